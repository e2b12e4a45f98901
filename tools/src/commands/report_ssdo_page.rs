//! The report page's section on SSDO's prefiltered sky (maud): the strip of images and the
//! table of errors, noise and times at N = 8, 16, 32 (see `report_ssdo`).

use maud::{Markup, html};

use crate::commands::report_page::opt;
use crate::commands::report_ssdo::SsdoPrefilterStudy;

/// The section.
pub fn section(s: &SsdoPrefilterStudy) -> Markup {
    html! {
        h2 { "SSDO: the sky prefiltered" }
        p {
            "Each SSDO sample stands for a solid angle of π/(N cos θ) (2π/N on average); read at one texel it \
             sees a point of the sky. With " code { "ssdo.prefilter = true" } " (the default) it reads the sky's \
             prefiltered level whose texels are that large (levels of solid-angle-weighted 2×2 means, read \
             trilinearly; " code { "docs/ssdo-prefilter.md" } "). The sky here is " (s.map.0) "×" (s.map.1)
            " texels with " (s.levels) " levels; R = " (s.radius) " m. Against " code { (s.truth) } " (whose own \
             noise is " (opt(s.truth_noise, 4)) " RMS, taken out of the corrected columns); noise is the RMS of \
             what the 4×4 blur removes."
        }
        figure {
            img src=(s.image) style="width: 100%; max-width: 1000px" alt="truth, N = 8 without and with prefiltering";
            figcaption { "truth · N = 8 without prefiltering · N = 8 prefiltered (blurred)" }
        }
        table {
            tr {
                @for h in ["N", "prefilter", "RMSE", "corrected", "bias", "raw RMSE", "raw corrected",
                           "noise", "CPU ms", "GPU ms"] {
                    th { (h) }
                }
            }
            @for r in &s.rows {
                tr {
                    td { (r.samples) }
                    td { (if r.prefilter { "on" } else { "off" }) }
                    td { (format!("{:.4}", r.blurred.rmse)) }
                    td { (opt(r.blurred.rmse_noise_corrected, 4)) }
                    td { (format!("{:+.4}", r.blurred.bias)) }
                    td { (format!("{:.4}", r.raw.rmse)) }
                    td { (opt(r.raw.rmse_noise_corrected, 4)) }
                    td { (format!("{:.4}", r.noise)) }
                    td { (format!("{:.1}", r.cpu_ms)) }
                    td { (opt(r.gpu_ms, 1)) }
                }
            }
        }
    }
}
