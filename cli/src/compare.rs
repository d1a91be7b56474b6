//! `cpg-biped compare`: the learners' benchmark. Every learner × seed is trained by `train`
//! (DIR/TASK/LEARNER/seed-N), its θ is tested at episode milestones along the run, and its
//! best.json is tested at the end. Writes DIR/TASK/results.csv (a row a run),
//! DIR/TASK/along.csv (a row a milestone), DIR/TASK/summary.md and DIR/TASK/comparison.svg.
//! A run whose test.json exists is not run again, so an interrupted benchmark resumes; read
//! with another `--trials` than it was tested with, it is refused.

use crate::files::{write_atomic, write_json_atomic};
use crate::train::{self, TrainArgs};
use clap::{Args, Parser, ValueEnum};
use cpg_biped_core::evaluate::{
    paper_table, run_test_task, TestTask, MIN_WALKING_SPEED, TEST_VARIANCE,
};
use cpg_biped_core::run::{simulate, RunConfig};
use cpg_biped_core::theta_file::ThetaRecord;
use cpg_biped_core::{ModelParams, Terrain, Theta};
use plotters::prelude::*;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Task {
    /// From θ = 0 on level ground; best.json tested in 100 trials of 1000 s.
    Zero,
    /// From θ_HT on the 5.7° up-slope; best.json tested on Table 2's terrains (level,
    /// ±5.7°), 100 trials of 20 s each.
    Slope,
}

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The task.
    #[arg(long, value_enum)]
    task: Task,
    /// Learners, comma-separated: cma-es, nac, or the paper's actor-critic presets.
    #[arg(long, value_delimiter = ',', default_value = "cma-es,nac,slow-td")]
    learners: Vec<String>,
    /// Seeds: `A-B` or a comma-separated list.
    #[arg(long, default_value = "1-10")]
    seeds: String,
    /// Episode budget of every run [default: cma-es 5000, nac 5000, the paper's learner
    /// 50,000 from zero and 15,000 on the slope, as in the paper].
    #[arg(long)]
    episodes: Option<u64>,
    /// Trials of each best.json's test.
    #[arg(long, allow_negative_numbers = true, default_value_t = 100)]
    trials: u32,
    /// Trials of each test along a run (its curve in the figure).
    #[arg(long, allow_negative_numbers = true, default_value_t = 10)]
    along_trials: u32,
    /// Time limit of the tests along a run, s [default: 100 from zero, 20 on the slope].
    #[arg(long)]
    along_limit: Option<f64>,
    /// Runs at a time (each also uses every core for its walks).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Output folder.
    #[arg(long, default_value = "runs/compare")]
    out: PathBuf,
}

/// `cpg-biped train` parsed from words, for a run's exact command.
#[derive(Parser)]
#[command(name = "cpg-biped train")]
struct TrainCommand {
    #[command(flatten)]
    args: TrainArgs,
}

/// The final test's terrains and the goal of a task.
struct TaskSpec {
    slope: f64,
    from: &'static str,
    /// (name, slope °) of the final test's terrains.
    terrains: Vec<(String, f64)>,
    limit: f64,
}

fn spec(task: Task) -> TaskSpec {
    match task {
        Task::Zero => TaskSpec {
            slope: 0.0,
            from: "zero",
            terrains: vec![("level".into(), 0.0)],
            limit: 1000.0,
        },
        Task::Slope => TaskSpec {
            slope: 5.7,
            from: "ht",
            terrains: paper_table(2)
                .expect("Table 2")
                .rows
                .iter()
                .map(|&(_, slope, _, _)| {
                    let name = match slope {
                        s if s > 0.0 => "up",
                        s if s < 0.0 => "down",
                        _ => "level",
                    };
                    (name.to_string(), slope)
                })
                .collect(),
            limit: 20.0,
        },
    }
}

/// The default budget of a learner on a task.
fn default_budget(learner: &str, task: Task) -> u64 {
    match (learner, task) {
        ("cma-es" | "nac", _) => 5000,
        (_, Task::Zero) => 50_000,
        (_, Task::Slope) => 15_000,
    }
}

/// Mean test walk, s, that the natural actor-critic's goal from zero asks for (issue 35: the
/// paper's 30.9 s in a tenth of its episodes).
const NAC_GOAL_MEAN_WALK_S: f64 = 30.0;

