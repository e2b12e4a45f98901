//! Checking a user's shader, or an image from their engine, against the ray-traced truth: the
//! library behind `ssgi check`, for a user's own `cargo test` as much as for the command.
//!
//! ```no_run
//! use ssgi_tools::check::{Checker, Definition, Quantity, load_shader};
//! use ssgi_reference::scene::Scene;
//!
//! let definition = Definition::ao(0.5, 256); // cosine-weighted, no falloff, R = 0.5 m
//! let shader = load_shader("my_ao.wgsl".as_ref(), definition.output(), &[])?;
//! let checker = Checker::new(shader)?;
//! let scene = Scene::load("scenes/corner.toml".as_ref())?.with_resolution(128, 128)?;
//! let result = checker.scene(&scene, &definition)?;
//! assert!(result.figures.rmse_noise_removed.unwrap() < 0.06, "{:?}", result.figures);
//! # Ok::<(), anyhow::Error>(())
//! ```

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Serialize;
use ssgi_gpu::GpuContext;
use ssgi_gpu::interface::{self, Inputs, InterfacePass, InterfaceRun};
pub use ssgi_gpu::interface::{OutputKind, ParamBlock, UserShader, VERSION};
use ssgi_reference::ao::AoImage;
use ssgi_reference::bvh::Tracer;
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::image::png::Rgb8;
use ssgi_reference::image::{ColorImage, Image};
use ssgi_reference::metrics::{compare, signed_error};
use ssgi_reference::scene::Scene;
use ssgi_reference::settings::Range;
use ssgi_reference::truth::ao::{AoFalloff, AoTruthSettings, AoWeight, ao_truth};
use ssgi_reference::truth::bounce::{Visibility, bounce_truth};
pub use ssgi_reference::truth::direct::DirectSources;
use ssgi_reference::truth::direct::direct_truth;

pub use crate::cli::Quantity;
use crate::techniques::{Entry, Frame};

/// What is checked: the quantity and the truth's settings (radius, weighting, falloff, rays).
#[derive(Clone, Copy, Debug)]
pub struct Definition {
    pub quantity: Quantity,
    pub truth: AoTruthSettings,
    /// The light the light quantities include: `LightsOnly` leaves the environment out (what
    /// reflective shadow maps carry), `EnvironmentOnly` (direct only) the lights.
    pub sources: DirectSources,
    /// `Some`: visibility decided by the G-buffer alone (AO's screen-space truth,
    /// `ssgi_reference::truth::screen`); `None`: the scene's triangles.
    pub screen: Option<ssgi_reference::truth::screen::ScreenVisibility>,
}

impl Definition {
    /// Cosine-weighted accessibility without falloff within `radius` metres, `spp` rays.
    pub fn ao(radius: f32, spp: u32) -> Definition {
        Definition {
            quantity: Quantity::Ao,
            truth: AoTruthSettings {
                spp,
                seed: 0,
                radius,
                weight: AoWeight::Cosine,
                falloff: AoFalloff::None,
            },
            sources: DirectSources::All,
            screen: None,
        }
    }

    /// What a shader of this quantity writes.
    pub fn output(&self) -> OutputKind {
        output_of(self.quantity)
    }

    /// The truth's definition, in words.
    pub fn name(&self) -> String {
        let s = &self.truth;
        match self.quantity {
            Quantity::Ao if self.screen.is_some() => format!(
                "ao ({}-weighted, {}, R = {} m), visibility by the G-buffer alone ({:?})",
                format!("{:?}", s.weight).to_lowercase(),
                match s.falloff {
                    AoFalloff::None => "no falloff".to_string(),
                    f => format!("{} falloff", f.name()),
                },
                s.radius,
                self.screen.expect("guarded")
            ),
            Quantity::Ao => format!(
                "ao ({}-weighted, {}, R = {} m)",
                format!("{:?}", s.weight).to_lowercase(),
                match s.falloff {
                    AoFalloff::None => "no falloff".to_string(),
                    f => format!("{} falloff", f.name()),
                },
                s.radius
            ),
            Quantity::Direct => {
                let what = match self.sources {
                    DirectSources::All => "lights exact, environment with every occluder",
                    DirectSources::LightsOnly => "the lights alone, exact",
                    DirectSources::EnvironmentOnly => "the environment alone, every occluder",
                };
                format!("direct ({what})")
            }
            Quantity::Onebounce => format!(
                "onebounce (one diffuse bounce, full visibility{})",
                self.lights_note()
            ),
            Quantity::OnebounceNovis => format!(
                "onebounce-novis (no visibility between bounce and receiver{})",
                self.lights_note()
            ),
        }
    }

