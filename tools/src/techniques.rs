//! The screen-space techniques the CLI knows: their names, settings (defaults, then the scene
//! file's table, then `--set`), their CPU and GPU runs, and the truth each is matched with.

use anyhow::{Context, Result, bail};
use clap::ValueEnum;
use ssgi_gpu::GpuContext;
use ssgi_gpu::ao::AoRun;
use ssgi_gpu::ao::gtao::GtaoPass;
use ssgi_gpu::ao::hbao::HbaoPass;
use ssgi_gpu::ao::ssao::SsaoPass;
use ssgi_gpu::compute::Stage;
use ssgi_gpu::gbuffer::{GBufferPass, GpuMesh};
use ssgi_gpu::gpu_gbuffer::GpuGBuffer;
use ssgi_gpu::rsm::multires::MultiresPass;
use ssgi_gpu::rsm::{RsmIndirect, RsmPass};
use ssgi_gpu::shadow::ShadowPass;
use ssgi_gpu::ssdo::SsdoPass;
use ssgi_reference::ao::AoImage;
use ssgi_reference::ao::gtao::{GtaoSettings, gtao};
use ssgi_reference::ao::hbao::{HbaoSettings, hbao};
use ssgi_reference::ao::ssao::{SsaoSettings, ssao};
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::image::png::Rgb8;
use ssgi_reference::image::{ColorImage, Image};
use ssgi_reference::rsm::lowres::{LowResSettings, gather_interpolated};
use ssgi_reference::rsm::multires::{MultiresSettings, multires};
use ssgi_reference::rsm::shoot::{ShootSettings, shoot};
use ssgi_reference::rsm::{RsmSettings, exhaustive, gather, generate};
use ssgi_reference::scene::Scene;
use ssgi_reference::scene::settings::{SetError, check, split_set, value_text};
use ssgi_reference::shadow::{ShadowSettings, direct_lights, render_shadow_maps};
use ssgi_reference::ssdo::{SsdoSettings, ssdo, ssdo_indirect, ssdo_layers};
use ssgi_reference::truth::ao::{AoFalloff, AoWeight};

/// A technique's name on the command line.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TechniqueName {
    /// Crytek SSAO, sphere kernel.
    Ssao,
    /// SSAO in the normal-oriented hemisphere.
    SsaoHemisphere,
    /// Horizon-based AO (Bavoil and Sainz 2008).
    Hbao,
    /// Ground-truth AO (Jimenez et al. 2016).
    Gtao,
    /// Screen-space directional occlusion, direct light (Ritschel et al. 2009).
    Ssdo,
    /// SSDO with each direction ray-marched out to R (its limitations section's fix).
    SsdoMarched,
    /// SSDO with a depth-peeled second G-buffer layer (its limitations section's other fix).
    SsdoTwoLayer,
    /// SSDO's one indirect bounce from nearby geometry (the output is the bounce alone).
    SsdoIndirect,
    /// Direct light from the scene's lights through shadow maps.
    DirectLights,
    /// One bounce of the lights' light gathered from reflective shadow maps (Dachsbacher and
    /// Stamminger 2005): a few hundred texels around the receiver's projection, no visibility.
    RsmGather,
    /// The gather on a low-resolution grid, interpolated where the grid's samples lie on the
    /// pixel's surface and gathered at full resolution elsewhere (the paper's speed-up).
    RsmInterpolated,
    /// VPLs from the maps splatted within the screen rectangle of their cut-off radius.
    RsmShoot,
    /// The VPLs splatted, without cut-off, into the patches of a min-max pyramid of the
    /// G-buffer refined at depth and normal edges (Nichols and Wyman 2009).
    RsmMultires,
    /// Every RSM texel of every view a pixel light: the gather's limit without sampling error
    /// (slow: texels × pixels, so 64² maps by default; not in the report or bench).
    RsmExhaustive,
}

/// The techniques the report and bench run (all but the exhaustive RSM sum).
pub const ALL: [TechniqueName; 13] = [
    TechniqueName::Ssao,
    TechniqueName::SsaoHemisphere,
    TechniqueName::Hbao,
    TechniqueName::Gtao,
    TechniqueName::Ssdo,
    TechniqueName::SsdoMarched,
    TechniqueName::SsdoTwoLayer,
    TechniqueName::SsdoIndirect,
    TechniqueName::DirectLights,
    TechniqueName::RsmGather,
    TechniqueName::RsmInterpolated,
    TechniqueName::RsmShoot,
    TechniqueName::RsmMultires,
];

