//! The temporal accumulation pass: twin of `ssgi_reference::temporal::accumulate`.
//!
//! The history lives on the GPU between frames ([`GpuHistory`]): the accumulated
//! (value, count) buffer and the G-buffer textures of the frame it was made in.

use glam::{Vec3, Vec4};
use ssgi_reference::params::AccumulateParams;
use ssgi_reference::temporal::accumulate::{History, TemporalSettings};

use crate::compute::{ComputePass, color_buffer};
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::readback::{read_buffer, read_texture_f32};
use crate::{shaders, upload};

pub struct AccumulatePass {
    pass: ComputePass,
}

/// The accumulated image of one frame on the GPU and the G-buffer it was made with.
pub struct GpuHistory {
    /// (value, count) per pixel.
    pub value: wgpu::Buffer,
    pub gbuffer: GpuGBuffer,
}

impl GpuHistory {
    /// Read back as the reference's type.
    pub fn read(&self, ctx: &GpuContext) -> Result<History> {
        let gb = &self.gbuffer;
        let value: Vec<[f32; 4]> = read_buffer(ctx, &self.value, gb.pixel_count())?;
        let position = read_texture_f32(ctx, &gb.position)?;
        let normal = read_texture_f32(ctx, &gb.normal)?;
        Ok(History {
            width: gb.width,
            height: gb.height,
            value: value.into_iter().map(Vec4::from_array).collect(),
            depth: position.chunks_exact(4).map(|p| p[3]).collect(),
            normal: normal
                .chunks_exact(4)
                .map(|n| Vec3::new(n[0], n[1], n[2]))
                .collect(),
        })
    }
}

impl AccumulatePass {
    pub fn new(ctx: &GpuContext) -> Result<AccumulatePass> {
        Self::with_source(ctx, shaders::accumulate())
    }

    /// The pass compiled from another source (the parity tests' mutations).
    #[doc(hidden)]
    pub fn with_source(ctx: &GpuContext, source: String) -> Result<AccumulatePass> {
        Ok(AccumulatePass {
            pass: ComputePass::new(ctx, "temporal_accumulate", source)?,
        })
    }

    /// One frame: `current` (one vec4 per pixel, AO in x or RGB; `channels` 1 or 3) on the
    /// G-buffer `gb`, its reprojection (two vec4 per pixel) and the previous frame's history.
    /// Returns the new history, which keeps `gb`.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: GpuGBuffer,
        current: &wgpu::Buffer,
        channels: u32,
        reprojection: &wgpu::Buffer,
        history: Option<&GpuHistory>,
        s: &TemporalSettings,
    ) -> Result<GpuHistory> {
        Ok(self
            .run_timed(ctx, gb, current, channels, reprojection, history, s, None)?
            .0)
    }

    /// [`AccumulatePass::run`] and the pass's time, ms (`timer`'s timestamps where given, else
    /// the wall time from submission to idle; uploads not included).
    #[allow(clippy::too_many_arguments)]
    pub fn run_timed(
        &self,
        ctx: &GpuContext,
        gb: GpuGBuffer,
        current: &wgpu::Buffer,
        channels: u32,
        reprojection: &wgpu::Buffer,
        history: Option<&GpuHistory>,
        s: &TemporalSettings,
        timer: Option<&crate::timing::GpuTimer>,
    ) -> Result<(GpuHistory, f64)> {
        let params = upload::uniform(
            ctx,
            "accumulate_params",
            &AccumulateParams {
                size: [gb.width, gb.height, channels, history.is_some() as u32],
                settings: [s.alpha, s.gamma, s.depth_tolerance, s.normal_threshold],
                flags: [s.clip as u32, 0, 0, 0],
            },
        );
        let out = color_buffer(ctx, "accumulated", gb.pixel_count());
        let none = upload::storage(ctx, "no_history", &[[0f32; 4]]);
        let (past, past_gb) = match history {
            Some(h) => (&h.value, &h.gbuffer),
            None => (&none, &gb),
        };
        let ms = self
            .pass
            .bind()
            .buffer("params", &params)
            .texture("gbuffer_position", &gb.position)
            .buffers([
                ("current", current),
                ("reprojection", reprojection),
                ("history", past),
                ("accumulated", &out),
            ])
            .texture("history_position", &past_gb.position)
            .texture("history_normal", &past_gb.normal)
            .dispatch(ctx, gb.width, gb.height, timer)?;
        Ok((
            GpuHistory {
                value: out,
                gbuffer: gb,
            },
            ms,
        ))
    }
}

/// Per-pixel values as the pass's `current` buffer (one vec4 per pixel).
pub fn upload_current(ctx: &GpuContext, values: &[Vec3]) -> wgpu::Buffer {
    let texels: Vec<[f32; 4]> = values.iter().map(|v| v.extend(0.0).to_array()).collect();
    upload::storage(ctx, "accumulate_current", &texels)
}
crate::compiled_by_new!(AccumulatePass);
