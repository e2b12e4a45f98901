//! The report's reflective-shadow-map study, on one set of maps (64² per light view, so that
//! the exhaustive sum — every texel a pixel light at every pixel — stays affordable):
//!
//! 1. the error split of every RSM technique: sampling (the technique against the exhaustive
//!    sum), discretisation (the exhaustive sum against `onebounce-novis-lights`) and missing
//!    visibility (`onebounce-novis-lights` against `onebounce-lights`), beside the total
//!    (the technique against `onebounce-lights`); a table and a stacked bar chart;
//! 2. the cut-off sweep of VPL shooting (Dachsbacher and Stamminger 2005, section 5): each
//!    threshold's error against the same VPLs without cut-off, and its time;
//! 3. multi-resolution splatting (Nichols and Wyman 2009) against full-resolution splatting
//!    of the same VPLs, as the paper compares them, at several VPL counts: both errors
//!    against the exhaustive sum, their ratio, and the speed-up. (Across VPL counts the error
//!    is no guide to time: VPL error is heavy-tailed — a VPL next to a receiver spikes by
//!    1/d⁴ — so on one VPL set full splatting's RMSE need not fall with the VPL count.)
//!
//! Times are of the indirect pass alone (maps given — on the GPU, uploaded once and kept
//! there; VPL selection included for shooting and splatting), medians of three (one run for
//! passes over 250 ms): on the CPU wall clock; on the GPU each technique's passes in one
//! submission, timed by GPU timestamps where the adapter has them (`gpu_timing`), else
//! submission to idle.

use anyhow::Result;
use serde::Serialize;
use ssgi_gpu::GpuContext;
use ssgi_gpu::gpu_gbuffer::GpuGBuffer;
use ssgi_gpu::rsm::multires::MultiresPass;
use ssgi_gpu::rsm::{GpuTexels, RsmIndirect, RsmPass};
use ssgi_gpu::submission::Submission;
use ssgi_gpu::timing::{GpuTimer, TimingMethod};
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::image::png::Rgb8;
use ssgi_reference::image::{ColorImage, Image};
use ssgi_reference::metrics::errors;
use ssgi_reference::rsm::lowres::{LowResSettings, gather_interpolated};
use ssgi_reference::rsm::multires::{MultiresSettings, multires, multires_occluded};
use ssgi_reference::rsm::shoot::{ShootSettings, shoot, shoot_counted};
use ssgi_reference::rsm::{RsmSettings, exhaustive, gather, generate};
use ssgi_reference::scene::Scene;
use ssgi_reference::settings::line;

use crate::commands::report_rows::{GpuTimingPolicy, Truths};
use crate::techniques::TruthKind;
use crate::timing::{ONCE_OVER_MS, median_of};

/// Map side of the study.
const MAPS: u32 = 64;
/// VPL stride of the study's shooting and splatting: up to 1024 VPLs per 64² view, as many
/// as the defaults take from a 256² view.
pub const STRIDE: u32 = 2;
/// Repetitions of each timing, unless the first run takes over `ONCE_OVER_MS`: the study's
/// long passes (the exhaustive sum, full splats of thousands of VPLs) are timed once.
const REPS: usize = 3;

fn median_ms(f: impl FnMut() -> Result<f64>) -> Result<f64> {
    median_of(REPS, Some(ONCE_OVER_MS), f)
}

/// RMSE and bias of one comparison.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Error {
    pub rmse: f64,
    pub bias: f64,
}

fn error(reference: &Image, test: &Image) -> Result<Error> {
    let c = errors(reference, test)?;
    Ok(Error {
        rmse: c.rmse,
        bias: c.bias,
    })
}

/// One technique's error split.
#[derive(Debug, Serialize)]
pub struct SplitRow {
    pub technique: String,
    pub settings: String,
    /// Against the exhaustive sum over the same maps.
    pub sampling: Error,
    /// Against `onebounce-lights`.
    pub total: Error,
}