/// What a technique produces.
pub enum Output {
    /// Accessibility.
    Ao(AoImage),
    /// Radiance (linear RGB).
    Color(ColorImage),
}

impl Output {
    pub fn to_image(&self) -> Image {
        match self {
            Output::Ao(a) => a.to_image(),
            Output::Color(c) => c.to_image(),
        }
    }

    pub fn preview(&self) -> Rgb8 {
        match self {
            Output::Ao(a) => Rgb8::scalar(a.width, a.height, &a.coverage, &a.value),
            Output::Color(c) => Rgb8::color(c.width, c.height, &c.coverage, &c.value),
        }
    }

    /// Mean over covered pixels of the value (AO) or of the channel mean (colour).
    pub fn mean(&self) -> f64 {
        let (sum, n) = match self {
            Output::Ao(a) => (0..a.value.len())
                .filter(|&k| a.coverage[k])
                .fold((0.0, 0), |(s, n), k| (s + a.value[k] as f64, n + 1)),
            Output::Color(c) => (0..c.value.len())
                .filter(|&k| c.coverage[k])
                .fold((0.0, 0), |(s, n), k| {
                    (s + c.value[k].element_sum() as f64 / 3.0, n + 1)
                }),
        };
        sum / (n as f64).max(1.0)
    }
}

/// The truth a technique's image is compared with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TruthKind {
    /// Ground-truth AO with a weighting and a falloff, radius R.
    Ao(AoWeight, AoFalloff),
    /// Direct light from the environment alone, occluders within R (`finite`) or all.
    DirectEnvironment { finite: bool },
    /// One diffuse bounce of direct light, full visibility.
    OneBounce,
    /// One diffuse bounce of the lights alone, full visibility (the RSM error split's truth).
    OneBounceLights,
    /// One diffuse bounce of the lights alone, no visibility between the bounce surface and
    /// the receiver (what an RSM converges to).
    OneBounceNoVisLights,
    /// Direct light from the scene's lights, exact shadows.
    DirectLights,
}

impl TruthKind {
    /// A short name for files and tables.
    pub fn name(&self) -> String {
        match self {
            TruthKind::Ao(w, f) => format!(
                "{}-{}",
                format!("{w:?}").to_lowercase(),
                format!("{f:?}").to_lowercase()
            ),
            TruthKind::DirectEnvironment { finite: true } => "direct-environment-r".into(),
            TruthKind::DirectEnvironment { finite: false } => "direct-environment".into(),
            TruthKind::OneBounce => "onebounce".into(),
            TruthKind::OneBounceLights => "onebounce-lights".into(),
            TruthKind::OneBounceNoVisLights => "onebounce-novis-lights".into(),
            TruthKind::DirectLights => "direct-lights".into(),
        }
    }
}

/// A technique with its settings.
#[derive(Clone, Copy, Debug)]
pub enum Technique {
    Ssao(SsaoSettings),
    Hbao(HbaoSettings),
    Gtao(GtaoSettings),
    Ssdo(SsdoSettings),
    SsdoTwoLayer(SsdoSettings),
    SsdoIndirect(SsdoSettings, ShadowSettings),
    DirectLights(ShadowSettings),
    RsmGather(RsmSettings),
    RsmInterpolated(RsmSettings, LowResSettings),
    RsmShoot(RsmSettings, ShootSettings),
    RsmMultires(RsmSettings, ShootSettings, MultiresSettings),
    RsmExhaustive(RsmSettings),
}

