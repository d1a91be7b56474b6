//! The `cpg-biped` binary from outside: JSON summary, CSV rows, argument errors.

use std::process::Command;

fn cpg_biped(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cpg-biped"))
        .args(args)
        .output()
        .expect("run cpg-biped")
}

#[test]
fn simulate_json_is_one_object_with_the_gait() {
    let out = cpg_biped(&["simulate", "--duration", "20", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1, "{text}");
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    for key in [
        "fell",
        "fall_time_s",
        "fall_cause",
        "duration_s",
        "distance_m",
        "stride_period_s",
        "stride_length_m",
        "speed_mps",
        "mean_hip_height_m",
        "mean_cost",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    assert_eq!(v["fell"], false);
    assert!(v["fall_time_s"].is_null());
    assert!(v["distance_m"].as_f64().unwrap() > 20.0);
    let period = v["stride_period_s"].as_f64().unwrap();
    assert!((period - 1.126).abs() < 0.02, "{period}");
}

#[test]
fn simulate_reports_a_fall_uphill() {
    let v = cpg_biped_json(&["simulate", "--slope", "5.7", "--duration", "10", "--json"]);
    assert_eq!(v["fell"], true);
    let fall = v["fall_time_s"].as_f64().unwrap();
    assert!(fall < 10.0);
    // The summary describes the walk until the fall, whether or not the run goes on.
    let stopped = cpg_biped(&[
        "simulate",
        "--slope",
        "5.7",
        "--duration",
        "10",
        "--json",
        "--stop-on-fall",
    ]);
    let w: serde_json::Value = serde_json::from_slice(&stopped.stdout).unwrap();
    assert!((w["duration_s"].as_f64().unwrap() - fall).abs() < 0.011);
    assert_eq!(v["duration_s"], 10.0);
    for key in [
        "distance_m",
        "mean_hip_height_m",
        "mean_cost",
        "fall_time_s",
    ] {
        assert_eq!(v[key], w[key], "{key}");
    }
    let hip = v["mean_hip_height_m"].as_f64().unwrap();
    assert!(hip > 0.7 && hip < 1.1, "{hip}");
    let distance = v["distance_m"].as_f64().unwrap();
    assert!(distance > 1.0 && distance < 1.5 * fall, "{distance}");
}

#[test]
fn slope_start_moves_where_the_slope_begins() {
    let run = |extra: &[&str]| {
        let mut args = vec!["simulate", "--duration", "10", "--json"];
        args.extend_from_slice(extra);
        let out = cpg_biped(&args);
        assert!(out.status.success(), "{extra:?}");
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    // The summary echoes the terrain and the model; `gait` is the summary without them.
    let gait = |mut v: serde_json::Value| {
        let members = v.as_object_mut().unwrap();
        for key in [
            "slope_deg",
            "slope_start_m",
            "incline",
            "angles_from",
            "terrain",
            "model",
        ] {
            assert!(members.remove(key).is_some(), "{key} missing");
        }
        v
    };
    let level = run(&[]);
    assert_eq!(
        (
            &level["slope_deg"],
            &level["slope_start_m"],
            &level["incline"]
        ),
        (&0.0.into(), &0.5.into(), &false.into())
    );
    // Beyond the 10 s walk (≈ 13 m) the slope is never reached: the run is level ground's.
    let far = run(&["--slope", "5.7", "--slope-start", "30"]);
    assert_eq!(far["slope_start_m"], 30.0);
    assert_eq!(far["slope_deg"], 5.7);
    assert_eq!(gait(far), gait(level.clone()));
    // θ_HT falls at 2.9 s on a 5.7° up-slope from x = 0.5 m; from x = 4 m it meets it ≈ 3 s later.
    let near = run(&["--slope", "5.7"])["fall_time_s"].as_f64().unwrap();
    let later = run(&["--slope", "5.7", "--slope-start", "4"])["fall_time_s"]
        .as_f64()
        .unwrap();
    assert!(near < 3.5 && later > near + 2.0, "{near} {later}");
    // --incline tilts gravity instead: level at 0°, and θ_HT walks up 2.9° of it the 10 s
    // that it falls within on the height-profile slope.
    assert_eq!(level["angles_from"], serde_json::Value::Null);
    let flat_incline = run(&["--incline"]);
    assert_eq!(flat_incline["incline"], true);
    assert_eq!(flat_incline["angles_from"], "slope-normal");
    assert_eq!(flat_incline["slope_start_m"], serde_json::Value::Null);
    assert_eq!(gait(flat_incline), gait(level));
    let profile = run(&["--slope", "2.9"]);
    let incline = run(&["--slope", "2.9", "--incline"]);
    assert!(profile["fell"].as_bool().unwrap(), "{profile}");
    assert!(!incline["fell"].as_bool().unwrap(), "{incline}");
    assert!(incline["distance_m"].as_f64().unwrap() > 10.0, "{incline}");
}

#[test]
fn csv_has_one_row_per_control_step() {
    let dir = std::env::temp_dir().join(format!("cpg-biped-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let out = cpg_biped(&[
        "simulate",
        "--duration",
        "1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 101, "header + 100 control steps");
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(header.len(), 1 + 12 + 2 + 6 + 1);
    assert_eq!(header[0], "time_s");
    let last: Vec<f64> = lines[100].split(',').map(|s| s.parse().unwrap()).collect();
    assert!((last[0] - 1.0).abs() < 1e-9);
    assert!((last[1] - 1.4972).abs() < 1e-3, "x1 at 1 s = {}", last[1]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_arguments_name_the_argument_and_fail() {
    let cases: [(&[&str], &str); 29] = [
        (&["simulate", "--dt", "0.003"], "`--dt`: must divide"),
        (&["simulate", "--fall-height", "0"], "--fall-height"),
        (
            &["evaluate", "--fall-height", "nan", "--trials", "1"],
            "--fall-height",
        ),
        (
            &["evaluate", "--dt", "0", "--trials", "1"],
            "`--dt`: must be positive",
        ),
        (
            &["train", "--episodes", "1", "--knee-stop", "hard"],
            "--knee-stop",
        ),
        (&["simulate", "--theta", "1,2,3"], "--theta"),
        (&["simulate", "--theta", "1,2,3,4,5,6,7,x"], "theta_8"),
        (
            &["evaluate", "--theta", "1,2,3,4,5,6,7,x", "--trials", "1"],
            "theta_8",
        ),
        (
            &["evaluate", "--theta", "hx", "--trials", "1"],
            "--theta hx: expected a preset (ht, rl, rl-flat, rl-slope, zero)",
        ),
        (&["simulate", "--variance", "-1"], "theta_9"),
        (&["simulate", "--duration", "-2"], "--duration"),
        (&["simulate", "--knee-stop", "soft"], "--knee-stop"),
        (&["simulate", "--slope-start", "nan"], "--slope-start"),
        (
            &["evaluate", "--slope-start", "inf", "--trials", "1"],
            "--slope-start",
        ),
        (
            &["train", "--episodes", "1", "--best-window", "0"],
            "--best-window",
        ),
        (&["evaluate", "--leg-offsets", "0.6,0"], "--leg-offsets"),
        (
            &["simulate", "--incline", "--slope-start", "2"],
            "--slope-start",
        ),
        (
            &[
                "train",
                "--resume",
                "runs/x",
                "--incline",
                "--episodes",
                "1",
            ],
            "--incline",
        ),
        (&["simulate", "--leg-offsets", "0.1"], "--leg-offsets"),
        (&["simulate", "--angles-from", "gravity"], "--incline"),
        (
            &["simulate", "--incline", "--angles-from", "up"],
            "--angles-from",
        ),
        (
            &["train", "--episodes", "1", "--learner", "avg"],
            "--learner avg",
        ),
        (&["evaluate", "--u0", "nan", "--trials", "1"], "--u0"),
        (&["train", "--episodes", "1", "--u0", "inf"], "--u0"),
        // One CMA-ES generation is 12 candidates × 2 walks: a run stops only between them.
        (
            &["train", "--learner", "cma-es", "--episodes", "23"],
            "--episodes: 23 is fewer than the 24 episodes of one cma-es iteration",
        ),
        (
            &[
                "train",
                "--resume",
                "runs/x",
                "--u0",
                "6",
                "--episodes",
                "1",
            ],
            "--u0",
        ),
        (
            &["evaluate", "--theta", "ht", "--fall-thigh-angle", "0"],
            "`--fall-thigh-angle`: must be positive",
        ),
        (
            &[
                "train",
                "--resume",
                "runs/x",
                "--fall-thigh-angle",
                "1.2",
                "--episodes",
                "1",
            ],
            "--fall-thigh-angle",
        ),
        (
            &[
                "train",
                "--resume",
                "runs/x",
                "--other-model",
                "--episodes",
                "1",
            ],
            "--other-model",
        ),
    ];
    for (args, needle) in cases {
        let out = cpg_biped(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle),
            "{args:?}: `{err}` does not name {needle}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cpg-biped-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `train` with `args`; a new run is the paper's learner from θ_HT with seed 0 unless `args`
/// say otherwise (the tests of that learner were written against those, once `train`'s
/// defaults).
fn train(args: &[&str]) {
    let mut all = vec!["train", "--quiet", "--checkpoint-every", "7"];
    if !args.contains(&"--resume") {
        for (flag, value) in [("--learner", "default"), ("--from", "ht"), ("--seed", "0")] {
            if !args.contains(&flag) {
                all.extend([flag, value]);
            }
        }
    }
    all.extend(args);
    let out = cpg_biped(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The JSON object `cpg-biped args` prints; the run must succeed.
fn cpg_biped_json(args: &[&str]) -> serde_json::Value {
    let out = cpg_biped(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The model stored by `train --episodes 2` with the model options `args`.
fn trained_model(name: &str, args: &[&str]) -> serde_json::Value {
    let dir = scratch(name);
    let out = ["--episodes", "2", "--out", dir.to_str().unwrap()];
    train(&[&out[..], args].concat());
    let checkpoint: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("checkpoint.json")).unwrap())
            .unwrap();
    std::fs::remove_dir_all(dir).unwrap();
    checkpoint["model"].clone()
}

#[test]
fn train_resume_is_bit_identical_and_writes_its_files() {
    let dir = scratch("resume");
    let (a, b) = (dir.join("a"), dir.join("b"));
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    train(&[
        "--from",
        "ht",
        "--episodes",
        "40",
        "--seed",
        "5",
        "--out",
        a,
        "--best-window",
        "10",
    ]);
    train(&[
        "--from",
        "ht",
        "--episodes",
        "15",
        "--seed",
        "5",
        "--out",
        b,
        "--best-window",
        "10",
    ]);
    train(&["--resume", b, "--episodes", "25", "--best-window", "10"]);
    let read = |d: &str, f: &str| std::fs::read_to_string(std::path::Path::new(d).join(f)).unwrap();
    let state = |d: &str| {
        let v: serde_json::Value = serde_json::from_str(&read(d, "checkpoint.json")).unwrap();
        v["state"].clone()
    };
    assert_eq!(state(a), state(b));
    assert_eq!(state(a)["episodes"], 40);
    assert_eq!(read(a, "curve.csv"), read(b, "curve.csv"));
    assert_eq!(read(a, "curve.csv").lines().count(), 41);
    assert!(read(a, "curve.svg").contains("<svg"));
    // best.json: the same after resuming but for the command that started each run, and
    // the lowest-cost window of curve.csv.
    let without_command = |d: &str| {
        let mut v: serde_json::Value = serde_json::from_str(&read(d, "best.json")).unwrap();
        let command = v["run"]["command"].take();
        (v, command.as_str().unwrap().to_string())
    };
    let ((best_a, command_a), (best_b, command_b)) = (without_command(a), without_command(b));
    assert_eq!(best_a, best_b);
    assert!(command_a.contains("--episodes 40") && command_a.ends_with("--best-window 10"));
    assert!(command_b.contains("--episodes 15") && !command_b.contains("--resume"));
    let best: serde_json::Value = serde_json::from_str(&read(a, "best.json")).unwrap();
    let rows: Vec<Vec<f64>> = read(a, "curve.csv")
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .enumerate()
                .map(|(i, f)| if i == 1 { 0.0 } else { f.parse().unwrap() })
                .collect()
        })
        .collect();
    let pooled = |end: usize| {
        let w = &rows[end - 10..end];
        w.iter().map(|r| r[4] * r[2]).sum::<f64>() / w.iter().map(|r| r[2]).sum::<f64>()
    };
    let lowest = (10..=40).map(pooled).fold(f64::INFINITY, f64::min);
    let episode = best["episode"].as_u64().unwrap() as usize;
    assert!((pooled(episode) - lowest).abs() < 1e-12);
    assert!((best["cost_per_step"].as_f64().unwrap() - lowest).abs() < 1e-12);
    let theta: Vec<f64> = serde_json::from_value(best["theta"].clone()).unwrap();
    assert_eq!(theta, rows[episode - 1][8..17]);
    let best_path = std::path::Path::new(a).join("best.json");
    let tested = evaluate_briefly(best_path.to_str().unwrap());
    assert_eq!(tested["theta"][0].as_f64().unwrap(), theta[0]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn train_learner_takes_a_preset_name_or_a_file() {
    let dir = scratch("learner");
    let (preset, file) = (dir.join("preset"), dir.join("file"));
    let learner_file = dir.join("learner.json");
    std::fs::write(&learner_file, r#"{"critic_warmup_episodes": 2}"#).unwrap();
    let run = |out: &std::path::Path, learner: &str| {
        let (out, learner) = (out.to_str().unwrap(), learner);
        train(&[
            "--from",
            "ht",
            "--episodes",
            "3",
            "--out",
            out,
            "--learner",
            learner,
        ]);
        let text = std::fs::read_to_string(out.to_string() + "/checkpoint.json").unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["learner"].clone()
    };
    let averaged = run(&preset, "averaged-td");
    assert_eq!(averaged["critic_averaging_episodes"], 4000);
    assert_eq!(averaged["critic_warmup_episodes"], 4000);
    assert_eq!(averaged["trace_decay"], 0.99);
    let from_file = run(&file, learner_file.to_str().unwrap());
    assert_eq!(from_file["critic_warmup_episodes"], 2);
    assert_eq!(from_file["critic_averaging_episodes"], 0);
    std::fs::remove_dir_all(&dir).ok();
}

/// `evaluate --theta THETA` over 2 trials of 1 s; asserts success and returns the JSON.
fn evaluate_briefly(theta: &str) -> serde_json::Value {
    cpg_biped_json(&[
        "evaluate", "--theta", theta, "--trials", "2", "--limit", "1", "--json",
    ])
}

#[test]
fn corrupt_or_truncated_checkpoint_is_refused_and_kept() {
    let dir = scratch("corrupt");
    let run = dir.join("run");
    let run_s = run.to_str().unwrap();
    train(&["--from", "ht", "--episodes", "3", "--out", run_s]);
    let ck = run.join("checkpoint.json");
    let full = std::fs::read_to_string(&ck).unwrap();
    for broken in [
        &full[..full.len() / 2],
        "{\"format\": \"something else\"}",
        "",
    ] {
        std::fs::write(&ck, broken).unwrap();
        let out = cpg_biped(&["train", "--quiet", "--resume", run_s, "--episodes", "2"]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("checkpoint.json"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(
            std::fs::read_to_string(&ck).unwrap(),
            broken,
            "the checkpoint was touched"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn leg_offsets_move_the_initial_posture() {
    // θ_RL^flat walks from a start with the legs turned forward (docs/results.md §2.2) far more
    // often than from Taga's posture.
    let successes = |extra: &[&str]| {
        let args = [
            &["evaluate", "--theta", "rl-flat", "--trials", "20", "--json"],
            extra,
        ]
        .concat();
        let v = cpg_biped_json(&args);
        v["successes"].as_u64().unwrap()
    };
    let (taga, turned) = (successes(&[]), successes(&["--leg-offsets=-0.08,-0.04"]));
    assert!(turned >= taga + 6, "{taga} -> {turned}");
    // The posture itself: the first CSV row has the turned legs and the hip lowered so the
    // lower ankle (now the left one) keeps the right ankle's clearance of Taga's posture.
    let dir = scratch("legs");
    let row = |extra: &[&str], name: &str| {
        let csv = dir.join(name);
        let args = [
            &[
                "simulate",
                "--duration",
                "0.01",
                "--csv",
                csv.to_str().unwrap(),
            ],
            extra,
        ]
        .concat();
        assert!(cpg_biped(&args).status.success());
        let text = std::fs::read_to_string(csv).unwrap();
        let fields: Vec<f64> = text
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect();
        fields
    };
    let (a, b) = (
        row(&[], "a.csv"),
        row(&["--leg-offsets=-0.08,-0.04"], "b.csv"),
    );
    // a2 (column 3) and a3 after one control step: within a few mrad of the offsets.
    assert!((b[3] - a[3] + 0.08).abs() < 5e-3, "{} {}", a[3], b[3]);
    assert!((b[4] - a[4] + 0.04).abs() < 5e-3, "{} {}", a[4], b[4]);
    let (pi, leg) = (std::f64::consts::PI, 1.1f64);
    let turned_lowest = (0.45 * pi - 0.08).sin().max((0.57 * pi - 0.04).sin());
    let expected_drop = leg * ((0.45 * pi).sin() - turned_lowest);
    assert!(
        (a[2] - b[2] - expected_drop).abs() < 2e-3,
        "{} {}",
        a[2],
        b[2]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn evaluate_along_a_run_writes_its_longest_walker() {
    let dir = scratch("along");
    let run = dir.join("run");
    let run_str = run.to_str().unwrap();
    // From θ_RL^flat with a wide policy the three θ tested walk 2.92, 2.90 and 2.90 s.
    train(&[
        "--from",
        "rl-flat",
        "--variance",
        "0.3",
        "--episodes",
        "50",
        "--seed",
        "3",
        "--out",
        run_str,
    ]);
    // The screen: every 20 episodes and the last, 3 trials of 3 s, seed 11; `extra` adds flags.
    let screen = |extra: &[&str]| -> serde_json::Value {
        let base = [
            "evaluate", "--along", run_str, "--every", "20", "--json", "--trials", "3", "--limit",
            "3", "--seed", "11",
        ];
        let out = cpg_biped(&[base.as_slice(), extra].concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        // The finalists' stage says first how long it can take: k × 3 trials × 4 s.
        if let Some(i) = extra.iter().position(|a| *a == "--finalists") {
            let k: u64 = extra[i + 1].parse().unwrap();
            let note = format!(
                "3 trials each of up to 4 s: at most {} s of walking",
                12 * k
            );
            assert!(err.contains(&note), "`{err}` lacks `{note}`");
        }
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = screen(&[]);
    let screened = v["screened"].as_array().unwrap();
    let episodes: Vec<u64> = screened
        .iter()
        .map(|s| s["episode"].as_u64().unwrap())
        .collect();
    assert_eq!(episodes, [20, 40, 50], "every 20th episode and the last");
    let times: Vec<f64> = screened
        .iter()
        .map(|s| s["mean_walk_time_s"].as_f64().unwrap())
        .collect();
    let longest = times.iter().cloned().fold(f64::MIN, f64::max);
    let first_longest = episodes[times.iter().position(|&t| t == longest).unwrap()];
    let tested: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("tested.json")).unwrap()).unwrap();
    assert_eq!(tested, v["tested"]);
    assert_eq!(tested["episode"].as_u64().unwrap(), first_longest);
    assert_eq!(tested["mean_walk_time_s"].as_f64().unwrap(), longest);
    // Its θ1..θ8 are the curve's after that episode, its θ9 the test's.
    let curve = std::fs::read_to_string(run.join("curve.csv")).unwrap();
    let row: Vec<f64> = curve
        .lines()
        .find(|l| l.starts_with(&format!("{first_longest},")))
        .unwrap()
        .split(',')
        .skip(8)
        .map(|x| x.parse().unwrap())
        .collect();
    let theta: Vec<f64> = tested["theta"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(theta[..8], row[..8]);
    assert_eq!(theta[8], 0.01);
    // Testing tested.json alone gives the same walking time.
    let tested_path = run.join("tested.json");
    let walk_time = |limit: &str, seed: &str| -> f64 {
        let v = cpg_biped_json(&[
            "evaluate",
            "--theta",
            tested_path.to_str().unwrap(),
            "--trials",
            "3",
            "--limit",
            limit,
            "--seed",
            seed,
            "--json",
        ]);
        v["mean_walk_time_s"].as_f64().unwrap()
    };
    assert_eq!(walk_time("3", "11"), longest);
    // With two finalists: the screen's two longest (ties: the earlier) are tested again with
    // their own limit and seed, and the longer of those is picked.
    let with_finalists =
        |k: &str| screen(&["--finalists", k, "--final-limit", "4", "--final-seed", "12"]);
    let finals = with_finalists("2");
    assert_eq!(finals["screened"], v["screened"], "the same screen");
    let mut ranked: Vec<usize> = (0..episodes.len()).collect();
    ranked.sort_by(|&a, &b| times[b].total_cmp(&times[a]));
    let mut expected: Vec<u64> = ranked[..2].iter().map(|&k| episodes[k]).collect();
    expected.sort();
    let finalists = finals["finalists"].as_array().unwrap();
    let final_episodes: Vec<u64> = finalists
        .iter()
        .map(|s| s["episode"].as_u64().unwrap())
        .collect();
    assert_eq!(final_episodes, expected);
    let final_times: Vec<f64> = finalists
        .iter()
        .map(|s| s["mean_walk_time_s"].as_f64().unwrap())
        .collect();
    let final_best = if final_times[1] > final_times[0] {
        1
    } else {
        0
    };
    let tested: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&tested_path).unwrap()).unwrap();
    assert_eq!(tested, finals["tested"]);
    assert_eq!(tested["episode"].as_u64().unwrap(), expected[final_best]);
    assert_eq!(tested["limit_s"].as_f64().unwrap(), 4.0);
    assert_eq!(tested["seed"].as_u64().unwrap(), 12);
    assert_eq!(walk_time("4", "12"), final_times[final_best]);
    // One finalist: the screen's pick, tested again with the final limit and seed.
    let one = with_finalists("1");
    assert_eq!(one["tested"]["episode"].as_u64().unwrap(), first_longest);
    assert_eq!(one["tested"]["limit_s"].as_f64().unwrap(), 4.0);
    assert_eq!(
        walk_time("4", "12"),
        one["tested"]["mean_walk_time_s"].as_f64().unwrap()
    );
    // Errors name the argument.
    for (flag, bad_args) in [
        ("--finalists", ["--finalists", "0"].as_slice()),
        (
            "--final-limit",
            ["--finalists", "2", "--final-limit", "0"].as_slice(),
        ),
    ] {
        let bad = cpg_biped(&[["evaluate", "--along", run_str].as_slice(), bad_args].concat());
        assert!(!bad.status.success());
        let err = String::from_utf8_lossy(&bad.stderr);
        assert!(err.contains(&format!("{flag}: must be")), "{err}");
    }
    // --final-limit without --finalists would be ignored, so it is refused.
    let alone = cpg_biped(&["evaluate", "--along", run_str, "--final-limit", "4"]);
    assert!(!alone.status.success());
    assert!(String::from_utf8_lossy(&alone.stderr).contains("--finalists"));
    let missing = cpg_biped(&["evaluate", "--along", dir.join("none").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&missing.stderr).contains("--along"));
    let zero = cpg_biped(&["evaluate", "--along", run_str, "--every", "0"]);
    assert!(String::from_utf8_lossy(&zero.stderr).contains("--every"));
    let negative = cpg_biped(&["evaluate", "--along", run_str, "--variance", "-1"]);
    assert!(!negative.status.success());
    assert!(String::from_utf8_lossy(&negative.stderr).contains("--variance"));
    // A hand-edited curve with a NaN θ3 after episode 40 names that row, not --variance.
    let edited = dir.join("edited");
    std::fs::create_dir_all(&edited).unwrap();
    let nan_row: String = curve
        .lines()
        .map(|l| match l.strip_prefix("40,") {
            Some(_) => {
                let mut f: Vec<&str> = l.split(',').collect();
                f[10] = "NaN";
                f.join(",")
            }
            None => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(edited.join("curve.csv"), nan_row).unwrap();
    let bad = cpg_biped(&[
        "evaluate",
        "--along",
        edited.to_str().unwrap(),
        "--every",
        "20",
    ]);
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("curve.csv episode 40") && err.contains("theta_3"),
        "{err}"
    );
    assert!(!err.contains("--variance"), "{err}");
    assert!(!edited.join("tested.json").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn evaluate_json_counts_successes() {
    let v = cpg_biped_json(&[
        "evaluate", "--theta", "ht", "--trials", "6", "--limit", "3", "--json",
    ]);
    assert_eq!(v["trials"], 6);
    let s = v["successes"].as_u64().unwrap();
    assert!(s <= 6);
    let t = v["mean_walk_time_s"].as_f64().unwrap();
    assert!(t > 0.0 && t <= 3.0 + 1e-9);
    // θ may start with a negative number.
    let negative = evaluate_briefly("-0.5,1,1.5,1.5,3,1.5,3,1.5");
    assert_eq!(negative["theta"][0], -0.5);
    let bad = cpg_biped(&["evaluate", "--trials", "0"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--trials"));
}

/// `evaluate --table 1` runs θ_HT and θ_RL^flat on the paper's three terrains, as `evaluate
/// --theta` does one at a time, and counts its cells within ±10 of the paper's per 100 trials.
#[test]
fn evaluate_table_is_the_test_tasks_beside_the_papers_counts() {
    let brief = ["--trials", "8", "--limit", "4", "--json"];
    let table = cpg_biped_json(&[&["evaluate", "--table", "1"][..], &brief].concat());
    assert_eq!(table["learned"], "rl-flat");
    assert_eq!(table["tolerance"], 10);
    let rows = table["rows"].as_array().unwrap();
    let slopes: Vec<f64> = rows
        .iter()
        .map(|r| r["slope_deg"].as_f64().unwrap())
        .collect();
    assert_eq!(slopes, [0.0, 2.9, -2.9]);
    let paper: Vec<&serde_json::Value> = rows.iter().map(|r| &r["paper"]).collect();
    assert_eq!(
        paper,
        [
            &serde_json::json!([94, 96]),
            &serde_json::json!([17, 44]),
            &serde_json::json!([95, 95])
        ]
    );
    let mut within = 0;
    for row in rows {
        let slope = row["slope_deg"].to_string();
        for (k, theta) in ["ht", "rl-flat"].into_iter().enumerate() {
            let single = cpg_biped_json(
                &[
                    &["evaluate", "--theta", theta, "--slope", &slope][..],
                    &brief,
                ]
                .concat(),
            );
            let ours = row["ours"][k].as_u64().unwrap();
            assert_eq!(
                single["successes"].as_u64().unwrap(),
                ours,
                "{theta} on {slope}°"
            );
            let paper = row["paper"][k].as_u64().unwrap();
            within += usize::from((ours * 100).abs_diff(paper * 8) <= 10 * 8);
        }
    }
    assert_eq!(
        table["cells_within_tolerance"].as_u64().unwrap() as usize,
        within
    );
    let text = cpg_biped(&["evaluate", "--table", "1", "--trials", "8", "--limit", "4"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains(&format!(
            "cells within ±10 of the paper's (per 100 trials): {within} of 6"
        )),
        "{text}"
    );
}

/// `--u0` reaches the test task and the learner's model: θ_RL^flat climbs the 2.9° slope far
/// more often with the faster gait of u0 = 6 (docs/ablations.md §3.1).
#[test]
fn u0_sets_the_tonic_drive_of_evaluate_and_train() {
    let climb = |u0: &str| {
        let v = cpg_biped_json(&[
            "evaluate", "--theta", "rl-flat", "--slope", "2.9", "--trials", "40", "--u0", u0,
            "--json",
        ]);
        assert_eq!(v["u0"].as_f64(), Some(u0.parse().unwrap()));
        v["successes"].as_u64().unwrap()
    };
    let (default, faster) = (climb("5.5"), climb("6"));
    assert!(
        faster >= default + 6,
        "u0 5.5: {default} of 40, u0 6: {faster}"
    );
    let model = trained_model("u0", &["--u0", "6"]);
    assert_eq!(model["oscillator"]["u0"], 6.0);
}

/// `evaluate --json` of θ = 0 (4 trials of 5 s) with the options `extra`: its JSON and mean
/// fall time, θ = 0 falling in every trial.
fn theta_zero_falls(extra: &[&str]) -> (serde_json::Value, f64) {
    let base = [
        "evaluate", "--theta", "zero", "--trials", "4", "--limit", "5", "--json",
    ];
    let v = cpg_biped_json(&[&base[..], extra].concat());
    assert_eq!(v["successes"], 0, "θ = 0 does not walk 5 s");
    let time = v["mean_walk_time_s"].as_f64().unwrap();
    (v, time)
}

/// `--dt` and `--knee-stop` reach the test task and the learner's model: θ = 0 falls at a
/// different time with each (its fall time is counted in RK4 steps), and `train` stores both.
#[test]
fn dt_and_knee_stop_set_the_model_of_evaluate_and_train() {
    // The mean fall time with the options `extra`, which the JSON must name as `dt`, `stop`.
    let fall_time = |extra: &[&str], dt: f64, stop: &str| {
        let (v, time) = theta_zero_falls(extra);
        assert_eq!(v["dt_s"].as_f64(), Some(dt));
        assert_eq!(v["knee_stop"], stop);
        time
    };
    let default = fall_time(&[], 1e-4, "smooth");
    let fine = fall_time(&["--dt", "1e-5"], 1e-5, "smooth");
    let as_printed = fall_time(
        &["--dt", "1e-5", "--knee-stop", "as-printed"],
        1e-5,
        "as-printed",
    );
    assert!(
        default != fine && fine != as_printed && default != as_printed,
        "mean fall times {default}, {fine}, {as_printed} s"
    );
    let model = trained_model(
        "dt-knee-stop",
        &["--dt", "5e-5", "--knee-stop", "as-printed"],
    );
    assert_eq!(model["timing"]["dt"], 5e-5);
    assert_eq!(model["passive"]["knee_stop"], "as-printed");
}

/// `--fall-height` is where `evaluate` and `train` count a fall: θ = 0 falls sooner from a
/// higher one, the JSON names it, `train` stores it and `--resume` refuses it.
#[test]
fn fall_height_sets_where_evaluate_and_train_count_a_fall() {
    let fall_time = |height: f64| {
        let (v, time) = theta_zero_falls(&["--fall-height", &height.to_string()]);
        assert_eq!(v["fall_height_m"].as_f64(), Some(height));
        time
    };
    let (default, higher) = (fall_time(0.7), fall_time(0.9));
    assert!(
        higher < default - 0.05,
        "mean fall times {default} s (0.7 m), {higher} s (0.9 m)"
    );
    let model = trained_model("fall-height", &["--fall-height", "0.8"]);
    assert_eq!(model["fall"]["min_hip_height"], 0.8);
    let out = cpg_biped(&[
        "train",
        "--resume",
        "runs/x",
        "--fall-height",
        "0.8",
        "--episodes",
        "1",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--fall-height"));
}

/// `--fall-thigh-angle` counts legs windmilling round a held-up hip as a fall: without it
/// `evaluate` counts that θ as walking; the JSON names it, `train` stores it and the default
/// stores nothing.
#[test]
fn fall_thigh_angle_stops_a_windmill_counting_as_walking() {
    let windmill_theta = "--theta=-30,29,0.24,2.15,0.03,0.25,0.08,4.14";
    let windmill = |extra: &[&str]| {
        let base = [
            "evaluate",
            windmill_theta,
            "--trials",
            "8",
            "--limit",
            "5",
            "--json",
        ];
        cpg_biped_json(&[&base[..], extra].concat())
    };
    let (off, on) = (windmill(&[]), windmill(&["--fall-thigh-angle", "1.5"]));
    assert_eq!(off["fall_thigh_angle_rad"], serde_json::Value::Null);
    assert_eq!(on["fall_thigh_angle_rad"].as_f64(), Some(1.5));
    assert!(off["successes"].as_u64().unwrap() >= 4, "{off}");
    assert_eq!(on["successes"], 0, "{on}");
    assert!(on["mean_walk_time_s"].as_f64().unwrap() < 0.5, "{on}");

    let model = trained_model("thigh-angle", &["--fall-thigh-angle", "1.2"]);
    assert_eq!(model["fall"]["max_thigh_angle"], 1.2);
    let model = trained_model("no-thigh-angle", &[]);
    assert!(model["fall"].get("max_thigh_angle").is_none(), "{model}");
    // `simulate` says why a run fell.
    let cause = |args: &[&str]| {
        let v = cpg_biped_json(&[&["simulate", "--duration", "1", "--json"], args].concat());
        v["fall_cause"].clone()
    };
    assert_eq!(
        cause(&[windmill_theta, "--fall-thigh-angle", "1.5"]),
        "ThighOverturned"
    );
    assert_eq!(cause(&[windmill_theta]), serde_json::Value::Null);
    assert_eq!(cause(&["--theta", "zero"]), "HipTooLow");
    // A bad limit and `--resume` with it: `bad_arguments_name_the_argument_and_fail`.
}

/// A θ file from a run in another model (a checkpoint, best.json, tested.json, or `--along`'s
/// run) is refused by `evaluate` and `train --from`, naming the options that give its
/// model; with them, or with `--other-model`, it runs. The terrain and the perturbation are
/// the test's own.
#[test]
fn a_theta_file_is_tested_in_its_own_model_or_refused() {
    let dir = scratch("own-model");
    let run = dir.join("run");
    let run_str = run.to_str().unwrap();
    let own = [
        "--u0",
        "6",
        "--fall-thigh-angle",
        "1.5",
        "--leg-offsets=-0.08,-0.04",
    ];
    let base = ["--episodes", "3", "--best-window", "2", "--out", run_str];
    train(&[&base[..], &own].concat());
    let quick = ["--trials", "2", "--limit", "1", "--json"];
    let evaluate = |theta: &str, extra: &[&str]| {
        let args = [&["evaluate", "--theta", theta][..], &quick, extra].concat();
        cpg_biped(&args)
    };
    let refusal = |out: std::process::Output, source: &str| {
        assert!(!out.status.success(), "{source} was not refused");
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(
            err.contains(&format!("{source} is from another model: this command's with --u0 6 --fall-thigh-angle 1.5 --leg-offsets=-0.08,-0.04; give those options, "))
                && err.contains("or --other-model")
                && err.contains("--file-model") == source.starts_with("--theta"),
            "{err}"
        );
    };
    // A run that failed with `needle` in its error.
    let fails_with = |out: std::process::Output, needle: &str| {
        assert!(!out.status.success(), "{needle}: it ran");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{err}");
    };
    // A test that ran: its JSON and its stderr.
    let tested = |out: std::process::Output| {
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(out.status.success(), "{err}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (v, err)
    };
    for file in ["checkpoint.json", "best.json"] {
        let theta = run.join(file);
        let theta = theta.to_str().unwrap();
        refusal(evaluate(theta, &[]), &format!("--theta {theta}"));
        // The named options give its model; another slope and perturbation are the test's.
        let (v, _) = tested(evaluate(
            theta,
            &[&own[..], &["--slope", "2", "--perturbation", "0.05"]].concat(),
        ));
        assert_eq!(v["u0"], 6.0);
        // --other-model tests it in this command's model, and says so.
        let (v, note) = tested(evaluate(theta, &["--other-model"]));
        assert_eq!(v["u0"], 5.5);
        assert!(note.contains("note: --theta"), "{note}");
    }
    // Only the options that differ are named.
    fails_with(
        evaluate(
            run.join("best.json").to_str().unwrap(),
            &["--u0", "6", "--leg-offsets=-0.08,-0.04", "--dt", "5e-5"],
        ),
        "this command's with --dt 0.0001 --fall-thigh-angle 1.5; give",
    );
    // train --from: the same check.
    let checkpoint = run.join("checkpoint.json");
    let from = [
        "train",
        "--quiet",
        "--learner",
        "default",
        "--seed",
        "0",
        "--episodes",
        "1",
        "--from",
        checkpoint.to_str().unwrap(),
    ];
    let retrain = dir.join("retrain");
    let out_dir = ["--out", retrain.to_str().unwrap()];
    refusal(
        cpg_biped(&[&from[..], &out_dir].concat()),
        &format!("--from {}", checkpoint.display()),
    );
    assert!(cpg_biped(&[&from[..], &out_dir, &own].concat())
        .status
        .success());
    assert!(
        cpg_biped(&[&from[..], &out_dir, &["--other-model", "--force"]].concat())
            .status
            .success()
    );
    // That re-training is in docs/model.md's model: the options it lacks are named.
    fails_with(
        evaluate(retrain.join("checkpoint.json").to_str().unwrap(), &own),
        "this command's with --u0 5.5, without --fall-thigh-angle and --leg-offsets; give",
    );
    // --along: the run's checkpoint; its tested.json keeps the model it was tested in.
    let along = [
        "evaluate", "--along", run_str, "--trials", "2", "--limit", "1",
    ];
    refusal(
        cpg_biped(&along),
        &format!("--along {run_str} (its checkpoint.json)"),
    );
    assert!(cpg_biped(&[&along[..], &own].concat()).status.success());
    let tested_path = run.join("tested.json");
    let tested_model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&tested_path).unwrap()).unwrap();
    let trained_model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&checkpoint).unwrap()).unwrap();
    assert_eq!(tested_model["model"], trained_model["model"]);
    let tested_path = tested_path.to_str().unwrap();
    refusal(
        evaluate(tested_path, &[]),
        &format!("--theta {tested_path}"),
    );
    tested(evaluate(tested_path, &own));
    // simulate: the same check; the file's θ1..θ8 are what typing them gives.
    let checkpoint_str = checkpoint.to_str().unwrap();
    let simulate = ["simulate", "--duration", "1", "--json"];
    refusal(
        cpg_biped(&[&simulate[..], &["--theta", checkpoint_str]].concat()),
        &format!("--theta {checkpoint_str}"),
    );
    let weights: Vec<String> = trained_model["state"]["theta"].as_array().unwrap()[..8]
        .iter()
        .map(|w| w.as_f64().unwrap().to_string())
        .collect();
    let typed = format!("--theta={}", weights.join(","));
    assert_eq!(
        cpg_biped_json(&[&simulate[..], &["--theta", checkpoint_str], &own].concat()),
        cpg_biped_json(&[&simulate[..], &[typed.as_str()], &own].concat())
    );
    // A model no option makes: only --other-model runs it.
    let mut edited = trained_model.clone();
    edited["model"]["body"]["thigh_mass"] = 9.0.into();
    let edited_path = dir.join("edited.json");
    std::fs::write(&edited_path, edited.to_string()).unwrap();
    fails_with(
        evaluate(edited_path.to_str().unwrap(), &own),
        "this command's with another body, which no option sets; give --file-model to use the file's model, or --other-model",
    );
    // The page's θ file ("Save θ"): its model is checked too, and its members named.
    let page_path = dir.join("page.json");
    let page = serde_json::json!({"format": "cpg-biped-theta", "theta": [1.5, 1, 1.5, 1.5, 3, 1.5, 3, 1.5, 0.01],
        "u0": 6, "slope": 2.9, "posture": "custom", "leg_offsets": [-0.08, -0.04], "fall_height": 0.7,
        "fall_thigh_angle": 1.5});
    std::fs::write(&page_path, page.to_string()).unwrap();
    let page_str = page_path.to_str().unwrap();
    refusal(evaluate(page_str, &[]), &format!("--theta {page_str}"));
    let (v, _) = tested(evaluate(page_str, &own));
    assert_eq!(v["theta"][8], 0.01);
    let mut older = page.clone();
    older["u0"] = "fast".into();
    std::fs::write(&page_path, older.to_string()).unwrap();
    fails_with(evaluate(page_str, &own), "`u0`: invalid type");
    // A broken model member is an error naming the file and the member.
    let broken_path = dir.join("broken.json");
    let mut best: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("best.json")).unwrap()).unwrap();
    best["model"]["fall"]["min_hip_height"] = (-1.0).into();
    std::fs::write(&broken_path, best.to_string()).unwrap();
    fails_with(
        evaluate(broken_path.to_str().unwrap(), &own),
        &format!(
            "--theta {}: model: invalid parameter `fall.min_hip_height`",
            broken_path.display()
        ),
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ctrl_c_writes_a_checkpoint_that_resumes_bit_identically() {
    let dir = scratch("sigint");
    let run = dir.join("run");
    let run_s = run.to_str().unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_cpg-biped"))
        .args([
            "train",
            "--quiet",
            "--learner",
            "default",
            "--from",
            "ht",
            "--episodes",
            "100000",
            "--seed",
            "9",
            "--out",
            run_s,
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Let it run a few episodes, then interrupt it as Ctrl-C would.
    let curve = run.join("curve.csv");
    let started = std::time::Instant::now();
    while std::fs::read_to_string(&curve).map_or(0, |t| t.lines().count()) < 2 {
        assert!(started.elapsed().as_secs() < 60, "training did not start");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    std::thread::sleep(std::time::Duration::from_millis(300));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    assert!(!out.status.success(), "an interrupted run reports it");
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted"));
    let ck: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("checkpoint.json")).unwrap())
            .unwrap();
    let done = ck["state"]["episodes"].as_u64().unwrap();
    assert!(done >= 1);
    assert_eq!(
        std::fs::read_to_string(&curve).unwrap().lines().count() as u64,
        done + 1
    );
    // Resume to done + 5 and compare with one uninterrupted run of that length.
    train(&["--resume", run_s, "--episodes", "5"]);
    let whole = dir.join("whole");
    let total = (done + 5).to_string();
    train(&[
        "--from",
        "ht",
        "--episodes",
        &total,
        "--seed",
        "9",
        "--out",
        whole.to_str().unwrap(),
    ]);
    let state = |d: &std::path::Path| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("checkpoint.json")).unwrap())
                .unwrap();
        v["state"].clone()
    };
    assert_eq!(state(&run), state(&whole));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_closed_stdout_ends_quietly_instead_of_panicking() {
    // As in `cpg-biped evaluate … | head -0`: the reader is gone before the first line.
    let mut child = Command::new(env!("CARGO_BIN_EXE_cpg-biped"))
        .args(["evaluate", "--theta", "ht", "--trials", "2", "--limit", "1"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    assert!(
        out.status.success(),
        "status {:?}, stderr: {stderr}",
        out.status
    );
    assert!(stderr.is_empty(), "stderr: {stderr}");
}

/// CMA-ES and the natural actor-critic through `train`: best.json carries the θ9 to test
/// with and the run's command, `evaluate` tests with it, and `--resume` goes on.
#[test]
fn train_runs_the_new_learners_and_best_json_carries_its_test_variance() {
    let dir = scratch("new-learners");
    for (name, settings) in [
        (
            "cma-es",
            r#"{"cma_es": {"population": 4, "trials": 1, "episode_s": 2.0, "check_trials": 2, "check_s": 2.0}}"#,
        ),
        (
            "nac",
            r#"{"nac": {"batch": 10, "episode_s": 2.0, "check_trials": 2, "check_s": 2.0}}"#,
        ),
    ] {
        let file = dir.join(format!("{name}.json"));
        std::fs::write(&file, settings).unwrap();
        let out = dir.join(name);
        let out_s = out.to_str().unwrap();
        train(&[
            "--learner",
            file.to_str().unwrap(),
            "--from",
            "zero",
            "--episodes",
            "10",
            "--seed",
            "3",
            "--out",
            out_s,
        ]);
        let best: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("best.json")).unwrap()).unwrap();
        assert_eq!(best["test_variance"], 0.01, "{name}: {best}");
        assert_eq!(best["theta"][8], 0.01, "{name}");
        assert_eq!(best["run"]["learner"], name);
        let episodes = best["run"]["episodes"].as_u64().unwrap();
        assert!(episodes >= 10, "{name}: {episodes}");
        assert!(best["run"]["command"]
            .as_str()
            .unwrap()
            .contains("--seed 3"));
        let curve = std::fs::read_to_string(out.join("curve.csv")).unwrap();
        assert!(curve.starts_with("episode,simulated_s,"), "{curve}");
        let tested = evaluate_briefly(out.join("best.json").to_str().unwrap());
        assert_eq!(tested["theta"][8], 0.01);
        for i in 0..8 {
            assert_eq!(tested["theta"][i], best["theta"][i]);
        }
        // The checkpoint names its learner's format and resumes.
        let checkpoint = std::fs::read_to_string(out.join("checkpoint.json")).unwrap();
        assert!(checkpoint.contains(&format!("cpg-biped-{name}-checkpoint")));
        train(&["--resume", out_s, "--episodes", "10"]);
        let resumed: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("best.json")).unwrap()).unwrap();
        assert!(resumed["run"]["episodes"].as_u64().unwrap() >= episodes + 10);
        let rows = std::fs::read_to_string(out.join("curve.csv")).unwrap();
        let last: u64 = rows
            .lines()
            .last()
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(last, resumed["run"]["episodes"].as_u64().unwrap());
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A checkpoint of the paper's learner trains with its θ9 but is tested with the calibrated
/// 0.01, not its training variance.
#[test]
fn evaluate_tests_an_actor_critic_checkpoint_with_the_test_variance() {
    let dir = scratch("checkpoint-variance");
    let out = dir.join("run");
    train(&[
        "--from",
        "ht",
        "--episodes",
        "2",
        "--variance",
        "0.05",
        "--out",
        out.to_str().unwrap(),
    ]);
    let checkpoint = out.join("checkpoint.json");
    let text = std::fs::read_to_string(&checkpoint).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // θ9 learns from 0.05 in the run; the test uses 0.01 all the same.
    assert!(v["state"]["theta"][8].as_f64().unwrap() > 0.04, "{v}");
    let tested = evaluate_briefly(checkpoint.to_str().unwrap());
    assert_eq!(tested["theta"][8], 0.01);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_learner_names_files_and_options_are_refused_by_name() {
    let dir = scratch("bad-learners");
    let typo = dir.join("typo.json");
    std::fs::write(&typo, r#"{"cma_es": {"populaton": 4}}"#).unwrap();
    let small = dir.join("small.json");
    std::fs::write(&small, r#"{"nac": {"batch": 3}}"#).unwrap();
    let typo_s = typo.to_str().unwrap();
    let small_s = small.to_str().unwrap();
    for (args, needles) in [
        (
            vec!["train", "--episodes", "1", "--learner", "cma"],
            vec!["--learner cma", "cma-es"],
        ),
        (
            vec!["train", "--episodes", "1", "--learner", typo_s],
            vec![typo_s, "populaton"],
        ),
        (
            vec!["train", "--episodes", "1", "--learner", small_s],
            vec![small_s, "nac.batch"],
        ),
        (
            vec![
                "train",
                "--episodes",
                "1",
                "--learner",
                "nac",
                "--search",
                "feedback-and-cpg",
            ],
            vec!["--search"],
        ),
        (
            vec!["compare", "--task", "zero", "--learners", "cma-es,bogus"],
            vec!["--learners", "bogus"],
        ),
    ] {
        let out = cpg_biped(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: {err}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A benchmark run already tested is read back, not run again; read with another `--trials`
/// it is refused, naming the argument, instead of being labelled with the new count.
#[test]
fn compare_keeps_a_tested_run_and_refuses_other_trials() {
    let dir = scratch("compare-cache");
    let out = dir.to_str().unwrap();
    let compare = |trials: &str| {
        cpg_biped(&[
            "compare",
            "--task",
            "zero",
            "--learners",
            "cma-es",
            "--seeds",
            "1",
            "--episodes",
            "24",
            "--trials",
            trials,
            "--along-trials",
            "1",
            "--along-limit",
            "1",
            "--out",
            out,
        ])
    };
    let first = compare("2");
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let test_json = dir.join("zero/cma-es/seed-1/test.json");
    let tested = std::fs::read_to_string(&test_json).unwrap();
    let results = std::fs::read_to_string(dir.join("zero/results.csv")).unwrap();
    assert!(results.lines().nth(1).unwrap().ends_with(",2"), "{results}");
    // best.json keeps its record and gains the test, and reads back as a θ file.
    let best_path = dir.join("zero/cma-es/seed-1/best.json");
    let best: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&best_path).unwrap()).unwrap();
    assert_eq!(best["test"]["trials"], 2, "{best}");
    assert_eq!(best["test_variance"], 0.01, "{best}");
    assert!(best["run"]["episodes"].as_u64().unwrap() >= 24, "{best}");
    assert!(cpg_biped(&[
        "evaluate",
        "--theta",
        best_path.to_str().unwrap(),
        "--trials",
        "1",
        "--limit",
        "1"
    ])
    .status
    .success());
    // The same benchmark again: the run is read back and the tables are the same.
    std::fs::remove_file(dir.join("zero/cma-es/seed-1/best.json")).unwrap();
    let again = compare("2");
    assert!(again.status.success());
    assert!(
        !dir.join("zero/cma-es/seed-1/best.json").exists(),
        "the run was trained again"
    );
    assert_eq!(std::fs::read_to_string(&test_json).unwrap(), tested);
    assert_eq!(
        std::fs::read_to_string(dir.join("zero/results.csv")).unwrap(),
        results
    );
    let other = compare("3");
    let err = String::from_utf8_lossy(&other.stderr);
    assert!(!other.status.success());
    assert!(
        err.contains("--trials 3") && err.contains("tested with 2 trials"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `--terrain` and `--push` errors name the argument and the part of it that is wrong.
#[test]
fn bad_terrains_and_pushes_name_the_argument() {
    let missing = scratch("terrain-csv").join("none.csv");
    let missing = missing.to_str().unwrap();
    let cases: [(&[&str], &str); 12] = [
        (&["evaluate", "--terrain", "hills"], "--terrain"),
        (
            &[
                "train",
                "--episodes",
                "1",
                "--learner",
                "cma-es",
                "--terrains",
                "level,hills",
            ],
            "--terrains: `hills`: unknown terrain",
        ),
        (
            &[
                "train",
                "--episodes",
                "1",
                "--learner",
                "nac",
                "--terrains",
                "push:fast",
            ],
            "--terrains: `push:fast`: DV",
        ),
        (
            &[
                "train",
                "--episodes",
                "1",
                "--learner",
                "default",
                "--terrains",
                "level",
            ],
            "only the cma-es and nac learners take a terrain set",
        ),
        (&["evaluate", "--terrain", "rough:x"], "AMP_M"),
        (
            &["evaluate", "--terrain", "rough:0.9"],
            "AMP_M: must lie in",
        ),
        (&["simulate", "--terrain", "slope:60"], "--terrain"),
        (
            &["train", "--episodes", "1", "--terrain", "rough:0.01:0"],
            "SPACING_M",
        ),
        (&["evaluate", "--terrain", missing], "cannot read"),
        (
            &["evaluate", "--terrain", "level", "--slope", "2"],
            "--slope",
        ),
        (&["evaluate", "--push", "nan", "--trials", "1"], "`--push`"),
        (
            &["evaluate", "--push", "1", "--limit", "5", "--trials", "1"],
            "`--limit`",
        ),
    ];
    for (args, needle) in cases {
        let out = cpg_biped(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle),
            "{args:?}: `{err}` does not name {needle}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// `--terrain slope:DEG` is `--slope DEG`; rough ground, a CSV profile and a push each change
/// what a test finds, and say so in the JSON.
#[test]
fn terrains_and_pushes_reach_the_test() {
    let brief = ["evaluate", "--trials", "8", "--limit", "8", "--json"];
    let run = |extra: &[&str]| cpg_biped_json(&[&brief[..], extra].concat());
    let slope = run(&["--slope", "-2.9"]);
    let spec = run(&["--terrain", "slope:-2.9"]);
    assert_eq!(slope["successes"], spec["successes"]);
    assert_eq!(slope["mean_walk_time_s"], spec["mean_walk_time_s"]);
    assert_eq!(spec["terrain"], "slope:-2.9");
    let level = run(&[]);
    let rough = run(&["--terrain", "rough:0.03"]);
    assert_eq!(rough["terrain"], "rough:0.03:0.3:1");
    assert!(
        rough["mean_walk_time_s"].as_f64() < level["mean_walk_time_s"].as_f64(),
        "θ_HT stumbles on ±3 cm: {rough} against {level}"
    );
    // A step of 10 cm at x = 3 m, as a CSV profile: θ_HT cannot climb it.
    let dir = scratch("terrain-step");
    let csv = dir.join("step.csv");
    std::fs::write(&csv, "x,height\n0,0\n2.99,0\n3,0.1\n").unwrap();
    let step = run(&["--terrain", csv.to_str().unwrap()]);
    assert_eq!(step["successes"], 0, "{step}");
    let pushed = run(&["--push", "-1.5", "--push-window", "0.5"]);
    assert_eq!(pushed["push_mps"], -1.5);
    assert!(
        pushed["mean_walk_time_s"].as_f64() < level["mean_walk_time_s"].as_f64(),
        "{pushed}"
    );
}

/// The report's rows are `evaluate`'s: its slope rows equal `evaluate --slope`, its rough
/// rows `evaluate --terrain rough:A`, its push rows `evaluate --push`; it writes its figure.
#[test]
fn the_robustness_report_is_evaluate_row_by_row() {
    let dir = scratch("robustness");
    let figure = dir.join("robustness.svg");
    let report = cpg_biped_json(&[
        "robustness",
        "--trials",
        "4",
        "--limit",
        "7",
        "--seed",
        "3",
        "--json",
        "--figure",
        figure.to_str().unwrap(),
    ]);
    let rows = report["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 14);
    let evaluate = |extra: &[&str]| {
        let base = [
            "evaluate", "--trials", "4", "--limit", "7", "--seed", "3", "--json",
        ];
        cpg_biped_json(&[&base[..], extra].concat())
    };
    for (row, extra) in [
        (0, vec!["--slope", "0"]),
        (2, vec!["--slope", "-2.9"]),
        (3, vec!["--slope", "5.7"]),
        (7, vec!["--terrain", "rough:0.03"]),
    ] {
        let ours = &rows[row]["summary"];
        let theirs = evaluate(&extra);
        assert_eq!(ours["successes"], theirs["successes"], "{extra:?}");
        assert_eq!(
            ours["mean_walk_time_s"], theirs["mean_walk_time_s"],
            "{extra:?}"
        );
    }
    let push = &rows[10];
    assert_eq!(push["name"], "push -1 m/s");
    let window = push["push_window_s"].as_f64().unwrap();
    assert!((window - 1.126).abs() < 0.01, "θ_HT's stride: {window}");
    let theirs = evaluate(&["--push", "-1"]);
    assert_eq!(
        push["summary"]["mean_walk_time_s"],
        theirs["mean_walk_time_s"]
    );
    let svg = std::fs::read_to_string(&figure).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("rough ±3 cm"),
        "{svg:.200}"
    );
}

/// `stability --json` gives the multipliers as [re, im] pairs, largest first, their largest
/// modulus and whether two ε agree; a θ that falls is an error naming it.
#[test]
fn stability_reports_the_gaits_multipliers() {
    let v = cpg_biped_json(&["stability", "--theta", "ht", "--json"]);
    let multipliers = v["multipliers"].as_array().unwrap();
    assert_eq!(multipliers.len(), 47);
    let modulus = |m: &serde_json::Value| m[0].as_f64().unwrap().hypot(m[1].as_f64().unwrap());
    let largest = v["max_abs_multiplier"].as_f64().unwrap();
    assert_eq!(modulus(&multipliers[0]), largest);
    assert!(modulus(&multipliers[1]) <= largest);
    assert_eq!(v["converged"], true);
    let period = v["stride_period_s"].as_f64().unwrap();
    assert!((period - 1.126).abs() < 0.01, "{period}");
    let out = cpg_biped(&["stability", "--theta", "zero"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--theta zero: the walker falls within 20 s"),
        "{err}"
    );
}

/// `train` refuses to replace a saved run unless `--force`, and `--resume` refuses a
/// `--learner` (the checkpoint holds its own).
#[test]
fn train_keeps_a_saved_run_unless_forced() {
    let out = scratch("train-force");
    let dir = out.to_str().unwrap();
    let first = [
        "train",
        "--learner",
        "cma-es",
        "--from",
        "zero",
        "--episodes",
        "24",
        "--quiet",
        "--out",
        dir,
    ];
    assert!(cpg_biped(&first).status.success());
    let saved = std::fs::read_to_string(out.join("checkpoint.json")).unwrap();
    let again = cpg_biped(&[
        "train",
        "--learner",
        "nac",
        "--from",
        "zero",
        "--episodes",
        "2",
        "--quiet",
        "--out",
        dir,
    ]);
    assert!(!again.status.success());
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(
        err.contains("holds a run") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("checkpoint.json")).unwrap(),
        saved
    );
    let resumed = cpg_biped(&[
        "train",
        "--resume",
        dir,
        "--learner",
        "nac",
        "--episodes",
        "2",
    ]);
    assert!(!resumed.status.success());
    assert!(String::from_utf8_lossy(&resumed.stderr).contains("--learner"));
    let forced = [&first[..], &["--force", "--seed", "3"]].concat();
    assert!(cpg_biped(&forced).status.success());
    assert_ne!(
        std::fs::read_to_string(out.join("checkpoint.json")).unwrap(),
        saved
    );
}

/// A θ file's bad θ9 and a bad `--variance` are errors naming them.
#[test]
fn theta_files_and_variances_out_of_range_are_named() {
    let dir = scratch("theta-range");
    let file = dir.join("huge.json");
    std::fs::write(&file, r#"{"theta": [0, 0, 0, 0, 0, 0, 0, 0, 1e308]}"#).unwrap();
    let file = file.to_str().unwrap();
    for (args, needle) in [
        (
            vec!["evaluate", "--theta", file, "--trials", "1"],
            "theta[8]",
        ),
        (
            vec!["evaluate", "--variance", "nan", "--trials", "1"],
            "`--variance`: must be finite",
        ),
        (
            vec!["evaluate", "--variance", "20", "--trials", "1"],
            "`--variance`: the policy variance must lie in [0, 10]",
        ),
        (
            vec!["evaluate", "--slope", "95", "--trials", "1"],
            "`--slope`: must lie",
        ),
        (
            vec!["evaluate", "--dt", "0.003", "--trials", "1"],
            "`--dt`: must divide",
        ),
    ] {
        let out = cpg_biped(&args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// `evaluate --along` walks any learner's run: a CMA-ES curve of generations too.
#[test]
fn evaluate_along_takes_a_cma_es_run() {
    let out = scratch("along-cma-es");
    let dir = out.to_str().unwrap();
    let run = [
        "train",
        "--learner",
        "cma-es",
        "--from",
        "zero",
        "--episodes",
        "100",
        "--quiet",
        "--out",
        dir,
    ];
    assert!(cpg_biped(&run).status.success());
    let along = cpg_biped(&[
        "evaluate", "--along", dir, "--every", "50", "--trials", "2", "--limit", "2", "--json",
    ]);
    assert!(
        along.status.success(),
        "{}",
        String::from_utf8_lossy(&along.stderr)
    );
    let tested: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("tested.json")).unwrap()).unwrap();
    assert!(tested["episode"].as_u64().unwrap() >= 50, "{tested}");
}

/// `train`'s defaults are Python's and the page's: CMA-ES from θ = 0 with seed 1.
#[test]
fn train_defaults_to_cma_es_from_zero_with_seed_1() {
    let dir = scratch("train-defaults");
    let best = |out: &std::path::Path, extra: &[&str]| {
        let out_s = out.to_str().unwrap();
        let args = [
            &["train", "--episodes", "60", "--quiet", "--out", out_s][..],
            extra,
        ]
        .concat();
        assert!(cpg_biped(&args).status.success(), "{args:?}");
        let text = std::fs::read_to_string(out.join("best.json")).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap()
    };
    let defaults = best(&dir.join("defaults"), &[]);
    let explicit = best(
        &dir.join("explicit"),
        &["--learner", "cma-es", "--from", "zero", "--seed", "1"],
    );
    assert_eq!(defaults["theta"], explicit["theta"]);
    assert_eq!(defaults["run"]["learner"], "cma-es");
    let other = best(&dir.join("other"), &["--seed", "2"]);
    assert_ne!(defaults["theta"], other["theta"]);
}
