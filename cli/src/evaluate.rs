//! `cpg-biped evaluate`: the paper's test task, and its Tables 1 and 2.

use crate::files::read_theta;
use crate::posture_args::{offset_legs, parse_leg_offsets};
use crate::terrain_args::slope_terrain;
use clap::Args;
use cpg_biped_core::evaluate::{paper_table, run_test_task, TestTask, TEST_VARIANCE};
use cpg_biped_core::terrain::DEFAULT_SLOPE_START_X;
use cpg_biped_core::{ModelParams, Theta, ThetaPreset};

#[derive(Args, Debug)]
pub struct EvaluateArgs {
    /// θ1..θ8: a preset (ht, rl, rl-flat, rl-slope, zero), eight numbers, or a θ/checkpoint file.
    #[arg(
        long,
        default_value = "ht",
        conflicts_with = "table",
        allow_hyphen_values = true
    )]
    theta: String,
    /// Test-time policy variance θ9 [default: the file's θ9, else the calibrated 0.01].
    #[arg(long, allow_negative_numbers = true)]
    variance: Option<f64>,
    /// Number of trials.
    #[arg(long, default_value_t = 100)]
    trials: u32,
    /// Time limit of a trial, s.
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    limit: f64,
    /// Terrain slope in degrees (positive = up-slope).
    #[arg(
        long,
        default_value_t = 0.0,
        allow_negative_numbers = true,
        conflicts_with = "table"
    )]
    slope: f64,
    /// Where the slope begins, m of x (the hip starts at x = 0).
    #[arg(long, default_value_t = DEFAULT_SLOPE_START_X, allow_negative_numbers = true)]
    slope_start: f64,
    /// Turn the initial posture's right (front) and left (rear) legs by DR,DL rad, each leg
    /// straight, the hip moved to keep the lower ankle's clearance (docs/results.md §2).
    #[arg(long, value_name = "DR,DL", value_parser = parse_leg_offsets, allow_hyphen_values = true)]
    leg_offsets: Option<[f64; 2]>,
    /// Half-width of the initial leg-angle perturbation, rad [default: posture.perturbation].
    #[arg(long, allow_negative_numbers = true)]
    perturbation: Option<f64>,
    /// Seed; trial k uses stream k of it.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Run the paper's Table 1 or 2 and print ours beside the paper's.
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=2))]
    table: Option<u8>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

fn model(slope: f64, args: &EvaluateArgs) -> Result<ModelParams, String> {
    let mut m = ModelParams::default();
    m.terrain = slope_terrain(slope, args.slope_start)?;
    offset_legs(&mut m, args.leg_offsets)?;
    if let Some(p) = args.perturbation {
        m.posture.perturbation = p;
    }
    m.validate().map_err(|e| {
        e.to_string().replace(
            "posture.perturbation",
            "--perturbation (posture.perturbation)",
        )
    })?;
    Ok(m)
}

pub fn run(args: EvaluateArgs) -> Result<(), String> {
    if args.trials == 0 {
        return Err("--trials: must be at least 1".into());
    }
    if !(args.limit.is_finite() && args.limit > 0.0) {
        return Err(format!(
            "--limit: must be a positive number of seconds, got {}",
            args.limit
        ));
    }
    if let Some(n) = args.table {
        return run_table(n, &args);
    }
    let (weights, file_variance) = read_theta(&args.theta)?;
    let theta = Theta::new(
        weights,
        args.variance.or(file_variance).unwrap_or(TEST_VARIANCE),
    );
    theta.validate("--variance").map_err(|e| e.to_string())?;
    let m = model(args.slope, &args)?;
    let task = TestTask {
        theta,
        trials: args.trials,
        limit_s: args.limit,
        seed: args.seed,
        perturb: true,
    };
    let started = std::time::Instant::now();
    let s = run_test_task(&m, &task).map_err(|e| e.to_string())?;
    let secs = started.elapsed().as_secs_f64();
    if args.json {
        let v = serde_json::json!({
            "successes": s.successes,
            "trials": s.trials,
            "mean_walk_time_s": s.mean_walk_time_s,
            "theta": theta.0,
            "slope_deg": args.slope,
            "slope_start_m": args.slope_start,
            "limit_s": args.limit,
            "perturbation_rad": m.posture.perturbation,
            "leg_offsets_rad": args.leg_offsets,
            "seed": args.seed,
            "wall_time_s": secs,
        });
        println!("{v}");
    } else {
        println!(
            "{} of {} trials walked {} s (mean walking time {:.2} s); θ9 = {}, slope {}°, {:.1} trials/s",
            s.successes,
            s.trials,
            args.limit,
            s.mean_walk_time_s,
            theta.variance(),
            args.slope,
            s.trials as f64 / secs
        );
    }
    Ok(())
}

fn run_table(n: u8, args: &EvaluateArgs) -> Result<(), String> {
    let table = paper_table(n).ok_or_else(|| format!("--table: no table {n}"))?;
    let variance = args.variance.unwrap_or(TEST_VARIANCE);
    let mut rows = Vec::new();
    let started = std::time::Instant::now();
    for (name, slope, paper_ht, paper_rl) in table.rows {
        let m = model(slope, args)?;
        let mut ours = [0u32; 2];
        for (k, preset) in [ThetaPreset::Ht, table.learned].into_iter().enumerate() {
            let task = TestTask {
                theta: preset.theta(variance),
                trials: args.trials,
                limit_s: args.limit,
                seed: args.seed,
                perturb: true,
            };
            ours[k] = run_test_task(&m, &task)
                .map_err(|e| e.to_string())?
                .successes;
        }
        rows.push((name, slope, paper_ht, paper_rl, ours));
    }
    let secs = started.elapsed().as_secs_f64();
    if args.json {
        let cells: Vec<_> = rows
            .iter()
            .map(|(name, slope, pht, prl, ours)| {
                serde_json::json!({"terrain": name, "slope_deg": slope, "paper": [pht, prl], "ours": ours})
            })
            .collect();
        println!(
            "{}",
            serde_json::json!({"table": n, "learned": table.learned.name(), "trials": args.trials, "variance": variance, "rows": cells, "wall_time_s": secs})
        );
    } else {
        println!(
            "Table {n}: successes of {} trials, {} s limit, θ9 = {variance}, seed {}",
            args.trials, args.limit, args.seed
        );
        println!(
            "{:<18} {:>12} {:>12} {:>14} {:>14}",
            "terrain",
            "θ_HT paper",
            "θ_HT ours",
            format!("θ_{} paper", table.learned.name()),
            format!("θ_{} ours", table.learned.name())
        );
        for (name, _, pht, prl, ours) in &rows {
            println!(
                "{name:<18} {pht:>12} {:>12} {prl:>14} {:>14}",
                ours[0], ours[1]
            );
        }
        println!("({secs:.1} s)");
    }
    Ok(())
}