impl TechniqueName {
    /// Whether the technique has a screen-space occlusion radius R (the `radius` of its
    /// table), which the report sets to the truths' R. The RSM gather's `radius` is a
    /// sampling disk, not an occlusion radius. No wildcard: a new technique must say.
    pub fn has_occlusion_radius(self) -> bool {
        match self {
            TechniqueName::Ssao
            | TechniqueName::SsaoHemisphere
            | TechniqueName::Hbao
            | TechniqueName::Gtao
            | TechniqueName::Ssdo
            | TechniqueName::SsdoMarched
            | TechniqueName::SsdoTwoLayer
            | TechniqueName::SsdoIndirect => true,
            TechniqueName::DirectLights
            | TechniqueName::RsmGather
            | TechniqueName::RsmInterpolated
            | TechniqueName::RsmShoot
            | TechniqueName::RsmMultires
            | TechniqueName::RsmExhaustive => false,
        }
    }

    pub fn as_str(&self) -> &'static str {
        match self {
            TechniqueName::Ssao => "ssao",
            TechniqueName::SsaoHemisphere => "ssao-hemisphere",
            TechniqueName::Hbao => "hbao",
            TechniqueName::Gtao => "gtao",
            TechniqueName::Ssdo => "ssdo",
            TechniqueName::SsdoMarched => "ssdo-marched",
            TechniqueName::SsdoTwoLayer => "ssdo-two-layer",
            TechniqueName::SsdoIndirect => "ssdo-indirect",
            TechniqueName::DirectLights => "direct-lights",
            TechniqueName::RsmGather => "rsm-gather",
            TechniqueName::RsmInterpolated => "rsm-interpolated",
            TechniqueName::RsmShoot => "rsm-shoot",
            TechniqueName::RsmMultires => "rsm-multires",
            TechniqueName::RsmExhaustive => "rsm-exhaustive",
        }
    }

    /// The settings table of the scene file and prefix of `--set` (the hemisphere variant
    /// shares SSAO's).
    pub fn table(&self) -> &'static str {
        match self {
            TechniqueName::Ssao | TechniqueName::SsaoHemisphere => "ssao",
            TechniqueName::Hbao => "hbao",
            TechniqueName::Gtao => "gtao",
            TechniqueName::Ssdo
            | TechniqueName::SsdoMarched
            | TechniqueName::SsdoTwoLayer
            | TechniqueName::SsdoIndirect => "ssdo",
            TechniqueName::DirectLights => "shadow",
            TechniqueName::RsmGather
            | TechniqueName::RsmInterpolated
            | TechniqueName::RsmShoot
            | TechniqueName::RsmMultires
            | TechniqueName::RsmExhaustive => "rsm",
        }
    }
}

impl Technique {
    /// Defaults, then the scene's `[table]`, then each `--set key=value` (or `table.key=value`).
    pub fn configure(name: TechniqueName, scene: &Scene, sets: &[String]) -> Result<Technique> {
        let mut t = match name {
            TechniqueName::Ssao => Technique::Ssao(SsaoSettings::default()),
            TechniqueName::SsaoHemisphere => Technique::Ssao(SsaoSettings {
                hemisphere: true,
                ..Default::default()
            }),
            TechniqueName::Hbao => Technique::Hbao(HbaoSettings::default()),
            TechniqueName::Gtao => Technique::Gtao(GtaoSettings::default()),
            TechniqueName::Ssdo => Technique::Ssdo(SsdoSettings::default()),
            TechniqueName::SsdoMarched => Technique::Ssdo(SsdoSettings {
                march_steps: 8,
                ..Default::default()
            }),
            TechniqueName::SsdoTwoLayer => Technique::SsdoTwoLayer(SsdoSettings::default()),
            TechniqueName::SsdoIndirect => {
                Technique::SsdoIndirect(SsdoSettings::default(), ShadowSettings::default())
            }
            TechniqueName::DirectLights => Technique::DirectLights(ShadowSettings::default()),
            TechniqueName::RsmGather => Technique::RsmGather(RsmSettings::default()),
            TechniqueName::RsmInterpolated => {
                Technique::RsmInterpolated(RsmSettings::default(), LowResSettings::default())
            }
            TechniqueName::RsmShoot => {
                Technique::RsmShoot(RsmSettings::default(), ShootSettings::default())
            }
            TechniqueName::RsmMultires => Technique::RsmMultires(
                RsmSettings::default(),
                // Every VPL reaches the whole screen.
                ShootSettings {
                    cutoff: 0.0,
                    ..Default::default()
                },
                MultiresSettings::default(),
            ),
            TechniqueName::RsmExhaustive => Technique::RsmExhaustive(RsmSettings {
                resolution: 64,
                ..Default::default()
            }),
        };
        let table = name.table();
        if let Some(toml::Value::Table(entries)) = scene.settings.get(table) {
            for (key, value) in entries {
                let text = value_text(value);
                t.set(key, &text)
                    .with_context(|| format!("{}: table [{table}]", scene.path.display()))?;
            }
        }
        for set in sets {
            let (key, value) = match split_set(table, set) {
                Ok(kv) => kv,
                Err(SetError::NoEquals) => {
                    bail!("--set {set}: expected key=value, e.g. --set {table}.radius=0.3")
                }
                Err(SetError::OtherTable(prefix)) => bail!(
                    "--set {set}: `{prefix}` is not the {} technique's table `{table}`",
                    name.as_str()
                ),
            };
            t.set(key, value).with_context(|| format!("--set {set}"))?;
        }
        t.validate()?;
        Ok(t)
    }