/// Whether a run's final test meets its learner's goal on the task. From zero: the natural
/// actor-critic a mean walk of 30 s, every other learner 95 of 100 at 1000 s; on the slope
/// 90 up and 95 on level ground and down. Every goal also asks for a walking speed of at
/// least `MIN_WALKING_SPEED`.
fn meets_goal(task: Task, r: &RunResult) -> bool {
    let per_100 = |s: u32| s as f64 * 100.0 / r.trials as f64;
    let test = match task {
        Task::Zero if r.learner == "nac" => r.mean_walk_s[0] >= NAC_GOAL_MEAN_WALK_S,
        Task::Zero => per_100(r.successes[0]) >= 95.0,
        Task::Slope => r
            .successes
            .iter()
            .zip(spec(task).terrains)
            .all(|(&s, (_, slope))| per_100(s) >= if slope > 0.0 { 90.0 } else { 95.0 }),
    };
    test && r.speed_mps >= MIN_WALKING_SPEED
}

fn parse_seeds(s: &str) -> Result<Vec<u64>, String> {
    let bad = || format!("--seeds: expected `A-B` or a comma-separated list, got `{s}`");
    if let Some((a, b)) = s.split_once('-') {
        let (a, b): (u64, u64) = (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        );
        if a > b {
            return Err(bad());
        }
        return Ok((a..=b).collect());
    }
    s.split(',')
        .map(|x| x.trim().parse().map_err(|_| bad()))
        .collect()
}

/// One run's results.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct RunResult {
    learner: String,
    seed: u64,
    episodes: u64,
    simulated_s: f64,
    wall_s: f64,
    /// Trials of the final test on each terrain.
    trials: u32,
    /// Successes per final-test terrain.
    successes: Vec<u32>,
    /// Mean walking time per final-test terrain, s.
    mean_walk_s: Vec<f64>,
    /// Hip speed over a 60 s walk from the perturbed posture (seed 1, the test variance),
    /// m/s: a θ that stands still passes the test task without walking.
    speed_mps: f64,
    goal: bool,
    /// (episodes, mean test walking time) along the run.
    along: Vec<(u64, f64)>,
}

pub fn run(args: CompareArgs) -> Result<(), String> {
    let seeds = parse_seeds(&args.seeds)?;
    crate::arg_checks::at_least_one("--trials", args.trials.into())?;
    crate::arg_checks::at_least_one("--along-trials", args.along_trials.into())?;
    crate::arg_checks::at_least_one("--jobs", args.jobs as u64)?;
    for l in &args.learners {
        if l != "cma-es"
            && l != "nac"
            && l.parse::<cpg_biped_core::learner::LearnerPreset>().is_err()
        {
            return Err(format!(
                "--learners: unknown learner `{l}` (expected one of {})",
                cpg_biped_core::learner::learner_names()
            ));
        }
    }
    let task_dir = args.out.join(match args.task {
        Task::Zero => "zero",
        Task::Slope => "slope",
    });
    fs::create_dir_all(&task_dir).map_err(|e| format!("--out {}: {e}", task_dir.display()))?;
    let jobs: Vec<(String, u64)> = args
        .learners
        .iter()
        .flat_map(|l| seeds.iter().map(move |&s| (l.clone(), s)))
        .collect();
    let next = AtomicUsize::new(0);
    let results = Mutex::new(vec![None; jobs.len()]);
    let first_error = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..args.jobs.min(jobs.len()) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= jobs.len() || first_error.lock().unwrap().is_some() {
                    break;
                }
                let (learner, seed) = &jobs[i];
                match run_one(&args, &task_dir, learner, *seed) {
                    Ok(r) => results.lock().unwrap()[i] = Some(r),
                    Err(e) => *first_error.lock().unwrap() = Some(e),
                }
            });
        }
    });
    if let Some(e) = first_error.into_inner().unwrap() {
        return Err(e);
    }
    let results: Vec<RunResult> = results
        .into_inner()
        .unwrap()
        .into_iter()
        .flatten()
        .collect();
    write_results(&task_dir, args.task, &results)?;
    let summary = summary(&args, &results);
    write_atomic(&task_dir.join("summary.md"), summary.as_bytes())?;
    outln!("{summary}");
    plot(&task_dir.join("comparison.svg"), &args, &results)?;
    outln!(
        "wrote {}/{{results.csv,along.csv,summary.md,comparison.svg}}",
        task_dir.display()
    );
    Ok(())
}

