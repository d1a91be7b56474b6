//! `cpg-biped evaluate`: the paper's test task, and its Tables 1 and 2.

use crate::arg_checks::{at_least_one, positive_seconds};
use crate::files::{read_learner, read_theta, write_atomic};
use crate::model_args::{check_trained_model, model_of, FileModelArgs, ModelArgs};
use crate::terrain_args::TerrainArgs;
use crate::train::thetas_along;
use clap::Args;
use cpg_biped_core::evaluate::{
    paper_table, run_test_task, run_test_tasks, run_test_tasks_observed, Push, TestTask,
    CELL_TOLERANCE, TEST_VARIANCE,
};
use cpg_biped_core::options::ModelOptions;
use cpg_biped_core::theta_file::ThetaRecord;
use cpg_biped_core::{ModelParams, Theta};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct EvaluateArgs {
    /// θ1..θ8: a preset (ht, rl, rl-flat, rl-slope, zero), eight numbers, or a θ/checkpoint file.
    #[arg(
        long,
        default_value = "ht",
        conflicts_with_all = ["table", "along"],
        allow_hyphen_values = true
    )]
    theta: String,
    /// Test θ1..θ8 along the training run in DIR instead (its curve.csv, every --every
    /// episodes and the last) and write the longest walker to DIR/tested.json. Choose a
    /// --seed other than the one of the final test, so that the choice is not fitted to it.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["table", "file_model"])]
    along: Option<PathBuf>,
    /// With --along: test θ after every this many episodes.
    #[arg(long, default_value_t = 1000, requires = "along")]
    every: u64,
    /// With --along: test the K longest walkers of that screen again, with --final-limit
    /// and --final-seed, and pick the longest of them (all θ tested if fewer than K)
    /// [default: the screen's longest].
    #[arg(long, value_name = "K", requires = "along")]
    finalists: Option<usize>,
    /// With --finalists: time limit of a finalist's trials, s.
    #[arg(
        long,
        default_value_t = 1000.0,
        requires = "finalists",
        allow_negative_numbers = true
    )]
    final_limit: f64,
    /// With --finalists: seed of the finalists' trials [default: --seed + 1].
    #[arg(long, requires = "finalists")]
    final_seed: Option<u64>,
    /// Test-time policy variance θ9 [default: the file's test variance (a θ file's
    /// `test_variance`, a checkpoint's recommendation, else its θ9), else the calibrated 0.01].
    #[arg(long, allow_negative_numbers = true)]
    variance: Option<f64>,
    /// Push each trial once: the hip's forward velocity changes by DV m/s (negative:
    /// backward) at a time drawn from [5 s, 5 s + --push-window] (docs/model.md §8).
    #[arg(
        long,
        value_name = "DV",
        allow_negative_numbers = true,
        conflicts_with_all = ["table", "along"]
    )]
    push: Option<f64>,
    /// With --push: the window of push times after 5 s, s [default: one stride of θ's
    /// mean-policy walk on level ground, else of θ_HT's].
    #[arg(
        long,
        value_name = "S",
        requires = "push",
        allow_negative_numbers = true
    )]
    push_window: Option<f64>,
    /// Number of trials.
    #[arg(long, allow_negative_numbers = true, default_value_t = 100)]
    trials: u32,
    /// Time limit of a trial, s.
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    limit: f64,
    #[command(flatten)]
    terrain: TerrainArgs,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    file_model: FileModelArgs,
    /// Half-width of the initial leg-angle perturbation, rad [default: posture.perturbation].
    #[arg(long, allow_negative_numbers = true)]
    perturbation: Option<f64>,
    /// Seed; trial k uses stream k of it.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    seed: u64,
    /// Run the paper's Table 1 or 2 and print ours beside the paper's.
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=2), conflicts_with_all = ["slope", "terrain", "file_model"])]
    table: Option<u8>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// The model of `args` with the terrain options `options` (`args`' own, or a table row's).
fn model(options: &ModelOptions, args: &EvaluateArgs) -> Result<ModelParams, String> {
    let mut m = model_of(options)?;
    if let Some(p) = args.perturbation {
        m.posture.perturbation = p;
        m.validate().map_err(|e| match e {
            cpg_biped_core::Error::InvalidParameter { reason, .. } => {
                format!("`--perturbation`: {reason}")
            }
            other => other.to_string(),
        })?;
    }
    Ok(m)
}

/// The model options of `args`.
fn options(args: &EvaluateArgs) -> ModelOptions {
    args.model.options(Some(&args.terrain))
}