    fn set(&mut self, key: &str, value: &str) -> Result<()> {
        match self {
            Technique::Ssao(s) => s.set(key, value)?,
            Technique::Hbao(s) => s.set(key, value)?,
            Technique::Gtao(s) => s.set(key, value)?,
            Technique::Ssdo(s) | Technique::SsdoTwoLayer(s) | Technique::SsdoIndirect(s, _) => {
                s.set(key, value)?
            }
            Technique::DirectLights(s) => s.set(key, value)?,
            Technique::RsmGather(_)
            | Technique::RsmExhaustive(_)
            | Technique::RsmInterpolated(..)
            | Technique::RsmShoot(..)
            | Technique::RsmMultires(..) => self.set_rsm(key, value)?,
        }
        Ok(())
    }

    /// The `[rsm]` table is shared by every RSM technique: each applies the keys it uses and
    /// passes over the others' (a scene may set `factor` for `rsm-interpolated` and still
    /// render `rsm-gather`); a key no RSM technique knows is an error naming them all.
    fn set_rsm(&mut self, key: &str, value: &str) -> Result<()> {
        const MAPS: [&str; 3] = ["resolution", "samples", "radius"];
        const LOW_RES: [&str; 3] = ["factor", "position_threshold", "normal_threshold"];
        const SHOOT: [&str; 2] = ["stride", "cutoff"];
        const MULTIRES: [&str; 4] = ["levels", "depth_threshold", "normal_threshold", "bilinear"];
        // One list of the table's keys, the reference's (every RSM settings type's).
        check("rsm", key, value)?;
        let maps = MAPS.contains(&key);
        match self {
            Technique::RsmGather(s) | Technique::RsmExhaustive(s) if maps => s.set(key, value)?,
            Technique::RsmInterpolated(s, _) if maps => s.set(key, value)?,
            Technique::RsmInterpolated(_, l) if LOW_RES.contains(&key) => l.set(key, value)?,
            Technique::RsmShoot(s, _) if maps => s.set(key, value)?,
            Technique::RsmShoot(_, sh) if SHOOT.contains(&key) => sh.set(key, value)?,
            // Splatting keeps every VPL's reach: its cut-off stays 0.
            Technique::RsmMultires(s, _, _) if maps => s.set(key, value)?,
            Technique::RsmMultires(_, sh, _) if key == "stride" => sh.set(key, value)?,
            Technique::RsmMultires(_, _, m) if MULTIRES.contains(&key) => m.set(key, value)?,
            _ => {}
        }
        Ok(())
    }

    fn validate(&self) -> Result<()> {
        match self {
            Technique::Ssao(s) => s.validate()?,
            Technique::Hbao(s) => s.validate()?,
            Technique::Gtao(s) => s.validate()?,
            Technique::Ssdo(s) | Technique::SsdoTwoLayer(s) => s.validate()?,
            Technique::SsdoIndirect(s, sh) => {
                s.validate()?;
                sh.validate()?
            }
            Technique::DirectLights(s) => s.validate()?,
            Technique::RsmGather(s) | Technique::RsmExhaustive(s) => s.validate()?,
            Technique::RsmInterpolated(s, l) => {
                s.validate()?;
                l.validate()?
            }
            Technique::RsmShoot(s, sh) => {
                s.validate()?;
                sh.validate()?
            }
            Technique::RsmMultires(s, sh, m) => {
                s.validate()?;
                sh.validate()?;
                m.validate()?
            }
        }
        Ok(())
    }

