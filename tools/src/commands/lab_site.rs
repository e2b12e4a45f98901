//! The browser lab's static site (`ssgi lab`): everything the page needs to run the
//! techniques' own interface shaders in WebGPU beside the ray-traced truth, computed here once.
//!
//! The site is `index.html`, `lab.js`, `metrics.js` (a worker), `lab.css` and `lab.json`, the
//! manifest the page reads, with binary files (little-endian `f32`/`u32`, row-major from the
//! top row) under `views/`, `patterns/` and `shaders/`. Nothing in the page restates what Rust
//! knows: the shaders are the files `gpu/` composes (each technique's prelude, as
//! `gpu::interface::prelude` writes it, and its source), the bind group layout and the
//! parameter block's member offsets are naga's reading of the composed module, the sample
//! patterns are `ParamBlock::pattern_data`'s, and the settings' ranges and defaults are the
//! registry's schema.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use anyhow::{Context, Result, bail};
use glam::Vec3;
use serde::Serialize;
use ssgi_gpu::interface::{self, OutputKind, ParamBlock, ParamType};
use ssgi_gpu::shaders::{self, Binding};
use ssgi_reference::gbuffer::GBuffer;
use ssgi_reference::image::Image;
use ssgi_reference::params::InterfaceCamera;
use ssgi_reference::rsm::RsmSettings;
use ssgi_reference::scene::Scene;
use ssgi_reference::settings::Range;
use ssgi_reference::truth::ao::AoTruthSettings;

use super::report_rows::Truths;
use crate::lab_views::lab_views;
use crate::techniques::{Configured, Entry, KeyInfo, REGISTRY, TruthAt};

/// What the site is built with.
pub struct LabOptions {
    pub width: u32,
    pub height: u32,
    /// Rays per pixel of every truth.
    pub spp: u32,
    /// The occlusion radii the truths are traced at: the radius control's choices.
    pub radii: Vec<f32>,
    /// The sample counts the patterns are computed for: the `samples` control's choices.
    pub samples: Vec<u32>,
    /// The side of the reflective shadow maps the RSM techniques are given (fixed in the lab).
    pub rsm_resolution: u32,
}

/// The RSM gathering radii the lab's patterns are computed for, as fractions of the map's side
/// (those whose error `RsmSettings::radius` documents).
const RSM_RADII: [f64; 4] = [0.1, 0.3, 0.5, 0.7];

/// The reflective shadow maps of the scene's lights, once for every view (they are the
/// lights' views, not the camera's): the interface's `rsm` inputs as files.
#[derive(Serialize)]
struct LabRsm {
    resolution: u32,
    views: usize,
    /// By binding name: `rsm` (side, views, matrices), `rsm_position`, `rsm_normal`, `rsm_flux`.
    files: BTreeMap<&'static str, String>,
}

#[derive(Serialize)]
struct Manifest {
    scene: String,
    interface_version: u32,
    width: u32,
    height: u32,
    spp: u32,
    radii: Vec<f32>,
    /// `environment.bin`: (width, height, 0, 0) u32, then the texels (RGBA f32).
    environment: String,
    views: Vec<View>,
    /// The scene's motion as frames, where it moves (`None` for a still scene).
    sequence: Option<LabSequence>,
    rsm: LabRsm,
    techniques: Vec<LabTechnique>,
}

/// A moving scene's frames for the lab's playback: each a view (its camera carries the frame
/// index), with the motion into the frame before, and the accumulation stage's shader.
#[derive(Serialize)]
struct LabSequence {
    fps: f32,
    /// `temporal/accumulate.wgsl` composed as the GPU crate runs it (screen helpers first).
    accumulate: String,
    /// The stage's defaults (α, γ, τ_d, τ_n, clip).
    temporal: ssgi_reference::temporal::accumulate::TemporalSettings,
    frames: Vec<View>,
    /// Per frame: its reprojection into the frame before, two vec4 per pixel (zeros for
    /// frame 0), as `temporal/reprojection.wgsl` writes it.
    motion: Vec<String>,
}

/// Most frames the lab plays.
pub const LAB_FRAMES: u32 = 12;

