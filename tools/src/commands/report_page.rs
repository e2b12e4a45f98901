//! The report's `index.html`, written with maud: every value interpolated into the page is
//! escaped (`&`, `<`, `>` and `"`; attributes are double-quoted), so a scene name, a path or an
//! adapter string cannot break the markup. The chart is plotters' SVG, included as it is (plotters escapes its text).

use maud::{DOCTYPE, Markup, PreEscaped, html};

use crate::commands::report::Report;
use crate::commands::report_cost_page;
use crate::commands::report_rsm_page;
use crate::commands::report_ssdo_page;

/// The pages' style sheet (the report's and `ssgi check`'s).
pub const STYLE: &str = "
body { font-family: system-ui, sans-serif; margin: 2em; max-width: 75em; }
figure { display: inline-block; margin: 0 1em 1em 0; }
img { width: 256px; image-rendering: pixelated; }
table { border-collapse: collapse; }
td, th { padding: 0.2em 0.8em; border-bottom: 1px solid #ccc; text-align: left; }
code.settings { font-size: 0.9em; }
";

/// `v` with `p` decimals, or a dash when absent.
pub fn opt(v: Option<f64>, p: usize) -> String {
    v.map_or("–".to_string(), |v| format!("{v:.p$}"))
}

fn figure(file: &str, caption: &str) -> Markup {
    html! { figure { img src=(file) alt=(caption); figcaption { (caption) } } }
}

/// The GPU line of the facts table.
fn gpu_line(r: &Report) -> String {
    match (&r.gpu, &r.machine.adapter, &r.gpu_unavailable) {
        (Some(g), Some(a), _) => format!(
            "{a}: G-buffer {:.1} ms with readback; against the CPU: {} coverage and {} primitive \
             mismatches, max position error {:.2e} m, max normal error {:.2e}, max albedo \
             error {:.2e}",
            g.gbuffer_ms,
            g.difference.coverage_mismatch,
            g.difference.primitive_mismatch,
            g.difference.max_position_error,
            g.difference.max_normal_error,
            g.difference.max_albedo_error
        ),
        (_, _, Some(e)) => format!("not available: {e}"),
        _ => String::new(),
    }
}

/// The page; `rsm_chart` is the RSM study's chart (SVG), when the report has the study.
pub fn page(r: &Report, rsm_chart: Option<&str>, cost_charts: &[String]) -> String {
    let s = &r.scene;
    let ao = &r.truth.ao;
    let radius = ao.radius.map_or("∞".to_string(), |r| format!("{r} m"));
    let names: Vec<&str> = r.techniques.iter().map(|t| t.technique.as_str()).collect();
    let adapter = r
        .machine
        .adapter
        .as_ref()
        .map_or("no adapter".to_string(), |a| a.to_string());
    html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                title { "ssgi report: " (s.name) }
                style { (PreEscaped(STYLE)) }
            }
            body {
                h1 { "ssgi report: " (s.name) }
                table {
                    tr { th { "scene" } td { (s.given) " (" code { (s.file) } ")" } }
                    tr { th { "image" } td { (s.width) "×" (s.height) ", " (s.covered_pixels) " pixels covered" } }
                    tr { th { "triangles" } td { (s.triangles) " (" (s.degenerate_skipped) " degenerate skipped)" } }
                    tr { th { "machine" } td { (r.machine.cpu) ", " (r.machine.threads) " threads" } }
                    tr { th { "G-buffer" } td { "CPU rasterizer, " (format!("{:.1}", r.gbuffer.cpu_ms)) " ms" } }
                    tr { th { "GPU" } td { (gpu_line(r)) } }
                }
                h2 { "G-buffer" }
                @for v in ["albedo", "normal", "geonormal", "depth", "primid"] {
                    (figure(&format!("{v}.png"), v))
                }
                h2 { "Ground truth: ambient occlusion" }
                p {
                    "Accessibility A" sub { "R" } "(x) = (1/π) ∫ V" sub { "R" } "(x, ω) cos θ dω, ray traced with "
                    (ao.spp) " cosine-distributed rays per pixel, R = " (radius) ". Mean A = "
                    (format!("{:.4}", ao.mean)) ", mean standard error " (format!("{:.2e}", ao.mean_std_error))
                    "; " (format!("{:.2}", ao.seconds)) " s, " (format!("{:.1}", ao.rays_per_second / 1e6))
                    " million rays/s (BVH build " (format!("{:.1}", ao.bvh_build_ms)) " ms)."
                }
                (figure("ao-truth.png", "ao-truth.exr"))
                h2 { "Directional occlusion" }
                p {
                    img src="ssdo-vs-ao.png" style="width: 75%" alt="truth, SSDO, AO times light";
                    br;
                    "Environment light with exact visibility (truth), SSDO, and ambient occlusion times the \
                     unoccluded environment light: where occlusion depends on direction, AO greys out what SSDO \
                     keeps coloured."
                }
                h2 { "Techniques" }
                p {
                    img src="techniques.png" style="width: 100%" alt="every technique";
                    br; "Physical truth, then " (names.join(", ")) "." br;
                    img src="techniques-error.png" style="width: 80%" alt="signed errors";
                    br; "Signed error of each against the physical truth."
                }
                p {
                    "Each technique on the CPU G-buffer with R = " (radius) ", against the physical truth \
                     (cosine-weighted, no falloff) and against the truth of its own definition. Times: CPU \
                     reference median of 3 (blur included), a run over " (crate::timing::ONCE_OVER_MS) " ms timed once; GPU passes on " (adapter) ", "
                     (r.gpu_timing.rows_in_words()) ". The heatmap \
                     is the signed error against the physical truth (blue: darker than the truth, red: brighter; \
                     full scale ±0.5)."
                }
                table {
                    tr {
                        @for h in ["technique", "CPU ms", "GPU ms", "|GPU − CPU|", "RMSE", "bias", "SSIM", "FLIP",
                                   "matched truth", "RMSE", "bias", "SSIM", "FLIP"] {
                            th { (h) }
                        }
                    }
                    @for t in &r.techniques {
                        tr {
                            td { (t.technique) }
                            td { (format!("{:.1}", t.cpu_ms)) }
                            td { (opt(t.gpu_ms, 2)) }
                            td { (t.gpu_vs_cpu_max_abs.map_or("–".into(), |v| format!("{v:.1e}"))) }
                            td { (format!("{:.4}", t.physical.rmse)) }
                            td { (format!("{:+.4}", t.physical.bias)) }
                            td { (format!("{:.3}", t.physical.ssim)) }
                            td { (format!("{:.3}", t.physical.flip)) }
                            td { (t.matched.truth) }
                            td { (format!("{:.4}", t.matched.rmse)) }
                            td { (format!("{:+.4}", t.matched.bias)) }
                            td { (format!("{:.3}", t.matched.ssim)) }
                            td { (format!("{:.3}", t.matched.flip)) }
                        }
                    }
                }
                @if !r.skipped.is_empty() {
                    p.skipped {
                        "Not run on this scene: "
                        @for (i, s) in r.skipped.iter().enumerate() {
                            @if i > 0 { "; " }
                            strong { (s.technique) } " (" (s.why) ")"
                        }
                        "."
                    }
                }
                @for t in &r.techniques {
                    h3 { (t.technique) }
                    p { code.settings { (t.settings.join(", ")) } }
                    (figure(&t.image, &t.technique))
                    (figure(&t.matched_truth_image, &format!("{} truth", t.matched.truth)))
                    (figure(&t.heatmap, "error vs physical truth"))
                }
                (report_cost_page::section(&r.cost, cost_charts))
                @if let Some(study) = &r.ssdo_prefilter {
                    (report_ssdo_page::section(study))
                }
                @if let Some(study) = &r.sequence {
                    (crate::commands::report_sequence_page::section(study))
                }
                @if let Some(study) = &r.rsm {
                    (report_rsm_page::section(study, rsm_chart.unwrap_or_default()))
                }
            }
        }
    }
    .into_string()
}
