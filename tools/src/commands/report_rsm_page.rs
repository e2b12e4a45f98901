//! The report page's section on reflective shadow maps (maud): the error split's chart and
//! table, the cut-off sweep and full- against multi-resolution splatting.

use maud::{Markup, PreEscaped, html};

use crate::commands::report_page::opt;
use crate::commands::report_rsm::{OCCLUSION_STEPS, RsmStudy, STRIDE};

/// A header row.
fn heads(names: &[&str]) -> Markup {
    html! { tr { @for h in names { th { (h) } } } }
}

/// The section; `chart` is the error split as SVG (plotters escapes its own text).
pub fn section(r: &RsmStudy, chart: &str) -> Markup {
    html! {
        h2 { "Reflective shadow maps: where the error comes from" }
        p {
            (r.map_resolution) "² maps per light view (" (r.views) " view(s)); the exhaustive sum (every texel \
             a pixel light at every pixel) took " (format!("{:.0}", r.exhaustive_cpu_ms)) " ms on the CPU. Each \
             error is measured against the next-better estimate: " b { "sampling" } " (the technique against \
             the exhaustive sum over the same maps), " b { "discretisation" } " (the exhaustive sum against "
            code { "onebounce-novis-lights" } ": texels as point lights) and " b { "missing visibility" } " ("
            code { "onebounce-novis-lights" } " against " code { "onebounce-lights" } ": no occlusion between the \
             bounce surface and the receiver). RMSE is a norm, so the three stacked bound the total (the black \
             tick, the technique against " code { "onebounce-lights" } ") from above."
        }
        @if let Some(why) = &r.gpu_not_timed {
            p { "The GPU columns below are empty: " (why) "." }
        }
        @if let Some(how) = r.gpu_timing {
            p {
                "GPU times: each technique's passes in one submission, timed by "
                @if how == ssgi_gpu::timing::TimingMethod::GpuTimestamps {
                    "GPU timestamps"
                } @else {
                    "wall clock from submission to idle (the adapter has no usable timestamps)"
                } "."
            }
        }
        (PreEscaped(chart))
        br;
        @for f in &r.images {
            figure { img src=(f) alt=(f); figcaption { (f) } }
        }
        table {
            (heads(&["technique", "settings", "sampling RMSE", "bias", "discretisation RMSE",
                     "visibility RMSE", "total RMSE", "bias"]))
            @for t in &r.split {
                tr {
                    td { (t.technique) }
                    td { code.settings { (t.settings) } }
                    td { (format!("{:.4}", t.sampling.rmse)) }
                    td { (format!("{:+.4}", t.sampling.bias)) }
                    td { (format!("{:.4}", r.discretisation.rmse)) }
                    td { (format!("{:.4}", r.missing_visibility.rmse)) }
                    td { (format!("{:.4}", t.total.rmse)) }
                    td { (format!("{:+.4}", t.total.bias)) }
                }
            }
        }
        p {
            "Biases of the shared parts: discretisation " (format!("{:+.4}", r.discretisation.bias))
            ", missing visibility " (format!("{:+.4}", r.missing_visibility.bias)) "."
        }
        h3 { "Occlusion by ray marching" }
        p {
            "The same techniques with " code { "occlusion_steps = " (OCCLUSION_STEPS) } ": each pixel light \
             left out where the segment from the receiver to it passes behind a surface of the camera's depth \
             buffer (the notes' suggestion; the paper ignores occlusion). Against " code { "onebounce-lights" }
            " it should recover the missing visibility; it also blocks where the depth buffer hides empty space \
             (a surface is taken as infinitely thick) and misses what the camera does not see."
        }
        table {
            (heads(&["technique", "RMSE vs onebounce-lights", "with occlusion", "bias", "with occlusion",
                     "RMSE vs onebounce-novis-lights", "with occlusion", "CPU ms", "with occlusion"]))
            @for o in &r.occlusion {
                tr {
                    td { (o.technique) }
                    td { (format!("{:.4}", o.total.rmse)) }
                    td { (format!("{:.4}", o.total_occluded.rmse)) }
                    td { (format!("{:+.4}", o.total.bias)) }
                    td { (format!("{:+.4}", o.total_occluded.bias)) }
                    td { (format!("{:.4}", o.novis.rmse)) }
                    td { (format!("{:.4}", o.novis_occluded.rmse)) }
                    td { (format!("{:.0}", o.cpu_ms)) }
                    td { (format!("{:.0}", o.occluded_cpu_ms)) }
                }
            }
        }
        h3 { "VPL shooting: the cut-off" }
        p {
            "Each VPL splatted within the screen rectangle of the sphere where its irradiance exceeds c times \
             its value at 1 m (r = 1 m/√c); stride " (STRIDE) " (one VPL per " (STRIDE) "×" (STRIDE) " texels). \
             “Lost” is the error against the same VPLs without cut-off: the long-range light the threshold drops."
        }
        table {
            (heads(&["cut-off c", "radius", "lost RMSE", "lost bias", "RMSE vs onebounce-novis-lights",
                     "CPU ms", "GPU ms", "volume: lost RMSE", "volume: RMSE vs truth",
                     "volume: pairs saved"]))
            @for c in &r.cutoff_sweep {
                tr {
                    td { (if c.cutoff == 0.0 { "0 (none)".to_string() } else { format!("{} %", c.cutoff * 100.0) }) }
                    td { (c.radius_m.map_or("∞".to_string(), |r| format!("{r:.1} m"))) }
                    td { (format!("{:.4}", c.lost.rmse)) }
                    td { (format!("{:+.5}", c.lost.bias)) }
                    td { (format!("{:.4}", c.vs_truth.rmse)) }
                    td { (format!("{:.1}", c.cpu_ms)) }
                    td { (opt(c.gpu_ms, 1)) }
                    @if let Some(v) = &c.volume {
                        td { (format!("{:.4}", v.lost.rmse)) }
                        td { (format!("{:.4}", v.vs_truth.rmse)) }
                        td { (format!("{:.0} %", 100.0 * v.pairs_saved)) }
                    } @else {
                        td { "–" } td { "–" } td { "–" }
                    }
                }
            }
        }
        p {
            "The “volume” columns splat each VPL only where the receiver lies inside its cut-off sphere (the \
             notes' 3D bounding volume, " code { "volume = true" } "), not over the whole rectangle: they lose the \
             light beyond r that the rectangle's corners kept, and save the (pixel, VPL) pairs outside the \
             sphere (on the GPU whole 16×16 tiles whose surfaces miss it are skipped; " code { "ssgi bench" } " \
             times it on the courtyard at 1 %, 5 % and 7 %). Where the sphere holds the whole scene nothing \
             is saved and the image is the rectangle's."
        }
        h3 { "Multi-resolution splatting against full-resolution splatting" }
        p {
            "The same VPLs without cut-off, splatted at every pixel or into the patches of the G-buffer's \
             min-max pyramid; RMSE against the exhaustive sum. As in the paper, both splat the same VPLs: the \
             error ratio (multi-resolution RMSE over full RMSE; ≤ 1 is no less accurate) says whether the \
             speed-up comes at equal error. Stride 1 makes every texel a VPL: its full splat is the exhaustive \
             sum, so the multi-resolution RMSE there is the pyramid's own error."
        }
        table {
            (heads(&["stride", "VPLs", "full RMSE", "full CPU ms", "full GPU ms", "patches", "multires RMSE",
                     "multires CPU ms", "multires GPU ms", "error ratio", "speed-up CPU", "GPU"]))
            @for s in &r.splatting {
                tr {
                    td { (s.stride) }
                    td { (s.vpls) }
                    td { (format!("{:.4}", s.full.rmse)) }
                    td { (format!("{:.1}", s.full_cpu_ms)) }
                    td { (opt(s.full_gpu_ms, 1)) }
                    td { (s.patches) }
                    td { (format!("{:.4}", s.multires.rmse)) }
                    td { (format!("{:.1}", s.multires_cpu_ms)) }
                    td { (opt(s.multires_gpu_ms, 1)) }
                    td { (opt(s.error_ratio, 2)) }
                    td { (format!("{:.1}", s.speedup_cpu)) }
                    td { (opt(s.speedup_gpu, 1)) }
                }
            }
        }
    }
}