/// Trains, tests along the run and tests best.json; or reads test.json of a finished run.
fn run_one(
    args: &CompareArgs,
    task_dir: &Path,
    learner: &str,
    seed: u64,
) -> Result<RunResult, String> {
    let dir = task_dir.join(learner).join(format!("seed-{seed}"));
    let done = dir.join("test.json");
    if done.is_file() {
        let text = fs::read_to_string(&done).map_err(|e| format!("{}: {e}", done.display()))?;
        let mut r: RunResult = serde_json::from_str(&text)
            .map_err(|e| format!("{}: {e} (remove it to test the run again)", done.display()))?;
        if r.trials != args.trials {
            return Err(format!(
                "--trials {}: {} was tested with {} trials (pass --trials {}, or remove it to \
                 test the run again)",
                args.trials,
                done.display(),
                r.trials,
                r.trials
            ));
        }
        // The goal as this build judges it, whichever build tested the run.
        r.goal = meets_goal(args.task, &r);
        return Ok(r);
    }
    let s = spec(args.task);
    let budget = args.episodes.unwrap_or(default_budget(learner, args.task));
    let words = vec![
        "train".to_string(),
        "--learner".into(),
        learner.into(),
        "--from".into(),
        s.from.into(),
        "--episodes".into(),
        budget.to_string(),
        "--seed".into(),
        seed.to_string(),
        "--slope".into(),
        s.slope.to_string(),
        "--out".into(),
        dir.display().to_string(),
        "--quiet".into(),
    ];
    let command = format!("cpg-biped {}", words.join(" "));
    let mut train_args = TrainCommand::try_parse_from(&words)
        .map_err(|e| format!("{command}: {e}"))?
        .args;
    train_args.command = Some(command.clone());
    let _ = fs::remove_dir_all(&dir);
    let started = std::time::Instant::now();
    train::run(train_args).map_err(|e| format!("{command}: {e}"))?;
    let wall_s = started.elapsed().as_secs_f64();

    // best.json read once, as the record train wrote: θ, θ9 to test with, the model, the run.
    let best_path = dir.join("best.json");
    let best_text = fs::read_to_string(&best_path).map_err(|e| e.to_string())?;
    let record =
        ThetaRecord::from_json(&best_text).map_err(|e| format!("{}: {e}", best_path.display()))?;
    let model = record.model.clone();
    let weights = record.theta[..8].try_into().expect("nine numbers");
    let theta = Theta::new(weights, record.test_variance);
    let (mut successes, mut means) = (Vec::new(), Vec::new());
    for (_, slope) in &s.terrains {
        let m = with_slope(&model, *slope);
        let t = task(theta, args.trials, s.limit, 1);
        let r = run_test_task(&m, &t).map_err(|e| e.to_string())?;
        successes.push(r.successes);
        means.push(r.mean_walk_time_s);
    }
    let run = |member: &str| {
        record
            .about
            .get("run")
            .and_then(|r| r.get(member))
            .and_then(|v| v.as_f64())
            .ok_or_else(|| format!("{}: run.{member}: missing", best_path.display()))
    };
    let (episodes, simulated_s) = (run("episodes")? as u64, run("simulated_s")?);
    let along = test_along(args, &dir, &model, budget, episodes)?;
    let speed_mps = walking_speed(&model, theta)?;
    let mut result = RunResult {
        learner: learner.into(),
        seed,
        episodes,
        simulated_s,
        wall_s,
        trials: args.trials,
        goal: false,
        speed_mps,
        successes,
        mean_walk_s: means,
        along,
    };
    result.goal = meets_goal(args.task, &result);
    let tested = record.with(
        "test",
        serde_json::json!({
            "trials": args.trials,
            "limit_s": s.limit,
            "seed": 1,
            "terrains_deg": s.terrains.iter().map(|t| t.1).collect::<Vec<_>>(),
            "successes": result.successes,
            "mean_walk_time_s": result.mean_walk_s,
        }),
    );
    let text = tested.to_json().map_err(|e| e.to_string())?;
    write_atomic(&best_path, text.as_bytes())?;
    write_json_atomic(
        &done,
        &serde_json::to_value(&result).map_err(|e| e.to_string())?,
    )?;
    Ok(result)
}

