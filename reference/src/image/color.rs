//! Colour images: what every light technique (SSDO, shadow-mapped lights, RSMs) returns.

use glam::Vec3;

use crate::gbuffer::GBuffer;
use crate::image::{Channel, Image};

/// A linear RGB image with coverage (`R`, `G`, `B`, `A` in EXR).
#[derive(Clone, Debug, PartialEq)]
pub struct ColorImage {
    pub width: u32,
    pub height: u32,
    pub value: Vec<Vec3>,
    pub coverage: Vec<bool>,
}

impl ColorImage {
    pub fn to_image(&self) -> Image {
        let mut img = Image::new(self.width, self.height);
        img.push(Channel::coverage(&self.coverage));
        for (k, name) in ["R", "G", "B"].iter().enumerate() {
            img.push(Channel::f32(
                name,
                self.value.iter().map(|v| v[k]).collect(),
            ));
        }
        img
    }

    pub(crate) fn from_fn(g: &GBuffer, f: impl Fn(u32, u32, usize) -> Vec3 + Sync) -> ColorImage {
        ColorImage {
            width: g.width,
            height: g.height,
            value: g.map_covered(f),
            coverage: g.coverage(),
        }
    }
}