    fn lights_note(&self) -> &'static str {
        if self.sources == DirectSources::LightsOnly {
            ", the lights alone"
        } else {
            ""
        }
    }

    /// The truth at the G-buffer `g` of `scene`.
    pub fn truth(&self, scene: &Scene, g: &GBuffer) -> Result<Image> {
        self.truth.validate().context("ground-truth settings")?;
        let cam = scene.matrices()?;
        let tracer = Tracer::build(&scene.mesh);
        let (s, none) = (&self.truth, &|_| {});
        if self.sources == DirectSources::EnvironmentOnly && self.quantity != Quantity::Direct {
            bail!("--environment-only applies to --quantity direct only");
        }
        // The bounce's senders are lit by the lights alone without the environment.
        let lit = if self.sources == DirectSources::LightsOnly {
            scene.lights_only()
        } else {
            scene.clone()
        };
        if let Some(visibility) = self.screen {
            if self.quantity != Quantity::Ao {
                bail!("the screen-space truths are AO's so far (--visibility with --quantity ao)");
            }
            let (_, back) = GBuffer::rasterize_layers(&scene.mesh, &cam);
            let screen = ssgi_reference::truth::screen::ScreenScene {
                g,
                back: Some(&back),
                cam: &cam,
                visibility,
            };
            return Ok(ssgi_reference::truth::screen::screen_ao_truth(&screen, s)?.to_image());
        }
        Ok(match self.quantity {
            Quantity::Ao => ao_truth(&tracer, g, &cam, s, none)?.to_image(),
            Quantity::Direct => {
                direct_truth(scene, &tracer, g, &cam, s, self.sources, none)?.to_image()
            }
            Quantity::Onebounce => {
                bounce_truth(&lit, &tracer, g, &cam, s, Visibility::Full, none)?.to_image()
            }
            Quantity::OnebounceNovis => {
                bounce_truth(&lit, &tracer, g, &cam, s, Visibility::None, none)?.to_image()
            }
        })
    }
}

/// What a shader of `quantity` writes: one f32 for AO, an RGB for light.
pub fn output_of(quantity: Quantity) -> OutputKind {
    match quantity {
        Quantity::Ao => OutputKind::Scalar,
        Quantity::Direct | Quantity::Onebounce | Quantity::OnebounceNovis => OutputKind::Rgb,
    }
}

/// The figures of one view of one scene.
#[derive(Clone, Debug, Serialize)]
pub struct Figures {
    pub scene: String,
    /// Which view of the scene (the scene's camera, or an orbit: `--views`).
    pub view: String,
    pub width: u32,
    pub height: u32,
    /// Covered pixels compared.
    pub pixels: usize,
    pub rmse: f64,
    /// √max(0, MSE − the truth's mean variance): the shader's own error, the figure
    /// `--max-rmse` gates (the table's "RMSE−σ").
    pub rmse_noise_removed: Option<f64>,
    pub bias: f64,
    pub ssim: f64,
    pub flip: f64,
    /// Covered pixels the shader never wrote (compared as 0; `None` for an image, which has
    /// no unwritten pixels, only uncovered ones: see `coverage`).
    pub unwritten: Option<usize>,
    /// The first of them (x, y), to point `--probe` at.
    pub unwritten_at: Vec<[u32; 2]>,
    /// Covered pixels that are NaN or ±∞ (compared as 0).
    pub non_finite: usize,
    pub non_finite_at: Vec<[u32; 2]>,
    /// Covered pixels outside the quantity's range beyond rounding (AO outside [0, 1] by more
    /// than 10⁻³; light below −10⁻⁴): an image scaled by 100, a shader that forgot a clamp.
    pub out_of_range: usize,
    pub out_of_range_at: Vec<[u32; 2]>,
    /// Uncovered pixels the shader wrote (ignored; `None` for an image).
    pub written_uncovered: Option<usize>,
    /// For an image: its coverage against the scene's G-buffer.
    pub coverage: Option<CoverageAgreement>,
    /// The pass's wall time, ms (`None` for an image).
    pub gpu_ms: Option<f64>,
    /// With `--like`: the shader against that technique's CPU reference.
    pub like: Option<Parity>,
    /// With `--probe X,Y`: what the shader did at that pixel.
    pub probe: Option<PixelProbe>,
}