    /// The physical quantity this technique approximates (at R = ∞ for SSDO's light).
    pub fn physical_truth(&self) -> TruthKind {
        match self {
            Technique::Ssdo(_) | Technique::SsdoTwoLayer(_) => {
                TruthKind::DirectEnvironment { finite: false }
            }
            Technique::SsdoIndirect(..)
            | Technique::RsmGather(_)
            | Technique::RsmInterpolated(..)
            | Technique::RsmShoot(..)
            | Technique::RsmMultires(..)
            | Technique::RsmExhaustive(_) => TruthKind::OneBounce,
            Technique::DirectLights(_) => TruthKind::DirectLights,
            // Every AO technique approximates the physical accessibility; a new technique
            // must say here what it is compared with (no wildcard).
            Technique::Ssao(_) | Technique::Hbao(_) | Technique::Gtao(_) => {
                TruthKind::Ao(AoWeight::Cosine, AoFalloff::None)
            }
        }
    }

    /// The truth of this technique's own definition (see each module's docs).
    pub fn matched_truth(&self) -> TruthKind {
        match self {
            Technique::Ssao(_) => TruthKind::Ao(AoWeight::Uniform, AoFalloff::Quadratic),
            Technique::Hbao(s) if s.attenuation => {
                TruthKind::Ao(AoWeight::Uniform, AoFalloff::Quadratic)
            }
            Technique::Hbao(_) => TruthKind::Ao(AoWeight::Uniform, AoFalloff::None),
            Technique::Gtao(_) => TruthKind::Ao(AoWeight::Cosine, AoFalloff::None),
            Technique::Ssdo(_) | Technique::SsdoTwoLayer(_) => {
                TruthKind::DirectEnvironment { finite: true }
            }
            // Its senders are lit by SSDO's direct pass (the environment) plus the
            // shadow-mapped lights, the truth's by both with exact visibility.
            Technique::SsdoIndirect(..) => TruthKind::OneBounce,
            Technique::DirectLights(_) => TruthKind::DirectLights,
            // RSMs carry no visibility for the bounce and their senders are lit by the lights
            // alone (the physical truth keeps the sky's bounce).
            Technique::RsmGather(_)
            | Technique::RsmInterpolated(..)
            | Technique::RsmShoot(..)
            | Technique::RsmMultires(..)
            | Technique::RsmExhaustive(_) => TruthKind::OneBounceNoVisLights,
        }
    }

    /// The number of VPLs a shooting or splatting technique takes from the scene's maps.
    pub fn vpl_count(&self, scene: &Scene) -> Option<usize> {
        let (s, sh) = match self {
            Technique::RsmShoot(s, sh) | Technique::RsmMultires(s, sh, _) => (s, sh),
            Technique::Ssao(_)
            | Technique::Hbao(_)
            | Technique::Gtao(_)
            | Technique::Ssdo(_)
            | Technique::SsdoTwoLayer(_)
            | Technique::SsdoIndirect(..)
            | Technique::DirectLights(_)
            | Technique::RsmGather(_)
            | Technique::RsmInterpolated(..)
            | Technique::RsmExhaustive(_) => return None,
        };
        let views = generate(&scene.mesh, &scene.lights, s);
        Some(ssgi_reference::rsm::shoot::select_vpls(&views, sh).len())
    }