/// One technique with and without the occlusion test (`rsm::occlusion`).
#[derive(Debug, Serialize)]
pub struct OcclusionRow {
    pub technique: String,
    /// Against `onebounce-lights` (full visibility), without and with the test.
    pub total: Error,
    pub total_occluded: Error,
    /// Against `onebounce-novis-lights` (what the technique converges to without it).
    pub novis: Error,
    pub novis_occluded: Error,
    /// CPU time without and with the test (one run each).
    pub cpu_ms: f64,
    pub occluded_cpu_ms: f64,
}

/// The occlusion test's ray-march steps in the report's study.
pub const OCCLUSION_STEPS: u32 = 4;

/// One cut-off threshold of VPL shooting.
#[derive(Debug, Serialize)]
pub struct CutoffRow {
    /// c, as a fraction of a VPL's irradiance at 1 m.
    pub cutoff: f32,
    /// r = 1 m / √c, `None` for no cut-off.
    pub radius_m: Option<f32>,
    /// Against the same VPLs without cut-off (what the cut-off loses).
    pub lost: Error,
    /// Against `onebounce-novis-lights`.
    pub vs_truth: Error,
    pub cpu_ms: f64,
    pub gpu_ms: Option<f64>,
    /// The same cut-off with the 3D bounding volume (`volume = true`); `None` without one.
    pub volume: Option<VolumeRow>,
}

/// Shooting at one cut-off splatted only inside the VPLs' cut-off spheres.
#[derive(Debug, Serialize)]
pub struct VolumeRow {
    /// Against the same VPLs without cut-off.
    pub lost: Error,
    /// Against `onebounce-novis-lights`.
    pub vs_truth: Error,
    /// The fraction of the rectangle's (pixel, VPL) pairs it leaves out (0 where the sphere
    /// holds the scene: then its image is the rectangle's).
    pub pairs_saved: f64,
}

/// One VPL count of full- and multi-resolution splatting.
#[derive(Debug, Serialize)]
pub struct SplatRow {
    pub stride: u32,
    pub vpls: usize,
    /// Full-resolution splatting (no cut-off) against the exhaustive sum.
    pub full: Error,
    pub full_cpu_ms: f64,
    pub full_gpu_ms: Option<f64>,
    /// Multi-resolution splatting (default pyramid) against the exhaustive sum.
    pub multires: Error,
    pub patches: usize,
    pub multires_cpu_ms: f64,
    pub multires_gpu_ms: Option<f64>,
    /// Multi-resolution RMSE over full-resolution RMSE (≤ 1: no less accurate); `None` at
    /// stride 1, whose full splat is the exhaustive sum itself.
    pub error_ratio: Option<f64>,
    /// Full-resolution time over multi-resolution time.
    pub speedup_cpu: f64,
    pub speedup_gpu: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct RsmStudy {
    pub map_resolution: u32,
    pub views: usize,
    pub exhaustive_cpu_ms: f64,
    /// Why the GPU columns are empty, when they are.
    pub gpu_not_timed: Option<String>,
    /// How the GPU columns were timed, where they were.
    pub gpu_timing: Option<TimingMethod>,
    /// `onebounce-novis-lights` against the exhaustive sum's limit: the exhaustive sum
    /// against the no-visibility truth.
    pub discretisation: Error,
    /// `onebounce-lights` against `onebounce-novis-lights`.
    pub missing_visibility: Error,
    pub split: Vec<SplitRow>,
    /// The gather, its interpolated variant and multires with the occlusion test
    /// ([`OCCLUSION_STEPS`] steps) against without (shooting, which marches from every pixel
    /// to every VPL within its cut-off, would cost the report many seconds: see
    /// docs/rsm-study.md).
    pub occlusion: Vec<OcclusionRow>,
    pub cutoff_sweep: Vec<CutoffRow>,
    pub splatting: Vec<SplatRow>,
    /// The study's images (PNG files in the report folder): the exhaustive sum, then each
    /// technique of the split.
    pub images: Vec<String>,
    /// Their pictures, written by the caller.
    #[serde(skip)]
    pub previews: Vec<Rgb8>,
}

/// The GPU side of the study: its passes and the scene's G-buffer and maps on the GPU.
struct GpuStudy<'a> {
    ctx: &'a GpuContext,
    rsm: RsmPass,
    multires: MultiresPass,
    gb: GpuGBuffer,
    maps: GpuTexels,
    /// Where the adapter has timestamps.
    timer: Option<GpuTimer>,
}