/// An image's coverage (its `A` channel, A > 0.5; every pixel where it has none) against the
/// scene's G-buffer at the same view: the figures compare the pixels covered in both.
#[derive(Clone, Debug, Serialize)]
pub struct CoverageAgreement {
    pub scene_covered: usize,
    pub image_covered: usize,
    /// Covered in the scene's G-buffer but not in the image, and the other way round.
    pub only_in_scene: usize,
    pub only_in_image: usize,
    /// (only_in_scene + only_in_image) / scene_covered.
    pub mismatch: f64,
    /// Whether the image has a coverage channel at all.
    pub has_channel: bool,
}

/// What a shader did at one pixel (its probe-mode run, docs/pass-interface-v1.md "Probes"),
/// beside its value and the truth's there.
#[derive(Clone, Debug, Serialize)]
pub struct PixelProbe {
    pub pixel: [u32; 2],
    /// Whether a surface is seen there (a shader writes nothing, and records nothing, where
    /// none is).
    pub covered: bool,
    /// The shader's value there: `Y` for AO, `R`, `G`, `B` for light.
    pub value: Vec<f32>,
    /// The truth's mean there, same channels, and the half-width of its 95% confidence
    /// interval (1.96 σ of the mean).
    pub truth: Vec<f32>,
    pub ci95: Vec<f32>,
    /// The records the shader made (all kept up to `interface::PROBE_CAPACITY`).
    pub made: u32,
    pub records: Vec<ProbeRow>,
}

/// One probe record, with its tag's name where it is one of the interface's.
#[derive(Clone, Debug, Serialize)]
pub struct ProbeRow {
    pub tag: u32,
    pub kind: &'static str,
    pub a: [f32; 4],
    pub b: [f32; 4],
}

impl ProbeRow {
    fn of(r: &interface::ProbeRecord) -> ProbeRow {
        ProbeRow {
            tag: r.tag,
            kind: interface::probe_tag_name(r.tag).unwrap_or("own"),
            a: r.a,
            b: r.b,
        }
    }
}

/// A shader against a technique's CPU reference at the same settings, per pixel over the
/// covered pixels and every channel: the largest, mean and 99.9th-percentile |difference|.
#[derive(Clone, Debug, Serialize)]
pub struct Parity {
    pub technique: String,
    /// The reference's settings, `key = value`.
    pub settings: String,
    pub max_abs: f64,
    pub mean_abs: f64,
    pub p999: f64,
}

impl Figures {
    /// The RMSE a gate compares: with the truth's noise removed where the truth has a variance.
    pub fn gated_rmse(&self) -> f64 {
        self.rmse_noise_removed.unwrap_or(self.rmse)
    }

    /// The covered pixels a gate fails on whatever the error: unwritten, not finite, or out
    /// of the quantity's range.
    pub fn broken(&self) -> usize {
        self.unwritten.unwrap_or(0) + self.non_finite + self.out_of_range
    }
}

/// One scene's result: the figures and the images they come from.
pub struct SceneResult {
    pub figures: Figures,
    pub tested: Image,
    pub tested_preview: Rgb8,
    pub truth: Image,
    /// Signed error (tested − truth), ±0.5 full scale.
    pub heatmap: Rgb8,
}

/// A user's shader from its file: the WGSL, and its parameter block from the TOML file of the
/// same name beside it (if any), then `sets` (`name=value`).
pub fn load_shader(path: &Path, output: OutputKind, sets: &[String]) -> Result<UserShader> {
    let source =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let toml_path = path.with_extension("toml");
    let mut params = if toml_path.is_file() {
        let text = std::fs::read_to_string(&toml_path)
            .with_context(|| format!("reading {}", toml_path.display()))?;
        let mut block = ParamBlock::from_toml(&text)
            .map_err(|e| anyhow::anyhow!("{}: {e}", toml_path.display()))?;
        block.origin = toml_path.display().to_string();
        block
    } else {
        ParamBlock {
            origin: format!(
                "no file: {} was looked for beside the shader and not found",
                toml_path.display()
            ),
            ..ParamBlock::default()
        }
    };
    for set in sets {
        let (k, v) = set
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--set {set}: expected name=value"))?;
        let k = k.trim();
        let k = k.strip_prefix("params.").unwrap_or(k);
        params
            .set(k, v)
            .map_err(|e| anyhow::anyhow!("--set {set}: {e}"))?;
    }
    Ok(UserShader {
        path: path.display().to_string(),
        source,
        params,
        output,
    })
}