    pub fn run_cpu(&self, g: &GBuffer, cam: &CameraMatrices, scene: &Scene) -> Result<Output> {
        let env = &scene.environment;
        Ok(match self {
            Technique::Ssao(s) => Output::Ao(ssao(g, cam, s)?),
            Technique::Hbao(s) => Output::Ao(hbao(g, cam, s)?),
            Technique::Gtao(s) => Output::Ao(gtao(g, cam, s)?),
            Technique::Ssdo(s) => Output::Color(ssdo(g, cam, env, s)?),
            Technique::SsdoTwoLayer(s) => {
                let (front, back) = GBuffer::rasterize_layers(&scene.mesh, cam);
                Output::Color(ssdo_layers(&front, &back, cam, env, s)?)
            }
            Technique::SsdoIndirect(s, sh) => {
                // The direct-lit buffer: SSDO's environment light plus the shadow-mapped lights.
                let mut direct = ssdo(g, cam, env, s)?;
                let maps = render_shadow_maps(&scene.mesh, &scene.lights, sh);
                let lights = direct_lights(g, cam, &scene.lights, &maps, sh);
                for (d, l) in direct.value.iter_mut().zip(&lights.value) {
                    *d += *l;
                }
                Output::Color(ssdo_indirect(g, cam, &direct, s)?)
            }
            Technique::DirectLights(sh) => {
                let maps = render_shadow_maps(&scene.mesh, &scene.lights, sh);
                Output::Color(direct_lights(g, cam, &scene.lights, &maps, sh))
            }
            Technique::RsmGather(s) => {
                let views = generate(&scene.mesh, &scene.lights, s);
                Output::Color(gather(g, cam, &views, s))
            }
            Technique::RsmInterpolated(s, l) => {
                let views = generate(&scene.mesh, &scene.lights, s);
                Output::Color(gather_interpolated(g, cam, &views, s, l).0)
            }
            Technique::RsmShoot(s, sh) => {
                let views = generate(&scene.mesh, &scene.lights, s);
                Output::Color(shoot(g, cam, &views, sh))
            }
            Technique::RsmMultires(s, sh, m) => {
                let views = generate(&scene.mesh, &scene.lights, s);
                Output::Color(multires(g, cam, &views, sh, m).0)
            }
            Technique::RsmExhaustive(s) => {
                let views = generate(&scene.mesh, &scene.lights, s);
                Output::Color(exhaustive(g, cam, &views))
            }
        })
    }
}

/// The compiled GPU passes, created once per context.
pub struct GpuTechniques {
    ssao: SsaoPass,
    hbao: HbaoPass,
    gtao: GtaoPass,
    ssdo: SsdoPass,
    shadow: ShadowPass,
    rsm: RsmPass,
    multires: MultiresPass,
    gbuffer: GBufferPass,
}

impl GpuTechniques {
    pub fn new(ctx: &GpuContext) -> Result<GpuTechniques> {
        Ok(GpuTechniques {
            ssao: SsaoPass::new(ctx)?,
            hbao: HbaoPass::new(ctx)?,
            gtao: GtaoPass::new(ctx)?,
            ssdo: SsdoPass::new(ctx)?,
            shadow: ShadowPass::new(ctx)?,
            rsm: RsmPass::new(ctx)?,
            multires: MultiresPass::new(ctx)?,
            gbuffer: GBufferPass::new(ctx)?,
        })
    }

    /// The scene's RSMs rendered on the GPU, kept there, and their VPLs selected there; the
    /// wall time of both, ms.
    fn resident_vpls(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        s: &RsmSettings,
        sh: &ShootSettings,
    ) -> Result<(Vec<ssgi_reference::rsm::RsmTexel>, f64)> {
        let start = std::time::Instant::now();
        let gpu_mesh = GpuMesh::upload(ctx, &scene.mesh);
        let maps = self
            .rsm
            .generate_resident(ctx, &scene.mesh, &gpu_mesh, &scene.lights, s)?;
        let vpls = self.rsm.select_vpls(ctx, &maps, s, sh)?;
        Ok((vpls, start.elapsed().as_secs_f64() * 1e3))
    }

