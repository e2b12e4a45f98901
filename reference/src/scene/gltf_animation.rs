//! glTF 2.0 animation channels (§3.11) as rigid motion: the translation, rotation and scale
//! channels of the file's first animation, read into tracks per node, and each animated mesh
//! node's world transform over time sampled into the keys of a
//! [`super::motion::Object`].
//!
//! A mesh node moves when it or one of its ancestors has a channel. Its world transform at
//! time t is the product of its chain's local transforms T(t) R(t) S(t) (each channel's track
//! where it has one, the node's own value where not), sampled at every key time of the chain's
//! channels, with midpoints inserted where two samples turn more than 90° apart or where the
//! interpolation between them strays from the chain's transform by more than [`MAX_STRAY`]
//! (m or rad) at the middle (a child swung on an arc by its parent); ssgi then interpolates
//! between the samples as between any keys (linear, slerp), exact at the keys and within
//! about [`MAX_STRAY`] between them. Departures, stated: CUBICSPLINE samplers are read at their
//! values only (their tangents are ignored, noted once); STEP holds each value until the next
//! key, which ssgi follows by a second sample just before it; morph-target weights and skins are
//! not read (noted); only `animations[0]` plays (the others are noted).

use std::collections::HashMap;

use glam::{Mat4, Quat, Vec3};
use gltf::animation::{Interpolation, util::ReadOutputs};

use crate::scene::motion::RigidKey;

/// How far (metres, radians, scale) the keys' interpolation may stray from the chain's own
/// transform at a segment's middle before a key is added there.
pub const MAX_STRAY: f32 = 1e-4;

/// Most keys one animated node gets.
pub const MAX_KEYS: usize = 4096;

/// One channel's samples: strictly increasing times and a value per time.
#[derive(Clone, Debug)]
pub(crate) struct Track<T> {
    times: Vec<f32>,
    values: Vec<T>,
    step: bool,
}

impl<T: Copy> Track<T> {
    /// The value at t: clamped outside the keys, held (STEP) or interpolated by `mix` between.
    fn at(&self, t: f32, mix: impl Fn(T, T, f32) -> T) -> T {
        let n = self.times.len();
        if t <= self.times[0] {
            return self.values[0];
        }
        if t >= self.times[n - 1] {
            return self.values[n - 1];
        }
        let k = self.times.partition_point(|&x| x <= t) - 1;
        if self.step {
            return self.values[k];
        }
        let s = (t - self.times[k]) / (self.times[k + 1] - self.times[k]);
        mix(self.values[k], self.values[k + 1], s)
    }
}

/// A node's animated channels.
#[derive(Clone, Debug, Default)]
pub(crate) struct NodeTracks {
    translation: Option<Track<Vec3>>,
    rotation: Option<Track<Quat>>,
    scale: Option<Track<Vec3>>,
}

impl NodeTracks {
    fn times(&self) -> Vec<(f32, bool)> {
        let mut out = Vec::new();
        if let Some(t) = &self.translation {
            out.extend(t.times.iter().map(|&x| (x, t.step)));
        }
        if let Some(t) = &self.rotation {
            out.extend(t.times.iter().map(|&x| (x, t.step)));
        }
        if let Some(t) = &self.scale {
            out.extend(t.times.iter().map(|&x| (x, t.step)));
        }
        out
    }
}

