//! Timing GPU passes: timestamp queries where the adapter has them, wall time around a
//! submit-and-wait otherwise. Every figure says which it is.
//!
//! Software adapters are always timed by wall clock: on lavapipe (Mesa 22.3.6) compute-pass
//! timestamps read about 0.04 ms for a pass that takes 40 ms once any render pass has run on
//! the same device (measured with the HBAO pass at 512²); there the "GPU" is the CPU anyway,
//! and submit-to-idle wall time is what the work costs.

use serde::Serialize;

use crate::context::GpuContext;
use crate::error::Result;
use crate::readback::read_buffer;

/// How a GPU time was measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TimingMethod {
    /// Timestamps written by the GPU at the start and end of the pass.
    GpuTimestamps,
    /// Wall time from submission to completion (includes submission overhead).
    WallClock,
}

/// A pair of timestamp queries for one pass.
pub struct GpuTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    period_ns: f32,
}

impl GpuTimer {
    /// `None` when the device cannot write timestamps, or is a software adapter (see the
    /// module docs): time by wall clock then.
    pub fn new(ctx: &GpuContext, label: &str) -> Option<GpuTimer> {
        if ctx.description.is_software() {
            return None;
        }
        Self::where_supported(ctx, label)
    }

    /// A timer wherever the device writes timestamps, software adapters included (whose
    /// figures mean little): for the tests that check the timestamped path runs.
    #[doc(hidden)]
    pub fn where_supported(ctx: &GpuContext, label: &str) -> Option<GpuTimer> {
        if !ctx.timestamps {
            return None;
        }
        let set = ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some(label),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let resolve = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: 16,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        Some(GpuTimer {
            set,
            resolve,
            period_ns: ctx.queue.get_timestamp_period(),
        })
    }

    pub fn render_pass_writes(&self) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        }
    }

    /// The writes of one compute pass of several spanned by this timer: the start in the
    /// first, the end in the last, nothing in between (`None`).
    pub fn span_writes(
        &self,
        first: bool,
        last: bool,
    ) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        (first || last).then(|| wgpu::ComputePassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: first.then_some(0),
            end_of_pass_write_index: last.then_some(1),
        })
    }

    /// Record the resolve of both queries (after the pass, in the same encoder).
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.set, 0..2, &self.resolve, 0);
    }

    /// Milliseconds between the two timestamps (after the work was submitted).
    pub fn read_ms(&self, ctx: &GpuContext) -> Result<f64> {
        let t: Vec<u64> = read_buffer(ctx, &self.resolve, 2)?;
        Ok(t[1].saturating_sub(t[0]) as f64 * self.period_ns as f64 * 1e-6)
    }
}