/// The study, or `None` for a scene without lights (an RSM has nothing to carry).
pub fn study(
    scene: &Scene,
    g: &GBuffer,
    cam: &CameraMatrices,
    truths: &mut Truths,
    gpu: Option<&GpuContext>,
    policy: GpuTimingPolicy,
) -> Result<Option<RsmStudy>> {
    if scene.lights.is_empty() {
        return Ok(None);
    }
    let s = RsmSettings {
        resolution: MAPS,
        ..Default::default()
    };
    let views = generate(&scene.mesh, &scene.lights, &s);
    let m = MultiresSettings::default();
    // On the GPU: the same G-buffer and maps, uploaded once and kept there.
    let passes = match gpu.filter(|_| policy.study) {
        Some(ctx) => Some(GpuStudy {
            ctx,
            rsm: RsmPass::new(ctx)?,
            multires: MultiresPass::new(ctx)?,
            gb: GpuGBuffer::upload(ctx, g),
            maps: GpuTexels::from_views(ctx, &views),
            timer: GpuTimer::new(ctx, "rsm_study_timestamps"),
        }),
        None => None,
    };
    let novis = truths.get(TruthKind::OneBounceNoVisLights)?.clone();
    let full_vis = truths.get(TruthKind::OneBounceLights)?.clone();

    // Every pass below is timed by the same pattern: median of REPS runs, last image kept.
    fn timed(mut f: impl FnMut() -> ColorImage) -> Result<(ColorImage, f64)> {
        let mut image = None;
        let ms = median_ms(|| {
            let start = std::time::Instant::now();
            image = Some(f());
            Ok(start.elapsed().as_secs_f64() * 1e3)
        })?;
        Ok((image.expect("median_ms ran the pass"), ms))
    }
    let gpu_ms_of = |how: &dyn Fn(&GpuStudy) -> Result<f64>| -> Result<Option<f64>> {
        match &passes {
            Some(study) => Ok(Some(median_ms(|| how(study))?)),
            None => Ok(None),
        }
    };
    // Shooting selects its VPLs on the GPU (timed), and so does multi-resolution splatting.
    let shoot_gpu = |st: &GpuStudy, sh: ShootSettings| -> Result<f64> {
        let how = RsmIndirect::Shoot(sh);
        let timer = st.timer.as_ref();
        Ok(st
            .rsm
            .indirect_from(st.ctx, &st.gb, cam, &st.maps, &s, &how, timer)?
            .1)
    };
    let multires_gpu = |st: &GpuStudy, sh: ShootSettings| -> Result<f64> {
        let mut sub = Submission::new(st.ctx, "rsm_study_multires", st.timer.as_ref());
        let vpls = st
            .rsm
            .record_select_vpls(st.ctx, &mut sub, &st.maps, &s, &sh)?;
        st.multires
            .record(st.ctx, &mut sub, &st.gb, cam, &vpls, &m, s.occlusion_steps)?;
        Ok(sub.finish()?)
    };

    let (all_colour, exhaustive_cpu_ms) = timed(|| exhaustive(g, cam, &views))?;
    let all = all_colour.to_image();
    let shoot_settings = |stride: u32, cutoff: f32| ShootSettings {
        stride,
        cutoff,
        volume: false,
    };

    // 2. The cut-off sweep (first: its images serve the split and its own "lost" column).
    // (The notes show 1 %, 5 % and 7 %; 20 % and 50 %, r = 2.2 m and 1.4 m, reach into a
    // room-sized scene.)
    let mut swept = Vec::new();
    for c in [0.0, 0.01, 0.05, 0.07, 0.2, 0.5] {
        let sh = shoot_settings(STRIDE, c);
        let (image, cpu_ms) = timed(|| shoot(g, cam, &views, &sh))?;
        let gpu_ms = gpu_ms_of(&|st| shoot_gpu(st, sh))?;
        swept.push((c, sh, image, cpu_ms, gpu_ms));
    }
    let uncut = swept[0].2.to_image();
    let mut cutoff_sweep = Vec::new();
    for (c, sh, image, cpu_ms, gpu_ms) in &swept {
        let image = image.to_image();
        // The same cut-off splatted inside its sphere (the notes' 3D bounding volume), with
        // the pairs it leaves out (its time is the bench's). Where the sphere holds the whole
        // scene it computes the rectangle's image to the bit (the same terms in the same
        // order), so it is not run again.
        let (lo, hi) = scene.mesh.bounds();
        let holds_scene = (hi - lo).length_squared() <= 0.999 * sh.radius() * sh.radius();
        let volume = match (*c > 0.0, holds_scene) {
            (false, _) => None,
            (true, true) => Some(VolumeRow {
                lost: error(&uncut, &image)?,
                vs_truth: error(&novis, &image)?,
                pairs_saved: 0.0,
            }),
            (true, false) => {
                let vol = ShootSettings {
                    volume: true,
                    ..*sh
                };
                let (v_image, work) = shoot_counted(g, cam, &views, &vol);
                let v_image = v_image.to_image();
                Some(VolumeRow {
                    lost: error(&uncut, &v_image)?,
                    vs_truth: error(&novis, &v_image)?,
                    pairs_saved: work.saved(),
                })
            }
        };
        cutoff_sweep.push(CutoffRow {
            cutoff: *c,
            radius_m: sh.radius().is_finite().then_some(sh.radius()),
            lost: error(&uncut, &image)?,
            vs_truth: error(&novis, &image)?,
            cpu_ms: *cpu_ms,
            gpu_ms: *gpu_ms,
            volume,
        });
    }
    // The sweep's uncut shooting is section 3's full splat at the study's stride.
    let uncut_run = (swept[0].2.clone(), swept[0].3, swept[0].4);
    let shot_at_5 = swept.swap_remove(2).2;

    // 1. The split (each image's time kept for the occlusion rows below, one run each).
    let once = |f: &dyn Fn() -> ColorImage| {
        let start = std::time::Instant::now();
        let image = f();
        (image, start.elapsed().as_secs_f64() * 1e3)
    };
    let l = LowResSettings::default();
    let sh0 = shoot_settings(STRIDE, 0.0);
    let (gathered, gather_ms) = once(&|| gather(g, cam, &views, &s));
    let (interpolated, interpolated_ms) = once(&|| gather_interpolated(g, cam, &views, &s, &l).0);
    let (splatted, multires_ms) = once(&|| multires(g, cam, &views, &sh0, &m).0);
    let techniques: [(&str, String, ColorImage); 4] = [
        ("rsm-gather", line(&s), gathered),
        ("rsm-interpolated", line(&(s, l)), interpolated),
        (
            "rsm-shoot",
            line(&(s, shoot_settings(STRIDE, 0.05))),
            shot_at_5,
        ),
        ("rsm-multires", line(&(s, sh0, m)), splatted),
    ];
    let split = techniques
        .iter()
        .map(|(name, settings, image)| {
            let image = image.to_image();
            Ok(SplitRow {
                technique: name.to_string(),
                settings: settings.clone(),
                sampling: error(&all, &image)?,
                total: error(&full_vis, &image)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    // 1b. Occlusion by ray marching: how much of the missing visibility it recovers (the
    // same techniques and settings as the split's, whose images and times serve as "without").
    let occluded_s = RsmSettings {
        occlusion_steps: OCCLUSION_STEPS,
        ..s
    };
    type Run<'r> = &'r dyn Fn(&RsmSettings) -> ColorImage;
    let pairs: [(&str, Run, usize, f64); 3] = [
        ("rsm-gather", &|s| gather(g, cam, &views, s), 0, gather_ms),
        (
            "rsm-interpolated",
            &|s| gather_interpolated(g, cam, &views, s, &l).0,
            1,
            interpolated_ms,
        ),
        (
            "rsm-multires",
            &|s| multires_occluded(g, cam, &views, &sh0, &m, s.occlusion_steps).0,
            3,
            multires_ms,
        ),
    ];
    let mut occlusion = Vec::new();
    for (name, run, k, cpu_ms) in pairs {
        let open = techniques[k].2.to_image();
        let (blocked, occluded_cpu_ms) = once(&|| run(&occluded_s));
        let blocked = blocked.to_image();
        occlusion.push(OcclusionRow {
            technique: name.to_string(),
            total: error(&full_vis, &open)?,
            total_occluded: error(&full_vis, &blocked)?,
            novis: error(&novis, &open)?,
            novis_occluded: error(&novis, &blocked)?,
            cpu_ms,
            occluded_cpu_ms,
        });
    }

    let preview = |c: &ColorImage| Rgb8::color(c.width, c.height, &c.coverage, &c.value);
    let mut images = vec!["rsm-study-exhaustive.png".to_string()];
    let mut previews = vec![preview(&all_colour)];
    for (name, _, image) in &techniques {
        images.push(format!("rsm-study-{}.png", name.trim_start_matches("rsm-")));
        previews.push(preview(image));
    }

    // 3. Full- against multi-resolution splatting, VPL counts from every texel down.
    let mut splatting = Vec::new();
    for stride in [1, 2, 4, 8] {
        let sh = shoot_settings(stride, 0.0);
        let (full, full_cpu_ms, full_gpu_ms) = match stride == STRIDE {
            true => uncut_run.clone(),
            false => {
                let (image, ms) = timed(|| shoot(g, cam, &views, &sh))?;
                (image, ms, gpu_ms_of(&|st| shoot_gpu(st, sh))?)
            }
        };
        let full = full.to_image();
        let mut patches = 0;
        let (pyramid, multires_cpu_ms) = timed(|| {
            let (image, n) = multires(g, cam, &views, &sh, &m);
            patches = n;
            image
        })?;
        let pyramid = pyramid.to_image();
        let multires_gpu_ms = gpu_ms_of(&|st| multires_gpu(st, sh))?;
        let (full, multires) = (error(&all, &full)?, error(&all, &pyramid)?);
        splatting.push(SplatRow {
            stride,
            vpls: ssgi_reference::rsm::shoot::select_vpls(&views, &sh).len(),
            full,
            full_cpu_ms,
            full_gpu_ms,
            multires,
            patches,
            multires_cpu_ms,
            multires_gpu_ms,
            error_ratio: (stride > 1).then_some(multires.rmse / full.rmse),
            speedup_cpu: full_cpu_ms / multires_cpu_ms,
            speedup_gpu: full_gpu_ms.zip(multires_gpu_ms).map(|(f, m)| f / m),
        });
    }
    Ok(Some(RsmStudy {
        map_resolution: MAPS,
        views: views.len(),
        exhaustive_cpu_ms,
        gpu_timing: passes.as_ref().map(|p| match p.timer {
            Some(_) => TimingMethod::GpuTimestamps,
            None => TimingMethod::WallClock,
        }),
        gpu_not_timed: match gpu {
            None => Some("no GPU adapter".to_string()),
            Some(ctx) if !policy.study => Some(format!(
                "{} is a software adapter: its times would measure the CPU's emulation of a GPU \
                 (ssgi report --full-gpu-timing times them anyway; ssgi bench times the RSM passes)",
                ctx.description
            )),
            Some(_) => None,
        },
        discretisation: error(&novis, &all)?,
        missing_visibility: error(&full_vis, &novis)?,
        split,
        occlusion,
        cutoff_sweep,
        splatting,
        images,
        previews,
    }))
}
