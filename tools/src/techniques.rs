//! The screen-space techniques the CLI knows: their names, settings (defaults, then the scene
//! file's table, then `--set`), their CPU and GPU runs, and the truth each is matched with.

use anyhow::{Context, Result, bail};
use clap::ValueEnum;
use ssgi_gpu::GpuContext;
use ssgi_gpu::ao::gtao::GtaoPass;
use ssgi_gpu::ao::hbao::HbaoPass;
use ssgi_gpu::ao::ssao::SsaoPass;
use ssgi_gpu::ao::{AoRun, GpuGBuffer};
use ssgi_reference::ao::AoImage;
use ssgi_reference::ao::gtao::{GtaoSettings, gtao};
use ssgi_reference::ao::hbao::{HbaoSettings, hbao};
use ssgi_reference::ao::ssao::{SsaoSettings, ssao};
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::scene::Scene;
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
}

pub const ALL: [TechniqueName; 4] = [
    TechniqueName::Ssao,
    TechniqueName::SsaoHemisphere,
    TechniqueName::Hbao,
    TechniqueName::Gtao,
];

/// A technique with its settings.
#[derive(Clone, Copy, Debug)]
pub enum Technique {
    Ssao(SsaoSettings),
    Hbao(HbaoSettings),
    Gtao(GtaoSettings),
}

impl TechniqueName {
    pub fn as_str(&self) -> &'static str {
        match self {
            TechniqueName::Ssao => "ssao",
            TechniqueName::SsaoHemisphere => "ssao-hemisphere",
            TechniqueName::Hbao => "hbao",
            TechniqueName::Gtao => "gtao",
        }
    }

    /// The settings table of the scene file and prefix of `--set` (the hemisphere variant
    /// shares SSAO's).
    pub fn table(&self) -> &'static str {
        match self {
            TechniqueName::Ssao | TechniqueName::SsaoHemisphere => "ssao",
            TechniqueName::Hbao => "hbao",
            TechniqueName::Gtao => "gtao",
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
        };
        let table = name.table();
        if let Some(toml::Value::Table(entries)) = scene.settings.get(table) {
            for (key, value) in entries {
                let text = match value {
                    toml::Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                t.set(key, &text)
                    .with_context(|| format!("{}: table [{table}]", scene.path.display()))?;
            }
        }
        for set in sets {
            let Some((key, value)) = set.split_once('=') else {
                bail!("--set {set}: expected key=value, e.g. --set {table}.radius=0.3");
            };
            let key = key.trim();
            let key = match key.split_once('.') {
                Some((prefix, rest)) if prefix == table => rest,
                Some((prefix, _)) => bail!(
                    "--set {set}: `{prefix}` is not the {} technique's table `{table}`",
                    name.as_str()
                ),
                None => key,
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
        }
        Ok(())
    }

    fn validate(&self) -> Result<()> {
        match self {
            Technique::Ssao(s) => s.validate()?,
            Technique::Hbao(s) => s.validate()?,
            Technique::Gtao(s) => s.validate()?,
        }
        Ok(())
    }

    /// The truth of this technique's own definition (see each module's docs).
    pub fn matched_truth(&self) -> (AoWeight, AoFalloff) {
        match self {
            Technique::Ssao(_) => (AoWeight::Uniform, AoFalloff::Quadratic),
            Technique::Hbao(s) if s.attenuation => (AoWeight::Uniform, AoFalloff::Quadratic),
            Technique::Hbao(_) => (AoWeight::Uniform, AoFalloff::None),
            Technique::Gtao(_) => (AoWeight::Cosine, AoFalloff::None),
        }
    }

    pub fn run_cpu(&self, g: &GBuffer, cam: &CameraMatrices) -> Result<AoImage> {
        Ok(match self {
            Technique::Ssao(s) => ssao(g, cam, s)?,
            Technique::Hbao(s) => hbao(g, cam, s)?,
            Technique::Gtao(s) => gtao(g, cam, s)?,
        })
    }
}

/// The compiled GPU passes, created once per context.
pub struct GpuTechniques {
    ssao: SsaoPass,
    hbao: HbaoPass,
    gtao: GtaoPass,
}

impl GpuTechniques {
    pub fn new(ctx: &GpuContext) -> Result<GpuTechniques> {
        Ok(GpuTechniques {
            ssao: SsaoPass::new(ctx)?,
            hbao: HbaoPass::new(ctx)?,
            gtao: GtaoPass::new(ctx)?,
        })
    }

    pub fn run(
        &self,
        ctx: &GpuContext,
        t: &Technique,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        timer: Option<&ssgi_gpu::timing::GpuTimer>,
    ) -> Result<AoRun> {
        Ok(match t {
            Technique::Ssao(s) => self.ssao.run(ctx, gb, cam, s, false, timer)?,
            Technique::Hbao(s) => self.hbao.run(ctx, gb, cam, s, false, timer)?,
            Technique::Gtao(s) => self.gtao.run(ctx, gb, cam, s, false, timer)?,
        })
    }
}
