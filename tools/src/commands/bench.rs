//! `ssgi bench`: how fast the reference is, measured, with the machine named.
//!
//! Per scene (at 512×384 by default, 1024×768 with `--profile full`, 256×192 with `quick`;
//! the expected time is printed first and each item as it is measured): every screen-space
//! technique (default settings, blur included) on
//! the CPU reference and on the GPU, with the ratio; BVH build time, CPU G-buffer time, GPU
//! G-buffer pass time (GPU
//! timestamps where the adapter has them, wall time of submit-to-idle otherwise, labelled) and
//! ground-truth AO rays per second with R = 0.5 m and R = ∞. Every figure is the median of
//! several runs in this process. Without an adapter the GPU figures are absent and the reason
//! is printed.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;
use ssgi_gpu::GpuContext;
use ssgi_gpu::gbuffer::{GBufferPass, GpuMesh};
use ssgi_gpu::gpu_gbuffer::GpuGBuffer;
use ssgi_gpu::timing::{GpuTimer, TimingMethod};
use ssgi_reference::bvh::Tracer;
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::raster::rasterize;
use ssgi_reference::rsm::shoot::{ShootSettings, splat_work};
use ssgi_reference::rsm::{RsmSettings, generate};
use ssgi_reference::scene::Mesh;
use ssgi_reference::truth::ao::{AoTruthSettings, ao_truth};

use crate::cli::SceneArgs;
use crate::machine::{Machine, describe};
use crate::output::check_parent;
use crate::scenes;
use crate::techniques::{Entry, Frame, GpuFrame, GpuPasses, RSM_SHOOT, reported};
use crate::timing::median;

const SCENES: [&str; 2] = ["cornell-box", "courtyard"];

/// The scene and cut-offs (the course notes' 1 %, 5 % and 7 %) at which shooting is also
/// measured with the 3D bounding volume (`volume = true`) against the rectangle alone.
const VOLUME_SCENE: &str = "courtyard";
const VOLUME_CUTOFFS: [f32; 3] = [0.01, 0.05, 0.07];

#[derive(Serialize)]
struct Bench {
    profile: Profile,
    machine: Machine,
    /// Why there are no GPU figures, when there are none.
    gpu_unavailable: Option<String>,
    /// What the ray rates are read against (not measured here).
    ray_anchor: &'static str,
    width: u32,
    height: u32,
    repetitions: usize,
    scenes: Vec<SceneBench>,
}

#[derive(Serialize)]
struct SceneBench {
    scene: String,
    triangles: usize,
    bvh_build_ms: f64,
    gbuffer_cpu_ms: f64,
    gbuffer_gpu: Option<GpuTime>,
    ao: Vec<AoBench>,
    /// The traversal's any-hit and closest-hit rates on the AO truth's rays.
    rays: super::bench_rays::RayRates,
    /// The same on the GPU (`None` without an adapter): the GPU AO truth's rays.
    gpu_rays: Option<super::bench_rays::GpuRayRates>,
    /// Each screen-space technique (default settings, blur included) on CPU and GPU.
    techniques: Vec<TechniqueBench>,
    /// SSDO's cost relative to SSAO's on each backend (the paper reports a few percent more).
    ssdo_over_ssao_cpu: f64,
    ssdo_over_ssao_gpu: Option<f64>,
    /// SSDO direct + indirect (with its shadow-mapped lights) relative to SSAO (the paper
    /// reports about 30 % more for the bounce).
    ssdo_indirect_over_ssao_cpu: f64,
    ssdo_indirect_over_ssao_gpu: Option<f64>,
    /// (CPU, GPU) time of full-resolution splatting over multi-resolution splatting of the
    /// same VPLs (the paper's speed-up; their error is compared in the report).
    full_splat_over_multires: (f64, Option<f64>),
    /// On the courtyard: shooting's work by rectangle and by 3D volume at each cut-off.
    volume_work: Vec<VolumeWork>,
    /// The motion vectors and the accumulation stage on one frame.
    temporal: super::bench_temporal::TemporalBench,
    /// A sequence's truth cost per frame: the BVH build of the frame's mesh and the AO truth
    /// at R = 0.5 m (the sum of the two measured above; `ssgi sequence` rebuilds the BVH for
    /// every frame).
    sequence_truth_ms_per_frame: f64,
}