/// What a shader is run on: the camera, the G-buffer and the optional inputs it reads.
struct View {
    cam: CameraMatrices,
    g: GBuffer,
    back: Option<GBuffer>,
    rsm: Option<Vec<ssgi_reference::rsm::RsmView>>,
}

impl View {
    /// The interface's inputs: these and the scene's environment.
    fn inputs<'a>(&'a self, scene: &'a Scene) -> Inputs<'a> {
        Inputs {
            environment: Some(&scene.environment),
            back: self.back.as_ref(),
            rsm: self.rsm.as_deref(),
            ..Inputs::new(&self.g, &self.cam)
        }
    }
}

/// A compiled user shader on the default adapter.
pub struct Checker {
    ctx: GpuContext,
    pass: InterfacePass,
}

impl Checker {
    pub fn new(shader: UserShader) -> Result<Checker> {
        let ctx = GpuContext::new()?;
        let pass = InterfacePass::new(&ctx, shader)?;
        Ok(Checker { ctx, pass })
    }

    /// The settings of `technique` that match the shader's parameter block: every member that
    /// is one of the technique's keys, and `blur = false` where it has a blur (a shader is a
    /// raw pass).
    pub fn like_settings(&self, technique: &dyn Entry) -> Vec<String> {
        let keys = technique.keys();
        let key = |name: &str| keys.iter().find(|k| k.key.name == name);
        let has = |name: &str| key(name).is_some();
        // A flag of the technique is a u32 in a parameter block: nonzero is true.
        let text = |name: &str, v: f64| match key(name).map(|k| k.key.range) {
            Some(Range::Flag) => (v != 0.0).to_string(),
            _ => v.to_string(),
        };
        let mut sets: Vec<String> = self
            .pass
            .shader()
            .params
            .params
            .iter()
            .filter(|p| has(&p.name))
            .map(|p| format!("{}={}", p.name, text(&p.name, p.value)))
            .collect();
        if has("blur") {
            sets.push("blur=false".into());
        }
        sets
    }

    /// The shader's image of `result` against `technique`'s CPU reference on `scene`.
    pub fn like(
        &self,
        result: &SceneResult,
        scene: &Scene,
        technique: &'static dyn Entry,
    ) -> Result<Parity> {
        let configured = technique.configure(scene, &self.like_settings(technique))?;
        let cam = scene.matrices()?;
        let g = GBuffer::rasterize(&scene.mesh, &cam);
        let frame = Frame {
            g: &g,
            cam: &cam,
            scene,
        };
        let reference = configured.run_cpu(&frame)?.to_image();
        let channels: &[&str] = match self.pass.shader().output {
            OutputKind::Scalar => &["Y"],
            OutputKind::Rgb => &["R", "G", "B"],
        };
        let mut diffs = Vec::new();
        for name in channels {
            let (Some(a), Some(b)) = (result.tested.f32_channel(name), reference.f32_channel(name))
            else {
                bail!("{} writes no `{name}` to compare with", technique.name());
            };
            for k in (0..a.len()).filter(|&k| g.covered(k)) {
                diffs.push((a[k] as f64 - b[k] as f64).abs());
            }
        }
        diffs.sort_by(f64::total_cmp);
        let n = diffs.len().max(1);
        Ok(Parity {
            technique: technique.name().to_string(),
            settings: configured.settings_text(),
            max_abs: diffs.last().copied().unwrap_or(0.0),
            mean_abs: diffs.iter().sum::<f64>() / n as f64,
            p999: diffs
                .get((n as f64 * 0.999) as usize)
                .copied()
                .unwrap_or(0.0),
        })
    }

