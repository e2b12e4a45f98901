//! `ssgi bench`'s temporal rows: the motion vectors and the accumulation stage on one frame
//! (the view reprojected into itself, so every pixel has a history and takes the stage's
//! whole path: bilinear taps, rejection tests, the 3×3 clip, the blend), CPU and GPU.

use anyhow::Result;
use glam::Vec3;
use serde::Serialize;
use ssgi_gpu::GpuContext;
use ssgi_gpu::gpu_gbuffer::GpuGBuffer;
use ssgi_gpu::temporal::accumulate::{AccumulatePass, GpuHistory, upload_current};
use ssgi_gpu::temporal::reprojection::ReprojectionPass;
use ssgi_gpu::timing::{GpuTimer, TimingMethod};
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::temporal::accumulate::{TemporalSettings, accumulate};
use ssgi_reference::temporal::reprojection::{Previous, reproject};

use super::bench::{GpuTime, time};
use crate::timing::median;

#[derive(Serialize)]
pub struct TemporalBench {
    /// Motion vectors of every pixel (CPU, ms; GPU pass time).
    pub reproject_cpu_ms: f64,
    pub reproject_gpu: Option<GpuTime>,
    /// One frame of the accumulation stage on an AO image (CPU, ms; GPU pass time).
    pub accumulate_cpu_ms: f64,
    pub accumulate_gpu: Option<GpuTime>,
}

pub fn measure(
    g: &GBuffer,
    cam: &CameraMatrices,
    gpu: Option<&GpuContext>,
    reps: usize,
) -> Result<TemporalBench> {
    let prev = Previous {
        cam,
        displacements: &[],
        object_of: &[],
    };
    let s = TemporalSettings {
        accumulate: true,
        ..Default::default()
    };
    let r = reproject(g, cam, &prev);
    let current: Vec<Vec3> = (0..g.len())
        .map(|k| Vec3::new(((k * 7919) % 101) as f32 / 100.0, 0.0, 0.0))
        .collect();
    let history = accumulate(&current, 1, g, &r, None, &s);
    let reproject_cpu_ms = time(reps, || reproject(g, cam, &prev)) * 1e3;
    let accumulate_cpu_ms = time(reps, || accumulate(&current, 1, g, &r, Some(&history), &s)) * 1e3;
    let (reproject_gpu, accumulate_gpu) = match gpu {
        None => (None, None),
        Some(ctx) => {
            let timer = GpuTimer::new(ctx, "bench_temporal_timestamps");
            let method = if timer.is_some() {
                TimingMethod::GpuTimestamps
            } else {
                TimingMethod::WallClock
            };
            let gb = GpuGBuffer::upload(ctx, g);
            let pass = ReprojectionPass::new(ctx)?;
            let (motion, _) = pass.run_timed(ctx, &gb, &g.prim, cam, &prev, timer.as_ref())?;
            let mut ms = Vec::new();
            for _ in 0..reps {
                ms.push(
                    pass.run_timed(ctx, &gb, &g.prim, cam, &prev, timer.as_ref())?
                        .1,
                );
            }
            let reproject = GpuTime {
                ms: median(ms),
                method,
            };
            let acc = AccumulatePass::new(ctx)?;
            let values = upload_current(ctx, &current);
            let past = GpuHistory {
                value: ssgi_gpu::upload::storage(
                    ctx,
                    "bench_history",
                    &history
                        .value
                        .iter()
                        .map(|v| v.to_array())
                        .collect::<Vec<_>>(),
                ),
                gbuffer: GpuGBuffer::upload(ctx, g),
            };
            let mut ms = Vec::new();
            for k in 0..=reps {
                let (_, t) = acc.run_timed(
                    ctx,
                    GpuGBuffer::upload(ctx, g),
                    &values,
                    1,
                    &motion,
                    Some(&past),
                    &s,
                    timer.as_ref(),
                )?;
                if k > 0 {
                    ms.push(t); // the first is the warm-up
                }
            }
            (
                Some(reproject),
                Some(GpuTime {
                    ms: median(ms),
                    method,
                }),
            )
        }
    };
    Ok(TemporalBench {
        reproject_cpu_ms,
        reproject_gpu,
        accumulate_cpu_ms,
        accumulate_gpu,
    })
}
