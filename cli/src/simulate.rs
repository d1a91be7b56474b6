//! `cpg-biped simulate`.

use crate::arg_checks::positive_seconds;
use crate::files::read_theta;
use crate::model_args::{FileModelArgs, ModelArgs};
use crate::terrain_args::TerrainArgs;
use clap::Args;
use cpg_biped_core::run::{simulate_with, RunConfig};
use cpg_biped_core::Theta;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// θ1..θ8: a preset (ht, rl, rl-flat, rl-slope, zero), eight comma-separated numbers, or
    /// a θ/checkpoint file (its model is checked as `evaluate --theta` checks it).
    #[arg(long, default_value = "ht", allow_hyphen_values = true)]
    theta: String,
    /// θ9, the policy variance; 0 is the deterministic controller (also for a θ file's θ).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    variance: f64,
    #[command(flatten)]
    file_model: FileModelArgs,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    terrain: TerrainArgs,
    /// Model time to simulate, s.
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    duration: f64,
    /// Seed of every random draw (initial perturbation, policy noise).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0)]
    seed: u64,
    /// Randomise the initial leg angles (uniform within ±posture.perturbation).
    #[arg(long)]
    perturb: bool,
    /// Stop at the first fall instead of simulating the whole duration.
    #[arg(long)]
    stop_on_fall: bool,
    /// Write one row per control step to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Print exactly one JSON object instead of the human summary.
    #[arg(long)]
    json: bool,
}

const CSV_HEADER: &str = "time_s,x1,h1,a2,a3,a4,a5,dx1,dh1,da2,da3,da4,da5,contact_right,contact_left,tau_hip_r,tau_hip_l,tau_knee_r,tau_knee_l,tau_ankle_r,tau_ankle_l,cost";

pub fn run(args: SimulateArgs) -> Result<(), String> {
    let params = args.model.model(Some(&args.terrain))?;
    let file = read_theta(&args.theta)?;
    let params = args.file_model.model_for(&args.theta, &file, params)?;
    let theta = Theta::new(file.weights, args.variance);
    theta
        .validate("--variance/--theta")
        .map_err(|e| e.to_string())?;
    positive_seconds("--duration", args.duration)?;
    let config = RunConfig {
        theta,
        seed: args.seed,
        perturb: args.perturb,
        duration_s: args.duration,
        stop_on_fall: args.stop_on_fall,
    };

    let mut csv = match &args.csv {
        Some(path) => {
            let f = File::create(path).map_err(|e| format!("--csv {}: {e}", path.display()))?;
            let mut w = BufWriter::new(f);
            writeln!(w, "{CSV_HEADER}").map_err(|e| e.to_string())?;
            Some(w)
        }
        None => None,
    };
    let mut io_error = None;
    let summary = simulate_with(&params, &config, |sim, outcome| {
        if let Some(w) = csv.as_mut() {
            let o = sim.outputs();
            let mut row = format!("{:.4}", outcome.time_s);
            for v in o.physical {
                row.push_str(&format!(",{v:.9}"));
            }
            for c in o.contact {
                row.push_str(if c { ",1" } else { ",0" });
            }
            for t in o.torques {
                row.push_str(&format!(",{t:.6}"));
            }
            row.push_str(&format!(",{:.9}", outcome.cost));
            if let Err(e) = writeln!(w, "{row}") {
                io_error.get_or_insert(e);
            }
        }
    })
    .map_err(|e| e.to_string())?;
    if let Some(mut w) = csv {
        if let Some(e) = io_error {
            return Err(format!("--csv: {e}"));
        }
        w.flush().map_err(|e| format!("--csv: {e}"))?;
    }

    if args.json {
        let mut v = serde_json::to_value(&summary).map_err(|e| e.to_string())?;
        args.model.add_to_json(&mut v);
        args.terrain.add_to_json(&params.terrain, &mut v);
        v["model"] = serde_json::to_value(&params).map_err(|e| e.to_string())?;
        outln!("{v}");
    } else {
        let opt =
            |v: Option<f64>, unit: &str| v.map_or("n/a".to_string(), |v| format!("{v:.3} {unit}"));
        outln!(
            "cpg-biped simulate: θ = {:?}, θ9 = {}, slope {}, {}",
            file.weights,
            args.variance,
            args.terrain.slope_label(&params.terrain),
            args.model.describe()
        );
        match summary.fall_time_s.zip(summary.fall_cause) {
            Some((t, cause)) => {
                outln!(
                    "  FELL at t = {t:.3} s, {} (the figures below are of the walk until then)",
                    cause.describe()
                )
            }
            None => outln!("  walked {:.1} s without falling", summary.duration_s),
        }
        outln!("  distance        {:.3} m", summary.distance_m);
        outln!("  stride period   {}", opt(summary.stride_period_s, "s"));
        outln!("  stride length   {}", opt(summary.stride_length_m, "m"));
        outln!("  speed           {}", opt(summary.speed_mps, "m/s"));
        outln!("  mean hip height {:.3} m", summary.mean_hip_height_m);
        outln!(
            "  touch-downs     {} ({} bounces: contacts after less than {} s in the air)",
            summary.touchdowns,
            summary.bounces,
            cpg_biped_core::sim::MIN_SWING_TIME_S
        );
        outln!("  mean cost       {:.4}", summary.mean_cost);
    }
    Ok(())
}
