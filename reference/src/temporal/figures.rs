//! The error over time (docs/truth.md, "The error over a sequence").
//!
//! Frame k has an estimate T_k (a technique's image, accumulated or not), a truth R_k traced
//! for that frame with its own seed (so that its noise is independent from frame to frame)
//! and the variance σ²_k of R_k's mean, per pixel; both reduced to one quantity per pixel (AO,
//! or q = (R + G + B)/3 for light, as the colour truths' variance is of q). Its error is
//! e_k = T_k − R_k over the covered pixels.
//!
//! **Pairs.** A pixel p of frame k is *seen in both* frames k − 1 and k when its reprojection
//! (motion m, previous depth d', previous normal n') lands on a covered pixel
//! p' = ⌊p + m⌋ of frame k − 1 whose depth and normal agree with it
//! (|d_{p'} − d'| ≤ τ_d d', n_{p'} · n' ≥ τ_n; τ as the accumulation's defaults). Nearest
//! pixel, not bilinear: a bilinear read would average frame k − 1's noise over four pixels
//! and understate every figure below.
//!
//! **Figures**, over the sequence:
//!
//! - per frame: RMSE and bias of e_k (convergence: the RMSE against k on a static view);
//! - **instability** I = RMS over every pair (k, p) of Δe = e_k(p) − e_{k−1}(p');
//! - the **truth's noise** N = RMS over the same pairs of √(σ²_k(p) + σ²_{k−1}(p')): what I
//!   is when the estimate is exactly still (Δe = −ΔR, whose mean square that is); beside it the
//!   measured RMS of ΔR, equal to N on a static view;
//! - **excess instability** √max(I² − N², 0): the estimate's own frame-to-frame error change,
//!   the truth's noise taken out (they are independent, so their mean squares add);
//! - **flicker** F = RMS of ΔT: what a viewer sees change;
//! - **lag**: each pixel's age a_k(p) = a_{k−1}(p') + 1 when seen in both, 0 when not (just
//!   disoccluded, or in frame 0); the RMSE over pixels of age < K (disoccluded within the last
//!   K frames) against the RMSE over the rest, over frames k ≥ K only (before that every pixel
//!   is young because the sequence just began).
//!
//! Known answers (tests/temporal_figures.rs): an exact estimate (T = R) has I = 0; a still
//! estimate on a static view has I = N, and the measured ΔR matches N.

use glam::Vec3;

use crate::temporal::reprojection::Reprojected;

/// Frames since disocclusion below which a pixel counts as recently disoccluded (K).
pub const DEFAULT_RECENT: u32 = 4;

/// One frame as the figures read it (every slice has one element per pixel).
pub struct FrameInput<'a> {
    pub width: u32,
    pub height: u32,
    pub estimate: &'a [f32],
    pub truth: &'a [f32],
    pub truth_variance: &'a [f32],
    pub coverage: &'a [bool],
    /// Linear depth and view-space normal (the G-buffer's).
    pub depth: &'a [f32],
    pub normal: &'a [Vec3],
    /// Into the frame before (ignored for the first frame).
    pub reprojection: &'a [Reprojected],
}

impl<'a> FrameInput<'a> {
    /// A frame seen through G-buffer `g` (its size, depth and normals), `coverage` its
    /// coverage mask.
    pub fn on(
        g: &'a crate::gbuffer::GBuffer,
        coverage: &'a [bool],
        (estimate, truth, truth_variance): (&'a [f32], &'a [f32], &'a [f32]),
        reprojection: &'a [Reprojected],
    ) -> FrameInput<'a> {
        FrameInput {
            width: g.width,
            height: g.height,
            estimate,
            truth,
            truth_variance,
            coverage,
            depth: &g.depth,
            normal: &g.normal,
            reprojection,
        }
    }
}

