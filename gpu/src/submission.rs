//! One technique's GPU work recorded into one command encoder and submitted once, timed as a
//! whole: by timestamps where a [`GpuTimer`] is given (an empty compute pass writes the start
//! before the first recorded pass and another the end after the last, so the span covers
//! every render pass, copy and dispatch in between), else by the wall time from submission to
//! idle.
//!
//! ```ignore
//! let mut sub = Submission::new(ctx, "rsm_shoot", timer);
//! maps = rsm.generate_resident(ctx, &mut sub, …)?;   // render passes and copies
//! out = rsm.record_indirect(ctx, &mut sub, …)?;      // compute passes
//! let ms = sub.finish()?;                            // submit, wait, time
//! ```

use crate::context::GpuContext;
use crate::error::Result;
use crate::timing::GpuTimer;

/// Commands being recorded for one submission.
pub struct Submission<'a> {
    ctx: &'a GpuContext,
    label: &'static str,
    pub encoder: wgpu::CommandEncoder,
    timer: Option<&'a GpuTimer>,
}

impl<'a> Submission<'a> {
    /// Start recording; with a timer, the start timestamp is the first command.
    pub fn new(ctx: &'a GpuContext, label: &'static str, timer: Option<&'a GpuTimer>) -> Self {
        let mut encoder = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) });
        if let Some(t) = timer {
            encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("timestamp_start"),
                timestamp_writes: t.span_writes(true, false),
            });
        }
        Submission {
            ctx,
            label,
            encoder,
            timer,
        }
    }

    /// Submit everything recorded and wait for it; the time in ms (timestamps where a timer
    /// was given, else submission to idle).
    pub fn finish(self) -> Result<f64> {
        let Submission {
            ctx,
            label,
            mut encoder,
            timer,
        } = self;
        if let Some(t) = timer {
            encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("timestamp_end"),
                timestamp_writes: t.span_writes(false, true),
            });
            t.resolve(&mut encoder);
        }
        let mut submitted = std::time::Instant::now();
        ctx.scoped(label, || {
            let commands = encoder.finish();
            submitted = std::time::Instant::now();
            ctx.queue.submit([commands]);
        })?;
        ctx.wait()?;
        let wall = submitted.elapsed().as_secs_f64() * 1e3;
        match timer {
            Some(t) => t.read_ms(ctx),
            None => Ok(wall),
        }
    }
}
