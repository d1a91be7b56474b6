//! `cpg-biped train`: the CPG-actor-critic with curve.csv, checkpoint.json, curve.svg and
//! best.json.

use crate::arg_checks::at_least_one;
use crate::files::{read_checkpoint, read_theta, write_atomic, write_json_atomic};
use crate::model_args::{check_trained_model, name_options, ModelArgs};
use crate::plot::plot_curve;
use crate::terrain_args::TerrainArgs;
use clap::Args;
use cpg_biped_core::best_window::{lowest_cost_window, DEFAULT_BEST_WINDOW};
use cpg_biped_core::learner::{
    Checkpoint, EpisodeRecord, Learner, LearnerParams, LearnerPreset, Phase,
};
use cpg_biped_core::{ModelParams, Theta};
use indicatif::{ProgressBar, ProgressStyle};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Args, Debug)]
pub struct TrainArgs {
    /// Initial actor: ht, zero, random (θ1..θ8 uniform in ±0.1), a preset, or a θ/checkpoint file.
    #[arg(long, default_value = "ht", allow_hyphen_values = true)]
    from: String,
    /// Episodes to run in this invocation.
    #[arg(long)]
    episodes: u64,
    #[command(flatten)]
    terrain: TerrainArgs,
    #[command(flatten)]
    model: ModelArgs,
    /// Seed of every random draw of the run.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Initial policy variance θ9 (raised to the learner's floor).
    #[arg(long, default_value_t = 0.02)]
    variance: f64,
    /// Output folder for curve.csv, checkpoint.json, curve.svg and best.json.
    #[arg(long, default_value = "runs/train")]
    out: PathBuf,
    /// Continue the run saved in this folder (bit-identically); writes there.
    #[arg(long, conflicts_with_all = ["from", "slope", "slope_start", "incline", "angles_from", "u0", "leg_offsets", "dt", "knee_stop", "fall_height", "fall_thigh_angle", "variance"])]
    resume: Option<PathBuf>,
    /// Re-training: forget the critic (r = 0) before the first episode.
    #[arg(long)]
    reset_critic: bool,
    /// Write the checkpoint every this many episodes.
    #[arg(long, default_value_t = 500)]
    checkpoint_every: u64,
    /// best.json holds θ at the end of the window of this many consecutive episodes with
    /// the lowest pooled cost per step (written once the run is that long).
    #[arg(long, default_value_t = DEFAULT_BEST_WINDOW)]
    best_window: usize,
    /// Learner hyper-parameters: a preset (default, averaged-td, slow-td, slow-td-retrain) or
    /// a JSON file (LearnerParams; members left out keep their defaults). A preset name wins
    /// over a file of that name.
    #[arg(long, value_name = "PRESET|FILE")]
    learner: Option<String>,
    /// Train from a θ file's θ in this command's model even where the file is from another
    /// (a checkpoint's, best.json's or tested.json's model). Without it that is refused,
    /// naming the options that give the file's model; the terrain and the perturbation are
    /// the run's own and never compared.
    #[arg(long, conflicts_with = "resume")]
    other_model: bool,
    /// No progress bar (for logs).
    #[arg(long)]
    quiet: bool,
}

const CURVE_HEADER: &str = "episode,phase,steps,fell,mean_cost,mean_critic,td_variance,average_cost,theta_1,theta_2,theta_3,theta_4,theta_5,theta_6,theta_7,theta_8,theta_9";

