//! Images as named channels (the EXR model), their EXR files and PNG previews.
//!
//! Conventions (DESIGN.md): every EXR has a coverage channel `A` (1 where geometry was hit);
//! scalar quantities are `Y`, colours `R`, `G`, `B`; a truth image adds `Y.var` (the variance
//! of the mean). Row 0 is the top row.

mod color;
pub mod exr;
pub mod png;

pub use color::ColorImage;

use std::path::{Path, PathBuf};

use glam::Vec3;

use crate::error::{Error, Result};

/// The samples of one channel.
#[derive(Clone, Debug, PartialEq)]
pub enum Samples {
    F32(Vec<f32>),
    U32(Vec<u32>),
}

/// One named channel.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    pub name: String,
    pub samples: Samples,
}

impl Channel {
    /// The coverage channel `A`: 1 where covered, 0 elsewhere.
    pub fn coverage(mask: &[bool]) -> Channel {
        Channel::f32(
            "A",
            mask.iter().map(|&c| if c { 1.0 } else { 0.0 }).collect(),
        )
    }

    pub fn f32(name: &str, data: Vec<f32>) -> Channel {
        Channel {
            name: name.to_string(),
            samples: Samples::F32(data),
        }
    }

    pub fn u32(name: &str, data: Vec<u32>) -> Channel {
        Channel {
            name: name.to_string(),
            samples: Samples::U32(data),
        }
    }

    pub fn len(&self) -> usize {
        match &self.samples {
            Samples::F32(v) => v.len(),
            Samples::U32(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A width × height image made of named channels of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub channels: Vec<Channel>,
}

impl Image {
    pub fn new(width: u32, height: u32) -> Image {
        Image {
            width,
            height,
            channels: Vec::new(),
        }
    }

    pub fn pixel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }

    pub fn push(&mut self, channel: Channel) {
        debug_assert_eq!(
            channel.len(),
            self.pixel_count(),
            "channel {}",
            channel.name
        );
        self.channels.push(channel);
    }

    /// Push a vector quantity as three channels `prefix.c0`, `prefix.c1`, `prefix.c2`.
    pub fn push_vec3(&mut self, prefix: &str, names: [&str; 3], v: &[Vec3]) {
        for (k, name) in names.iter().enumerate() {
            let data = v.iter().map(|p| p[k]).collect();
            self.push(Channel::f32(&format!("{prefix}.{name}"), data));
        }
    }

    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// A float channel by name.
    pub fn f32_channel(&self, name: &str) -> Option<&[f32]> {
        match &self.channel(name)?.samples {
            Samples::F32(v) => Some(v),
            Samples::U32(_) => None,
        }
    }

    /// The coverage mask: channel `A` > ½.
    pub fn coverage(&self) -> Option<Vec<bool>> {
        Some(self.f32_channel("A")?.iter().map(|&a| a > 0.5).collect())
    }
}

/// Write a file through a temporary sibling and a rename, so that a failure never leaves a
/// partial file under the final name.
pub fn write_atomically(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let name = path
        .file_name()
        .ok_or_else(|| Error::Image {
            path: path.to_path_buf(),
            message: "not a file name".into(),
        })?
        .to_string_lossy();
    let tmp: PathBuf = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let result =
        write(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