/// The test task of `theta` with the trials, limit and seed of `args`.
fn test_task(theta: Theta, args: &EvaluateArgs) -> TestTask {
    TestTask {
        theta,
        trials: args.trials,
        limit_s: args.limit,
        seed: args.seed,
        perturb: true,
        push: None,
    }
}

pub fn run(args: EvaluateArgs) -> Result<(), String> {
    at_least_one("--trials", args.trials.into())?;
    positive_seconds("--limit", args.limit)?;
    if let Some(n) = args.table {
        return run_table(n, &args);
    }
    if let Some(dir) = &args.along {
        return run_along(dir, &args);
    }
    let file = read_theta(&args.theta)?;
    let theta = file
        .test_theta(args.variance, "--variance")
        .map_err(|e| e.to_string())?;
    let m = model(&options(&args), &args)?;
    let m = args.file_model.model_for(&args.theta, &file, m)?;
    let push = match args.push {
        Some(dv) => {
            let push = match args.push_window {
                Some(window_s) => Push {
                    delta_v_mps: dv,
                    window_s,
                },
                None => Push::over_a_stride(&m, &theta, dv)
                    .map_err(|e| format!("--push-window: {e}"))?,
            };
            push.validate(["--push", "--push-window"])
                .map_err(|e| e.to_string())?;
            Some(push)
        }
        None => None,
    };
    let task = TestTask {
        push,
        ..test_task(theta, &args)
    };
    task.validate()
        .map_err(|e| e.to_string().replace("`limit_s`", "`--limit`"))?;
    let started = std::time::Instant::now();
    // Progress on a terminal (indicatif draws nothing elsewhere): trials started.
    let bar = indicatif::ProgressBar::new(task.trials.into());
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} trials started  ETA {eta}")
    {
        bar.set_style(style);
    }
    let s = run_test_tasks_observed(&m, std::slice::from_ref(&task), &|| bar.inc(1))
        .map_err(|e| e.to_string())?
        .remove(0);
    bar.finish_and_clear();
    let secs = started.elapsed().as_secs_f64();
    if args.json {
        let mut v = serde_json::json!({
            "successes": s.successes,
            "trials": s.trials,
            "mean_walk_time_s": s.mean_walk_time_s,
            "theta": theta.0,
            "limit_s": args.limit,
            "perturbation_rad": m.posture.perturbation,
            "seed": args.seed,
            "push_mps": push.map(|p| p.delta_v_mps),
            "push_window_s": push.map(|p| p.window_s),
            "wall_time_s": secs,
        });
        args.model.add_to_json(&mut v);
        args.terrain.add_to_json(&m.terrain, &mut v);
        outln!("{v}");
    } else {
        let pushed = match push {
            Some(p) => format!(
                ", pushed by {} m/s in [5, {:.3}] s",
                p.delta_v_mps,
                5.0 + p.window_s
            ),
            None => String::new(),
        };
        outln!(
            "{} of {} trials walked {} s (mean walking time {:.2} s); θ9 = {}, terrain {}{pushed}, {:.1} trials/s",
            s.successes,
            s.trials,
            args.limit,
            s.mean_walk_time_s,
            theta.variance(),
            args.terrain.slope_label(&m.terrain),
            s.trials as f64 / secs
        );
    }
    Ok(())
}

fn run_table(n: u8, args: &EvaluateArgs) -> Result<(), String> {
    let table = paper_table(n).ok_or_else(|| format!("--table: no table {n}"))?;
    let variance = args.variance.unwrap_or(TEST_VARIANCE);
    let started = std::time::Instant::now();
    let ours = table.successes_by_row(|slope, presets| {
        // The row's two θ share its model, so their trials run in one batch.
        let tasks = presets.map(|preset| test_task(preset.theta(variance), args));
        let summaries = run_test_tasks(&model(&options(args).with_slope(slope), args)?, &tasks)
            .map_err(|e| e.to_string())?;
        Ok::<_, String>([summaries[0].successes, summaries[1].successes])
    })?;
    let secs = started.elapsed().as_secs_f64();
    let within = table.cells_within_tolerance(&ours, args.trials);
    if args.json {
        let cells: Vec<_> = table
            .rows
            .iter()
            .zip(&ours)
            .map(|((name, slope, pht, prl), ours)| {
                serde_json::json!({"terrain": name, "slope_deg": slope, "paper": [pht, prl], "ours": ours})
            })
            .collect();
        let mut v = serde_json::json!({"table": n, "learned": table.learned.name(), "trials": args.trials, "variance": variance, "rows": cells, "cells_within_tolerance": within, "tolerance": CELL_TOLERANCE, "wall_time_s": secs});
        args.model.add_to_json(&mut v);
        args.terrain.add_form_to_json(&mut v); // each row has its own slope_deg
        outln!("{v}");
    } else {
        outln!(
            "Table {n}: successes of {} trials, {} s limit, θ9 = {variance}, seed {}, {}, {}",
            args.trials,
            args.limit,
            args.seed,
            args.model.describe(),
            args.terrain.describe()
        );
        outln!(
            "{:<18} {:>12} {:>12} {:>14} {:>14}",
            "terrain",
            "θ_HT paper",
            "θ_HT ours",
            format!("θ_{} paper", table.learned.name()),
            format!("θ_{} ours", table.learned.name())
        );
        for ((name, _, pht, prl), ours) in table.rows.iter().zip(&ours) {
            outln!(
                "{name:<18} {pht:>12} {:>12} {prl:>14} {:>14}",
                ours[0],
                ours[1]
            );
        }
        outln!("cells within ±{CELL_TOLERANCE} of the paper's (per 100 trials): {within} of 6 ({secs:.1} s)");
    }
    Ok(())
}

