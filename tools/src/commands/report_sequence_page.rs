//! The report page's sequence section (maud): the error over time of each row, the frames and
//! the animation (see `report_sequence`).

use maud::{Markup, html};

use crate::commands::report_page::opt;
use crate::commands::report_sequence::SequenceStudy;

pub fn section(s: &SequenceStudy) -> Markup {
    html! {
        h2 { "Over time" }
        p {
            "The scene moves: " (s.frames) " frames at " (s.fps) " fps, " (s.width) "×" (s.height)
            ", each technique without and with the temporal accumulation stage (" code { "+accumulate" }
            ": α = " (s.temporal.alpha) ", clip γ = " (s.temporal.gamma) "), each frame against a truth \
             traced for it (" (s.spp) " rays per pixel, R = " (s.radius) " m). Instability is the RMS \
             frame-to-frame change of the error on pixels seen in both frames, beside the truth's own \
             noise; excess is the part that is the technique's; the last two columns are the RMSE on \
             pixels disoccluded within the last 4 frames and on the rest (" code { "docs/temporal.md" } ")."
        }
        table {
            tr {
                @for h in ["row", "truth", "truth mean", "RMSE", "instability", "truth noise", "excess",
                           "flicker", "RMSE, disoccluded", "RMSE, the rest"] {
                    th { (h) }
                }
            }
            @for r in &s.rows {
                tr {
                    td { code { (r.name) } }
                    td { (r.truth) }
                    td { (format!("{:.3}", r.figures.truth_mean)) }
                    td { (format!("{:.4}", r.figures.rmse)) }
                    td { (format!("{:.4}", r.figures.instability)) }
                    td { (format!("{:.4}", r.figures.truth_noise)) }
                    td { (format!("{:.4}", r.figures.excess_instability)) }
                    td { (format!("{:.4}", r.figures.flicker)) }
                    td { (opt(r.figures.rmse_recent, 4)) }
                    td { (opt(r.figures.rmse_settled, 4)) }
                }
            }
        }
        figure {
            img src=(s.image) style="width: 100%; max-width: 1000px" alt="frames of the sequence";
            figcaption {
                "frames " (s.image_frames.iter().map(|f| f.to_string()).collect::<Vec<_>>().join(", "))
                ", top to bottom; left to right: " (s.image_order.join(" · "))
                ". Every row animated: " a href=(s.preview) { (s.preview) }
            }
        }
    }
}