/// Hip x travelled in 60 s of level walking per second (perturbed start, seed 1), m/s.
fn walking_speed(model: &ModelParams, theta: Theta) -> Result<f64, String> {
    let config = RunConfig {
        theta,
        seed: 1,
        perturb: true,
        duration_s: 60.0,
        stop_on_fall: true,
    };
    let level = with_slope(model, 0.0);
    let s = simulate(&level, &config).map_err(|e| e.to_string())?;
    Ok(s.distance_m / config.duration_s)
}

fn with_slope(model: &ModelParams, slope: f64) -> ModelParams {
    let mut m = model.clone();
    m.terrain = Terrain::slope_from(slope, cpg_biped_core::terrain::DEFAULT_SLOPE_START_X);
    m
}

fn task(theta: Theta, trials: u32, limit_s: f64, seed: u64) -> TestTask {
    TestTask {
        theta,
        trials,
        limit_s,
        seed,
        perturb: true,
        push: None,
    }
}

/// Milestones 50·2^k up to the budget, and the run's end: the θ of the last curve row at
/// or before each (a run that stopped keeps its last θ up to the budget), tested in the
/// training terrain with seed 2, so that it is not the final test's.
fn test_along(
    args: &CompareArgs,
    dir: &Path,
    model: &ModelParams,
    budget: u64,
    episodes: u64,
) -> Result<Vec<(u64, f64)>, String> {
    let limit = args.along_limit.unwrap_or(match args.task {
        Task::Zero => 100.0,
        Task::Slope => 20.0,
    });
    let thetas = train::thetas_along(&dir.join("curve.csv"))?;
    let mut milestones: Vec<u64> = std::iter::successors(Some(50u64), |m| Some(m * 2))
        .take_while(|&m| m < budget)
        .collect();
    milestones.push(budget);
    if episodes < budget && !milestones.contains(&episodes) {
        milestones.push(episodes);
        milestones.sort_unstable();
    }
    let mut out = Vec::new();
    for m in milestones {
        let Some(&(_, weights)) = thetas.iter().take_while(|(e, _)| *e <= m).last() else {
            continue;
        };
        let t = task(
            Theta::new(weights, TEST_VARIANCE),
            args.along_trials,
            limit,
            2,
        );
        let r = run_test_task(model, &t).map_err(|e| e.to_string())?;
        out.push((m, r.mean_walk_time_s));
    }
    Ok(out)
}

fn write_results(dir: &Path, task: Task, results: &[RunResult]) -> Result<(), String> {
    let terrains = spec(task).terrains;
    let mut csv = String::from("learner,seed,episodes,simulated_s,wall_s,speed_mps,goal");
    for (name, _) in &terrains {
        csv.push_str(&format!(",successes_{name},mean_walk_s_{name}"));
    }
    csv.push_str(",trials\n");
    let mut along = String::from("learner,seed,episode,mean_walk_s\n");
    for r in results {
        csv.push_str(&format!(
            "{},{},{},{:.1},{:.2},{:.3},{}",
            r.learner, r.seed, r.episodes, r.simulated_s, r.wall_s, r.speed_mps, r.goal as u8
        ));
        for (s, m) in r.successes.iter().zip(&r.mean_walk_s) {
            csv.push_str(&format!(",{s},{m:.2}"));
        }
        csv.push_str(&format!(",{}\n", r.trials));
        for (e, m) in &r.along {
            along.push_str(&format!("{},{},{e},{m:.3}\n", r.learner, r.seed));
        }
    }
    write_atomic(&dir.join("results.csv"), csv.as_bytes())?;
    write_atomic(&dir.join("along.csv"), along.as_bytes())
}

