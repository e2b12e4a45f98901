//! One module per subcommand.

mod bench;
pub(crate) mod bench_rays;
mod bench_temporal;
pub mod check;
mod check_frames;
mod check_page;
mod compare;
mod gbuffer;
mod lab;
pub use bench::Profile as BenchProfile;
mod lab_assets;
mod lab_serve;
mod lab_site;
mod render;
mod report;
mod report_chart;
mod report_cost;
mod report_cost_page;
mod report_page;
mod report_rows;
mod report_rsm;
mod report_rsm_page;
mod report_sequence;
mod report_sequence_page;
mod report_ssdo;
mod report_ssdo_page;
mod sequence;
mod sequence_measure;
mod sequence_output;
mod sequence_rows;
mod techniques;
mod truth;
mod tune;

use anyhow::Result;

use crate::cli::{Cli, Command};

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Gbuffer {
            scene,
            backend,
            preview,
            out,
        } => gbuffer::run(&scene, backend, preview, &out),
        Command::Sequence {
            scene,
            frames,
            fps,
            techniques,
            variants,
            accumulate,
            still,
            backend,
            spp,
            radius,
            recent,
            settings,
            sets,
            out,
        } => sequence::run(&sequence::SequenceArgs {
            scene: &scene,
            frames,
            fps,
            techniques: &techniques,
            variants: &variants,
            accumulate,
            still,
            backend,
            spp,
            radius,
            recent,
            settings: settings.as_deref(),
            sets: &sets,
            out: &out,
        }),
        Command::Render {
            scene,
            technique,
            backend,
            gbuffer,
            settings,
            sets,
            out,
        } => render::run(
            &scene,
            &technique,
            (backend, gbuffer),
            (settings.as_deref(), &sets),
            &out,
        ),
        Command::Truth {
            scene,
            quantity,
            ao,
            backend,
            out,
        } => truth::run(&scene, quantity, &ao, backend, &out),
        Command::Compare {
            reference,
            test,
            heatmap,
            json,
        } => compare::run(&reference, &test, heatmap.as_deref(), json),
        Command::Report {
            scene,
            out,
            spp,
            radius,
            settings,
            full_gpu_timing,
        } => report::run(
            &scene,
            out,
            spp,
            radius,
            settings.as_deref(),
            full_gpu_timing,
        ),
        Command::Tune {
            technique,
            scenes,
            holdout,
            width,
            height,
            views,
            samples,
            budget_ms,
            sets,
            spp,
            rounds,
            out,
        } => tune::run(&tune::TuneArgs {
            technique: &technique,
            scenes: &scenes,
            holdout: &holdout,
            width,
            height,
            views,
            samples,
            budget_ms,
            sets: &sets,
            spp,
            rounds,
            out: &out,
        }),
        Command::Techniques { json } => techniques::run(json),
        Command::Lab {
            scene,
            out,
            spp,
            radii,
            rsm_resolution,
            serve,
            port,
        } => lab::run(&lab::LabArgs {
            scene: &scene,
            out: &out,
            spp,
            radii: &radii,
            rsm_resolution,
            serve,
            port,
        }),
        Command::Check {
            shader,
            image,
            scenes,
            width,
            height,
            quantity,
            truth,
            sets,
            max_rmse,
            timeout,
            like,
            probe,
            views,
            frames,
            max_coverage_mismatch,
            json,
            out,
        } => check::run(&check::CheckArgs {
            tested: match (&shader, &image) {
                (Some(s), _) => check::Tested::Shader(s),
                (None, Some(i)) => check::Tested::Image(i),
                (None, None) => anyhow::bail!("give --shader or --image"),
            },
            scenes: &scenes,
            width,
            height,
            quantity,
            truth: &truth,
            sets: &sets,
            max_rmse,
            timeout,
            like: like.as_deref(),
            probe,
            views,
            frames,
            max_coverage_mismatch,
            json,
            out: out.as_deref(),
        }),
        Command::Bench {
            json,
            out,
            profile,
            quick,
        } => bench::run(
            json,
            out.as_deref(),
            if quick { BenchProfile::Quick } else { profile },
        ),
    }
}
