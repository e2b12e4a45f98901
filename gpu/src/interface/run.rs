//! Running a composed pass: binding its inputs, filling `output` with a sentinel, dispatching,
//! and counting what it wrote (unwritten, outside coverage, not finite).

use super::*;

/// What a run of a user's pass wrote, and what it did wrong.
#[derive(Clone, Debug)]
pub struct InterfaceRun {
    /// Per pixel: the value (AO) or the RGB (light); 0 where never written or uncovered.
    pub values: Vec<[f32; 3]>,
    /// Covered pixels the shader never wrote.
    pub unwritten: usize,
    /// The first [`FIRST_PIXELS`] of them (x, y), in row order.
    pub unwritten_at: Vec<[u32; 2]>,
    /// Uncovered pixels it wrote (their values are ignored).
    pub written_uncovered: usize,
    /// Covered pixels whose value is NaN or infinite.
    pub non_finite: usize,
    /// The first [`FIRST_PIXELS`] of them (x, y), in row order.
    pub non_finite_at: Vec<[u32; 2]>,
    /// The pass's wall time, ms.
    pub ms: f64,
}

/// How many pixels of each kind of fault a run lists (to point `--probe` at).
pub const FIRST_PIXELS: usize = 8;

/// The bit pattern `output` holds before the pass: a NaN no arithmetic produces (a signalling
/// NaN with a payload), so that a pixel still holding it was never written.
const SENTINEL: u32 = 0x7fa5_5a5a;

impl InterfacePass {
    pub fn shader(&self) -> &UserShader {
        &self.shader
    }

    /// Whether `main` reads any of the reflective shadow maps' inputs ([`RSM_INPUTS`]).
    pub fn reads_rsm(&self) -> bool {
        RSM_INPUTS.iter().any(|n| self.reads(n))
    }

    /// Whether `main` reads the interface input `name` (an optional one is bound only then).
    pub fn reads(&self, name: &str) -> bool {
        self.pass.binding_names().any(|n| n == name)
    }

    /// Run on the reference's G-buffer seen through its camera, with the optional inputs the
    /// shader reads (an error names one it reads and `inputs` lacks).
    pub fn run(&self, ctx: &GpuContext, inputs: &Inputs) -> Result<InterfaceRun> {
        Ok(self.run_at(ctx, inputs, None)?.0)
    }

    /// Run in probe mode (a pass made by [`InterfacePass::probing`]) and read what the shader
    /// recorded at `pixel` besides its image.
    pub fn probe(
        &self,
        ctx: &GpuContext,
        inputs: &Inputs,
        pixel: [u32; 2],
    ) -> Result<(InterfaceRun, Probe)> {
        let fail = |message: String| GpuError::Shader {
            path: self.shader.path.clone(),
            at: None,
            message,
        };
        if !self.probing {
            return Err(fail(
                "probe needs a pass made by InterfacePass::probing".into(),
            ));
        }
        if pixel[0] >= inputs.g.width || pixel[1] >= inputs.g.height {
            return Err(fail(format!(
                "probe pixel ({}, {}) is outside the {}×{} image",
                pixel[0], pixel[1], inputs.g.width, inputs.g.height
            )));
        }
        let (run, probe) = self.run_at(ctx, inputs, Some(pixel))?;
        let probe = probe.unwrap_or(Probe {
            pixel,
            records: Vec::new(),
            made: 0,
        });
        Ok((run, probe))
    }

