//! `cpg-biped train`: any learner (CMA-ES, the natural actor-critic, the paper's
//! CPG-actor-critic) with curve.csv, checkpoint.json, curve.svg and best.json.

use crate::arg_checks::at_least_one;
use crate::files::{read_learner, read_theta, write_atomic};
use crate::model_args::{check_trained_model, ModelArgs};
use crate::plot::{plot_curve, plot_iterations};
use crate::terrain_args::TerrainArgs;
use clap::{Args, ValueEnum};
use cpg_biped_core::best_window::{lowest_cost_window, DEFAULT_BEST_WINDOW};
use cpg_biped_core::evaluate::TEST_VARIANCE;
use cpg_biped_core::learner::cma_es::{Objective, SearchSpace};
use cpg_biped_core::learner::{
    learner_names, Budget, CurveRow, EpisodeRecord, IterationRecord, Learner, LearnerChoice, Phase,
    RECOMMENDED_LEARNER, START_VARIANCE,
};
use cpg_biped_core::options::Naming;
use cpg_biped_core::theta_file::ThetaRecord;
use cpg_biped_core::Theta;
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
    /// Initial actor: zero, ht, random (θ1..θ8 uniform in ±0.1), a preset, or a θ/checkpoint file.
    #[arg(long, default_value = "zero", allow_hyphen_values = true)]
    from: String,
    /// Episodes to run in this invocation, in whole iterations: at least one iteration's (one
    /// CMA-ES generation is population × trials), and the run stops at the end of the
    /// iteration that reaches it.
    #[arg(long, allow_negative_numbers = true)]
    episodes: u64,
    #[command(flatten)]
    terrain: TerrainArgs,
    #[command(flatten)]
    model: ModelArgs,
    /// Seed of every random draw of the run (Python's and the page's default too).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    seed: u64,
    /// Initial policy variance θ9 of the actor-critic (raised to its floor) [default: the
    /// --from file's θ9, else 0.02]. CMA-ES and the natural actor-critic hold their own.
    #[arg(long)]
    variance: Option<f64>,
    /// Output folder for curve.csv, checkpoint.json, curve.svg and best.json.
    #[arg(long, default_value = "runs/train")]
    out: PathBuf,
    /// With --learner cma-es or nac: learn over a set of terrains and pushes, each walk
    /// drawing one, the check walking each: comma-separated --terrain values and push:DV
    /// items (level ground pushed by DV m/s in [5 s, 5 s + one stride of θ_HT]), e.g.
    /// level,slope:5.7,slope:-5.7,rough:0.03,push:-1,push:1.5 (docs/learners.md).
    #[arg(long, value_name = "SET", conflicts_with_all = ["terrain", "slope", "slope_start", "incline"])]
    terrains: Option<String>,
    /// Continue the run saved in this folder (bit-identically); writes there.
    #[arg(long, conflicts_with_all = ["from", "learner", "terrains", "terrain", "slope", "slope_start", "incline", "angles_from", "u0", "leg_offsets", "dt", "knee_stop", "fall_height", "fall_thigh_angle", "variance", "out", "force"])]
    resume: Option<PathBuf>,
    /// Replace the run already saved in --out (else train refuses to).
    #[arg(long)]
    force: bool,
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
    /// The learner: cma-es (CMA-ES over θ1..θ8, the fastest), nac (the episodic natural
    /// actor-critic), or the paper's actor-critic as a preset (default, averaged-td,
    /// slow-td, slow-td-retrain) or a JSON file (LearnerParams, or {"cma_es": {...}} or
    /// {"nac": {...}}; members left out keep their defaults) [default: cma-es, as in Python
    /// and the page]. A name wins over a file of that name.
    #[arg(long, value_name = "NAME|FILE")]
    learner: Option<String>,
    /// With --learner cma-es: search θ1..θ8 only (feedback) or also the CPG's u0, torque
    /// gains and weights (feedback-and-cpg).
    #[arg(long, value_enum)]
    search: Option<SearchArg>,
    /// With --learner cma-es: what a walk scores beyond walking time.
    #[arg(long, value_enum)]
    objective: Option<ObjectiveArg>,
    /// Train from a θ file's θ in this command's model even where the file is from another
    /// (a checkpoint's, best.json's or tested.json's model). Without it that is refused,
    /// naming the options that give the file's model; the terrain and the perturbation are
    /// the run's own and never compared.
    #[arg(long, conflicts_with = "resume")]
    other_model: bool,
    /// No progress bar (for logs).
    #[arg(long)]
    quiet: bool,
    /// The command line recorded in best.json [default: this process's].
    #[arg(skip)]
    pub(crate) command: Option<String>,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum SearchArg {
    Feedback,
    FeedbackAndCpg,
}