pub fn run(args: TrainArgs) -> Result<(), String> {
    at_least_one("--episodes", args.episodes)?;
    at_least_one("--checkpoint-every", args.checkpoint_every)?;
    at_least_one("--best-window", args.best_window as u64)?;
    let (mut learner, out) = match &args.resume {
        Some(dir) => {
            let c = read_checkpoint(&dir.join("checkpoint.json"))?;
            (c.into_learner().map_err(|e| e.to_string())?, dir.clone())
        }
        None => (new_learner(&args)?, args.out.clone()),
    };
    if args.reset_critic {
        learner.reset_critic();
    }
    fs::create_dir_all(&out).map_err(|e| format!("--out {}: {e}", out.display()))?;
    let curve_path = out.join("curve.csv");
    let mut history = load_curve(&curve_path, learner.state().episodes)?;
    let mut curve = open_curve(&curve_path, &history)?;

    let interrupted = Arc::new(AtomicBool::new(false));
    {
        let flag = interrupted.clone();
        // A second handler registration (tests running in-process) is not an error for us.
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    }
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(args.episodes)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} episodes  {per_sec}  ETA {eta}  {msg}")
            .map_err(|e| e.to_string())?,
    );
    let mut recent: VecDeque<EpisodeRecord> = VecDeque::new();
    let started = std::time::Instant::now();
    for i in 0..args.episodes {
        if interrupted.load(Ordering::SeqCst) {
            save(&learner, &out, &mut curve, &history, args.best_window)?;
            bar.abandon_with_message("interrupted: checkpoint written");
            return Err(format!(
                "interrupted after {} episodes; resume with --resume {}",
                learner.state().episodes,
                out.display()
            ));
        }
        let record = learner.run_episode().map_err(|e| e.to_string())?;
        let row = curve_row(&record);
        writeln!(curve, "{row}").map_err(|e| format!("{}: {e}", curve_path.display()))?;
        // The history holds what curve.csv holds, so a resumed run, which reads it back,
        // picks the same best window as an uninterrupted one.
        history.push(parse_curve_row(&row).expect("a row this function just wrote"));
        recent.push_back(record);
        if recent.len() > 100 {
            recent.pop_front();
        }
        if (i + 1) % args.checkpoint_every == 0 {
            save(&learner, &out, &mut curve, &history, args.best_window)?;
        }
        if i % 20 == 0 || i + 1 == args.episodes {
            let n = recent.len() as f64;
            let steps = recent.iter().map(|r| r.steps as f64).sum::<f64>() / n;
            let cost = recent.iter().map(|r| r.mean_cost).sum::<f64>() / n;
            bar.set_message(format!("steps to failure {steps:.0}  cost {cost:.4}"));
        }
        bar.inc(1);
    }
    bar.finish();
    save(&learner, &out, &mut curve, &history, args.best_window)?;
    let secs = started.elapsed().as_secs_f64();
    let theta = learner.theta();
    outln!(
        "trained {} episodes in {secs:.1} s ({:.0} episodes/s); {} in total",
        args.episodes,
        args.episodes as f64 / secs,
        learner.state().episodes
    );
    outln!("θ = {:?}", theta.0);
    outln!(
        "wrote {}/{{curve.csv,checkpoint.json,curve.svg{}}}",
        out.display(),
        if history.len() >= args.best_window {
            ",best.json"
        } else {
            ""
        }
    );
    Ok(())
}

fn new_learner(args: &TrainArgs) -> Result<Learner, String> {
    let mut model = ModelParams::default();
    model.terrain = args.terrain.terrain()?;
    args.model.apply(&mut model)?;
    model.validate().map_err(name_options)?;
    let params = match args.learner.as_deref() {
        None => LearnerParams::default(),
        Some(name) => match name.parse::<LearnerPreset>() {
            Ok(preset) => preset.params(),
            Err(not_a_preset) => read_learner_file(name, &not_a_preset)?,
        },
    };
    let (weights, file_variance) = if args.from == "random" {
        let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
        rng.set_stream(u64::MAX);
        (std::array::from_fn(|_| rng.random_range(-0.1..=0.1)), None)
    } else {
        let file = read_theta(&args.from).map_err(|e| e.replace("--theta", "--from"))?;
        if let Some(trained) = &file.model {
            let source = format!("--from {}", args.from);
            check_trained_model(&source, trained, &model, args.other_model)?;
        }
        (file.weights, file.variance)
    };
    let theta = Theta::new(weights, file_variance.unwrap_or(args.variance));
    theta
        .validate("--from/--variance")
        .map_err(|e| e.to_string())?;
    Learner::new(model, params, theta, args.seed).map_err(|e| e.to_string())
}

