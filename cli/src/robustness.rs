//! `cpg-biped robustness`: one θ on the paper's five slopes, rough ground and pushes, as a
//! table, JSON and a figure (docs/robustness.md).

use crate::arg_checks::{at_least_one, positive_seconds};
use crate::files::{read_theta, write_atomic};
use crate::model_args::{FileModelArgs, ModelArgs};
use clap::Args;
use cpg_biped_core::robustness::{robustness_report, Condition, ReportRow};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct RobustnessArgs {
    /// θ1..θ8: a preset (ht, rl, rl-flat, rl-slope, zero), eight numbers, or a θ/checkpoint file.
    #[arg(long, default_value = "ht", allow_hyphen_values = true)]
    theta: String,
    /// Test-time policy variance θ9 [default: the file's test variance, else the calibrated
    /// 0.01].
    #[arg(long, allow_negative_numbers = true)]
    variance: Option<f64>,
    /// Trials per row.
    #[arg(long, allow_negative_numbers = true, default_value_t = 100)]
    trials: u32,
    /// Time limit of a trial, s (a push comes in [5 s, 5 s + one stride]).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    limit: f64,
    /// Seed; trial k of every row uses stream k of it (and on rough ground its own profile).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    file_model: FileModelArgs,
    /// Also draw the report as an SVG bar chart here.
    #[arg(long, value_name = "FILE.svg")]
    figure: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn run(args: RobustnessArgs) -> Result<(), String> {
    at_least_one("--trials", args.trials.into())?;
    positive_seconds("--limit", args.limit)?;
    let file = read_theta(&args.theta)?;
    let theta = file
        .test_theta(args.variance, "--variance")
        .map_err(|e| e.to_string())?;
    let m = args.model.model(None)?;
    let m = args.file_model.model_for(&args.theta, &file, m)?;
    let started = std::time::Instant::now();
    let rows = robustness_report(&m, &theta, args.trials, args.limit, args.seed)
        .map_err(|e| e.to_string().replace("`limit_s`", "`--limit`"))?;
    let secs = started.elapsed().as_secs_f64();
    if let Some(path) = &args.figure {
        plot_report(path, &rows, &args.theta)?;
    }
    if args.json {
        let mut v = serde_json::json!({
            "theta": theta.0,
            "trials": args.trials,
            "limit_s": args.limit,
            "seed": args.seed,
            "rows": rows,
            "wall_time_s": secs,
        });
        args.model.add_to_json(&mut v);
        outln!("{v}");
    } else {
        outln!(
            "robustness of --theta {}: successes of {} trials of {} s, θ9 = {}, seed {}, {}",
            args.theta,
            args.trials,
            args.limit,
            theta.variance(),
            args.seed,
            args.model.describe()
        );
        outln!(
            "{:<16} {:>9} {:>14}",
            "condition",
            "successes",
            "mean walk, s"
        );
        for row in &rows {
            let window = row
                .push_window_s
                .map_or(String::new(), |w| format!("  (in [5, {:.3}] s)", 5.0 + w));
            outln!(
                "{:<16} {:>9} {:>14.2}{window}",
                row.name,
                row.summary.successes,
                row.summary.mean_walk_time_s
            );
        }
        outln!("({} rows in {secs:.1} s)", rows.len());
    }
    Ok(())
}

/// The report as horizontal bars of successes per row, coloured by kind, written atomically.
fn plot_report(path: &Path, rows: &[ReportRow], theta: &str) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("--figure {}: {e}", path.display());
    let mut svg = String::new();
    {
        let height = 80 + 28 * rows.len() as u32;
        let root = SVGBackend::with_string(&mut svg, (760, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let trials = rows.first().map_or(100, |r| r.summary.trials);
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("robustness of {theta}"), ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(120)
            .build_cartesian_2d(0u32..trials, (0..rows.len()).into_segmented())
            .map_err(|e| err(&e))?;
        let names: Vec<String> = rows.iter().map(|r| r.name.clone()).collect();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc(format!("successes of {trials} trials"))
            .y_label_formatter(&|y| match y {
                SegmentValue::CenterOf(i) => names.get(*i).cloned().unwrap_or_default(),
                _ => String::new(),
            })
            .y_labels(rows.len())
            .draw()
            .map_err(|e| err(&e))?;
        let colour = |c: &Condition| match c {
            Condition::Slope { .. } => BLUE.mix(0.7),
            Condition::Rough { .. } => GREEN.mix(0.7),
            Condition::Push { .. } => RED.mix(0.6),
        };
        chart
            .draw_series(rows.iter().enumerate().map(|(i, r)| {
                Rectangle::new(
                    [
                        (0, SegmentValue::Exact(i)),
                        (r.summary.successes, SegmentValue::Exact(i + 1)),
                    ],
                    colour(&r.condition).filled(),
                )
            }))
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    write_atomic(path, svg.as_bytes())
}
