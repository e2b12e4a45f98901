//! The report's charts, drawn with plotters' SVG backend. The RSM error split: one horizontal
//! bar per technique — its sampling, the shared discretisation and missing-visibility RMSE
//! stacked — and a black tick at its total RMSE. RMSE is a norm, so the stack bounds the total
//! from above (the triangle inequality); the chart shows how close each is to that bound.

use anyhow::{Result, anyhow};
use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;

use crate::commands::report_cost::{CostPoint, CostStudy};
use crate::commands::report_rsm::RsmStudy;

/// The legend both charts draw: upper right, on a nearly opaque white box.
fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> std::result::Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

/// The three parts, in stacking order, with their colours.
const PARTS: [(&str, RGBColor); 3] = [
    ("sampling", RGBColor(0x48, 0x78, 0xd0)),
    ("discretisation", RGBColor(0xee, 0x85, 0x4a)),
    ("missing visibility", RGBColor(0x8c, 0x8c, 0x8c)),
];

/// The chart as an SVG document.
pub fn error_split(r: &RsmStudy) -> Result<String> {
    let names: Vec<&str> = r.split.iter().map(|t| t.technique.as_str()).collect();
    let n = names.len() as u32;
    // Each row's stack: [start, end) of every part, and the total.
    let stacks: Vec<([f64; 4], f64)> = r
        .split
        .iter()
        .map(|t| {
            let s = t.sampling.rmse;
            let d = s + r.discretisation.rmse;
            let v = d + r.missing_visibility.rmse;
            ([0.0, s, d, v], t.total.rmse)
        })
        .collect();
    let longest = stacks
        .iter()
        .map(|(s, total)| s[3].max(*total))
        .fold(1e-12, f64::max);
    let mut svg = String::new();
    let height = 90 + 34 * n;
    {
        let area = SVGBackend::with_string(&mut svg, (760, height)).into_drawing_area();
        let draw = |e: String| anyhow!("drawing the RSM error split: {e}");
        area.fill(&WHITE).map_err(|e| draw(e.to_string()))?;
        let mut chart = ChartBuilder::on(&area)
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(130)
            // Room on the right for the legend; `0..n − 1` segmented is n rows.
            .build_cartesian_2d(0.0..longest * 1.45, (0..n.max(1) - 1).into_segmented())
            .map_err(|e| draw(e.to_string()))?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(n as usize)
            // Row i is drawn at y = n − 1 − i: the first technique at the top.
            .y_label_formatter(&|v| match v {
                SegmentValue::CenterOf(y) => {
                    names.get((n - 1 - y) as usize).unwrap_or(&"").to_string()
                }
                _ => String::new(),
            })
            .x_desc("RMSE against onebounce-lights")
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(|e| draw(e.to_string()))?;
        for (k, (label, colour)) in PARTS.iter().enumerate() {
            let bars = stacks.iter().enumerate().map(|(i, (s, _))| {
                let i = n - 1 - i as u32;
                let corners = [
                    (s[k], SegmentValue::Exact(i)),
                    (s[k + 1], SegmentValue::Exact(i + 1)),
                ];
                let mut bar = Rectangle::new(corners, colour.filled());
                bar.set_margin(6, 6, 0, 0);
                bar
            });
            chart
                .draw_series(bars)
                .map_err(|e| draw(e.to_string()))?
                .label(*label)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 12, y + 5)], colour.filled())
                });
        }
        let ticks = stacks.iter().enumerate().map(|(i, (_, total))| {
            let i = n - 1 - i as u32;
            PathElement::new(
                vec![
                    (*total, SegmentValue::Exact(i)),
                    (*total, SegmentValue::Exact(i + 1)),
                ],
                BLACK.stroke_width(2),
            )
        });
        chart
            .draw_series(ticks)
            .map_err(|e| draw(e.to_string()))?
            .label("total")
            .legend(|(x, y)| {
                PathElement::new(vec![(x + 6, y - 6), (x + 6, y + 6)], BLACK.stroke_width(2))
            });
        legend(&mut chart).map_err(draw)?;
        area.present().map_err(|e| draw(e.to_string()))?;
    }
    Ok(svg)
}

/// The colours of the error-against-cost chart's techniques, in order.
const SERIES: [RGBColor; 6] = [
    RGBColor(0x48, 0x78, 0xd0),
    RGBColor(0xee, 0x85, 0x4a),
    RGBColor(0x6a, 0xa8, 0x4f),
    RGBColor(0xc4, 0x4e, 0x52),
    RGBColor(0x81, 0x72, 0xb3),
    RGBColor(0x8c, 0x8c, 0x8c),
];

/// The error-against-cost chart (SVG): each technique's points joined in order of their
/// sample count, RMSE against its time (`gpu`: the GPU's, else the CPU's) on a log axis, the
/// Pareto front's points ringed.
pub fn error_cost(s: &CostStudy, gpu: bool) -> Result<String> {
    let time = |p: &CostPoint| if gpu { p.gpu_ms } else { Some(p.cpu_ms) };
    let points: Vec<(&CostPoint, f64)> = s
        .points
        .iter()
        .filter_map(|p| time(p).map(|t| (p, t.max(1e-3))))
        .collect();
    let draw = |e: String| anyhow!("drawing the error-against-cost chart: {e}");
    if points.is_empty() {
        return Err(draw("no points".into()));
    }
    let (lo, hi) = points
        .iter()
        .fold((f64::MAX, 0.0f64), |(l, h), (_, t)| (l.min(*t), h.max(*t)));
    let top = points.iter().map(|(p, _)| p.rmse).fold(1e-6, f64::max);
    let mut names: Vec<&str> = Vec::new();
    for (p, _) in &points {
        if !names.contains(&p.technique.as_str()) {
            names.push(&p.technique);
        }
    }
    let mut svg = String::new();
    {
        let area = SVGBackend::with_string(&mut svg, (760, 420)).into_drawing_area();
        area.fill(&WHITE).map_err(|e| draw(e.to_string()))?;
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((lo / 1.5..hi * 1.5).log_scale(), 0.0..top * 1.15)
            .map_err(|e| draw(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(if gpu { "GPU ms (log)" } else { "CPU ms (log)" })
            .y_desc(format!("RMSE against {}", s.truth))
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(|e| draw(e.to_string()))?;
        for (i, name) in names.iter().enumerate() {
            let colour = SERIES[i % SERIES.len()];
            let series: Vec<(f64, f64)> = points
                .iter()
                .filter(|(p, _)| p.technique == *name)
                .map(|(p, t)| (*t, p.rmse))
                .collect();
            chart
                .draw_series(std::iter::once(PathElement::new(
                    series.clone(),
                    colour.stroke_width(2),
                )))
                .map_err(|e| draw(e.to_string()))?
                .label(*name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 14, y)], colour.stroke_width(2))
                });
            chart
                .draw_series(series.iter().map(|&xy| Circle::new(xy, 4, colour.filled())))
                .map_err(|e| draw(e.to_string()))?;
        }
        let front = points
            .iter()
            .filter(|(p, _)| if gpu { p.front_gpu } else { p.front_cpu })
            .map(|(p, t)| Circle::new((*t, p.rmse), 8, BLACK.stroke_width(2)));
        chart
            .draw_series(front)
            .map_err(|e| draw(e.to_string()))?
            .label("Pareto front")
            .legend(|(x, y)| Circle::new((x + 7, y), 6, BLACK.stroke_width(2)));
        legend(&mut chart).map_err(draw)?;
        area.present().map_err(|e| draw(e.to_string()))?;
    }
    Ok(svg)
}