    fn run_at(
        &self,
        ctx: &GpuContext,
        inputs: &Inputs,
        probe_at: Option<[u32; 2]>,
    ) -> Result<(InterfaceRun, Option<Probe>)> {
        let (g, cam) = (inputs.g, inputs.cam);
        let lacks = |name: &str, what: &str| GpuError::Shader {
            path: self.shader.path.clone(),
            at: None,
            message: format!("the shader reads `{name}`, but this run has no {what}"),
        };
        let environment = match (self.reads("environment"), inputs.environment) {
            (false, _) => None,
            (true, Some(env)) => Some(environment_buffer(ctx, env)),
            (true, None) => return Err(lacks("environment", "environment")),
        };
        let back = match (self.reads("gbuffer_back_position"), inputs.back) {
            (false, _) => None,
            (true, Some(back)) => Some(GpuGBuffer::upload(ctx, back)),
            (true, None) => return Err(lacks("gbuffer_back_position", "back layer")),
        };
        let rsm = match (self.reads_rsm(), inputs.rsm) {
            (false, _) => None,
            (true, Some(views)) => Some(GpuTexels::from_views(ctx, views)),
            (true, None) => return Err(lacks("rsm", "reflective shadow maps")),
        };
        let temporal = if TEMPORAL_INPUTS.iter().any(|n| self.reads(n)) {
            let t = inputs
                .temporal
                .ok_or_else(|| lacks("history", "frame before (check a sequence: --frames)"))?;
            let comps = self.shader.output.components();
            let history: Vec<f32> = t
                .history
                .iter()
                .flat_map(|v| (0..comps).map(move |c| if c < 3 { v[c] } else { 0.0 }))
                .collect();
            Some((
                upload::storage(ctx, "interface_history", &history),
                crate::temporal::reprojection::upload_reprojection(ctx, t.reprojection),
                GpuGBuffer::upload(ctx, t.previous),
            ))
        } else {
            None
        };
        let gb = GpuGBuffer::upload(ctx, g);
        let geo: Vec<u32> = g
            .geo_normal
            .iter()
            .flat_map(|n| [n.x, n.y, n.z, 0.0].map(f32::to_bits))
            .collect();
        let geonormal = texture_with(ctx, "interface_geonormal", g.width, g.height, &geo);
        let camera = upload::uniform(ctx, "interface_camera", &InterfaceCamera::new(cam));
        let params = upload::bytes(ctx, "interface_params", &self.shader.params.bytes());
        let n = g.len();
        let comps = self.shader.output.components();
        let output = upload::storage(ctx, "interface_output", &vec![SENTINEL; n * comps]);
        let pattern_buffers =
            self.shader
                .params
                .upload_patterns(ctx)
                .map_err(|message| GpuError::Shader {
                    path: self.shader.path.clone(),
                    at: None,
                    message,
                })?;
        let mut bindings = self
            .pass
            .bind()
            .buffer("camera", &camera)
            .gbuffer(&gb)
            .texture("gbuffer_geonormal", &geonormal)
            .buffer("params", &params)
            .buffer("output", &output);
        for (name, buffer) in &pattern_buffers {
            bindings = bindings.buffer(name, buffer);
        }
        if let Some(env) = &environment {
            bindings = bindings.buffer("environment", env);
        }
        if let Some(back) = &back {
            bindings = bindings.texture("gbuffer_back_position", &back.position);
        }
        if let Some((history, motion, previous)) = &temporal {
            for (name, buffer) in [("history", history), ("motion", motion)] {
                if self.reads(name) {
                    bindings = bindings.buffer(name, buffer);
                }
            }
            if self.reads("history_position") {
                bindings = bindings.texture("history_position", &previous.position);
            }
            if self.reads("history_normal") {
                bindings = bindings.texture("history_normal", &previous.normal);
            }
        }
        if let Some(maps) = &rsm {
            let buffers = [&maps.header, &maps.position, &maps.normal, &maps.flux];
            for (name, buffer) in RSM_INPUTS.iter().zip(buffers) {
                if self.reads(name) {
                    bindings = bindings.buffer(name, buffer);
                }
            }
            if self.reads("rsm_maps") {
                bindings = bindings.texture_if("rsm_maps", maps.maps.as_ref());
            }
        }
        // A shader that makes no probe call does not reach `probe_log`: nothing to bind.
        let probe_log = match probe_at {
            Some(pixel) if self.reads("probe_log") => Some(upload::storage(
                ctx,
                "interface_probe_log",
                &probe_log_words(pixel),
            )),
            _ => None,
        };
        if let Some(log) = &probe_log {
            bindings = bindings.buffer("probe_log", log);
        }
        let ms = bindings.dispatch(ctx, g.width, g.height, None)?;
        let probe = match &probe_log {
            Some(log) => {
                let words: Vec<u32> = read_buffer(ctx, log, 4 + 12 * PROBE_CAPACITY)?;
                Some(probe_from_words(&words))
            }
            None => None,
        };
        let words: Vec<u32> = read_buffer(ctx, &output, n * comps)?;
        let mut run = InterfaceRun {
            values: vec![[0.0; 3]; n],
            unwritten: 0,
            unwritten_at: Vec::new(),
            written_uncovered: 0,
            non_finite: 0,
            non_finite_at: Vec::new(),
            ms,
        };
        let at = |k: usize| [(k as u32) % g.width, (k as u32) / g.width];
        for k in 0..n {
            let w = &words[k * comps..(k + 1) * comps];
            let written = w.iter().any(|&b| b != SENTINEL);
            if !g.covered(k) {
                run.written_uncovered += usize::from(written);
                continue;
            }
            if !written {
                run.unwritten += 1;
                if run.unwritten_at.len() < FIRST_PIXELS {
                    run.unwritten_at.push(at(k));
                }
                continue;
            }
            let f = |i: usize| f32::from_bits(w[i.min(comps - 1)]);
            let v = [f(0), f(1), f(2)];
            if v.iter().any(|x| !x.is_finite()) {
                run.non_finite += 1;
                if run.non_finite_at.len() < FIRST_PIXELS {
                    run.non_finite_at.push(at(k));
                }
                continue;
            }
            run.values[k] = v;
        }
        Ok((run, probe))
    }
}