    /// The camera, the reference's G-buffer and, where the shader reads them, the
    /// depth-peeled back layer (the CPU's, as the two-layer reference's) and the reflective
    /// shadow maps of the scene's lights (the CPU's, at the block's `resolution`).
    fn view(&self, scene: &Scene) -> Result<View> {
        let cam = scene.matrices()?;
        let (g, back) = if self.pass.reads("gbuffer_back_position") {
            let (front, back) = GBuffer::rasterize_layers(&scene.mesh, &cam);
            (front, Some(back))
        } else {
            (GBuffer::rasterize(&scene.mesh, &cam), None)
        };
        let rsm = if self.pass.reads_rsm() {
            let s = self.pass.shader().params.rsm();
            ssgi_reference::settings::Settings::validate(&s)
                .context("the shader's RSM settings (resolution, samples, radius)")?;
            Some(ssgi_reference::rsm::generate(
                &scene.mesh,
                &scene.lights,
                &s,
            ))
        } else {
            None
        };
        Ok(View { cam, g, back, rsm })
    }

    /// Frame `f` of a sequence: the shader run on the frame's scene and G-buffer through its
    /// camera (whose frame index turns the shader's noise), with the frame before as
    /// `temporal` (pass interface v2; `None` on the first frame, when the inputs are zeros and
    /// every reprojected depth is 0); the tested image and the run.
    pub fn frame(
        &self,
        f: &ssgi_reference::temporal::sequence::Frame,
        temporal: Option<ssgi_gpu::interface::Temporal>,
    ) -> Result<(Image, InterfaceRun)> {
        let mut view = self.view(&f.scene)?;
        view.cam = f.cam;
        let zeros = vec![[0.0f32; 3]; f.g.len()];
        let none = vec![ssgi_reference::temporal::reprojection::Reprojected::default(); f.g.len()];
        let first = ssgi_gpu::interface::Temporal {
            history: &zeros,
            reprojection: &none,
            previous: &view.g,
        };
        let inputs = Inputs {
            temporal: Some(temporal.unwrap_or(first)),
            ..view.inputs(&f.scene)
        };
        let run = self.pass.run(&self.ctx, &inputs)?;
        let (image, _) = shader_image(&run, &view.g, self.pass.shader().output);
        Ok((image, run))
    }

    /// What the shader did at `pixel` of `scene` (whose [`Checker::scene`] gave `result`): the
    /// shader composed in probe mode and run again, its records read back.
    pub fn probe(
        &self,
        scene: &Scene,
        result: &SceneResult,
        pixel: [u32; 2],
    ) -> Result<PixelProbe> {
        let probing = InterfacePass::probing(&self.ctx, self.pass.shader().clone())?;
        let view = self.view(scene)?;
        let g = &view.g;
        let (_, probe) = probing.probe(&self.ctx, &view.inputs(scene), pixel)?;
        let k = (pixel[1] * g.width + pixel[0]) as usize;
        let names: &[&str] = match self.pass.shader().output {
            OutputKind::Scalar => &["Y"],
            OutputKind::Rgb => &["R", "G", "B"],
        };
        let at = |image: &Image, name: &str| image.f32_channel(name).map_or(f32::NAN, |c| c[k]);
        Ok(PixelProbe {
            pixel,
            covered: g.covered(k),
            value: names.iter().map(|n| at(&result.tested, n)).collect(),
            truth: names.iter().map(|n| at(&result.truth, n)).collect(),
            ci95: names
                .iter()
                .map(|n| 1.96 * at(&result.truth, &format!("{n}.var")).max(0.0).sqrt())
                .collect(),
            made: probe.made,
            records: probe.records.iter().map(ProbeRow::of).collect(),
        })
    }

    /// The adapter it runs on.
    pub fn adapter(&self) -> String {
        self.ctx.description.to_string()
    }

    /// Run the shader on `scene`'s G-buffer (the reference's, the truth's own surface points)
    /// and measure it against the truth of `definition`.
    pub fn scene(&self, scene: &Scene, definition: &Definition) -> Result<SceneResult> {
        let output = self.pass.shader().output;
        if output != definition.output() {
            bail!(
                "the shader was composed for {output:?} output, the definition wants {:?}",
                definition.output()
            );
        }
        let view = self.view(scene)?;
        let (g, run) = (&view.g, self.pass.run(&self.ctx, &view.inputs(scene))?);
        let (tested, preview) = shader_image(&run, g, output);
        let mut result = measure(scene, g, definition, tested, preview)?;
        let f = &mut result.figures;
        f.unwritten = Some(run.unwritten);
        f.unwritten_at = run.unwritten_at;
        f.non_finite = run.non_finite;
        f.non_finite_at = run.non_finite_at;
        f.written_uncovered = Some(run.written_uncovered);
        f.gpu_ms = Some(run.ms);
        Ok(result)
    }
}

