//! The report page's section on error against cost (maud): the charts and the table of
//! `report_cost`'s points.

use maud::{Markup, PreEscaped, html};

use crate::commands::report_cost::CostStudy;
use crate::commands::report_page::opt;

/// The section; `charts` are the SVG charts (CPU time, then GPU time where there is one).
pub fn section(s: &CostStudy, charts: &[String]) -> Markup {
    html! {
        h2 { "AO: error against cost" }
        p {
            "Each AO technique at its sample count halved, as it is and doubled, its RMSE against "
            code { (s.truth) } " against its time (one run each, blur included). Ringed: the Pareto \
             front, the points no other point beats on both error and time."
        }
        @if let Some(why) = &s.gpu_not_timed {
            p { "No GPU times: " (why) "." }
        }
        @for chart in charts {
            (PreEscaped(chart))
            br;
        }
        table {
            tr {
                @for h in ["technique", "count", "RMSE", "CPU ms", "GPU ms", "front (CPU)", "front (GPU)"] {
                    th { (h) }
                }
            }
            @for p in &s.points {
                tr {
                    td { (p.technique) }
                    td { code.settings { (p.key) } }
                    td { (format!("{:.4}", p.rmse)) }
                    td { (format!("{:.1}", p.cpu_ms)) }
                    td { (opt(p.gpu_ms, 1)) }
                    td { (if p.front_cpu { "●" } else { "" }) }
                    td { (if p.front_gpu { "●" } else { "" }) }
                }
            }
        }
    }
}