/// One θ of a run tested by `--along`.
struct Screened {
    episode: u64,
    theta: Theta,
    successes: u32,
    mean_walk_time_s: f64,
}

/// The first of the longest mean walking times (ties: the earlier episode).
fn longest<'a>(tested: impl IntoIterator<Item = &'a Screened>) -> Option<&'a Screened> {
    tested.into_iter().reduce(|a, b| {
        if b.mean_walk_time_s > a.mean_walk_time_s {
            b
        } else {
            a
        }
    })
}

/// `evaluate --along DIR`: the test task for θ after every `--every` episodes of the run
/// and after its last; DIR/tested.json gets the longest mean walking time (ties: the
/// earlier episode), of the `--finalists` longest tested again if more than one.
fn run_along(dir: &Path, args: &EvaluateArgs) -> Result<(), String> {
    at_least_one("--every", args.every)?;
    positive_seconds("--final-limit", args.final_limit)?;
    let finalists = match args.finalists {
        Some(k) => {
            at_least_one("--finalists", k as u64)?;
            let seed = match args.final_seed {
                Some(seed) => seed,
                None => args
                    .seed
                    .checked_add(1)
                    .ok_or("--final-seed: --seed is the largest seed; give --final-seed")?,
            };
            Some((k, seed))
        }
        None => None,
    };
    let curve_path = dir.join("curve.csv");
    if !curve_path.is_file() {
        return Err(format!(
            "--along {}: no curve.csv there (not a training run's folder)",
            dir.display()
        ));
    }
    // θ after each row of the curve, for any learner's layout.
    let history = thetas_along(&curve_path).map_err(|e| format!("--along: {e}"))?;
    let Some(&(last, _)) = history.last() else {
        return Err(format!(
            "--along {}: curve.csv has no episodes",
            curve_path.display()
        ));
    };
    let variance = args.variance.unwrap_or(TEST_VARIANCE);
    Theta::new([0.0; 8], variance)
        .validate("--variance")
        .map_err(|e| e.to_string())?;
    let m = model(&options(args), args)?;
    let checkpoint_path = dir.join("checkpoint.json");
    if checkpoint_path.is_file() {
        let trained = read_learner(&checkpoint_path)
            .map_err(|e| format!("--along: {e}"))?
            .model()
            .clone();
        let source = format!("--along {} (its checkpoint.json)", dir.display());
        check_trained_model(&source, &trained, &m, args.file_model.other_model, false)?;
    }
    let started = std::time::Instant::now();
    // The test task of one θ of the run, with its own limit and seed.
    let test = |label: &str, episode: u64, theta: Theta, limit_s: f64, seed: u64| {
        let task = TestTask {
            limit_s,
            seed,
            ..test_task(theta, args)
        };
        let r = run_test_task(&m, &task).map_err(|e| e.to_string())?;
        if !args.json {
            outln!(
                "{label}episode {episode}: {} of {} trials walked {limit_s} s (mean walking time {:.2} s)",
                r.successes,
                r.trials,
                r.mean_walk_time_s
            );
        }
        Ok::<_, String>(Screened {
            episode,
            theta,
            successes: r.successes,
            mean_walk_time_s: r.mean_walk_time_s,
        })
    };
    let mut screened: Vec<Screened> = Vec::new();
    // The rows where the episodes pass a multiple of --every (every such row of a curve of
    // episodes; a batch learner's generation boundaries), and the last.
    let mut previous = 0;
    let mut picked = Vec::new();
    for &(episode, weights) in &history {
        if episode / args.every != previous / args.every || episode == last {
            picked.push((episode, weights));
        }
        previous = episode;
    }
    for (episode, weights) in picked {
        let theta = Theta::new(weights, variance);
        theta
            .validate(&format!(
                "{} episode {}: theta",
                curve_path.display(),
                episode
            ))
            .map_err(|e| e.to_string())?;
        screened.push(test("", episode, theta, args.limit, args.seed)?);
    }
    let mut finals: Vec<Screened> = Vec::new();
    if let Some((k, final_seed)) = finalists {
        // A long limit on a screen of walkers can take minutes: say how long at most.
        let n = k.min(screened.len());
        let at_most_s = n as f64 * f64::from(args.trials) * args.final_limit;
        let walked_s: f64 = screened
            .iter()
            .map(|s| s.mean_walk_time_s * args.trials as f64)
            .sum();
        let pace = walked_s / started.elapsed().as_secs_f64().max(1e-6);
        crate::output::note(format_args!(
            "cpg-biped evaluate: testing the screen's {n} longest again, {} trials each of up to {} s: at most {} of walking, up to {} at the screen's {pace:.0} walked s per s",
            args.trials,
            args.final_limit,
            duration(at_most_s),
            duration(at_most_s / pace.max(1e-9)),
        ));
        // The screen's k longest, ties in episode order (a stable sort), tested in episode order.
        let mut ranked: Vec<&Screened> = screened.iter().collect();
        ranked.sort_by(|a, b| b.mean_walk_time_s.total_cmp(&a.mean_walk_time_s));
        ranked.truncate(k);
        ranked.sort_by_key(|s| s.episode);
        for s in ranked {
            finals.push(test(
                "finalist, ",
                s.episode,
                s.theta,
                args.final_limit,
                final_seed,
            )?);
        }
    }
    let (best, limit, seed, selected_by) = match finalists {
        Some((_, final_seed)) => (
            longest(&finals).expect("at least one finalist is tested"),
            args.final_limit,
            final_seed,
            format!("longest mean walking time, {} s limit and seed {final_seed}, of the {} longest of the test task ({} s limit, seed {}) after every {} episodes and the last; θ9 is the test's", args.final_limit, finals.len(), args.limit, args.seed, args.every),
        ),
        None => (
            longest(&screened).expect("the last episode is always tested"),
            args.limit,
            args.seed,
            format!("longest mean walking time of the test task after every {} episodes and the last; θ9 is the test's", args.every),
        ),
    };
    // The options the test ran with, as the other results name them.
    let mut options = serde_json::json!({});
    args.model.add_to_json(&mut options);
    args.terrain.add_to_json(&m.terrain, &mut options);
    let mut record = ThetaRecord::new(best.theta, best.theta.variance(), m.clone(), &selected_by)
        .with("episode", best.episode)
        .with("successes", best.successes)
        .with("trials", args.trials)
        .with("mean_walk_time_s", best.mean_walk_time_s)
        .with("limit_s", limit)
        .with("seed", seed)
        .with("perturbation_rad", m.posture.perturbation);
    if let serde_json::Value::Object(members) = options {
        record.about.extend(members);
    }
    let text = record.to_json().map_err(|e| format!("tested.json: {e}"))?;
    let tested = serde_json::to_value(&record).map_err(|e| e.to_string())?;
    let tested_path = dir.join("tested.json");
    write_atomic(&tested_path, text.as_bytes())?;
    let secs = started.elapsed().as_secs_f64();
    if args.json {
        let rows = |tested: &[Screened]| -> Vec<serde_json::Value> {
            tested
                .iter()
                .map(|s| serde_json::json!({"episode": s.episode, "successes": s.successes, "mean_walk_time_s": s.mean_walk_time_s}))
                .collect()
        };
        outln!(
            "{}",
            serde_json::json!({"screened": rows(&screened), "finalists": rows(&finals), "tested": tested, "wall_time_s": secs})
        );
    } else {
        outln!(
            "wrote {}: episode {} ({:.2} s mean walking time, {limit} s limit; {} θ and {} {} tested in {secs:.1} s)",
            tested_path.display(),
            best.episode,
            best.mean_walk_time_s,
            screened.len(),
            finals.len(),
            if finals.len() == 1 { "finalist" } else { "finalists" }
        );
    }
    Ok(())
}

/// A duration for a note: "42 s", "3.5 min" or "2.1 h".
fn duration(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    }
}