#[derive(Serialize)]
struct View {
    name: String,
    /// How the view was made.
    doc: String,
    /// `InterfaceCamera`'s 72 floats (`camera.bin`).
    camera: String,
    /// The G-buffer textures by interface name (RGBA f32 bits as u32 per pixel).
    gbuffer: BTreeMap<String, String>,
    /// Truths by kind name, then radius (as text): mean and variance files.
    truths: BTreeMap<String, BTreeMap<String, TruthFiles>>,
    covered: usize,
}

#[derive(Serialize)]
struct TruthFiles {
    /// Per pixel 1 f32 (Y) or 3 (R, G, B).
    mean: String,
    /// Per pixel 1 f32: the variance of the mean of the compared quantity (`Y.var`, or for
    /// light `RGB.var`: `ssgi_reference::metrics::quantity`'s).
    quantity_var: String,
    channels: usize,
}

#[derive(Serialize)]
struct LabTechnique {
    name: &'static str,
    doc: &'static str,
    family: &'static str,
    /// `ao` (one f32 per pixel) or `rgb` (vec4 per pixel).
    output: &'static str,
    /// The file in the repository.
    path: &'static str,
    /// The prelude `gpu/` puts before the source, and the source.
    prelude: String,
    prelude_lines: usize,
    source: String,
    /// naga's reading of the composed module's `@group(0)` bindings.
    bindings: Vec<Binding>,
    params_size: u32,
    params: Vec<LabParam>,
    patterns: Vec<LabPattern>,
    /// The matched truth's kind for each combination of the flags that change it.
    truths: Vec<TruthChoice>,
    /// Probe mode: the same source after `gpu::interface::probe_prelude`.
    probe: LabProbe,
    /// The setting whose value is its truths' occlusion radius, where it shares one with
    /// them (the registry's [`TruthAt::SharedRadius`]).
    radius_setting: Option<&'static str>,
    /// What its probe records, as the registry says (`sample`, `horizon`, …).
    probes: Vec<&'static str>,
    /// The settings as the technique's defaults give them (`key = value` rows).
    settings: Vec<(&'static str, String)>,
}

/// How the page runs a technique in probe mode and reads its records (docs/lab.md).
#[derive(Serialize)]
struct LabProbe {
    prelude: String,
    prelude_lines: usize,
    /// naga's bindings of the probe-mode module (`probe_log` among them).
    bindings: Vec<Binding>,
    /// `probe_log`'s header bytes (the records start there), one record's bytes, and the
    /// byte offsets of its members `tag`, `a`, `b`, all from naga.
    header: u32,
    record_size: u32,
    record: BTreeMap<String, u32>,
    /// The records the page's buffer holds.
    capacity: usize,
    /// The tags' numbers, as v1.wgsl names them.
    tags: BTreeMap<&'static str, u32>,
}

#[derive(Serialize)]
struct LabParam {
    name: String,
    #[serde(rename = "type")]
    ty: &'static str,
    offset: u32,
    value: f64,
    /// Where the member is one of the technique's settings: the control that sets it.
    control: Option<Control>,
}

#[derive(Serialize)]
struct Control {
    doc: &'static str,
    unit: &'static str,
    /// `choice` (values), `range` (min, max, step) or `flag`.
    kind: &'static str,
    values: Vec<f64>,
    min: f64,
    max: f64,
    step: f64,
}

#[derive(Serialize)]
struct LabPattern {
    binding: String,
    pattern: String,
    /// The members it depends on; `files` is keyed by `name=value,…` of them.
    reads: Vec<&'static str>,
    files: BTreeMap<String, String>,
    /// Its uniform array's length (`interface::pattern_capacity`): the page pads the file's
    /// entries with zeros to it.
    capacity: usize,
}

#[derive(Serialize)]
struct TruthChoice {
    /// Flag members and their values (0 or 1).
    flags: BTreeMap<String, u32>,
    kind: String,
    /// The truth's radius where the registry fixes it (a technique whose reach is in pixels,
    /// [`TruthAt::FixedRadius`]); `None`: the radius setting's value ([`LabTechnique::radius_setting`]),
    /// or no radius for a truth that needs none.
    radius: Option<f32>,
}

/// Write the site for `scene` into `dir` (created; must not exist or be empty). Returns the
/// total size in bytes.
pub fn write_site(scene: &Scene, dir: &Path, o: &LabOptions) -> Result<u64> {
    let techniques: Vec<&'static dyn Entry> = REGISTRY
        .iter()
        .copied()
        .filter(|t| t.shader().is_some())
        .collect();
    fs::create_dir_all(dir.join("views"))?;
    fs::create_dir_all(dir.join("shaders"))?;
    fs::create_dir_all(dir.join("patterns"))?;
    for (name, text) in super::lab_assets::ASSETS {
        fs::write(dir.join(name), text).with_context(|| format!("writing {name}"))?;
    }
    let env = interface::environment_words(&scene.environment);
    fs::write(dir.join("environment.bin"), bytemuck::cast_slice(&env))?;
    let rsm = rsm_files(scene, dir, o)?;

    let mut lab = Vec::new();
    for t in &techniques {
        lab.push(technique(*t, scene, dir, o)?);
    }
    // The truth kinds the techniques need: at every radius of the radius control, or at the
    // one the registry fixes for a technique.
    let mut kinds = Vec::new();
    for t in &techniques {
        for flags in flag_combinations(*t, scene)? {
            let configured = t.configure(scene, &flags)?;
            let fixed = match t.truth_at() {
                TruthAt::FixedRadius(r) => Some(r),
                _ => None,
            };
            let kind = (configured.matched_truth(), fixed);
            if !kinds.contains(&kind) {
                kinds.push(kind);
            }
        }
    }
    let mut views = Vec::new();
    for (k, (view_scene, doc)) in lab_views(scene, o.width, o.height).iter().enumerate() {
        views.push(view(
            &format!("view-{k}"),
            view_scene,
            0,
            doc,
            &kinds,
            dir,
            o,
        )?);
    }
    let sequence = match scene.motion.as_ref().filter(|m| !m.is_static()) {
        Some(motion) => Some(sequence_files(
            scene,
            motion.fps,
            motion.frame_count(motion.fps),
            &kinds,
            dir,
            o,
        )?),
        None => None,
    };
    let manifest = Manifest {
        scene: scene.name.clone(),
        interface_version: interface::VERSION,
        width: o.width,
        height: o.height,
        spp: o.spp,
        radii: o.radii.clone(),
        environment: "environment.bin".into(),
        views,
        sequence,
        rsm,
        techniques: lab,
    };
    fs::write(
        dir.join("lab.json"),
        serde_json::to_string_pretty(&manifest)?,
    )?;
    dir_size(dir)
}

/// The frames of a moving scene (at most [`LAB_FRAMES`]), each a view named `frame-K`.
fn sequence_files(
    scene: &Scene,
    fps: f32,
    count: u32,
    kinds: &[(crate::techniques::TruthKind, Option<f32>)],
    dir: &Path,
    o: &LabOptions,
) -> Result<LabSequence> {
    let sized = scene.clone().with_resolution(o.width, o.height)?;
    let mut frames = Vec::new();
    let mut motion = Vec::new();
    let mut prev: Option<ssgi_reference::temporal::sequence::Frame> = None;
    for k in 0..count.min(LAB_FRAMES) {
        let f = ssgi_reference::temporal::sequence::Frame::new(&sized, k, fps)?;
        let name = format!("frame-{k}");
        frames.push(view(
            &name,
            &f.scene,
            k,
            &format!("frame {k} of the scene's motion, t = {:.3} s", f.time),
            kinds,
            dir,
            o,
        )?);
        let r = match &prev {
            Some(p) => f.reproject_to(p),
            None => vec![Default::default(); f.g.len()],
        };
        let words: Vec<[f32; 4]> = r
            .iter()
            .flat_map(|r| {
                [
                    [r.motion.x, r.motion.y, r.depth, 0.0],
                    [r.normal.x, r.normal.y, r.normal.z, 0.0],
                ]
            })
            .collect();
        let file = format!("views/{name}/motion.bin");
        fs::write(dir.join(&file), bytemuck::cast_slice(&words))?;
        motion.push(file);
        prev = Some(f);
    }
    Ok(LabSequence {
        fps,
        accumulate: ssgi_gpu::shaders::accumulate(),
        temporal: Default::default(),
        frames,
        motion,
    })
}

fn view(
    name: &str,
    scene: &Scene,
    frame: u32,
    doc: &str,
    kinds: &[(crate::techniques::TruthKind, Option<f32>)],
    dir: &Path,
    o: &LabOptions,
) -> Result<View> {
    let name = name.to_string();
    let vdir = dir.join("views").join(&name);
    fs::create_dir_all(&vdir)?;
    let folder = name.clone();
    let rel = move |f: &str| format!("views/{folder}/{f}");
    let cam = scene.matrices()?.at_frame(frame);
    let (g, back) = GBuffer::rasterize_layers(&scene.mesh, &cam);
    let camera = InterfaceCamera::new(&cam);
    fs::write(vdir.join("camera.bin"), bytemuck::bytes_of(&camera))?;
    let mut gbuffer = BTreeMap::new();
    let texel = |v: Vec3, w: f32| [v.x, v.y, v.z, w];
    let layers: [(&str, Vec<[f32; 4]>); 5] = [
        (
            "gbuffer_position",
            (0..g.len())
                .map(|i| texel(g.position[i], g.depth[i]))
                .collect(),
        ),
        (
            "gbuffer_normal",
            g.normal.iter().map(|&n| texel(n, 0.0)).collect(),
        ),
        (
            "gbuffer_geonormal",
            g.geo_normal.iter().map(|&n| texel(n, 0.0)).collect(),
        ),
        (
            "gbuffer_albedo",
            g.albedo.iter().map(|&a| texel(a, 1.0)).collect(),
        ),
        (
            "gbuffer_back_position",
            (0..back.len())
                .map(|i| texel(back.position[i], back.depth[i]))
                .collect(),
        ),
    ];
    for (binding, data) in layers {
        let file = format!("{binding}.bin");
        fs::write(vdir.join(&file), bytemuck::cast_slice(&data))?;
        gbuffer.insert(binding.to_string(), rel(&file));
    }
    // A truth that depends on the occlusion radius at each of the radii (or at the one its
    // technique fixes); the others once, under `any`.
    let mut truths: BTreeMap<String, BTreeMap<String, TruthFiles>> = BTreeMap::new();
    let mut radii = o.radii.clone();
    radii.extend(kinds.iter().filter_map(|(_, fixed)| *fixed));
    radii.dedup();
    for (i, &radius) in radii.iter().enumerate() {
        // A sequence's frame k traces its truths with seed k, as `ssgi sequence` does.
        let base = AoTruthSettings {
            spp: o.spp,
            seed: frame,
            radius,
            ..Default::default()
        };
        let mut t = Truths::empty(scene, base);
        for &(kind, fixed) in kinds {
            let wanted = match fixed {
                Some(r) => r == radius,
                None => o.radii.contains(&radius),
            };
            let (key, file) = if kind.uses_radius() {
                if !wanted {
                    continue;
                }
                (
                    radius.to_string(),
                    format!("truth-{}-r{radius}", kind.name()),
                )
            } else if i == 0 {
                ("any".to_string(), format!("truth-{}", kind.name()))
            } else {
                continue;
            };
            if truths
                .get(&kind.name())
                .is_some_and(|m| m.contains_key(&key))
            {
                continue;
            }
            let image = t.get(kind)?;
            let files = truth_files(image, &vdir, &file, &rel)?;
            truths.entry(kind.name()).or_default().insert(key, files);
        }
    }
    Ok(View {
        name,
        doc: doc.to_string(),
        camera: rel("camera.bin"),
        gbuffer,
        truths,
        covered: (0..g.len()).filter(|&i| g.covered(i)).count(),
    })
}

/// The maps at the lab's resolution (the reference's, as `ssgi check` gives a shader), written
/// whether or not a technique reads them: every interface module declares the inputs.
fn rsm_files(scene: &Scene, dir: &Path, o: &LabOptions) -> Result<LabRsm> {
    let s = RsmSettings {
        resolution: o.rsm_resolution,
        ..Default::default()
    };
    let views = ssgi_reference::rsm::generate(&scene.mesh, &scene.lights, &s);
    let cams: Vec<_> = views.iter().map(|v| v.view).collect();
    let header = interface::rsm_header_words(o.rsm_resolution, &cams);
    let texels: Vec<_> = views
        .iter()
        .flat_map(|v| v.texels.iter().copied())
        .collect();
    let [p, n, f] = interface::rsm_texel_words(&texels);
    let mut files = BTreeMap::new();
    fs::write(dir.join("rsm.bin"), bytemuck::cast_slice(&header))?;
    files.insert("rsm", "rsm.bin".to_string());
    // rsm_maps: the same words as layers, three per view (positions, normals, fluxes).
    let side = (o.rsm_resolution as usize).pow(2);
    let layers: Vec<[f32; 4]> = (0..views.len())
        .flat_map(|v| [&p, &n, &f].map(|words| &words[v * side..(v + 1) * side]))
        .flatten()
        .copied()
        .collect();
    for (name, data) in [
        ("rsm_position", &p),
        ("rsm_normal", &n),
        ("rsm_flux", &f),
        ("rsm_maps", &layers),
    ] {
        let file = format!("{name}.bin");
        fs::write(dir.join(&file), bytemuck::cast_slice(data))?;
        files.insert(name, file);
    }
    Ok(LabRsm {
        resolution: o.rsm_resolution,
        views: views.len(),
        files,
    })
}

fn truth_files(
    image: &Image,
    vdir: &Path,
    stem: &str,
    rel: &dyn Fn(&str) -> String,
) -> Result<TruthFiles> {
    let names: &[&str] = if image.f32_channel("Y").is_some() {
        &["Y"]
    } else {
        &["R", "G", "B"]
    };
    let n = image.pixel_count();
    let mut mean = vec![0f32; n * names.len()];
    for (c, name) in names.iter().enumerate() {
        let m = image.f32_channel(name).context("truth channel")?;
        for i in 0..n {
            mean[i * names.len() + c] = m[i];
        }
    }
    fs::write(
        vdir.join(format!("{stem}.bin")),
        bytemuck::cast_slice(&mean),
    )?;
    // The noise correction needs the variance of the compared quantity's mean only.
    let (_, _, quantity_var) =
        ssgi_reference::metrics::quantity(image).context("truth quantity")?;
    let quantity_var = quantity_var.context("truth variance")?;
    fs::write(
        vdir.join(format!("{stem}.qvar.bin")),
        bytemuck::cast_slice(&quantity_var),
    )?;
    Ok(TruthFiles {
        mean: rel(&format!("{stem}.bin")),
        quantity_var: rel(&format!("{stem}.qvar.bin")),
        channels: names.len(),
    })
}

/// One `--set` list per combination of the technique's flag keys that are members of its
/// parameter block (their values change the matched truth, as HBAO's attenuation does).
fn flag_combinations(t: &'static dyn Entry, scene: &Scene) -> Result<Vec<Vec<String>>> {
    let block = t
        .defaults()
        .block()
        .context("an interface technique has a block")?;
    let flags: Vec<&'static str> = t
        .keys()
        .iter()
        .filter(|k| matches!(k.key.range, Range::Flag) && block.value(k.key.name).is_some())
        .map(|k| k.key.name)
        .collect();
    let _ = scene;
    let mut out = vec![vec![]];
    for f in flags {
        out = out
            .into_iter()
            .flat_map(|sets: Vec<String>| {
                [false, true].map(|v| {
                    let mut s = sets.clone();
                    s.push(format!("{f}={v}"));
                    s
                })
            })
            .collect();
    }
    Ok(out)
}

fn technique(
    t: &'static dyn Entry,
    scene: &Scene,
    dir: &Path,
    o: &LabOptions,
) -> Result<LabTechnique> {
    let info = t.shader().context("an interface technique")?;
    let defaults = t.defaults();
    let mut block = defaults
        .block()
        .context("an interface technique has a block")?;
    let prelude = interface::prelude(&block, info.output);
    let composed = format!("{prelude}{}", info.source);
    let bindings = shaders::bindings(&composed, "main").map_err(anyhow::Error::msg)?;
    // A shader given the maps is given them at the lab's resolution: its `resolution` is
    // fixed there (the site holds one set of maps).
    let reads_rsm = bindings
        .iter()
        .any(|b| b.used && interface::RSM_INPUTS.contains(&b.name.as_str()));
    if reads_rsm && block.value("resolution").is_some() {
        block
            .set("resolution", &o.rsm_resolution.to_string())
            .map_err(anyhow::Error::msg)?;
    }
    let (size, offsets) =
        shaders::struct_layout(&composed, "Params").map_err(anyhow::Error::msg)?;
    let keys = t.keys();
    let mut params = Vec::new();
    for p in &block.params {
        let Some((_, offset)) = offsets.iter().find(|(n, _)| *n == p.name) else {
            bail!("{}: no member {} in the composed Params", t.name(), p.name);
        };
        params.push(LabParam {
            name: p.name.clone(),
            ty: match p.ty {
                ParamType::F32 => "f32",
                ParamType::U32 => "u32",
                ParamType::I32 => "i32",
            },
            offset: *offset,
            value: p.value,
            control: keys
                .iter()
                .find(|k| k.key.name == p.name)
                .and_then(|k| control(t, k, p.value, &block, o)),
        });
    }
    let mut patterns = Vec::new();
    for (binding, pattern) in &block.patterns {
        let reads = interface::pattern_reads(pattern);
        let mut files = BTreeMap::new();
        for values in pattern_inputs(t, reads, &block, o) {
            let mut b = block.clone();
            let mut key = Vec::new();
            for (name, v) in reads.iter().zip(&values) {
                b.set(name, &v.to_string()).map_err(anyhow::Error::msg)?;
                key.push(format!("{name}={v}"));
            }
            let data = b.pattern_data().map_err(anyhow::Error::msg)?;
            let (_, data) = data
                .iter()
                .find(|(n, _)| n == binding)
                .context("pattern data")?;
            let file = format!(
                "patterns/{}-{binding}-{}.bin",
                t.name(),
                key.join("-").replace('=', "")
            );
            fs::write(dir.join(&file), bytemuck::cast_slice(data))?;
            files.insert(key.join(","), file);
        }
        patterns.push(LabPattern {
            binding: binding.clone(),
            pattern: pattern.clone(),
            reads: reads.to_vec(),
            files,
            capacity: interface::pattern_capacity(pattern),
        });
    }
    let mut truths = Vec::new();
    for sets in flag_combinations(t, scene)? {
        let configured: Box<dyn Configured> = t.configure(scene, &sets)?;
        let flags = sets
            .iter()
            .filter_map(|s| s.split_once('='))
            .map(|(k, v)| (k.to_string(), u32::from(v == "true")))
            .collect();
        truths.push(TruthChoice {
            flags,
            kind: configured.matched_truth().name(),
            radius: match t.truth_at() {
                TruthAt::FixedRadius(r) => Some(r),
                _ => None,
            },
        });
    }
    let prelude_file = format!("shaders/{}.prelude.wgsl", t.name());
    let source_file = format!("shaders/{}.wgsl", t.name());
    fs::write(dir.join(&prelude_file), &prelude)?;
    let probe = probe_mode(t, &block, info.output, dir)?;
    fs::write(dir.join(&source_file), info.source)?;
    Ok(LabTechnique {
        name: t.name(),
        doc: t.doc(),
        family: t.family().title(),
        output: match info.output {
            OutputKind::Scalar => "ao",
            OutputKind::Rgb => "rgb",
        },
        path: info.path,
        prelude_lines: prelude.matches('\n').count(),
        prelude: prelude_file,
        source: source_file,
        bindings,
        params_size: size.div_ceil(16).max(1) * 16,
        params,
        patterns,
        truths,
        probe,
        radius_setting: match t.truth_at() {
            TruthAt::SharedRadius(key) => Some(key),
            _ => None,
        },
        probes: t.probes().iter().map(|p| p.tag()).collect(),
        settings: defaults.settings(),
    })
}

/// The technique's probe-mode prelude, written beside the ordinary one, and how its records
/// are laid out.
fn probe_mode(
    t: &'static dyn Entry,
    block: &ParamBlock,
    output: OutputKind,
    dir: &Path,
) -> Result<LabProbe> {
    let info = t.shader().context("an interface technique")?;
    let prelude = interface::probe_prelude(block, output);
    let composed = format!("{prelude}{}", info.source);
    let bindings = shaders::bindings(&composed, "main").map_err(anyhow::Error::msg)?;
    let (_, header) =
        shaders::struct_layout(&composed, "InterfaceProbe").map_err(anyhow::Error::msg)?;
    let (record_size, record) =
        shaders::struct_layout(&composed, "InterfaceProbeRecord").map_err(anyhow::Error::msg)?;
    let file = format!("shaders/{}.probe-prelude.wgsl", t.name());
    fs::write(dir.join(&file), &prelude)?;
    Ok(LabProbe {
        prelude: file,
        prelude_lines: prelude.matches('\n').count(),
        bindings,
        header: header
            .iter()
            .find(|(n, _)| n == "records")
            .map(|(_, o)| *o)
            .context("InterfaceProbe.records")?,
        record_size,
        record: record.into_iter().collect(),
        capacity: interface::PROBE_CAPACITY,
        tags: interface::PROBE_TAGS.into_iter().collect(),
    })
}

/// Every combination of the values a pattern's inputs take in the lab: `samples` over the
/// lab's choices, a flag over 0 and 1, anything else at its default.
fn pattern_inputs(
    t: &'static dyn Entry,
    reads: &[&str],
    block: &ParamBlock,
    o: &LabOptions,
) -> Vec<Vec<f64>> {
    let mut out = vec![vec![]];
    for name in reads {
        let choices = lab_choices(t, name, block, o)
            .unwrap_or_else(|| vec![block.value(name).unwrap_or(0.0)]);
        out = out
            .into_iter()
            .flat_map(|v: Vec<f64>| {
                choices.iter().map(move |c| {
                    let mut w = v.clone();
                    w.push(*c);
                    w
                })
            })
            .collect();
    }
    out
}

/// The values a member takes in the lab where they are precomputed — the occlusion radius
/// over the truths' radii, and a pattern's inputs (SSAO's and SSDO's sample counts, the
/// hemisphere flag, the RSM gather's count and radius, with the default among them) — or
/// `None` for a member set freely.
fn lab_choices(
    t: &'static dyn Entry,
    name: &str,
    block: &ParamBlock,
    o: &LabOptions,
) -> Option<Vec<f64>> {
    let default = block.value(name)?;
    let patterned = block
        .patterns
        .iter()
        .any(|(_, p)| interface::pattern_reads(p).contains(&name));
    if matches!(t.truth_at(), TruthAt::SharedRadius(key) if key == name) {
        return Some(o.radii.iter().map(|&r| r as f64).collect());
    }
    if !patterned {
        return None;
    }
    let mut values: Vec<f64> = match name {
        "samples" => o.samples.iter().map(|&s| s as f64).collect(),
        "hemisphere" => vec![0.0, 1.0],
        "radius" => RSM_RADII.to_vec(),
        _ => vec![],
    };
    if !values.contains(&default) {
        values.push(default);
        values.sort_by(f64::total_cmp);
    }
    Some(values)
}

/// The control of a setting that is a block member: a precomputed member's choices
/// ([`lab_choices`]), a flag as a checkbox, a count as an integer slider, a number as a slider
/// over its range (a positive one from 0 to 4× its default); none for the RSM resolution,
/// fixed at the maps'.
fn control(
    t: &'static dyn Entry,
    k: &KeyInfo,
    value: f64,
    block: &ParamBlock,
    o: &LabOptions,
) -> Option<Control> {
    let c = |kind, values: Vec<f64>, min: f64, max: f64, step: f64| Control {
        doc: k.key.doc,
        unit: k.key.unit,
        kind,
        values,
        min,
        max,
        step,
    };
    let name = k.key.name;
    if name == "resolution" && block.patterns.iter().any(|(_, p)| p == "rsm_pattern") {
        return None;
    }
    if name != "hemisphere"
        && let Some(values) = lab_choices(t, name, block, o)
    {
        return Some(c("choice", values, 0.0, 0.0, 0.0));
    }
    Some(match k.key.range {
        Range::Flag => c("flag", vec![], 0.0, 1.0, 1.0),
        Range::Count { min, max } => c("range", vec![], min as f64, (max as f64).min(64.0), 1.0),
        Range::Cosine => c("range", vec![], -1.0, 1.0, 0.01),
        Range::Fraction => c("range", vec![], 0.0, 1.0, 0.01),
        Range::Below { hi, .. } => c("range", vec![], 0.0, hi as f64 * 0.95, hi as f64 / 200.0),
        Range::Positive | Range::NonNegative => {
            let max = if value > 0.0 { 4.0 * value } else { 0.1 };
            c("range", vec![], 0.0, max, max / 200.0)
        }
    })
}

fn dir_size(dir: &Path) -> Result<u64> {
    let mut total = 0;
    for entry in fs::read_dir(dir)? {
        let entry = entry?;
        let meta = entry.metadata()?;
        total += if meta.is_dir() {
            dir_size(&entry.path())?
        } else {
            meta.len()
        };
    }
    Ok(total)
}