#[derive(Serialize)]
struct VolumeWork {
    cutoff: f32,
    /// (pixel, VPL) pairs over covered pixels (`rsm::shoot::splat_work`).
    work: ssgi_reference::rsm::shoot::SplatWork,
    /// The fraction of the rectangle's pairs the volume leaves out.
    saved: f64,
}

#[derive(Serialize)]
struct TechniqueBench {
    technique: String,
    /// The settings benchmarked (map resolution, VPL stride, thresholds, …).
    settings: String,
    /// VPLs taken from the maps (shooting and splatting).
    vpls: Option<usize>,
    cpu_ms: f64,
    gpu: Option<GpuTime>,
    /// CPU time / GPU time, measured in this run.
    cpu_over_gpu: Option<f64>,
}

#[derive(Serialize)]
pub(super) struct GpuTime {
    pub ms: f64,
    pub method: TimingMethod,
}

#[derive(Serialize)]
struct AoBench {
    radius: Option<f32>,
    spp: u32,
    rays: u64,
    seconds: f64,
    rays_per_second: f64,
}

/// (CPU, GPU) time of `name` relative to `base`'s.
fn cost_ratio(rows: &[TechniqueBench], name: &str, base: &str) -> (f64, Option<f64>) {
    let (t, base) = (by_name(rows, name), by_name(rows, base));
    let gpu = match (&t.gpu, &base.gpu) {
        (Some(a), Some(b)) => Some(a.ms / b.ms),
        _ => None,
    };
    (t.cpu_ms / base.cpu_ms, gpu)
}

fn by_name<'a>(rows: &'a [TechniqueBench], name: &str) -> &'a TechniqueBench {
    rows.iter()
        .find(|t| t.technique == name)
        .expect("every reported technique is benchmarked")
}

pub(super) fn time<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    median(
        (0..reps)
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(f());
                start.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// How much `ssgi bench` measures: the image size, the repetitions (each figure their median)
/// and the truth's rays per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    /// 256×192, one run: a smoke test, not for quoting.
    Quick,
    /// 512×384, median of 3: the default, a few minutes.
    Standard,
    /// 1024×768, median of 5: the figures the README quotes.
    Full,
}

impl Profile {
    /// (width, height, repetitions, truth spp).
    fn size(self) -> (u32, u32, usize, u32) {
        match self {
            Profile::Quick => (256, 192, 1, 1),
            Profile::Standard => (512, 384, 3, 4),
            Profile::Full => (1024, 768, 5, 8),
        }
    }

    /// What it costs on the development machine (2 cores, lavapipe), stated before the run
    /// starts, as the range measured: on 2026-12-20's AVX-512 host quick took 16 s, standard
    /// 64–82 s and full 8.1 minutes; on the slower hosts of earlier builds, quick 28 s,
    /// standard 221 s and full 26 minutes (the GPU truth's rays on lavapipe included).
    fn expected(self) -> &'static str {
        match self {
            Profile::Quick => "15-30 s on 2 cores",
            Profile::Standard => "1-4 minutes on 2 cores",
            Profile::Full => "8-26 minutes on 2 cores",
        }
    }
}

/// One line per measured item on stderr: a bar where stderr is a terminal, else a line each
/// (so a log shows the run moving too).
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    done: u64,
    total: u64,
    start: Instant,
}

impl Progress {
    fn new(total: u64) -> Progress {
        use std::io::IsTerminal;
        let bar = std::io::stderr()
            .is_terminal()
            .then(|| crate::progress::bar(total, "bench"));
        Progress {
            bar,
            done: 0,
            total,
            start: Instant::now(),
        }
    }

