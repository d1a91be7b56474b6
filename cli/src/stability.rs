//! `cpg-biped stability`: the Floquet multipliers of θ's gait (docs/robustness.md §3).

use crate::files::read_theta;
use crate::model_args::{FileModelArgs, ModelArgs};
use clap::Args;
use cpg_biped_core::stability::{gait_multipliers, modulus, STABILITY_EPSILONS};
use cpg_biped_core::Theta;

#[derive(Args, Debug)]
pub struct StabilityArgs {
    /// θ1..θ8: a preset (ht, rl, rl-flat, rl-slope, zero), eight numbers, or a θ/checkpoint
    /// file; walked with the policy's mean (no noise).
    #[arg(long, default_value = "ht", allow_hyphen_values = true)]
    theta: String,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    file_model: FileModelArgs,
    /// Print one JSON object: max_abs_multiplier, multipliers ([re, im] pairs, largest |λ|
    /// first), converged, max_abs_by_epsilon and stride_period_s.
    #[arg(long)]
    json: bool,
}

pub fn run(args: StabilityArgs) -> Result<(), String> {
    let file = read_theta(&args.theta)?;
    let theta = Theta::new(file.weights, 0.0);
    let m = args.model.model(None)?;
    let m = args.file_model.model_for(&args.theta, &file, m)?;
    let started = std::time::Instant::now();
    let s = gait_multipliers(&m, &theta).map_err(|e| match e {
        cpg_biped_core::Error::InvalidParameter { reason, .. } => {
            format!("--theta {}: {reason}", args.theta)
        }
        other => format!("--theta {}: {other}", args.theta),
    })?;
    let secs = started.elapsed().as_secs_f64();
    if args.json {
        let mut v = serde_json::to_value(&s).map_err(|e| e.to_string())?;
        if let Some(members) = v.as_object_mut() {
            members.insert("epsilons".into(), serde_json::json!(STABILITY_EPSILONS));
            members.insert("wall_time_s".into(), secs.into());
        }
        args.model.add_to_json(&mut v);
        outln!("{v}");
        return Ok(());
    }
    let mu = &s.multipliers;
    outln!(
        "Floquet multipliers of --theta {} (policy mean, stride {:.4} s, section: right touch-down)",
        args.theta,
        s.stride_period_s
    );
    outln!(
        "max |λ| = {:.4} ({}: {:.4} at ε = {}, {:.4} at ε = {})",
        mu.max_abs_multiplier,
        if mu.converged {
            "converged"
        } else {
            "NOT converged"
        },
        mu.max_abs_by_epsilon[0],
        STABILITY_EPSILONS[0],
        mu.max_abs_by_epsilon[1],
        STABILITY_EPSILONS[1]
    );
    let listed: Vec<String> = mu
        .multipliers
        .iter()
        .take(8)
        .map(|l| format!("{:.4}{:+.4}i (|λ| {:.4})", l[0], l[1], modulus(*l)))
        .collect();
    outln!("largest eight: {}", listed.join(", "));
    outln!("({} multipliers in {secs:.1} s)", mu.multipliers.len());
    Ok(())
}