/// `--learner FILE`: LearnerParams as JSON, validated. `not_a_preset` is why `path` is not
/// a preset name, for the error when it is not a file either.
fn read_learner_file(path: &str, not_a_preset: &str) -> Result<LearnerParams, String> {
    let text = fs::read_to_string(path)
        .map_err(|e| format!("--learner {path}: {not_a_preset}, and not a readable file: {e}"))?;
    let params: LearnerParams =
        serde_json::from_str(&text).map_err(|e| format!("--learner {path}: {e}"))?;
    params
        .validate()
        .map_err(|e| format!("--learner {path}: {e}"))?;
    Ok(params)
}

fn save(
    learner: &Learner,
    out: &Path,
    curve: &mut fs::File,
    history: &[EpisodeRecord],
    best_window: usize,
) -> Result<(), String> {
    curve.sync_data().map_err(|e| format!("curve.csv: {e}"))?;
    write_atomic(
        &out.join("checkpoint.json"),
        Checkpoint::of(learner).to_json().as_bytes(),
    )?;
    if let Some(best) = lowest_cost_window(history, best_window) {
        let json = serde_json::json!({
            "theta": best.theta.0,
            "episode": best.last_episode,
            "window_episodes": best.window,
            "cost_per_step": best.cost_per_step,
            "mean_steps_to_failure": best.mean_steps,
            "selected_by": "lowest pooled cost per step (eq. 21) over a window of consecutive episodes; θ after its last episode",
            "model": learner.model(),
        });
        write_json_atomic(&out.join("best.json"), &json)?;
    }
    plot_curve(&out.join("curve.svg"), history)
}

fn curve_row(r: &EpisodeRecord) -> String {
    let mut row = format!(
        "{},{},{},{},{:.9},{:.9e},{:.9e},{:.9}",
        r.episode,
        match r.phase {
            Phase::Actor => "actor",
            Phase::Critic => "critic",
        },
        r.steps,
        r.fell as u8,
        r.mean_cost,
        r.mean_critic,
        r.td_variance,
        r.average_cost
    );
    for t in r.theta.0 {
        row.push_str(&format!(",{t:.9}"));
    }
    row
}

/// Reads the rows of an existing curve up to `episodes` (rows past the checkpoint are
/// from an interrupted stretch that the resumed run repeats).
pub(crate) fn load_curve(path: &Path, episodes: u64) -> Result<Vec<EpisodeRecord>, String> {
    if episodes == 0 || !path.exists() {
        return Ok(Vec::new());
    }
    let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate().skip(1) {
        let record = parse_curve_row(line)
            .ok_or_else(|| format!("{}: line {} is not a curve row", path.display(), n + 1))?;
        if record.episode > episodes {
            break;
        }
        out.push(record);
    }
    Ok(out)
}

/// One row of curve.csv back into a record; `None` if it is not one.
fn parse_curve_row(line: &str) -> Option<EpisodeRecord> {
    let f: Vec<&str> = line.split(',').collect();
    if f.len() != 17 {
        return None;
    }
    let num = |i: usize| f[i].parse::<f64>().ok();
    let mut theta = [0.0; 9];
    for (k, t) in theta.iter_mut().enumerate() {
        *t = num(8 + k)?;
    }
    Some(EpisodeRecord {
        episode: f[0].parse().ok()?,
        phase: match f[1] {
            "actor" => Phase::Actor,
            "critic" => Phase::Critic,
            _ => return None,
        },
        steps: f[2].parse().ok()?,
        fell: match f[3] {
            "1" => true,
            "0" => false,
            _ => return None,
        },
        mean_cost: num(4)?,
        mean_critic: num(5)?,
        td_variance: num(6)?,
        average_cost: num(7)?,
        theta: Theta(theta),
    })
}

/// Rewrites curve.csv with `history` and opens it for appending.
fn open_curve(path: &Path, history: &[EpisodeRecord]) -> Result<fs::File, String> {
    let mut text = String::from(CURVE_HEADER);
    text.push('\n');
    for r in history {
        text.push_str(&curve_row(r));
        text.push('\n');
    }
    write_atomic(path, text.as_bytes())?;
    fs::OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(|e| format!("{}: {e}", path.display()))
}