/// The tracks of `animations[0]`, by node index, and notes on what was not read.
pub(crate) fn read(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    notes: &mut Vec<String>,
) -> Result<HashMap<usize, NodeTracks>, String> {
    let mut tracks: HashMap<usize, NodeTracks> = HashMap::new();
    let Some(animation) = doc.animations().next() else {
        return Ok(tracks);
    };
    if doc.animations().len() > 1 {
        notes.push(format!(
            "playing animations[0] of {} animations",
            doc.animations().len()
        ));
    }
    let mut cubic = false;
    for channel in animation.channels() {
        let at = format!("animations[0].channels[{}]", channel.index());
        let node = channel.target().node().index();
        let sampler = channel.sampler();
        let step = sampler.interpolation() == Interpolation::Step;
        let spline = sampler.interpolation() == Interpolation::CubicSpline;
        cubic |= spline;
        let reader = channel.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
        let times: Vec<f32> = reader
            .read_inputs()
            .ok_or_else(|| format!("{at}: its sampler's input cannot be read"))?
            .collect();
        if times.is_empty() {
            return Err(format!("{at}: no keyframes"));
        }
        for (k, w) in times.windows(2).enumerate() {
            if !(w[1] > w[0]) {
                return Err(format!(
                    "{at}: key times must increase (key {} at {} after {})",
                    k + 1,
                    w[1],
                    w[0]
                ));
            }
        }
        if !times.iter().all(|t| t.is_finite() && *t >= 0.0) {
            return Err(format!("{at}: key times must be finite and ≥ 0"));
        }
        let outputs = reader
            .read_outputs()
            .ok_or_else(|| format!("{at}: its sampler's output cannot be read"))?;
        // A cubic spline stores (in-tangent, value, out-tangent) per key: keep the values.
        let pick = |v: Vec<[f32; 4]>| -> Vec<[f32; 4]> {
            if spline {
                v.chunks(3).filter_map(|c| c.get(1).copied()).collect()
            } else {
                v
            }
        };
        let count_ok = |n: usize| -> Result<(), String> {
            if n != times.len() {
                return Err(format!(
                    "{at}: {n} output values for {} key times",
                    times.len()
                ));
            }
            Ok(())
        };
        let entry = tracks.entry(node).or_default();
        let vec3s = |v: Vec<[f32; 3]>| -> Result<Track<Vec3>, String> {
            let values: Vec<Vec3> = pick(v.into_iter().map(|p| [p[0], p[1], p[2], 0.0]).collect())
                .into_iter()
                .map(|p| Vec3::new(p[0], p[1], p[2]))
                .collect();
            count_ok(values.len())?;
            if !values.iter().all(|v| v.is_finite()) {
                return Err(format!("{at}: a value is not finite"));
            }
            Ok(Track {
                times: times.clone(),
                values,
                step,
            })
        };
        match outputs {
            ReadOutputs::Translations(v) => entry.translation = Some(vec3s(v.collect())?),
            ReadOutputs::Scales(v) => entry.scale = Some(vec3s(v.collect())?),
            ReadOutputs::Rotations(r) => {
                let values: Vec<Quat> = pick(r.into_f32().collect())
                    .into_iter()
                    .map(Quat::from_array)
                    .collect();
                count_ok(values.len())?;
                if !values.iter().all(|q| q.is_finite() && q.length() > 1e-6) {
                    return Err(format!("{at}: a rotation is not finite or is zero"));
                }
                entry.rotation = Some(Track {
                    times: times.clone(),
                    values: values.into_iter().map(Quat::normalize).collect(),
                    step,
                });
            }
            ReadOutputs::MorphTargetWeights(_) => {
                notes.push(format!("{at}: morph-target weights not read"));
            }
        }
    }
    if cubic {
        notes.push(
            "CUBICSPLINE animation samplers read at their key values (tangents ignored)".into(),
        );
    }
    Ok(tracks)
}

/// One node of a mesh node's chain from the root: its index and its own T, R, S.
#[derive(Clone, Debug)]
pub(crate) struct ChainNode {
    pub index: usize,
    pub translation: Vec3,
    pub rotation: Quat,
    pub scale: Vec3,
    /// Its matrix where the file gives one (a node animated by channels has T, R, S instead,
    /// §3.5.3).
    pub matrix: Option<Mat4>,
}

