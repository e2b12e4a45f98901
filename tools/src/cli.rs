//! Command-line arguments (clap derive).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// ssgi: screen-space global illumination beside a ray-traced truth.
#[derive(Parser, Debug)]
#[command(name = "ssgi", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Rasterize the G-buffer and write it as EXR (+ PNG preview of one channel).
    Gbuffer {
        #[command(flatten)]
        scene: SceneArgs,
        /// Which implementation computes the G-buffer.
        #[arg(long, value_enum, default_value_t = Backend::Cpu)]
        backend: Backend,
        /// The channel the PNG preview shows.
        #[arg(long, value_enum, default_value_t = Preview::Normal)]
        preview: Preview,
        /// Output EXR file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Run a screen-space technique and write its image (EXR with Y and A, + PNG preview).
    Render {
        #[command(flatten)]
        scene: SceneArgs,
        /// The technique (`ssgi techniques` lists them with their settings).
        #[arg(long, value_parser = technique_names())]
        technique: String,
        /// Which implementation computes it (G-buffer and technique).
        #[arg(long, value_enum, default_value_t = Backend::Cpu)]
        backend: Backend,
        /// With `--backend gpu`: the G-buffer the technique reads — the GPU's own
        /// rasterization, or the reference's (CPU-rasterized, as `ssgi check` and the truth
        /// use it) uploaded.
        #[arg(long, value_enum, default_value_t = GBufferSource::Gpu)]
        gbuffer: GBufferSource,
        /// A settings file (technique tables, as `ssgi tune` writes them), applied after the
        /// scene file's tables and before `--set`.
        #[arg(long, value_name = "FILE")]
        settings: Option<PathBuf>,
        /// Override a setting: key=value or table.key=value (e.g. ssao.radius=0.3); repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Output EXR file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Frames of a scene in time: per frame the G-buffer with its motion vectors, each
    /// technique's image (with and without temporal accumulation) and the truth traced for
    /// that frame; the error-over-time figures (sequence.json), per-frame EXRs and an animated
    /// preview (preview.gif).
    Sequence {
        #[command(flatten)]
        scene: SceneArgs,
        /// Frames to render (default: the scene's motion's duration at its rate, or 16 for a
        /// still scene).
        #[arg(long)]
        frames: Option<u32>,
        /// Frames per second (default: the scene's `motion.fps`, else 24).
        #[arg(long)]
        fps: Option<f32>,
        /// A technique (`ssgi techniques` lists them); repeatable.
        #[arg(long = "technique", value_parser = technique_names(), required_unless_present = "variants")]
        techniques: Vec<String>,
        /// A technique at settings of its own, `T:key=value[,key=value…]` (`gtao:slices=1`):
        /// a row beside the others (a budget study: `--variant gtao:slices=1 --variant
        /// gtao:slices=8`); repeatable.
        #[arg(long = "variant", value_name = "T:KEY=VALUE,…")]
        variants: Vec<String>,
        /// Also run each technique with the temporal accumulation stage after it (the
        /// `[temporal]` settings; `--set temporal.alpha=0.05`). On by itself where the scene
        /// file says `[temporal] accumulate = true`.
        #[arg(long)]
        accumulate: bool,
        /// Hold the scene still (its frame 0) while the frame index turns the techniques'
        /// patterns: the convergence of an accumulation on a static view.
        #[arg(long)]
        still: bool,
        /// Which implementation runs the techniques, the motion vectors and the accumulation
        /// (the truths are traced on the CPU).
        #[arg(long, value_enum, default_value_t = Backend::Cpu)]
        backend: Backend,
        /// Rays per pixel of each frame's truth.
        #[arg(long, default_value_t = 64)]
        spp: u32,
        /// The occlusion radius R the techniques and truths are measured at, metres.
        #[arg(long, default_value = "0.5")]
        radius: f32,
        /// Frames since disocclusion under which a pixel counts as recently disoccluded in the
        /// lag figure.
        #[arg(long, default_value_t = 4)]
        recent: u32,
        /// A settings file (technique tables, as `ssgi tune` writes them).
        #[arg(long, value_name = "FILE")]
        settings: Option<PathBuf>,
        /// Override a setting: key=value, table.key=value or temporal.key=value; repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
    },
    /// Ray-traced ground truth at the G-buffer's surface points (EXR: Y, Y.var and A for AO;
    /// R, G, B and their .var for light).
    Truth {
        #[command(flatten)]
        scene: SceneArgs,
        /// The quantity to estimate.
        #[arg(long, value_enum)]
        quantity: Quantity,
        #[command(flatten)]
        ao: AoArgs,
        /// Where to trace: the CPU, or the GPU (the same BVH, samples and estimator in WGSL).
        #[arg(long, value_enum, default_value_t = Backend::Cpu)]
        backend: Backend,
        /// Output EXR file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Compare a test image with a reference over the pixels covered in both.
    Compare {
        /// The reference EXR (e.g. from `ssgi truth`).
        reference: PathBuf,
        /// The EXR to measure.
        test: PathBuf,
        /// Write a signed-error heatmap (test − reference; blue below, red above) as PNG.
        #[arg(long)]
        heatmap: Option<PathBuf>,
        /// Print the figures as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Write the G-buffer views and the ground truth of a scene with an index.html and a
    /// report.json.
    Report {
        #[command(flatten)]
        scene: SceneArgs,
        /// Output directory (created if missing); default report/<scene name>.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Rays per pixel of the ground-truth AO.
        #[arg(long, default_value_t = 256)]
        spp: u32,
        /// AO radius R of the ground truth in metres, or `inf`.
        #[arg(long, default_value = "0.5", allow_negative_numbers = true)]
        radius: f32,
        /// A settings file (technique tables, as `ssgi tune` writes them) over the scene file's
        /// tables, for every row of its tables.
        #[arg(long, value_name = "FILE")]
        settings: Option<PathBuf>,
        /// On a software adapter (lavapipe, llvmpipe) too, time every GPU pass as on hardware:
        /// the rows' median of 3 and the RSM study's GPU columns (minutes longer; by default a
        /// software adapter's rows are timed by their one run and the study's GPU is not timed).
        #[arg(long)]
        full_gpu_timing: bool,
    },
    /// Search a technique's settings for the lowest error against the truth of its own
    /// definition (its sample counts fixed), and write them as a settings file.
    Tune {
        /// The technique (`ssgi techniques` lists them).
        #[arg(long, value_parser = technique_names())]
        technique: String,
        /// A scene to tune on (a file or a built-in name); repeatable.
        #[arg(long = "scene", required = true)]
        scenes: Vec<String>,
        /// A scene measured at the defaults and at the result but not searched on; repeatable.
        #[arg(long)]
        holdout: Vec<String>,
        /// Override every scene's image width.
        #[arg(long)]
        width: Option<u32>,
        /// Override every scene's image height.
        #[arg(long)]
        height: Option<u32>,
        /// Views per scene: 1 (the scene's camera) to 3 (and the lab's ±15° orbits).
        #[arg(long, default_value_t = 1)]
        views: usize,
        /// The sample budget: the technique's `samples` (default: its default).
        #[arg(long, conflicts_with = "budget_ms")]
        samples: Option<u32>,
        /// A time budget instead (ms): the largest sample count (of the technique's first count
        /// key) whose CPU time on the first view is within it; depends on the machine.
        #[arg(long)]
        budget_ms: Option<f64>,
        /// Fix a setting that is not searched (key=value); repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Rays per pixel of the truths.
        #[arg(long, default_value_t = 256)]
        spp: u32,
        /// Grid rounds: the first over the keys' intervals, each next one narrowed.
        #[arg(long, default_value_t = 3)]
        rounds: u32,
        /// The settings file to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// The browser lab: a static site running the techniques' own WGSL in WebGPU beside the
    /// ray-traced truth, with live settings, error figures and a shader editor.
    Lab {
        /// The scene; `--width`/`--height` default to 128 (not the scene's size).
        #[command(flatten)]
        scene: SceneArgs,
        /// The site's folder (replaced if it holds an earlier site).
        #[arg(long, default_value = "lab")]
        out: PathBuf,
        /// Rays per pixel of the truths.
        #[arg(long, default_value_t = 256)]
        spp: u32,
        /// The radii (m) the truths are traced at, the radius control's choices; repeatable.
        #[arg(long = "radius", default_values_t = [0.25, 0.5, 1.0], allow_negative_numbers = true)]
        radii: Vec<f32>,
        /// The side of the reflective shadow maps the RSM gather is given (fixed in the lab).
        #[arg(long, default_value_t = 128)]
        rsm_resolution: u32,
        /// Serve the site from 127.0.0.1 after writing it, printing its URL.
        #[arg(long)]
        serve: bool,
        /// The port to serve on (0: any free one).
        #[arg(long, default_value_t = 8137)]
        port: u16,
    },
    /// Check your own WGSL pass (pass interface v1, docs/pass-interface-v1.md) against the
    /// ray-traced truth on one or more scenes.
    Check {
        /// The shader: a WGSL file with `@compute @workgroup_size(8, 8) fn main`; its
        /// parameter block is read from the TOML file of the same name beside it, if any.
        #[arg(long, required_unless_present = "image", conflicts_with = "image")]
        shader: Option<PathBuf>,
        /// Instead of a shader, an image rendered elsewhere (EXR: `Y` for AO or `R`, `G`, `B`
        /// for light, and optionally the coverage `A`) at the scene's view and resolution
        /// (`ssgi gbuffer` writes the view as `<out>.camera.json`).
        #[arg(long)]
        image: Option<PathBuf>,
        /// A scene file or built-in scene; repeat for several.
        #[arg(long = "scene", required = true)]
        scenes: Vec<String>,
        /// Override the scenes' image width.
        #[arg(long)]
        width: Option<u32>,
        /// Override the scenes' image height.
        #[arg(long)]
        height: Option<u32>,
        /// What the shader computes, and so the truth it is measured against: `ao` writes one
        /// f32 per pixel, the light quantities an RGB vec4.
        #[arg(long, value_enum)]
        quantity: Quantity,
        #[command(flatten)]
        truth: AoArgs,
        /// Set a member of the shader's parameter block: name=value; repeatable.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        sets: Vec<String>,
        /// Fail (non-zero exit) when a scene's RMSE (the truth's noise removed) exceeds this,
        /// or when the shader leaves covered pixels unwritten or writes NaN/inf.
        #[arg(long, allow_negative_numbers = true)]
        max_rmse: Option<f64>,
        /// Give up after this many seconds, with an error and nothing written (a GPU cannot be
        /// interrupted: a shader that never ends would hang the check otherwise).
        #[arg(long, default_value_t = 600.0)]
        timeout: f64,
        /// Also compare with this technique's CPU reference at the same settings (the
        /// shader's parameters that are the technique's keys, without its blur).
        #[arg(long, value_parser = technique_names())]
        like: Option<String>,
        /// Also show what the shader did at pixel X,Y of each scene: its probe() records
        /// (samples, horizons, light samples; docs/pass-interface-v1.md "Probes") beside its
        /// value and the truth's there.
        #[arg(long, value_name = "X,Y", value_parser = parse_pixel, allow_hyphen_values = true)]
        probe: Option<[u32; 2]>,
        /// Views of each scene: the scene's camera, then the lab's orbits of it (±15° about
        /// its target around +Y), so that a shader mixing world and view space (invisible
        /// where the camera is not rotated) shows. Default 2 for a shader, 1 for an image.
        #[arg(long, value_name = "1..3")]
        views: Option<usize>,
        /// Run a temporal shader (pass interface v2: it may read `history`, `motion`,
        /// `history_position`, `history_normal`) over N frames of each scene's motion, its own
        /// output fed back as the history, against a truth traced per frame; prints the error
        /// over the sequence (instability beside the truth's noise, flicker, lag;
        /// docs/pass-interface-v2.md). `--max-rmse` then gates the frames' mean RMSE.
        #[arg(long, value_name = "N")]
        frames: Option<u32>,
        /// For `--image`: the largest share of the scene's covered pixels where the image's
        /// coverage (`A`) may disagree with the scene's G-buffer before the image is refused.
        #[arg(long, default_value_t = crate::commands::check::MAX_COVERAGE_MISMATCH, value_name = "FRACTION")]
        max_coverage_mismatch: f64,
        /// Print the figures as JSON (docs/formats.md, "check.json").
        #[arg(long)]
        json: bool,
        /// Write the tested images, the truths, signed-error heatmaps, check.json and
        /// index.html here (check.json's `files` lists them).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// List every technique: its family, table, truths and settings (keys, units, ranges,
    /// defaults), from the registry.
    Techniques {
        /// Print the list as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Measure BVH build, G-buffer rasterization and ground-truth ray rates at 1024×768.
    Bench {
        /// Print the results as JSON instead of a table.
        #[arg(long)]
        json: bool,
        /// Also write the JSON to this file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// How much to measure: quick (256×192, one run, a smoke test), standard (512×384,
        /// median of 3, 1-4 minutes on 2 cores) or full (1024×768, median of 5, 8-26 minutes:
        /// the README's figures).
        #[arg(long, value_enum, default_value_t = crate::commands::BenchProfile::Standard)]
        profile: crate::commands::BenchProfile,
        /// The same as `--profile quick`.
        #[arg(long, conflicts_with = "profile")]
        quick: bool,
    },
}

/// The registry's technique names, each with its one-line doc for `--help`.
fn technique_names() -> clap::builder::PossibleValuesParser {
    let values: Vec<clap::builder::PossibleValue> = crate::techniques::REGISTRY
        .iter()
        .map(|t| clap::builder::PossibleValue::new(t.name()).help(t.doc()))
        .collect();
    clap::builder::PossibleValuesParser::new(values)
}

/// Settings of the ground-truth AO.
#[derive(Args, Debug, Clone, Copy)]
pub struct AoArgs {
    /// Rays per pixel.
    #[arg(long, default_value_t = 256)]
    pub spp: u32,
    /// Seed of the per-pixel hash; different seeds give independent estimates.
    #[arg(long, default_value_t = 0)]
    pub seed: u32,
    /// AO radius R in metres, or `inf` for unbounded (for `direct`: only occluders of the
    /// environment within R count). Default: unbounded; for `check --shader`, the shader's
    /// `params.radius` where its block has one.
    #[arg(long, allow_negative_numbers = true)]
    pub radius: Option<f32>,
    /// Direction weighting: cosine (1/π ∫ V cos θ dω) or uniform (1/2π ∫ V dω).
    #[arg(long, value_enum, default_value_t = Weight::Cosine)]
    pub weight: Weight,
    /// Distance falloff of an occluder at t: none; quadratic W = 1 − t²/R² or linear W = 1 −
    /// t/R within R (HBAO's, N8AO's); inverse-square W = 1/(1 + t²/R²) at any distance, R its
    /// scale (SAO's).
    #[arg(long, value_enum, default_value_t = Falloff::None)]
    pub falloff: Falloff,
    /// `direct` only: leave the scene's lights out (the environment alone, what SSDO computes).
    #[arg(long, conflicts_with = "lights_only")]
    pub environment_only: bool,
    /// `direct`, `onebounce`, `onebounce-novis`: leave the environment out (the lights alone,
    /// what reflective shadow maps carry).
    #[arg(long)]
    pub lights_only: bool,
    /// What decides visibility: `physical` (the scene's triangles), or the G-buffer alone
    /// (the same rays, docs/truth.md "The screen-space truth"): `screen` (a height field),
    /// `screen-thick=T` (slabs T metres thick), `two-layer` (slabs closed by the depth-peeled
    /// back layer). The screen-space ones: AO on the CPU.
    #[arg(long, default_value = "physical", value_parser = parse_visibility)]
    pub visibility: TruthVisibility,
}

impl AoArgs {
    /// The light the light quantities include, from `--environment-only` / `--lights-only`
    /// (clap keeps the two exclusive).
    pub fn sources(&self) -> ssgi_reference::truth::direct::DirectSources {
        use ssgi_reference::truth::direct::DirectSources;
        if self.environment_only {
            DirectSources::EnvironmentOnly
        } else if self.lights_only {
            DirectSources::LightsOnly
        } else {
            DirectSources::All
        }
    }
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weight {
    Cosine,
    Uniform,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Falloff {
    None,
    Quadratic,
    Linear,
    InverseSquare,
}

impl From<Weight> for ssgi_reference::truth::ao::AoWeight {
    fn from(w: Weight) -> Self {
        match w {
            Weight::Cosine => Self::Cosine,
            Weight::Uniform => Self::Uniform,
        }
    }
}

impl From<Falloff> for ssgi_reference::truth::ao::AoFalloff {
    fn from(f: Falloff) -> Self {
        match f {
            Falloff::None => Self::None,
            Falloff::Quadratic => Self::Quadratic,
            Falloff::Linear => Self::Linear,
            Falloff::InverseSquare => Self::InverseSquare,
        }
    }
}

/// The scene and its resolution.
#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    /// A scene file, or the name of a scene in scenes/ (cornell-box, cornell-box-dark,
    /// courtyard, plane, slab, corner, red-green, spots, living-room, passing).
    #[arg(long)]
    pub scene: String,
    /// Override the scene's image width.
    #[arg(long)]
    pub width: Option<u32>,
    /// Override the scene's image height.
    #[arg(long)]
    pub height: Option<u32>,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// The CPU reference (rayon).
    Cpu,
    /// wgpu on the adapter chosen by WGPU_BACKEND / WGPU_ADAPTER_NAME.
    Gpu,
}

/// The G-buffer channel a preview shows.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preview {
    /// Linear depth, near white.
    Depth,
    /// Shading normal.
    Normal,
    /// Geometric normal.
    Geonormal,
    /// Albedo (linear, shown through the sRGB curve).
    Albedo,
    /// Primitive id (hashed colours).
    Primid,
}

impl Preview {
    /// The name of its view in `views::gbuffer_views`.
    pub fn view_name(self) -> &'static str {
        match self {
            Preview::Depth => "depth",
            Preview::Normal => "normal",
            Preview::Geonormal => "geonormal",
            Preview::Albedo => "albedo",
            Preview::Primid => "primid",
        }
    }
}

/// Where a GPU render's G-buffer comes from.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GBufferSource {
    /// Rasterized on the GPU.
    Gpu,
    /// The reference's, rasterized on the CPU and uploaded.
    Reference,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Ambient occlusion as accessibility, (1/π) ∫ V_R cos θ dω.
    Ao,
    /// Direct light from the lights (exact) and the environment (occluders within --radius).
    Direct,
    /// One diffuse bounce of direct light, full visibility.
    Onebounce,
    /// One bounce without visibility between the bounce surface and the receiver.
    OnebounceNovis,
}

/// `X,Y`: a pixel, column then row from the top-left.
/// What decides a truth's visibility (`ssgi truth --visibility`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TruthVisibility {
    Physical,
    Screen(ssgi_reference::truth::screen::ScreenVisibility),
}

fn parse_visibility(text: &str) -> Result<TruthVisibility, String> {
    use ssgi_reference::truth::screen::ScreenVisibility;
    let expected = "expected physical, screen, screen-thick=T (metres, > 0) or two-layer";
    Ok(match text {
        "physical" => TruthVisibility::Physical,
        "screen" => TruthVisibility::Screen(ScreenVisibility::HeightField),
        "two-layer" => TruthVisibility::Screen(ScreenVisibility::TwoLayer),
        _ => match text.strip_prefix("screen-thick=").map(str::parse::<f32>) {
            Some(Ok(t)) if t > 0.0 && t.is_finite() => {
                TruthVisibility::Screen(ScreenVisibility::Thick(t))
            }
            _ => return Err(format!("{text:?}: {expected}")),
        },
    })
}

fn parse_pixel(text: &str) -> Result<[u32; 2], String> {
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("{text:?}: expected X,Y, two pixel indices such as 40,50"))
    };
    match text.split_once(',') {
        Some((x, y)) => Ok([parse(x)?, parse(y)?]),
        None => Err(format!(
            "{text:?}: expected X,Y, two pixel indices such as 40,50"
        )),
    }
}