/// An image rendered elsewhere (an engine's), measured against the truth of `definition` on
/// `scene`: `Y` (AO) or `R`, `G`, `B` (light), and the coverage `A` if it has one (else the
/// scene's); its resolution must be the scene's. The figures compare the pixels covered in
/// both; [`Figures::coverage`] says how the two coverages agree, NaN and ±∞ count as 0 (and
/// are counted), values out of the quantity's range are counted.
pub fn check_image(image: &Image, scene: &Scene, definition: &Definition) -> Result<SceneResult> {
    let cam = scene.matrices()?;
    if (image.width, image.height) != (cam.width, cam.height) {
        bail!(
            "the image is {}×{}, the scene renders {}×{} (use --width/--height, or render at the \
             scene's resolution)",
            image.width,
            image.height,
            cam.width,
            cam.height
        );
    }
    let found = || {
        let names: Vec<&str> = image.channels.iter().map(|c| c.name.as_str()).collect();
        if names.is_empty() {
            "it has no channel".to_string()
        } else {
            format!("it has {}", names.join(", "))
        }
    };
    let g = GBuffer::rasterize(&scene.mesh, &cam);
    let scene_coverage = g.coverage();
    let image_coverage: Vec<bool> = match image.f32_channel("A") {
        Some(a) => a.iter().map(|&a| a > 0.5).collect(),
        None => vec![true; g.len()],
    };
    let coverage: Vec<bool> = (0..g.len())
        .map(|k| image_coverage[k] && scene_coverage[k])
        .collect();
    let count = |f: &dyn Fn(usize) -> bool| (0..g.len()).filter(|&k| f(k)).count();
    let scene_covered = count(&|k| scene_coverage[k]);
    let agreement = CoverageAgreement {
        scene_covered,
        image_covered: count(&|k| image_coverage[k]),
        only_in_scene: count(&|k| scene_coverage[k] && !image_coverage[k]),
        only_in_image: count(&|k| image_coverage[k] && !scene_coverage[k]),
        mismatch: 0.0,
        has_channel: image.f32_channel("A").is_some(),
    };
    let agreement = CoverageAgreement {
        mismatch: (agreement.only_in_scene + agreement.only_in_image) as f64
            / scene_covered.max(1) as f64,
        ..agreement
    };
    // A covered pixel that is NaN or ±∞ in any channel counts as 0 and is counted, as a
    // shader's is.
    let mut non_finite = Vec::new();
    let mut finite_or_zero = |k: usize, v: &mut [f32]| {
        if coverage[k] && v.iter().any(|x| !x.is_finite()) {
            non_finite.push(k);
            v.fill(0.0);
        }
    };
    let tested = match definition.output() {
        OutputKind::Scalar => {
            let y = image
                .f32_channel("Y")
                .ok_or_else(|| anyhow::anyhow!("an AO image needs a `Y` channel; {}", found()))?;
            let mut value = y.to_vec();
            for (k, v) in value.iter_mut().enumerate() {
                finite_or_zero(k, std::slice::from_mut(v));
            }
            AoImage {
                width: image.width,
                height: image.height,
                value,
                coverage: coverage.clone(),
            }
            .to_image()
        }
        OutputKind::Rgb => {
            let ch = |n: &str| {
                image.f32_channel(n).ok_or_else(|| {
                    anyhow::anyhow!("a light image needs `R`, `G` and `B` channels; {}", found())
                })
            };
            let (r, gr, b) = (ch("R")?, ch("G")?, ch("B")?);
            let value = (0..r.len())
                .map(|k| {
                    let mut v = [r[k], gr[k], b[k]];
                    finite_or_zero(k, &mut v);
                    glam::Vec3::from_array(v)
                })
                .collect();
            ColorImage {
                width: image.width,
                height: image.height,
                value,
                coverage: coverage.clone(),
            }
            .to_image()
        }
    };
    if !coverage.iter().any(|&c| c) {
        bail!(
            "no pixel is covered in both the image and the scene's G-buffer (the scene covers {} \
             pixels, the image {}{})",
            agreement.scene_covered,
            agreement.image_covered,
            if agreement.has_channel {
                " by its `A` channel"
            } else {
                ""
            }
        );
    }
    let preview = Rgb8::preview(&tested).ok_or_else(|| anyhow::anyhow!("nothing to show"))?;
    let mut result = measure(scene, &g, definition, tested, preview)?;
    let f = &mut result.figures;
    f.non_finite = non_finite.len();
    f.non_finite_at = first_pixels(&non_finite, g.width);
    f.coverage = Some(agreement);
    Ok(result)
}

