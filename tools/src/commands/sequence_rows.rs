//! The rows of `ssgi sequence`: a configured technique, run frame after frame on the CPU or
//! the GPU, with or without the temporal accumulation stage after it (its history carried
//! from frame to frame on the backend that runs it).

use anyhow::Result;
use glam::Vec3;
use ssgi_gpu::GpuContext;
use ssgi_gpu::gpu_gbuffer::GpuGBuffer;
use ssgi_gpu::temporal::accumulate::{AccumulatePass, GpuHistory, upload_current};
use ssgi_reference::ao::AoImage;
use ssgi_reference::image::ColorImage;
use ssgi_reference::temporal::accumulate::{History, TemporalSettings, accumulate};
use ssgi_reference::temporal::reprojection::Reprojected;
use ssgi_reference::temporal::sequence::Frame as SequenceFrame;

use crate::techniques::{Configured, Frame, GpuFrame, GpuPasses, Output};

/// One row: a technique, and the accumulation's state when it has the stage.
pub struct Row {
    pub technique: Box<dyn Configured>,
    /// The stage's settings, when the row accumulates.
    pub temporal: Option<TemporalSettings>,
    /// Its label where it is a variant (`gtao[slices=1]`).
    label: Option<String>,
    cpu_history: Option<History>,
    gpu_history: Option<GpuHistory>,
}

/// What the GPU rows of one frame share: the context, the passes, the frame's G-buffer on the
/// GPU and its reprojection buffer.
pub struct GpuShared<'a> {
    pub ctx: &'a GpuContext,
    pub passes: &'a GpuPasses,
    pub gb: &'a GpuGBuffer,
    pub reprojection: &'a ssgi_gpu::wgpu::Buffer,
    pub accumulate: &'a AccumulatePass,
}

/// A technique's image as per-pixel values for the stage: AO in x (1 channel) or RGB (3).
fn values(out: &Output) -> (Vec<Vec3>, usize) {
    match out {
        Output::Ao(a) => (a.value.iter().map(|&v| Vec3::new(v, 0.0, 0.0)).collect(), 1),
        Output::Color(c) => (c.value.clone(), 3),
    }
}

/// The stage's history as the technique's kind of image.
fn from_history(h: &History, channels: usize, coverage: Vec<bool>) -> Output {
    if channels == 1 {
        Output::Ao(AoImage {
            width: h.width,
            height: h.height,
            value: h.channel(0),
            coverage,
        })
    } else {
        Output::Color(ColorImage {
            width: h.width,
            height: h.height,
            value: h.value.iter().map(|v| v.truncate()).collect(),
            coverage,
        })
    }
}

impl Row {
    pub fn new(
        technique: Box<dyn Configured>,
        temporal: Option<TemporalSettings>,
        label: Option<String>,
    ) -> Row {
        Row {
            technique,
            temporal,
            label,
            cpu_history: None,
            gpu_history: None,
        }
    }

    /// Its name in files and tables: the technique's (or the variant's label),
    /// `+accumulate` with the stage.
    pub fn name(&self) -> String {
        let base = self
            .label
            .clone()
            .unwrap_or_else(|| self.technique.entry().name().to_string());
        match self.temporal {
            Some(_) => format!("{base}+accumulate"),
            None => base.to_string(),
        }
    }

    /// Frame `f` on the CPU (`r`: its reprojection into the frame before, `None` for the
    /// first frame).
    pub fn step_cpu(&mut self, f: &SequenceFrame, r: Option<&[Reprojected]>) -> Result<Output> {
        let out = self.technique.run_cpu(&Frame {
            g: &f.g,
            cam: &f.cam,
            scene: &f.scene,
        })?;
        let Some(s) = self.temporal else {
            return Ok(out);
        };
        let (current, channels) = values(&out);
        let none = vec![Reprojected::default(); f.g.len()];
        let history = match r {
            Some(_) => self.cpu_history.as_ref(),
            None => None,
        };
        let h = accumulate(&current, channels, &f.g, r.unwrap_or(&none), history, &s);
        let out = from_history(&h, channels, f.g.coverage());
        self.cpu_history = Some(h);
        Ok(out)
    }

    /// Frame `f` on the GPU, on the frame's shared G-buffer and reprojection.
    pub fn step_gpu(
        &mut self,
        f: &SequenceFrame,
        shared: &GpuShared,
        first: bool,
    ) -> Result<Output> {
        let (out, _) = self.technique.run_gpu(&GpuFrame {
            ctx: shared.ctx,
            passes: shared.passes,
            gb: shared.gb,
            cam: &f.cam,
            scene: &f.scene,
            timer: None,
        })?;
        let Some(s) = self.temporal else {
            return Ok(out);
        };
        let (current, channels) = values(&out);
        let history = if first {
            None
        } else {
            self.gpu_history.as_ref()
        };
        let h = shared.accumulate.run(
            shared.ctx,
            GpuGBuffer::upload(shared.ctx, &f.g),
            &upload_current(shared.ctx, &current),
            channels as u32,
            shared.reprojection,
            history,
            &s,
        )?;
        let out = from_history(&h.read(shared.ctx)?, channels, f.g.coverage());
        self.gpu_history = Some(h);
        Ok(out)
    }
}