/// One frame's figures.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FrameFigures {
    pub frame: u32,
    /// The truth's mean over the covered pixels (the scale the figures below are read at).
    pub truth_mean: f64,
    pub rmse: f64,
    pub bias: f64,
    /// Pixels seen in both this frame and the one before.
    pub paired: usize,
    /// RMS of Δe, ΔT and ΔR over them (0 for frame 0).
    pub instability: f64,
    pub flicker: f64,
    pub truth_change: f64,
    /// Pixels of age < K, and the RMSE over them and over the rest.
    pub recent: usize,
    pub rmse_recent: f64,
    pub rmse_settled: f64,
}

/// The sequence's figures.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SequenceFigures {
    pub frames: Vec<FrameFigures>,
    /// Mean of the frames' truth means: instability / truth_mean is the relative flicker.
    pub truth_mean: f64,
    /// Mean of the frames' RMSE.
    pub rmse: f64,
    pub instability: f64,
    pub truth_noise: f64,
    pub truth_change: f64,
    pub excess_instability: f64,
    pub flicker: f64,
    /// K, and the lag figures over frames k ≥ K (`None` when no pixel falls in one side).
    pub recent_frames: u32,
    pub rmse_recent: Option<f64>,
    pub rmse_settled: Option<f64>,
    /// Pixels of age < K over frames k ≥ K.
    pub recent_pixels: usize,
}

/// What the figures keep of the frame before.
struct Previous {
    width: u32,
    height: u32,
    estimate: Vec<f32>,
    truth: Vec<f32>,
    truth_variance: Vec<f32>,
    coverage: Vec<bool>,
    depth: Vec<f32>,
    normal: Vec<Vec3>,
    age: Vec<u32>,
}

/// Sums of squares, and their count.
#[derive(Default, Clone, Copy)]
struct Rms {
    sum: f64,
    n: usize,
}

impl Rms {
    fn add(&mut self, x: f64) {
        self.sum += x * x;
        self.n += 1;
    }
    fn add_square(&mut self, x2: f64) {
        self.sum += x2;
        self.n += 1;
    }
    fn value(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum / self.n as f64).sqrt()
        }
    }
    fn merge(&mut self, o: Rms) {
        self.sum += o.sum;
        self.n += o.n;
    }
}

/// Accumulates frames into the sequence's figures.
pub struct TemporalFigures {
    recent_frames: u32,
    depth_tolerance: f32,
    normal_threshold: f32,
    previous: Option<Previous>,
    frames: Vec<FrameFigures>,
    instability: Rms,
    flicker: Rms,
    truth_change: Rms,
    truth_noise: Rms,
    recent: Rms,
    settled: Rms,
}

impl TemporalFigures {
    /// Figures with K = `recent_frames` and the pairing's tolerances τ_d, τ_n.
    pub fn new(recent_frames: u32, depth_tolerance: f32, normal_threshold: f32) -> TemporalFigures {
        TemporalFigures {
            recent_frames,
            depth_tolerance,
            normal_threshold,
            previous: None,
            frames: Vec::new(),
            instability: Rms::default(),
            flicker: Rms::default(),
            truth_change: Rms::default(),
            truth_noise: Rms::default(),
            recent: Rms::default(),
            settled: Rms::default(),
        }
    }

    /// The pixel of the frame before that pixel k of this frame was, if seen in both.
    fn pair(&self, f: &FrameInput, k: usize) -> Option<usize> {
        let p = self.previous.as_ref()?;
        let r = &f.reprojection[k];
        if r.depth <= 0.0 || p.width != f.width || p.height != f.height {
            return None;
        }
        let (i, j) = ((k as u32 % f.width) as f32, (k as u32 / f.width) as f32);
        let (x, y) = (
            (i + 0.5 + r.motion.x).floor(),
            (j + 0.5 + r.motion.y).floor(),
        );
        if x < 0.0 || y < 0.0 || x >= p.width as f32 || y >= p.height as f32 {
            return None;
        }
        let q = y as usize * p.width as usize + x as usize;
        let agree = p.coverage[q]
            && (p.depth[q] - r.depth).abs() <= self.depth_tolerance * r.depth
            && p.normal[q].dot(r.normal) >= self.normal_threshold;
        agree.then_some(q)
    }