impl From<SearchArg> for SearchSpace {
    fn from(s: SearchArg) -> Self {
        match s {
            SearchArg::Feedback => SearchSpace::Feedback,
            SearchArg::FeedbackAndCpg => SearchSpace::FeedbackAndCpg,
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ObjectiveArg {
    Walk,
    Speed,
    CostOfTransport,
}

impl From<ObjectiveArg> for Objective {
    fn from(o: ObjectiveArg) -> Self {
        match o {
            ObjectiveArg::Walk => Objective::Walk,
            ObjectiveArg::Speed => Objective::Speed,
            ObjectiveArg::CostOfTransport => Objective::CostOfTransport,
        }
    }
}

const CURVE_HEADER: &str = "episode,phase,steps,fell,mean_cost,mean_critic,td_variance,average_cost,theta_1,theta_2,theta_3,theta_4,theta_5,theta_6,theta_7,theta_8,theta_9";

pub fn run(args: TrainArgs) -> Result<(), String> {
    at_least_one("--checkpoint-every", args.checkpoint_every)?;
    at_least_one("--best-window", args.best_window as u64)?;
    let (mut learner, out) = match &args.resume {
        Some(dir) => (read_learner(&dir.join("checkpoint.json"))?, dir.clone()),
        None => {
            let saved = args.out.join("checkpoint.json");
            if saved.exists() && !args.force {
                return Err(format!(
                    "--out {}: holds a run ({}); --resume {} continues it, --force replaces it",
                    args.out.display(),
                    saved.display(),
                    args.out.display()
                ));
            }
            (new_learner(&args)?, args.out.clone())
        }
    };
    // A resumed run keeps the command that started it.
    let command = match (&args.command, &args.resume) {
        (Some(c), _) => c.clone(),
        (None, Some(dir)) => started_by(&dir.join("best.json")).unwrap_or_else(process_command),
        (None, None) => process_command(),
    };
    if args.reset_critic {
        learner
            .reset_critic()
            .map_err(|e| format!("--reset-critic: {e}"))?;
    }
    let budget =
        Budget::new(learner.as_ref(), args.episodes).map_err(|e| format!("--episodes: {e}"))?;
    fs::create_dir_all(&out).map_err(|e| format!("--out {}: {e}", out.display()))?;
    let curve_path = out.join("curve.csv");
    let mut history = Curve::load(&curve_path, learner.as_ref())?;
    let mut curve = history.open(&curve_path)?;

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
    let save = |learner: &dyn Learner, curve: &mut fs::File, history: &Curve| {
        save(learner, &out, curve, history, args.best_window, &command)
    };
    let mut recent: VecDeque<EpisodeRecord> = VecDeque::new();
    let started = std::time::Instant::now();
    let first_episode = learner.episodes();
    let mut since_checkpoint = 0;
    let mut iterations = 0u64;
    while budget.goes_on(learner.as_ref()) {
        if interrupted.load(Ordering::SeqCst) {
            save(learner.as_ref(), &mut curve, &history)?;
            bar.abandon_with_message("interrupted: checkpoint written");
            return Err(format!(
                "interrupted after {} episodes; resume with --resume {}",
                learner.episodes(),
                out.display()
            ));
        }
        let before = learner.episodes();
        let row = learner.iterate().map_err(|e| e.to_string())?;
        let text = history.push(&row);
        writeln!(curve, "{text}").map_err(|e| format!("{}: {e}", curve_path.display()))?;
        match &row {
            CurveRow::Episode(record) => {
                recent.push_back(*record);
                if recent.len() > 100 {
                    recent.pop_front();
                }
                if iterations.is_multiple_of(20) {
                    let n = recent.len() as f64;
                    let steps = recent.iter().map(|r| r.steps as f64).sum::<f64>() / n;
                    let cost = recent.iter().map(|r| r.mean_cost).sum::<f64>() / n;
                    bar.set_message(format!("steps to failure {steps:.0}  cost {cost:.4}"));
                }
            }
            CurveRow::Iteration(r) => bar.set_message(iteration_message(r)),
        }
        iterations += 1;
        let done = learner.episodes() - before;
        since_checkpoint += done;
        if since_checkpoint >= args.checkpoint_every {
            save(learner.as_ref(), &mut curve, &history)?;
            since_checkpoint = 0;
        }
        bar.inc(done);
    }
    bar.finish();
    save(learner.as_ref(), &mut curve, &history)?;
    let secs = started.elapsed().as_secs_f64();
    let run = learner.episodes() - first_episode;
    outln!(
        "trained {run} episodes in {secs:.1} s ({:.0} episodes/s); {} in total, {:.0} simulated s",
        run as f64 / secs,
        learner.episodes(),
        learner.simulated_s()
    );
    let recommended = learner.recommended().map_err(|e| e.to_string())?;
    if learner.finished() {
        outln!("stopped: {}", recommended.selected_by);
    }
    outln!("θ = {:?}", recommended.theta.0);
    outln!(
        "wrote {}/{{curve.csv,checkpoint.json,curve.svg{}}}",
        out.display(),
        if history.has_best(args.best_window) {
            ",best.json"
        } else {
            ""
        }
    );
    Ok(())
}

/// The progress bar's message after a batch: `generation 12 · best walk 8.4 s · check 20/20`.
fn iteration_message(r: &IterationRecord) -> String {
    let check = match r.check {
        Some([s, n]) => format!(" · check {s}/{n}"),
        None => String::new(),
    };
    format!(
        "iteration {} · best walk {:.1} s · mean {:.1} s{check}",
        r.iteration, r.best_walk_s, r.mean_walk_s
    )
}

fn new_learner(args: &TrainArgs) -> Result<Box<dyn Learner>, String> {
    let model = args.model.model(Some(&args.terrain))?;
    let choice = match args.learner.as_deref() {
        None => LearnerChoice::by_name(RECOMMENDED_LEARNER).expect("a learner's name"),
        Some(name) => match LearnerChoice::by_name(name) {
            Some(choice) => choice,
            None => read_learner_file(name)?,
        },
    };
    let choice = apply_search_options(choice, args)?;
    let (weights, file_variance) = if args.from == "random" {
        let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
        rng.set_stream(u64::MAX);
        (std::array::from_fn(|_| rng.random_range(-0.1..=0.1)), None)
    } else {
        let file = read_theta(&args.from).map_err(|e| e.replace("--theta", "--from"))?;
        if let Some(trained) = &file.model {
            let source = format!("--from {}", args.from);
            check_trained_model(&source, trained, &model, args.other_model, false)?;
        }
        (file.weights, file.variance)
    };
    let variance = args.variance.or(file_variance).unwrap_or(START_VARIANCE);
    let theta = Theta::new(weights, variance);
    theta
        .validate("--from/--variance")
        .map_err(|e| e.to_string())?;
    let read = |path: &str| std::fs::read_to_string(path);
    let terrains = args.terrains.as_deref();
    choice.start_over(model, &theta, args.seed, terrains, read, Naming::Cli)
}

/// `--search` and `--objective` set CMA-ES's; with another learner they are an error.
fn apply_search_options(choice: LearnerChoice, args: &TrainArgs) -> Result<LearnerChoice, String> {
    match choice {
        LearnerChoice::CmaEs(mut p) => {
            if let Some(s) = args.search {
                p.search = s.into();
            }
            if let Some(o) = args.objective {
                p.objective = o.into();
            }
            Ok(LearnerChoice::CmaEs(p))
        }
        other => {
            for (flag, given) in [
                ("--search", args.search.is_some()),
                ("--objective", args.objective.is_some()),
            ] {
                if given {
                    return Err(format!("{flag}: only --learner cma-es takes it"));
                }
            }
            Ok(other)
        }
    }
}

/// `--learner FILE`: JSON of the paper's learner's LearnerParams, or `{"cma_es": {...}}` or
/// `{"nac": {...}}` with CMA-ES's or the natural actor-critic's settings; members left out
/// keep their defaults. Validated; errors name the file and the member.
fn read_learner_file(path: &str) -> Result<LearnerChoice, String> {
    let text = fs::read_to_string(path).map_err(|e| {
        format!(
            "--learner {path}: not a learner (one of {}), and not a readable file: {e}",
            learner_names()
        )
    })?;
    LearnerChoice::from_json(&text).map_err(|e| format!("--learner {path}: {e}"))
}

/// Writes the checkpoint, best.json (the actor-critic's lowest-cost window, or the learner's
/// recommendation) and curve.svg.
fn save(
    learner: &dyn Learner,
    out: &Path,
    curve: &mut fs::File,
    history: &Curve,
    best_window: usize,
    command: &str,
) -> Result<(), String> {
    curve.sync_data().map_err(|e| format!("curve.csv: {e}"))?;
    write_atomic(
        &out.join("checkpoint.json"),
        learner.checkpoint_json().as_bytes(),
    )?;
    let run = serde_json::json!({
        "learner": learner.name(),
        "episodes": learner.episodes(),
        "simulated_s": learner.simulated_s(),
        "command": command,
    });
    let best = match history {
        Curve::Episodes(records) => lowest_cost_window(records, best_window).map(|best| {
            ThetaRecord::new(
                best.theta,
                TEST_VARIANCE,
                learner.model().clone(),
                "lowest pooled cost per step (eq. 21) over a window of consecutive episodes; θ after its last episode",
            )
            .with("episode", best.last_episode)
            .with("window_episodes", best.window)
            .with("cost_per_step", best.cost_per_step)
            .with("mean_steps_to_failure", best.mean_steps)
        }),
        Curve::Iterations(_) => {
            let r = learner.recommended().map_err(|e| e.to_string())?;
            Some(
                ThetaRecord::new(r.theta, r.theta.variance(), r.model, &r.selected_by)
                    .with("episode", learner.episodes()),
            )
        }
    };
    match best {
        Some(best) => {
            let text = best.with("run", run).to_json().map_err(|e| format!("best.json: {e}"))?;
            write_atomic(&out.join("best.json"), text.as_bytes())?;
        }
        None => crate::output::note(format_args!(
            "no best.json yet: the paper's learner picks the best {best_window} consecutive episodes (--best-window), and the run has {} so far",
            learner.episodes()
        )),
    }
    match history {
        Curve::Episodes(records) => plot_curve(&out.join("curve.svg"), records),
        Curve::Iterations(records) => plot_iterations(&out.join("curve.svg"), records),
    }
}

/// This process's command line.
fn process_command() -> String {
    let mut words = vec!["cpg-biped".to_string()];
    words.extend(std::env::args().skip(1));
    words.join(" ")
}

/// The command a run's best.json says started it.
fn started_by(best: &Path) -> Option<String> {
    let text = fs::read_to_string(best).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    Some(v["run"]["command"].as_str()?.to_string())
}

/// A run's learning curve as curve.csv holds it: episodes of the actor-critic, or the
/// batches of a batch learner.
enum Curve {
    Episodes(Vec<EpisodeRecord>),
    Iterations(Vec<IterationRecord>),
}

impl Curve {
    /// The rows of an existing curve up to the learner's episodes (rows past the checkpoint
    /// are from an interrupted stretch that the resumed run repeats).
    fn load(path: &Path, learner: &dyn Learner) -> Result<Curve, String> {
        let episodes = learner.episodes();
        let episodic = learner.name() == "actor-critic";
        if episodic {
            return load_curve(path, episodes).map(Curve::Episodes);
        }
        let mut out = Vec::new();
        if episodes > 0 && path.exists() {
            let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            for (n, line) in text.lines().enumerate().skip(1) {
                let r = parse_iteration_row(line).ok_or_else(|| {
                    format!("{}: line {} is not a curve row", path.display(), n + 1)
                })?;
                if r.episode > episodes {
                    break;
                }
                out.push(r);
            }
        }
        Ok(Curve::Iterations(out))
    }

    /// Rewrites curve.csv with these rows and opens it for appending.
    fn open(&self, path: &Path) -> Result<fs::File, String> {
        let mut text = String::new();
        match self {
            Curve::Episodes(records) => {
                text.push_str(CURVE_HEADER);
                text.push('\n');
                for r in records {
                    text.push_str(&curve_row(r));
                    text.push('\n');
                }
            }
            Curve::Iterations(records) => {
                text.push_str(ITERATION_HEADER);
                text.push('\n');
                for r in records {
                    text.push_str(&iteration_row(r));
                    text.push('\n');
                }
            }
        }
        write_atomic(path, text.as_bytes())?;
        fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Adds a row; returns its curve.csv line. The curve holds what curve.csv holds, so a
    /// resumed run, which reads it back, picks the same best window as an uninterrupted one.
    fn push(&mut self, row: &CurveRow) -> String {
        match (self, row) {
            (Curve::Episodes(records), CurveRow::Episode(r)) => {
                let text = curve_row(r);
                records.push(parse_curve_row(&text).expect("a row this function just wrote"));
                text
            }
            (Curve::Iterations(records), CurveRow::Iteration(r)) => {
                let text = iteration_row(r);
                records.push(parse_iteration_row(&text).expect("a row just written"));
                text
            }
            _ => unreachable!("a learner's rows are all of one kind"),
        }
    }

    /// Whether best.json is written (the actor-critic's once its first window is full).
    fn has_best(&self, best_window: usize) -> bool {
        match self {
            Curve::Episodes(records) => records.len() >= best_window,
            Curve::Iterations(_) => true,
        }
    }
}

/// θ1..θ8 after each row of a run's curve.csv, with the episodes so far (either layout).
pub(crate) fn thetas_along(path: &Path) -> Result<Vec<(u64, [f64; 8])>, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    // Both layouts of a batch learner's curve begin so (see ITERATION_HEADER).
    let iterations = text.starts_with("episode,simulated_s,iteration,");
    text.lines()
        .enumerate()
        .skip(1)
        .map(|(n, line)| {
            let row = if iterations {
                parse_iteration_row(line).map(|r| (r.episode, r.theta))
            } else {
                parse_curve_row(line).map(|r| (r.episode, r.theta))
            };
            row.map(|(e, t)| (e, t.0[..8].try_into().expect("eight")))
                .ok_or_else(|| format!("{}: line {} is not a curve row", path.display(), n + 1))
        })
        .collect()
}

/// The columns of a batch learner's curve.csv; a curve written before the last ten
/// (`check_mean_walk_s`, `best_theta_*`) were recorded still reads.
const ITERATION_HEADER: &str = "episode,simulated_s,iteration,mean_walk_s,best_walk_s,step_size,check_successes,check_trials,theta_1,theta_2,theta_3,theta_4,theta_5,theta_6,theta_7,theta_8,theta_9,check_mean_walk_s,best_theta_1,best_theta_2,best_theta_3,best_theta_4,best_theta_5,best_theta_6,best_theta_7,best_theta_8,best_theta_9";
/// Columns of curve.csv before `check_mean_walk_s` and `best_theta_*`.
const OLD_ITERATION_COLUMNS: usize = 17;

fn iteration_row(r: &IterationRecord) -> String {
    let (s, n) = match r.check {
        Some([s, n]) => (s.to_string(), n.to_string()),
        None => (String::new(), String::new()),
    };
    let mut row = format!(
        "{},{:.6},{},{:.6},{:.6},{:.9e},{s},{n}",
        r.episode, r.simulated_s, r.iteration, r.mean_walk_s, r.best_walk_s, r.step_size
    );
    for t in r.theta.0 {
        row.push_str(&format!(",{t:.9}"));
    }
    match r.check_mean_walk_s {
        Some(s) => row.push_str(&format!(",{s:.6}")),
        None => row.push(','),
    }
    match r.best_theta {
        Some(theta) => theta
            .0
            .iter()
            .for_each(|t| row.push_str(&format!(",{t:.9}"))),
        None => row.push_str(&",".repeat(9)),
    }
    row
}

fn parse_iteration_row(line: &str) -> Option<IterationRecord> {
    let f: Vec<&str> = line.split(',').collect();
    let columns = ITERATION_HEADER.split(',').count();
    if f.len() != columns && f.len() != OLD_ITERATION_COLUMNS {
        return None;
    }
    let num = |i: usize| f[i].parse::<f64>().ok();
    // An empty cell, or a curve without the column: none.
    let optional = |i: usize| match f.get(i) {
        None | Some(&"") => Some(None),
        Some(text) => text.parse::<f64>().ok().map(Some),
    };
    let best_theta = match optional(18)? {
        None => None,
        Some(first) => {
            let mut t = [first; 9];
            for (k, v) in t.iter_mut().enumerate().skip(1) {
                *v = num(18 + k)?;
            }
            Some(Theta(t))
        }
    };
    let check = match (f[6], f[7]) {
        ("", "") => None,
        (s, n) => Some([s.parse().ok()?, n.parse().ok()?]),
    };
    let mut theta = [0.0; 9];
    for (k, t) in theta.iter_mut().enumerate() {
        *t = num(8 + k)?;
    }
    Some(IterationRecord {
        episode: f[0].parse().ok()?,
        simulated_s: num(1)?,
        iteration: f[2].parse().ok()?,
        mean_walk_s: num(3)?,
        best_walk_s: num(4)?,
        step_size: num(5)?,
        check,
        check_mean_walk_s: optional(17)?,
        best_theta,
        theta: Theta(theta),
    })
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