    /// `what` is measured next.
    fn step(&mut self, what: &str) {
        self.done += 1;
        match &self.bar {
            Some(bar) => {
                bar.set_message(what.to_string());
                bar.inc(1);
            }
            None => eprintln!(
                "bench [{:>3}/{}] {what} ({:.0} s)",
                self.done,
                self.total,
                self.start.elapsed().as_secs_f64()
            ),
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

pub fn run(json: bool, out: Option<&Path>, profile: Profile) -> Result<()> {
    if let Some(out) = out {
        check_parent(out)?;
    }
    let (width, height, reps, spp) = profile.size();
    eprintln!(
        "ssgi bench ({profile:?}: {width}×{height}, median of {reps}; {}): {}{}",
        profile.expected(),
        SCENES.join(", "),
        if profile == Profile::Full {
            String::new()
        } else {
            format!(
                "; --profile full measures 1024×768 ({})",
                Profile::Full.expected()
            )
        }
    );
    // Per scene: BVH, CPU and GPU G-buffer, each technique, the full splat, two AO truths,
    // CPU and GPU rays; on one scene the volume's five rows and its work counts.
    let per_scene = 3 + reported().count() as u64 + 1 + 2 + 2 + 1;
    let volume = 2 * VOLUME_CUTOFFS.len() as u64 - 1 + 1;
    let mut progress = Progress::new(per_scene * SCENES.len() as u64 + volume);
    let gpu = GpuContext::new().and_then(|ctx| {
        let pass = GBufferPass::new(&ctx)?;
        Ok((ctx, pass))
    });
    let mut results = Vec::new();
    for name in SCENES {
        let scene = scenes::load(&SceneArgs {
            scene: name.to_string(),
            width: Some(width),
            height: Some(height),
        })?;
        let cam = scene.matrices()?;
        progress.step(&format!("{name}: BVH build"));
        let bvh_s = time(reps, || Tracer::build(&scene.mesh));
        progress.step(&format!("{name}: CPU G-buffer"));
        // Buffers reused across frames, as a renderer would: the time is the work, not the
        // first touch of fresh memory.
        let (mut frame, mut fragments) = (GBuffer::empty(), rasterize(&scene.mesh, &cam));
        let gbuffer_s = time(reps, || {
            frame.rasterize_into(&scene.mesh, &cam, &mut fragments)
        });
        progress.step(&format!("{name}: GPU G-buffer"));
        let gbuffer_gpu = match &gpu {
            Ok((ctx, pass)) => Some(gpu_gbuffer_time(ctx, pass, &scene.mesh, &cam, reps)?),
            Err(_) => None,
        };
        let tracer = Tracer::build(&scene.mesh);
        let g = GBuffer::rasterize(&scene.mesh, &cam);
        let mut techniques = Vec::new();
        let gpu_ao = match &gpu {
            Ok((ctx, _)) => Some((ctx, GpuPasses::new(), GpuGBuffer::upload(ctx, &g))),
            Err(_) => None,
        };
        // Every technique at its defaults, and full-resolution splatting (shooting without
        // cut-off): the baseline multi-resolution splatting is measured against.
        let full_splat: &'static dyn Entry = &RSM_SHOOT;
        let mut runs: Vec<(&dyn Entry, String, Vec<String>)> = reported()
            .map(|t| (t, t.name().to_string(), vec![]))
            .chain([(
                full_splat,
                "rsm-shoot cutoff=0".to_string(),
                vec!["cutoff=0".to_string()],
            )])
            .collect();
        if name == VOLUME_SCENE {
            for c in VOLUME_CUTOFFS {
                for volume in [false, true] {
                    // The default cut-off's rectangle row is rsm-shoot's own.
                    if c == ShootSettings::default().cutoff && !volume {
                        continue;
                    }
                    let mut sets = vec![format!("cutoff={c}")];
                    if volume {
                        sets.push("volume=true".to_string());
                    }
                    runs.push((&RSM_SHOOT, format!("rsm-shoot {}", sets.join(" ")), sets));
                }
            }
        }
        let frame = Frame {
            g: &g,
            cam: &cam,
            scene: &scene,
        };
        for (entry, label, sets) in runs {
            progress.step(&format!("{name}: {label}"));
            let t = entry.configure(&scene, &sets)?;
            let cpu_ms = time(reps, || t.run_cpu(&frame)) * 1e3;
            let gpu_time = match &gpu_ao {
                Some((ctx, passes, gb)) => {
                    let timer = GpuTimer::new(ctx, "bench_ao_timestamps");
                    let frame = GpuFrame {
                        ctx,
                        passes,
                        gb,
                        cam: &cam,
                        scene: &scene,
                        timer: timer.as_ref(),
                    };
                    t.run_gpu(&frame)?; // warm-up
                    let mut ms = Vec::new();
                    for _ in 0..reps {
                        ms.push(t.run_gpu(&frame)?.1);
                    }
                    Some(GpuTime {
                        ms: median(ms),
                        method: t.gpu_timing(timer.is_some()),
                    })
                }
                None => None,
            };
            techniques.push(TechniqueBench {
                technique: label,
                settings: t.settings_text(),
                vpls: t.vpl_count(&scene),
                cpu_ms,
                cpu_over_gpu: gpu_time.as_ref().map(|g| cpu_ms / g.ms),
                gpu: gpu_time,
            });
        }
        progress.step(&format!("{name}: motion vectors and accumulation"));
        let temporal =
            super::bench_temporal::measure(&g, &cam, gpu.as_ref().ok().map(|(ctx, _)| ctx), reps)?;
        let mut ao = Vec::new();
        for radius in [0.5, f32::INFINITY] {
            progress.step(&format!("{name}: AO truth rays, R = {radius}"));
            let s = AoTruthSettings {
                spp,
                seed: 0,
                radius,
                ..Default::default()
            };
            let seconds = time(reps.min(3), || ao_truth(&tracer, &g, &cam, &s, &|_| {}));
            let rays = g.coverage_count() as u64 * spp as u64;
            ao.push(AoBench {
                radius: radius.is_finite().then_some(radius),
                spp,
                rays,
                seconds,
                rays_per_second: rays as f64 / seconds,
            });
        }
        progress.step(&format!("{name}: any-hit and closest-hit rays"));
        let rays = super::bench_rays::measure(&tracer, &g, &cam, spp, reps.min(3));
        progress.step(&format!("{name}: GPU any-hit and closest-hit rays"));
        let gpu_rays = match &gpu {
            Ok((ctx, _)) => Some(super::bench_rays::measure_gpu(
                ctx,
                &tracer,
                &g,
                &cam,
                spp,
                reps.min(3),
            )?),
            Err(_) => None,
        };
        let sequence_truth_ms_per_frame = bvh_s * 1e3 + ao[0].seconds * 1e3;
        results.push(SceneBench {
            temporal,
            sequence_truth_ms_per_frame,
            scene: name.to_string(),
            triangles: scene.mesh.triangle_count(),
            bvh_build_ms: bvh_s * 1e3,
            gbuffer_cpu_ms: gbuffer_s * 1e3,
            gbuffer_gpu,
            gpu_rays,
            ao,
            rays,
            ssdo_over_ssao_cpu: cost_ratio(&techniques, "ssdo", "ssao").0,
            ssdo_over_ssao_gpu: cost_ratio(&techniques, "ssdo", "ssao").1,
            ssdo_indirect_over_ssao_cpu: cost_ratio(&techniques, "ssdo-indirect", "ssao").0,
            ssdo_indirect_over_ssao_gpu: cost_ratio(&techniques, "ssdo-indirect", "ssao").1,
            full_splat_over_multires: cost_ratio(&techniques, "rsm-shoot cutoff=0", "rsm-multires"),
            volume_work: if name == VOLUME_SCENE {
                progress.step(&format!(
                    "{name}: shooting's work by rectangle and by volume"
                ));
                let views = generate(&scene.mesh, &scene.lights, &RsmSettings::default());
                VOLUME_CUTOFFS
                    .iter()
                    .map(|&cutoff| {
                        let sh = ShootSettings {
                            cutoff,
                            ..Default::default()
                        };
                        let work = splat_work(&g, &cam, &views, &sh);
                        VolumeWork {
                            cutoff,
                            work,
                            saved: work.saved(),
                        }
                    })
                    .collect()
            } else {
                Vec::new()
            },
            techniques,
        });
    }
    progress.finish();
    let bench = Bench {
        profile,
        machine: describe(gpu.as_ref().ok().map(|(ctx, _)| ctx.description.clone())),
        gpu_unavailable: gpu.as_ref().err().map(|e| e.to_string()),
        ray_anchor: super::bench_rays::EMBREE_ANCHOR,
        width,
        height,
        repetitions: reps,
        scenes: results,
    };
    let text = serde_json::to_string_pretty(&bench)?;
    if let Some(out) = out {
        std::fs::write(out, &text).with_context(|| format!("writing {}", out.display()))?;
    }
    if json {
        println!("{text}");
    } else {
        print_table(&bench);
    }
    Ok(())
}

/// Median GPU time of the G-buffer pass (one warm-up run first: pipeline and upload).
fn gpu_gbuffer_time(
    ctx: &GpuContext,
    pass: &GBufferPass,
    mesh: &Mesh,
    cam: &CameraMatrices,
    reps: usize,
) -> Result<GpuTime> {
    let gpu_mesh = GpuMesh::upload(ctx, mesh);
    let timer = GpuTimer::new(ctx, "bench_gbuffer_timestamps");
    pass.draw(ctx, &gpu_mesh, cam, timer.as_ref())?;
    let mut times = Vec::with_capacity(reps);
    for _ in 0..reps {
        let start = Instant::now();
        let (_, ms) = pass.draw(ctx, &gpu_mesh, cam, timer.as_ref())?;
        times.push(ms.unwrap_or_else(|| start.elapsed().as_secs_f64() * 1e3));
    }
    Ok(GpuTime {
        ms: median(times),
        method: if timer.is_some() {
            TimingMethod::GpuTimestamps
        } else {
            TimingMethod::WallClock
        },
    })
}

fn print_table(b: &Bench) {
    println!(
        "ssgi bench: {}×{}, median of {} runs; {} ({} threads); GPU: {}",
        b.width,
        b.height,
        b.repetitions,
        b.machine.cpu,
        b.machine.threads,
        b.machine
            .adapter
            .as_ref()
            .map_or("none".to_string(), |a| a.to_string())
    );
    println!(
        "{:<12} {:>9} {:>10} {:>16} {:>16} {:>16} {:>16}",
        "scene",
        "triangles",
        "BVH ms",
        "G-buffer CPU ms",
        "G-buffer GPU ms",
        "AO R=0.5 Mray/s",
        "AO R=inf Mray/s"
    );
    for s in &b.scenes {
        let gpu = s.gbuffer_gpu.as_ref().map_or("-".to_string(), |g| {
            format!(
                "{:.2}{}",
                g.ms,
                if g.method == TimingMethod::WallClock {
                    " (wall)"
                } else {
                    ""
                }
            )
        });
        println!(
            "{:<12} {:>9} {:>10.1} {:>16.2} {:>16} {:>16.2} {:>16.2}",
            s.scene,
            s.triangles,
            s.bvh_build_ms,
            s.gbuffer_cpu_ms,
            gpu,
            s.ao[0].rays_per_second / 1e6,
            s.ao[1].rays_per_second / 1e6
        );
    }
    println!();
    println!("BVH traversal on the AO truth's rays (R = ∞): any-hit and closest-hit");
    for s in &b.scenes {
        println!(
            "{:<12} {:>9} rays  any-hit {:>7.2} Mrays/s  closest-hit {:>7.2} Mrays/s  ({:.0} % hit)",
            s.scene,
            s.rays.rays,
            s.rays.any_hit_per_second / 1e6,
            s.rays.closest_hit_per_second / 1e6,
            100.0 * s.rays.hit_fraction
        );
    }
    for s in &b.scenes {
        if let Some(g) = &s.gpu_rays {
            println!(
                "{:<12} {:>9} rays  any-hit {:>7.2} Mrays/s  closest-hit {:>7.2} Mrays/s  on the GPU ({}, wall)",
                s.scene,
                g.rays,
                g.any_hit_per_second / 1e6,
                g.closest_hit_per_second / 1e6,
                g.adapter
            );
        }
    }
    println!("anchor: {}", b.ray_anchor);
    println!();
    // The technique column as wide as its longest label.
    let tw = b
        .scenes
        .iter()
        .flat_map(|s| s.techniques.iter().map(|t| t.technique.chars().count()))
        .max()
        .unwrap_or(0)
        .max(20);
    println!(
        "{:<12} {:<tw$} {:>10} {:>16} {:>12}",
        "scene", "technique", "CPU ms", "GPU ms", "CPU / GPU"
    );
    println!("(settings of each row: `settings` in the JSON)");
    for s in &b.scenes {
        for t in &s.techniques {
            let gpu = t.gpu.as_ref().map_or("-".to_string(), |g| {
                format!(
                    "{:.2}{}",
                    g.ms,
                    if g.method == TimingMethod::WallClock {
                        " (wall)"
                    } else {
                        ""
                    }
                )
            });
            let ratio = t
                .cpu_over_gpu
                .map_or("-".to_string(), |r| format!("{r:.2}"));
            let vpls = t.vpls.map_or(String::new(), |n| format!("  ({n} VPLs)"));
            println!(
                "{:<12} {:<tw$} {:>10.2} {:>16} {:>12}{vpls}",
                s.scene, t.technique, t.cpu_ms, gpu, ratio
            );
        }
    }
    for s in &b.scenes {
        let gpu = |r: Option<f64>| r.map_or("-".to_string(), |r| format!("{r:.2}×"));
        println!(
            "{:<12} cost relative to SSAO: SSDO CPU {:.2}×, GPU {}; SSDO + indirect CPU {:.2}×, GPU {}",
            s.scene,
            s.ssdo_over_ssao_cpu,
            gpu(s.ssdo_over_ssao_gpu),
            s.ssdo_indirect_over_ssao_cpu,
            gpu(s.ssdo_indirect_over_ssao_gpu)
        );
        println!(
            "{:<12} multi-resolution splatting's speed-up over full-resolution splatting of the same VPLs: CPU {:.2}×, GPU {}",
            s.scene,
            s.full_splat_over_multires.0,
            gpu(s.full_splat_over_multires.1)
        );
        for v in &s.volume_work {
            println!(
                "{:<12} shooting at cut-off {} %: the 3D volume evaluates {} of the rectangle's {} \
                 (pixel, VPL) pairs, {:.1} % fewer",
                s.scene,
                100.0 * v.cutoff,
                v.work.volume,
                v.work.rectangle,
                100.0 * v.saved
            );
        }
    }
    for s in &b.scenes {
        let t = &s.temporal;
        let gpu = |g: &Option<GpuTime>| {
            g.as_ref().map_or("-".to_string(), |g| {
                let wall = if g.method == TimingMethod::WallClock {
                    " (wall)"
                } else {
                    ""
                };
                format!("{:.2}{wall}", g.ms)
            })
        };
        println!(
            "{:<12} temporal: motion vectors CPU {:.2} ms, GPU {}; accumulation CPU {:.2} ms, GPU {}; \
             a sequence's truth per frame (BVH build + AO truth) {:.0} ms",
            s.scene,
            t.reproject_cpu_ms,
            gpu(&t.reproject_gpu),
            t.accumulate_cpu_ms,
            gpu(&t.accumulate_gpu),
            s.sequence_truth_ms_per_frame
        );
    }
    if let Some(why) = &b.gpu_unavailable {
        println!("no GPU figures: {why}");
    } else {
        println!(
            "GPU times are from GPU timestamps unless marked (wall): submit-to-idle, used for \
             software adapters, whose compute timestamps are unreliable."
        );
    }
}