    /// Add frame `f`; returns its figures.
    pub fn push(&mut self, f: &FrameInput) -> FrameFigures {
        let n = f.coverage.len();
        let index = self.frames.len() as u32;
        let (mut all, mut bias_sum, mut truth_sum) = (Rms::default(), 0.0f64, 0.0f64);
        let (mut dis, mut dt, mut dr) = (Rms::default(), Rms::default(), Rms::default());
        let (mut recent, mut settled) = (Rms::default(), Rms::default());
        let mut noise = Rms::default();
        let mut age = vec![0u32; n];
        for k in (0..n).filter(|&k| f.coverage[k]) {
            let e = f.estimate[k] as f64 - f.truth[k] as f64;
            all.add(e);
            bias_sum += e;
            truth_sum += f.truth[k] as f64;
            if let Some(q) = self.pair(f, k) {
                let p = self
                    .previous
                    .as_ref()
                    .expect("paired with a previous frame");
                let e_prev = p.estimate[q] as f64 - p.truth[q] as f64;
                dis.add(e - e_prev);
                dt.add(f.estimate[k] as f64 - p.estimate[q] as f64);
                dr.add(f.truth[k] as f64 - p.truth[q] as f64);
                noise.add_square(f.truth_variance[k] as f64 + p.truth_variance[q] as f64);
                age[k] = p.age[q].saturating_add(1);
            }
            if age[k] < self.recent_frames {
                recent.add(e);
            } else {
                settled.add(e);
            }
        }
        let figures = FrameFigures {
            frame: index,
            truth_mean: if all.n == 0 {
                0.0
            } else {
                truth_sum / all.n as f64
            },
            rmse: all.value(),
            bias: if all.n == 0 {
                0.0
            } else {
                bias_sum / all.n as f64
            },
            paired: dis.n,
            instability: dis.value(),
            flicker: dt.value(),
            truth_change: dr.value(),
            recent: recent.n,
            rmse_recent: recent.value(),
            rmse_settled: settled.value(),
        };
        self.instability.merge(dis);
        self.flicker.merge(dt);
        self.truth_change.merge(dr);
        self.truth_noise.merge(noise);
        if index >= self.recent_frames {
            self.recent.merge(recent);
            self.settled.merge(settled);
        }
        self.previous = Some(Previous {
            width: f.width,
            height: f.height,
            estimate: f.estimate.to_vec(),
            truth: f.truth.to_vec(),
            truth_variance: f.truth_variance.to_vec(),
            coverage: f.coverage.to_vec(),
            depth: f.depth.to_vec(),
            normal: f.normal.to_vec(),
            age,
        });
        self.frames.push(figures.clone());
        figures
    }

    /// Each pixel's age in the last frame pushed (frames since it was disoccluded).
    pub fn ages(&self) -> Option<&[u32]> {
        self.previous.as_ref().map(|p| p.age.as_slice())
    }

    pub fn finish(self) -> SequenceFigures {
        let i = self.instability.value();
        let noise = self.truth_noise.value();
        let count = self.frames.len().max(1) as f64;
        SequenceFigures {
            truth_mean: self.frames.iter().map(|f| f.truth_mean).sum::<f64>() / count,
            rmse: self.frames.iter().map(|f| f.rmse).sum::<f64>() / count,
            instability: i,
            truth_noise: noise,
            truth_change: self.truth_change.value(),
            excess_instability: (i * i - noise * noise).max(0.0).sqrt(),
            flicker: self.flicker.value(),
            recent_frames: self.recent_frames,
            rmse_recent: (self.recent.n > 0).then(|| self.recent.value()),
            rmse_settled: (self.settled.n > 0).then(|| self.settled.value()),
            recent_pixels: self.recent.n,
            frames: self.frames,
        }
    }
}
