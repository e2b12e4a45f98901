//! The report's study of SSDO's prefiltered sky (`ssdo.prefilter`; the course notes' "direct
//! lighting computed using prefiltered environment maps"), on a scene whose sky is a lat-long
//! map (a constant sky has one level, and prefiltering changes nothing):
//! at N = 8, 16 and 32 samples, without and with the prefiltered levels, SSDO's image
//! against the truth of its own definition (`direct --environment-only --radius R`), raw
//! and blurred, and its noise, the RMS of what the 4×4 blur removes (raw − blurred: the
//! pattern of 16 kernel rotations). The truth is a Monte Carlo estimate; on a sky of small
//! bright regions its own noise is no small part of an RMSE, so each row also gives the RMSE
//! corrected for it, √max(0, MSE − mean var(truth)) (`ssgi compare`'s
//! `rmse_noise_corrected`). Times: CPU and GPU, median of three (GPU: submission to idle or
//! timestamps, as the rows), the blur included.

use anyhow::Result;
use serde::Serialize;
use ssgi_gpu::GpuContext;
use ssgi_gpu::compute::Run;
use ssgi_gpu::gpu_gbuffer::GpuGBuffer;
use ssgi_gpu::ssdo::SsdoPass;
use ssgi_gpu::timing::GpuTimer;
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::image::Image;
use ssgi_reference::image::png::Rgb8;
use ssgi_reference::metrics::errors;
use ssgi_reference::scene::{Environment, Scene};
use ssgi_reference::settings::Settings;
use ssgi_reference::ssdo::{SsdoSettings, blur_color, ssdo_raw};

use crate::commands::report_rows::{GpuTimingPolicy, Truths};
use crate::techniques::TruthKind;
use crate::timing::median_of;

/// The sample counts of the study (the and the notes' range).
pub const SAMPLES: [u32; 3] = [8, 16, 32];

/// One image against the truth.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Error {
    pub rmse: f64,
    /// √max(0, MSE − mean var(truth)): the RMSE with the truth's own noise taken out.
    pub rmse_noise_corrected: Option<f64>,
    pub bias: f64,
}

fn error(truth: &Image, test: &Image) -> Result<Error> {
    let e = errors(truth, test)?;
    Ok(Error {
        rmse: e.rmse,
        rmse_noise_corrected: e.rmse_noise_corrected,
        bias: e.bias,
    })
}

/// One sample count with or without the prefiltered sky.
#[derive(Debug, Serialize)]
pub struct PrefilterRow {
    pub samples: u32,
    pub prefilter: bool,
    /// The blurred image (SSDO's output) against the truth.
    pub blurred: Error,
    /// The raw image (before the blur) against the truth.
    pub raw: Error,
    /// RMS of raw − blurred: the noise the blur removes.
    pub noise: f64,
    /// CPU time, raw pass and blur, ms.
    pub cpu_ms: f64,
    /// GPU time of both passes, ms (the rows' timing), where a GPU is at hand.
    pub gpu_ms: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct SsdoPrefilterStudy {
    /// The map's size and its number of prefiltered levels.
    pub map: (u32, u32),
    pub levels: usize,
    /// SSDO's radius R (the report's).
    pub radius: f32,
    /// The truth compared against (its key in the report's truths).
    pub truth: String,
    /// √(mean variance) of the truth: its own noise.
    pub truth_noise: Option<f64>,
    pub rows: Vec<PrefilterRow>,
    /// `ssdo-prefilter.png`: the truth, then N = 8 without and with prefiltering (blurred).
    pub image: String,
    #[serde(skip)]
    pub preview: Option<Rgb8>,
}

/// The study, when the scene's sky is a lat-long map and R is finite; `None` otherwise.
pub fn study(
    scene: &Scene,
    g: &GBuffer,
    cam: &CameraMatrices,
    truths: &mut Truths,
    gpu: Option<&GpuContext>,
    policy: GpuTimingPolicy,
) -> Result<Option<SsdoPrefilterStudy>> {
    let Environment::LatLong(map) = &scene.environment else {
        return Ok(None);
    };
    let radius = truths.radius();
    if !radius.is_finite() {
        return Ok(None);
    }
    let kind = TruthKind::DirectEnvironment { finite: true };
    let truth = truths.get(kind)?.clone();
    let env = &scene.environment;
    let gpu = match gpu {
        Some(ctx) => Some((
            ctx,
            SsdoPass::new(ctx)?,
            GpuGBuffer::upload(ctx, g),
            GpuTimer::new(ctx, "ssdo_study_timestamps"),
        )),
        None => None,
    };
    let mut rows = Vec::new();
    let mut pictures = Vec::new();
    for samples in SAMPLES {
        for prefilter in [false, true] {
            let s = SsdoSettings {
                radius,
                samples,
                prefilter,
                ..Default::default()
            };
            s.validate()?;
            let mut images = None;
            let cpu_ms = median_of(3, None, || {
                let start = std::time::Instant::now();
                let raw = ssdo_raw(g, cam, env, &s);
                let blurred = blur_color(g, &raw, &s.blur_settings);
                let ms = start.elapsed().as_secs_f64() * 1e3;
                images = Some((raw, blurred));
                Ok(ms)
            })?;
            let (raw, blurred) = images.expect("median_of ran the pass");
            let gpu_ms = match &gpu {
                Some((ctx, pass, gb, timer)) => Some(median_of(policy.row_runs, None, || {
                    let run = pass.run(ctx, gb, cam, env, &s, Run::FINAL.timed(timer.as_ref()))?;
                    Ok(run.raw_ms + run.blur_ms.unwrap_or(0.0))
                })?),
                None => None,
            };
            let (raw, blurred) = (raw.to_image(), blurred.to_image());
            if samples == SAMPLES[0] {
                pictures.push(Rgb8::preview(&blurred));
            }
            rows.push(PrefilterRow {
                samples,
                prefilter,
                blurred: error(&truth, &blurred)?,
                raw: error(&truth, &raw)?,
                noise: errors(&blurred, &raw)?.rmse,
                cpu_ms,
                gpu_ms,
            });
        }
    }
    let truth_noise = errors(&truth, &truth)?.reference_variance.map(f64::sqrt);
    let mut strip = vec![Rgb8::preview(&truth)];
    strip.extend(pictures);
    let strip: Option<Vec<Rgb8>> = strip.into_iter().collect();
    let preview = strip.map(|s| Rgb8::side_by_side(&s.iter().collect::<Vec<_>>(), 4));
    Ok(Some(SsdoPrefilterStudy {
        map: (map.width, map.height),
        levels: ssgi_reference::scene::EnvironmentLevels::new(env)
            .levels
            .len(),
        radius,
        truth: kind.name(),
        truth_noise,
        rows,
        image: "ssdo-prefilter.png".into(),
        preview,
    }))
}