/// The first [`interface::FIRST_PIXELS`] pixels (x, y) of the indices `ks`.
fn first_pixels(ks: &[usize], width: u32) -> Vec<[u32; 2]> {
    ks.iter()
        .take(interface::FIRST_PIXELS)
        .map(|&k| [k as u32 % width, k as u32 / width])
        .collect()
}

/// The covered pixels of `tested` outside its quantity's range beyond rounding: AO outside
/// [−10⁻³, 1 + 10⁻³], light with a channel below −10⁻⁴.
fn out_of_range(tested: &Image) -> Vec<usize> {
    let n = tested.pixel_count();
    let cov = tested.coverage().unwrap_or_else(|| vec![true; n]);
    let (ao, light): (Option<&[f32]>, Vec<&[f32]>) = (
        tested.f32_channel("Y"),
        ["R", "G", "B"]
            .iter()
            .filter_map(|c| tested.f32_channel(c))
            .collect(),
    );
    (0..n)
        .filter(|&k| cov[k])
        .filter(|&k| match ao {
            Some(y) => !(-1e-3..=1.0 + 1e-3).contains(&y[k]),
            None => light.iter().any(|c| c[k] < -1e-4),
        })
        .collect()
}

/// The comparison of `tested` with the truth at `g`.
fn measure(
    scene: &Scene,
    g: &GBuffer,
    definition: &Definition,
    tested: Image,
    tested_preview: Rgb8,
) -> Result<SceneResult> {
    let truth = definition.truth(scene, g)?;
    let c = compare(&truth, &tested)?;
    let (err, mask) = signed_error(&truth, &tested)?;
    let outside = out_of_range(&tested);
    Ok(SceneResult {
        figures: Figures {
            scene: scene.name.clone(),
            view: "the scene's camera".to_string(),
            width: g.width,
            height: g.height,
            pixels: c.pixels,
            rmse: c.rmse,
            rmse_noise_removed: c.rmse_noise_corrected,
            bias: c.bias,
            ssim: c.ssim,
            flip: c.flip,
            unwritten: None,
            unwritten_at: Vec::new(),
            non_finite: 0,
            non_finite_at: Vec::new(),
            out_of_range: outside.len(),
            out_of_range_at: first_pixels(&outside, g.width),
            written_uncovered: None,
            coverage: None,
            gpu_ms: None,
            like: None,
            probe: None,
        },
        heatmap: Rgb8::signed(g.width, g.height, &mask, &err, 0.5),
        tested,
        tested_preview,
        truth,
    })
}

/// The shader's output as an image of the quantity.
fn shader_image(run: &InterfaceRun, g: &GBuffer, output: OutputKind) -> (Image, Rgb8) {
    let coverage = g.coverage();
    match output {
        OutputKind::Scalar => {
            let a = AoImage {
                width: g.width,
                height: g.height,
                value: run.values.iter().map(|v| v[0]).collect(),
                coverage,
            };
            let preview = Rgb8::scalar(a.width, a.height, &a.coverage, &a.value);
            (a.to_image(), preview)
        }
        OutputKind::Rgb => {
            let c = ColorImage {
                width: g.width,
                height: g.height,
                value: run
                    .values
                    .iter()
                    .map(|v| glam::Vec3::from_array(*v))
                    .collect(),
                coverage,
            };
            let preview = Rgb8::color(c.width, c.height, &c.coverage, &c.value);
            (c.to_image(), preview)
        }
    }
}