/// The median of sorted, non-empty `v`.
fn median(v: &[f64]) -> f64 {
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

/// Median and range of `v`, as `median (min–max)`.
fn median_range(v: &mut [f64], digits: usize) -> String {
    if v.is_empty() {
        return "—".into();
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let median = median(v);
    format!(
        "{median:.digits$} ({:.digits$}–{:.digits$})",
        v[0],
        v[n - 1]
    )
}

fn summary(args: &CompareArgs, results: &[RunResult]) -> String {
    let s = spec(args.task);
    let mut out = format!(
        "| learner | seeds reaching the goal | episodes | simulated s | wall s | speed m/s |{}\n|---|---|---|---|---|---|{}\n",
        s.terrains
            .iter()
            .map(|(n, _)| format!(" test {n}: successes of {}, mean walk s |", args.trials))
            .collect::<String>(),
        "---|".repeat(s.terrains.len())
    );
    for learner in &args.learners {
        let runs: Vec<&RunResult> = results.iter().filter(|r| &r.learner == learner).collect();
        let reached: Vec<&&RunResult> = runs.iter().filter(|r| r.goal).collect();
        let mut episodes: Vec<f64> = runs.iter().map(|r| r.episodes as f64).collect();
        let mut sim: Vec<f64> = runs.iter().map(|r| r.simulated_s).collect();
        let mut wall: Vec<f64> = runs.iter().map(|r| r.wall_s).collect();
        let mut speed: Vec<f64> = runs.iter().map(|r| r.speed_mps).collect();
        out.push_str(&format!(
            "| {learner} | {} of {} | {} | {} | {} | {} |",
            reached.len(),
            runs.len(),
            median_range(&mut episodes, 0),
            median_range(&mut sim, 0),
            median_range(&mut wall, 1),
            median_range(&mut speed, 2),
        ));
        for k in 0..s.terrains.len() {
            let mut succ: Vec<f64> = runs.iter().map(|r| r.successes[k] as f64).collect();
            let mut walk: Vec<f64> = runs.iter().map(|r| r.mean_walk_s[k]).collect();
            out.push_str(&format!(
                " {}; {} |",
                median_range(&mut succ, 0),
                median_range(&mut walk, 1)
            ));
        }
        out.push('\n');
    }
    out.push_str(&format!(
        "\nMedian (range) over seeds {}. Test: best.json, {} trials of {} s, seed 1, θ9 = its test variance.\n",
        args.seeds, args.trials, s.limit
    ));
    let goal = match args.task {
        Task::Zero => format!(
            "95 of 100 trials walk 1000 s (nac: a mean walk of at least {NAC_GOAL_MEAN_WALK_S} s)"
        ),
        Task::Slope => "90 of 100 trials up the slope, 95 on level ground and down it".into(),
    };
    out.push_str(&format!(
        "Goal: {goal}, at {MIN_WALKING_SPEED} m/s or faster.\n"
    ));
    out
}

/// comparison.svg: each learner's mean test walking time along its runs (median line,
/// min–max band over the seeds) against episodes, with the paper's point.
fn plot(path: &Path, args: &CompareArgs, results: &[RunResult]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let limit = args.along_limit.unwrap_or(match args.task {
        Task::Zero => 100.0,
        Task::Slope => 20.0,
    });
    let x_max = results
        .iter()
        .flat_map(|r| r.along.iter().map(|a| a.0))
        .max()
        .unwrap_or(100)
        .max(60_000) as f64;
    let tmp = path.with_extension("svg.tmp");
    {
        let root = SVGBackend::new(&tmp, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let title = match args.task {
            Task::Zero => "learning to walk from θ = 0",
            Task::Slope => "learning the 5.7° up-slope from θ_HT",
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((40f64..x_max).log_scale(), 0f64..limit * 1.05)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("episodes")
            .y_desc(format!(
                "mean test walking time, s ({} trials, limit {limit} s)",
                args.along_trials
            ))
            .x_label_formatter(&|x| format!("{x:.0}"))
            .draw()
            .map_err(|e| err(&e))?;
        for (i, learner) in args.learners.iter().enumerate() {
            let runs: Vec<&RunResult> = results.iter().filter(|r| &r.learner == learner).collect();
            let mut episodes: Vec<u64> = runs
                .iter()
                .flat_map(|r| r.along.iter().map(|a| a.0))
                .collect();
            episodes.sort_unstable();
            episodes.dedup();
            let mut band = Vec::new();
            for e in episodes {
                let mut v: Vec<f64> = runs
                    .iter()
                    .filter_map(|r| r.along.iter().find(|a| a.0 == e).map(|a| a.1))
                    .collect();
                if v.len() < runs.len() {
                    continue; // only milestones that every seed reached
                }
                v.sort_by(f64::total_cmp);
                band.push((e as f64, v[0], median(&v), v[v.len() - 1]));
            }
            let color = Palette99::pick(i).to_rgba();
            let mut area: Vec<(f64, f64)> = band.iter().map(|b| (b.0, b.3)).collect();
            area.extend(band.iter().rev().map(|b| (b.0, b.1)));
            chart
                .draw_series(std::iter::once(Polygon::new(
                    area,
                    color.mix(0.15).filled(),
                )))
                .map_err(|e| err(&e))?;
            chart
                .draw_series(LineSeries::new(
                    band.iter().map(|b| (b.0, b.2)),
                    color.stroke_width(2),
                ))
                .map_err(|e| err(&e))?
                .label(format!("{learner} (median, range of {} seeds)", runs.len()))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
                });
        }
        if args.task == Task::Zero {
            chart
                .draw_series(std::iter::once(Circle::new(
                    (50_000.0, 30.9),
                    6,
                    BLACK.filled(),
                )))
                .map_err(|e| err(&e))?
                .label("the paper: 30.9 s after 50,000 episodes")
                .legend(|(x, y)| Circle::new((x + 8, y), 4, BLACK.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    fs::rename(&tmp, path).map_err(|e| err(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_parse_as_a_range_or_a_list() {
        assert_eq!(parse_seeds("1-3").unwrap(), [1, 2, 3]);
        assert_eq!(parse_seeds("4, 7").unwrap(), [4, 7]);
        assert!(parse_seeds("3-1").unwrap_err().contains("--seeds"));
        assert!(parse_seeds("x").unwrap_err().contains("--seeds"));
    }

    #[test]
    fn goals_are_per_100_trials_per_terrain_and_per_learner() {
        let run =
            |learner: &str, trials, successes: Vec<u32>, mean_walk_s: Vec<f64>, speed| RunResult {
                learner: learner.into(),
                seed: 1,
                episodes: 0,
                simulated_s: 0.0,
                wall_s: 0.0,
                trials,
                successes,
                mean_walk_s,
                speed_mps: speed,
                goal: false,
                along: vec![],
            };
        let zero =
            |learner, trials, s: u32, mean: f64| run(learner, trials, vec![s], vec![mean], 1.0);
        assert!(meets_goal(Task::Zero, &zero("cma-es", 100, 95, 990.0)));
        assert!(!meets_goal(Task::Zero, &zero("cma-es", 100, 94, 990.0)));
        assert!(meets_goal(Task::Zero, &zero("cma-es", 20, 19, 990.0)));
        // The natural actor-critic's goal from zero is a mean walk of 30 s.
        assert!(meets_goal(Task::Zero, &zero("nac", 100, 0, 30.0)));
        assert!(!meets_goal(Task::Zero, &zero("nac", 100, 90, 29.9)));
        // Every goal asks for walking speed: a θ that stands still walks the test.
        let standing = run("cma-es", 100, vec![100], vec![1000.0], 0.1);
        assert!(!meets_goal(Task::Zero, &standing));
        // Slope: level 95, up 90, down 95 (Table 2's order).
        let slope = |learner, s: [u32; 3]| run(learner, 100, s.to_vec(), vec![20.0; 3], 1.0);
        assert!(meets_goal(Task::Slope, &slope("nac", [95, 90, 95])));
        assert!(!meets_goal(Task::Slope, &slope("cma-es", [95, 89, 95])));
        assert!(!meets_goal(Task::Slope, &slope("cma-es", [94, 100, 100])));
    }

    #[test]
    fn median_and_range() {
        assert_eq!(median_range(&mut [3.0, 1.0, 2.0], 0), "2 (1–3)");
        assert_eq!(median_range(&mut [4.0, 1.0, 2.0, 3.0], 1), "2.5 (1.0–4.0)");
        assert_eq!(median_range(&mut [], 1), "—");
    }
}