    pub fn run(
        &self,
        ctx: &GpuContext,
        t: &Technique,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        scene: &Scene,
        timer: Option<&ssgi_gpu::timing::GpuTimer>,
    ) -> Result<(Output, f64)> {
        let env = &scene.environment;
        let ao = |run: AoRun| {
            let ms = run.total_ms();
            (Output::Ao(run.image), ms)
        };
        Ok(match t {
            Technique::Ssao(s) => ao(self.ssao.run(ctx, gb, cam, s, Stage::Final, timer)?),
            Technique::Hbao(s) => ao(self.hbao.run(ctx, gb, cam, s, Stage::Final, timer)?),
            Technique::Gtao(s) => ao(self.gtao.run(ctx, gb, cam, s, Stage::Final, timer)?),
            Technique::Ssdo(s) => {
                let run = self.ssdo.run(ctx, gb, cam, env, s, Stage::Final, timer)?;
                (
                    Output::Color(run.image),
                    run.raw_ms + run.blur_ms.unwrap_or(0.0),
                )
            }
            Technique::SsdoTwoLayer(s) => {
                // Both layers peeled on the GPU (the given G-buffer is the front one).
                let mesh = GpuMesh::upload(ctx, &scene.mesh);
                let (front, back) = self.gbuffer.render_layers_for_passes(ctx, &mesh, cam)?;
                let run =
                    self.ssdo
                        .run_layers(ctx, &front, &back, cam, env, s, Stage::Final, timer)?;
                (
                    Output::Color(run.image),
                    run.raw_ms + run.blur_ms.unwrap_or(0.0),
                )
            }
            Technique::SsdoIndirect(s, sh) => {
                // Environment light (SSDO) plus shadow-mapped lights, summed into the
                // direct-lit buffer the bounce reads (read back and re-uploaded).
                let gpu_mesh = GpuMesh::upload(ctx, &scene.mesh);
                let maps =
                    self.shadow
                        .render_maps(ctx, &scene.mesh, &gpu_mesh, &scene.lights, sh)?;
                let (lights, lights_ms) =
                    self.shadow
                        .direct(ctx, gb, cam, &scene.lights, &maps, sh, timer)?;
                let mut direct = self.ssdo.run(ctx, gb, cam, env, s, Stage::Final, timer)?;
                for (d, l) in direct.image.value.iter_mut().zip(&lights.value) {
                    *d += *l;
                }
                let indirect =
                    self.ssdo
                        .run_indirect_from(ctx, gb, cam, &direct.image, s, Stage::Final)?;
                let ms = lights_ms
                    + direct.raw_ms
                    + direct.blur_ms.unwrap_or(0.0)
                    + indirect.raw_ms
                    + indirect.blur_ms.unwrap_or(0.0);
                (Output::Color(indirect.image), ms)
            }
            Technique::DirectLights(sh) => {
                let gpu_mesh = GpuMesh::upload(ctx, &scene.mesh);
                let maps =
                    self.shadow
                        .render_maps(ctx, &scene.mesh, &gpu_mesh, &scene.lights, sh)?;
                let (image, ms) =
                    self.shadow
                        .direct(ctx, gb, cam, &scene.lights, &maps, sh, timer)?;
                (Output::Color(image), ms)
            }
            Technique::RsmGather(s)
            | Technique::RsmInterpolated(s, _)
            | Technique::RsmShoot(s, _)
            | Technique::RsmExhaustive(s) => {
                // The maps stay on the GPU: rendered, copied into storage buffers and read
                // from there (shooting selects its VPLs there and reads back only those, for
                // the splat rectangles the CPU computes for both backends). The time is the
                // generation's wall time plus the passes'.
                let start = std::time::Instant::now();
                let gpu_mesh = GpuMesh::upload(ctx, &scene.mesh);
                let maps =
                    self.rsm
                        .generate_resident(ctx, &scene.mesh, &gpu_mesh, &scene.lights, s)?;
                let generate_ms = start.elapsed().as_secs_f64() * 1e3;
                let how = match t {
                    Technique::RsmExhaustive(_) => RsmIndirect::Exhaustive,
                    Technique::RsmInterpolated(_, l) => RsmIndirect::Interpolated(*l),
                    Technique::RsmShoot(_, sh) => RsmIndirect::Shoot(*sh),
                    Technique::RsmGather(_) => RsmIndirect::Gather,
                    other => unreachable!("{other:?} is not an RSM indirect technique"),
                };
                let (image, ms) = self.rsm.indirect_from(ctx, gb, cam, &maps, s, &how)?;
                (Output::Color(image), generate_ms + ms)
            }
            Technique::RsmMultires(s, sh, m) => {
                let (vpls, generate_ms) = self.resident_vpls(ctx, scene, s, sh)?;
                let run = self.multires.run_vpls(ctx, gb, cam, &vpls, m)?;
                (Output::Color(run.image), generate_ms + run.ms)
            }
        })
    }
}