/// The world transform of a chain at time t.
fn world_at(chain: &[ChainNode], tracks: &HashMap<usize, NodeTracks>, t: f32) -> Mat4 {
    chain.iter().fold(Mat4::IDENTITY, |m, n| {
        let local = match (tracks.get(&n.index), n.matrix) {
            (None, Some(matrix)) => matrix,
            (tr, _) => {
                let tr = tr.cloned().unwrap_or_default();
                let translation = tr
                    .translation
                    .map_or(n.translation, |x| x.at(t, |a, b, s| a.lerp(b, s)));
                let rotation = tr
                    .rotation
                    .map_or(n.rotation, |x| x.at(t, |a, b, s| a.slerp(b, s)));
                let scale = tr
                    .scale
                    .map_or(n.scale, |x| x.at(t, |a, b, s| a.lerp(b, s)));
                Mat4::from_scale_rotation_translation(scale, rotation, translation)
            }
        };
        m * local
    })
}

/// Whether any node of the chain is animated.
pub(crate) fn moves(chain: &[ChainNode], tracks: &HashMap<usize, NodeTracks>) -> bool {
    chain.iter().any(|n| tracks.contains_key(&n.index))
}

/// The keys of a mesh node's world transform over its chain's key times (see the module docs).
/// `at` names the node in errors.
pub(crate) fn keys(
    chain: &[ChainNode],
    tracks: &HashMap<usize, NodeTracks>,
    at: &str,
) -> Result<Vec<RigidKey>, String> {
    let mut times: Vec<f32> = Vec::new();
    for n in chain {
        if let Some(tr) = tracks.get(&n.index) {
            for (t, step) in tr.times() {
                times.push(t);
                if step && t > 0.0 {
                    // STEP jumps at t: hold the value before it until just before.
                    times.push(t - (t * 1e-4).max(1e-5));
                }
            }
        }
    }
    times.push(0.0);
    times.sort_by(f32::total_cmp);
    times.dedup();
    // Midpoints where two samples turn more than 90° (so that the slerp takes the file's arc),
    // and wherever the keys' interpolation at a segment's middle strays from the chain's own
    // transform by more than MAX_STRAY metres or radians (a child swung by its parent moves on
    // an arc, which its keys' linear translation would cut).
    let decomposed = |t: f32| world_at(chain, tracks, t).to_scale_rotation_translation();
    let mut k = 0;
    while k + 1 < times.len() {
        let (a, b) = (times[k], times[k + 1]);
        let ((sa, ra, ta), (sb, rb, tb)) = (decomposed(a), decomposed(b));
        let m = 0.5 * (a + b);
        let (sm, rm, tm) = decomposed(m);
        let rb = if ra.dot(rb) < 0.0 { -rb } else { rb };
        let stray = (ta.lerp(tb, 0.5) - tm)
            .length()
            .max(ra.slerp(rb, 0.5).angle_between(rm))
            .max((sa.lerp(sb, 0.5) - sm).abs().max_element());
        let split = ra.angle_between(rb) > std::f32::consts::FRAC_PI_2 || stray > MAX_STRAY;
        if split && b - a > 1e-4 && times.len() < MAX_KEYS {
            times.insert(k + 1, m);
        } else {
            k += 1;
        }
    }
    let mut keys: Vec<RigidKey> = Vec::with_capacity(times.len());
    for t in times {
        let world = world_at(chain, tracks, t);
        let (scale, mut rotation, translation) = world.to_scale_rotation_translation();
        let key = RigidKey {
            time: t,
            translation,
            rotation,
            scale,
        };
        // T·R·S cannot hold a shear (a non-uniform scale under a rotation in the chain).
        let back = key.matrix();
        let size = world
            .abs()
            .to_cols_array()
            .iter()
            .fold(0.0f32, |m, v| m.max(*v));
        let off = (back - world)
            .abs()
            .to_cols_array()
            .iter()
            .fold(0.0f32, |m, v| m.max(*v));
        if !(off <= 1e-3 * size.max(1.0)) || scale.min_element() <= 0.0 {
            return Err(format!(
                "{at}: its animated world transform at t = {t} is not a rotation, a positive \
                 scale and a translation (a shear, or a mirror), which rigid motion cannot follow"
            ));
        }
        if let Some(prev) = keys.last()
            && prev.rotation.dot(rotation) < 0.0
        {
            rotation = -rotation;
        }
        keys.push(RigidKey { rotation, ..key });
    }
    Ok(keys)
}
