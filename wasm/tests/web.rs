#![cfg(target_arch = "wasm32")]
//! wasm-bindgen tests of the bindings (run in Node by wasm-bindgen-test-runner).

use cpg_biped_core::best_window::lowest_cost_window;
use cpg_biped_core::golden::{ht_5s_trajectory, to_hex_json};
use cpg_biped_core::learner::cma_es::{CmaEs, CmaEsParams};
use cpg_biped_core::learner::natural_ac::{NacParams, NaturalActorCritic};
use cpg_biped_core::learner::{EpisodeRecord, LearnerPreset};
use cpg_biped_core::learner::{IterationRecord, Learner};
use cpg_biped_core::{Control, ModelParams, Simulation, Theta};
use cpg_biped_wasm::{
    batch_learners, calibrated_leg_offsets, learner_presets, presets, run_walk_job, Learning,
    TestRun, Trainer, Walker,
};
use wasm_bindgen_test::*;

const GOLDEN: &str = include_str!("../../core/tests/golden/ht_5s.json");
const HT: [f64; 9] = [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.0];
/// The page's default model: u0 5.5, level ground, Taga's posture, a fall below 0.7 m.
const LEVEL: &str = r#"{"u0": 5.5, "slope": 0, "slope_start": 0.5, "incline": false, "angles_from": "slope-normal", "leg_offsets": [0, 0], "fall_height": 0.7, "fall_thigh_angle": null}"#;

/// The model JSON of a height profile from x = 0.5 m (`incline` false) or an incline read from
/// its normal.
fn model(slope_deg: f64, incline: bool, leg_offsets: &[f64]) -> String {
    model_read_from(slope_deg, incline, "slope-normal", leg_offsets)
}

fn model_read_from(
    slope_deg: f64,
    incline: bool,
    angles_from: &str,
    leg_offsets: &[f64],
) -> String {
    let slope_start = (!incline).then_some(0.5);
    serde_json::json!({"u0": 5.5, "slope": slope_deg, "slope_start": slope_start, "incline": incline,
        "angles_from": angles_from, "leg_offsets": leg_offsets, "fall_height": 0.7, "fall_thigh_angle": null})
    .to_string()
}

/// Bit-identical to native: the same file the native suite checks (core/tests/golden.rs).
#[wasm_bindgen_test]
fn core_in_wasm_reproduces_the_native_golden_trajectory() {
    assert_eq!(to_hex_json(&ht_5s_trajectory()), GOLDEN);
}

#[wasm_bindgen_test]
fn walker_binding_follows_the_same_trajectory() {
    let mut w = Walker::new(&HT, LEVEL, 0, false).unwrap();
    let golden: Vec<Vec<String>> = serde_json::from_str(GOLDEN).unwrap();
    for row in golden {
        w.step(10).unwrap();
        let x = w.physical();
        for (v, g) in x.iter().zip(&row) {
            assert_eq!(format!("{:016x}", v.to_bits()), *g);
        }
    }
    assert!(!w.fallen());
    assert!((w.time() - 5.0).abs() < 1e-12);
    let j = w.joints();
    assert_eq!(j.len(), 10);
    assert_eq!(j[0], w.physical()[0]);
}

#[wasm_bindgen_test]
fn snapshot_restore_and_seeds_are_deterministic() {
    let mut a = Walker::new(
        &[1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.02],
        LEVEL,
        7,
        true,
    )
    .unwrap();
    a.step(100).unwrap();
    let snap = a.snapshot();
    a.step(100).unwrap();
    let end = a.physical();
    a.restore(&snap).unwrap();
    a.step(100).unwrap();
    assert_eq!(a.physical(), end);
    let presets: serde_json::Value = serde_json::from_str(&presets()).unwrap();
    assert_eq!(presets["rl-flat"][0], 1.46);
}

#[wasm_bindgen_test]
fn trainer_runs_episodes_and_checkpoints() {
    let mut t = Trainer::new(
        &[1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.02],
        LEVEL,
        1,
        "{}",
    )
    .unwrap();
    let records: serde_json::Value = serde_json::from_str(&t.run_episodes(4).unwrap()).unwrap();
    assert_eq!(records.as_array().unwrap().len(), 4);
    let again = Trainer::from_checkpoint(&t.checkpoint()).unwrap();
    assert_eq!(again.theta(), t.theta());
    assert_eq!(again.episodes(), 4.0);
}

/// The trainer's best stretch is `train`'s best.json: the cheapest window of the episodes it
/// has run (core `lowest_cost_window`), watched from `trackBestWindow` on.
#[wasm_bindgen_test]
fn trainer_keeps_the_cheapest_window_of_its_episodes() {
    let mut t = Trainer::new(
        &[0.1, -0.05, 0.02, 0.08, -0.03, 0.06, 0.01, -0.07, 0.05],
        LEVEL,
        3,
        "{}",
    )
    .unwrap();
    t.run_episodes(5).unwrap();
    assert_eq!(t.best_window(), None, "no full window of 1000 episodes yet");
    assert!(t.track_best_window(0).is_err());
    t.track_best_window(6).unwrap();
    let mut records: Vec<EpisodeRecord> = Vec::new();
    for _ in 0..8 {
        records.extend(
            serde_json::from_str::<Vec<EpisodeRecord>>(&t.run_episodes(5).unwrap()).unwrap(),
        );
    }
    let expected = lowest_cost_window(&records, 6).unwrap();
    let best: serde_json::Value = serde_json::from_str(&t.best_window().unwrap()).unwrap();
    assert_eq!(best, serde_json::to_value(expected).unwrap());
    assert_eq!(best["window"], 6);
    assert!(
        best["last_episode"].as_u64().unwrap() >= 11,
        "the window starts after episode 5"
    );
    // Episodes of different costs, so the pick is not simply the last window.
    let costs: Vec<f64> = records.iter().map(|r| r.mean_cost).collect();
    assert!(costs.iter().any(|&c| c != costs[0]));
}

#[wasm_bindgen_test]
fn trainer_takes_the_learner_presets_hyper_parameters() {
    let presets: serde_json::Value = serde_json::from_str(&learner_presets()).unwrap();
    assert_eq!(presets["default"]["critic_averaging_episodes"], 0);
    let averaged = &presets["averaged-td"];
    assert_eq!(averaged["critic_warmup_episodes"], 4000);
    // The page's menu lists every preset; slow-td-retrain differs from slow-td in its warm-up.
    let count = presets.as_object().unwrap().len();
    assert_eq!(count, LearnerPreset::ALL.len(), "{presets}");
    assert_eq!(presets["slow-td"]["critic_warmup_episodes"], 1000);
    assert_eq!(presets["slow-td-retrain"]["critic_warmup_episodes"], 4000);
    let start = [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.1];
    let json = averaged.to_string();
    let mut t = Trainer::new(&start, LEVEL, 1, &json).unwrap();
    t.run_episodes(2).unwrap();
    assert_eq!(t.theta(), start, "the actor moved during the warm-up");
    let checkpoint: serde_json::Value = serde_json::from_str(&t.checkpoint()).unwrap();
    assert_eq!(&checkpoint["learner"], averaged);
    let json = presets["default"].to_string();
    let mut d = Trainer::new(&start, LEVEL, 1, &json).unwrap();
    d.run_episodes(2).unwrap();
    assert_ne!(
        d.theta(),
        start,
        "the default learner alternates from episode 2"
    );
}

#[wasm_bindgen_test]
fn calibrated_leg_offsets_turn_the_initial_legs() {
    let offsets = calibrated_leg_offsets();
    assert_eq!(offsets, vec![-0.08, -0.04]);
    let taga = Walker::new(&HT, LEVEL, 0, false).unwrap();
    let turned = Walker::new(&HT, &model(0.0, false, &offsets), 0, false).unwrap();
    // physical = x1, h1, a2, a3, a4, a5, ...: the right leg 0.08 rad, the left 0.04 further
    // forward, the hip 4 mm lower.
    let (p, q) = (taga.physical(), turned.physical());
    assert!((q[2] - (p[2] - 0.08)).abs() < 1e-12 && (q[4] - (p[4] - 0.08)).abs() < 1e-12);
    assert!((q[3] - (p[3] - 0.04)).abs() < 1e-12 && (q[5] - (p[5] - 0.04)).abs() < 1e-12);
    assert!(q[1] < p[1] - 0.003, "{} vs {}", q[1], p[1]);
}

/// The incline choice reaches the walker: 0° is level ground bit for bit; at 5.7° gravity
/// is tilted (the drawing turns by it) and the walk differs, with the ground at height 0.
#[wasm_bindgen_test]
fn the_incline_choice_tilts_gravity() {
    let mut level = Walker::new(&HT, LEVEL, 0, false).unwrap();
    let mut flat_incline = Walker::new(&HT, &model(0.0, true, &[0.0, 0.0]), 0, false).unwrap();
    level.step(100).unwrap();
    flat_incline.step(100).unwrap();
    assert_eq!(level.physical(), flat_incline.physical());
    assert_eq!(level.gravity_direction(), vec![0.0, 1.0]);

    let mut incline = Walker::new(&HT, &model(5.7, true, &[0.0, 0.0]), 0, false).unwrap();
    let mut profile = Walker::new(&HT, &model(5.7, false, &[0.0, 0.0]), 0, false).unwrap();
    let g = incline.gravity_direction();
    assert!((g[0] - 5.7f64.to_radians().sin()).abs() < 1e-15);
    assert!((g[1] - 5.7f64.to_radians().cos()).abs() < 1e-15);
    assert_eq!(profile.gravity_direction(), vec![0.0, 1.0]);
    assert_eq!(incline.terrain_height(3.0), 0.0);
    assert!(profile.terrain_height(3.0) > 0.2);
    incline.step(50).unwrap();
    profile.step(50).unwrap();
    // Gravity tilted against the walk slows the hip from the start (the profile is level
    // up to x = 0.5 m).
    assert!(incline.physical()[0] < profile.physical()[0] - 1e-3);

    // Read from gravity's vertical, the same incline walks differently (feedback and hip
    // damping turned by α); at 0° it is level ground.
    let from_gravity = |slope| model_read_from(slope, true, "gravity", &[0.0, 0.0]);
    let mut flat_gravity = Walker::new(&HT, &from_gravity(0.0), 0, false).unwrap();
    flat_gravity.step(100).unwrap();
    assert_eq!(level.physical(), flat_gravity.physical());
    let mut gravity = Walker::new(&HT, &from_gravity(5.7), 0, false).unwrap();
    assert_eq!(gravity.gravity_direction(), incline.gravity_direction());
    gravity.step(50).unwrap();
    let (a, b) = (gravity.physical(), incline.physical());
    assert!((a[0] - b[0]).abs() > 1e-4, "hip x {} vs {}", a[0], b[0]);
    // "gravity" names an incline's reading: on a height profile it is refused.
    assert!(Walker::new(
        &HT,
        &model_read_from(5.7, false, "gravity", &[0.0, 0.0]),
        0,
        false
    )
    .is_err());
}

#[wasm_bindgen_test]
fn a_test_run_in_pieces_counts_as_one_in_a_piece() {
    const RL_FLAT: [f64; 9] = [1.46, 0.96, 1.39, 1.49, 2.73, 1.33, 2.72, 1.23, 0.01];
    // 7 trials of at most 400 control steps, run `piece` control steps at a time.
    let summary_in = |piece: u32| {
        let mut run = TestRun::new(&RL_FLAT, LEVEL, 7, 4.0, 1).unwrap();
        assert_eq!(run.summary(), None);
        let (mut calls, mut finished) = (0, 0);
        while !run.done() {
            let now = run.run(piece).unwrap();
            assert!(now >= finished && now <= 7);
            finished = now;
            calls += 1;
        }
        assert_eq!(run.run(500).unwrap(), 7, "a finished run runs nothing more");
        let s: serde_json::Value = serde_json::from_str(&run.summary().unwrap()).unwrap();
        (s, calls)
    };
    let (whole, one_call) = summary_in(7 * 400);
    assert_eq!(one_call, 1);
    for piece in [1, 37, 400] {
        let (s, calls) = summary_in(piece);
        assert_eq!(s, whole, "in pieces of {piece} control steps");
        assert!(calls > 1);
    }
    assert_eq!(whole["trials"], 7);
    // From Taga's posture θ_RL^flat falls on its first steps in some trials, not all.
    let successes = whole["successes"].as_u64().unwrap();
    assert!((1..7).contains(&successes), "{whole}");
    let mean = whole["mean_walk_time_s"].as_f64().unwrap();
    assert!(mean > 1.0 && mean < 4.0, "{whole}");
}

#[wasm_bindgen_test]
fn the_slope_start_moves_where_the_ground_rises() {
    let from = |start: f64| {
        let json = LEVEL
            .replace("\"slope\": 0", "\"slope\": 5.7")
            .replace("0.5", &start.to_string());
        Walker::new(&HT, &json, 0, false).unwrap()
    };
    let (near, far) = (from(0.5), from(2.0));
    let rise = 5.7f64.to_radians().tan();
    assert_eq!(near.terrain_height(0.5), 0.0);
    assert!((near.terrain_height(1.5) - rise).abs() < 1e-12);
    assert_eq!(far.terrain_height(1.5), 0.0);
    assert!((far.terrain_height(3.0) - rise).abs() < 1e-12);
    // Both start from the same level posture.
    assert_eq!(near.physical(), far.physical());
}

/// A walker of `theta` (unperturbed, seed 0) on `model` after `steps` control steps.
fn walker_after(theta: &[f64; 9], model: &str, steps: u32) -> Walker {
    let mut walker = Walker::new(theta, model, 0, false).unwrap();
    walker.step(steps).unwrap();
    walker
}

/// When the core's own simulation of `params` under `theta` falls within `steps` control
/// steps, s.
fn core_fall_time(params: ModelParams, theta: [f64; 9], steps: u32) -> Option<f64> {
    let mut sim = Simulation::new(params, 0).unwrap();
    sim.reset(Some(0), false);
    let control = Control::Stochastic(Theta(theta));
    for _ in 0..steps {
        sim.step(&control).unwrap();
    }
    sim.fall().map(|fall| fall.time_s)
}

/// θ_HT's gait keeps the hip at about 1.02 m: a fall below 0.7 m never comes in 3 s, one below
/// 1.05 m does, at the time the core's own simulation gives.
#[wasm_bindgen_test]
fn the_fall_height_sets_when_the_walker_has_fallen() {
    let high = LEVEL.replace("\"fall_height\": 0.7", "\"fall_height\": 1.05");
    assert!(!walker_after(&HT, LEVEL, 300).fallen());
    let early = walker_after(&HT, &high, 300);
    assert!(early.fallen());
    assert_eq!(early.fall_cause().as_deref(), Some("the hip too low"));
    let mut params = ModelParams::default();
    params.fall.min_hip_height = 1.05;
    assert_eq!(Some(early.fall_time()), core_fall_time(params, HT, 300));
}

/// The windmill θ of docs/ablations.md §5.13 (the legs turning round a held-up hip) stays up
/// for 2 s; with the thigh limit at π/2 it falls within 0.5 s, at the time the core's own
/// simulation gives.
#[wasm_bindgen_test]
fn the_thigh_limit_ends_the_windmill() {
    let windmill = [-30.0, 29.0, 0.24, 2.15, 0.03, 0.25, 0.08, 4.14, 0.0];
    let limited = LEVEL.replace(
        "\"fall_thigh_angle\": null",
        "\"fall_thigh_angle\": 1.5707963267948966",
    );
    assert!(!walker_after(&windmill, LEVEL, 200).fallen());
    let stopped = walker_after(&windmill, &limited, 200);
    assert!(stopped.fallen());
    assert_eq!(
        stopped.fall_cause().as_deref(),
        Some("a thigh past the limit")
    );
    assert!(stopped.fall_time() < 0.5, "{}", stopped.fall_time());
    let mut params = ModelParams::default();
    params.fall.max_thigh_angle = Some(std::f64::consts::FRAC_PI_2);
    assert_eq!(
        Some(stopped.fall_time()),
        core_fall_time(params, windmill, 200)
    );
}

// Error paths (they return JsError, which is only constructible on a wasm target).
#[wasm_bindgen_test]
fn bad_input_is_an_error_not_a_panic() {
    assert!(Walker::new(&[1.0; 3], LEVEL, 0, false).is_err());
    // The model JSON: known members, of the right type, valid (messages: the unit tests).
    assert!(Walker::new(&HT, "[]", 0, false).is_err());
    assert!(Walker::new(&HT, r#"{"slop": 1}"#, 0, false).is_err());
    assert!(Walker::new(&HT, &model(45.0, true, &[0.0, 0.0]), 0, false).is_err());
    // Leg offsets: two numbers within ±0.5 rad.
    assert!(Walker::new(&HT, &model(0.0, false, &[0.0]), 0, false).is_err());
    assert!(Walker::new(&HT, &model(0.0, false, &[0.6, 0.0]), 0, false).is_err());
    // The fall height: above 0 m.
    let zero = LEVEL.replace("\"fall_height\": 0.7", "\"fall_height\": 0");
    assert!(Walker::new(&HT, &zero, 0, false).is_err());
    // The thigh limit: none (null) or above 0 rad.
    let zero = LEVEL.replace("\"fall_thigh_angle\": null", "\"fall_thigh_angle\": 0");
    assert!(Walker::new(&HT, &zero, 0, false).is_err());
    let mut w = Walker::new(&HT, LEVEL, 0, false).unwrap();
    assert!(w.restore("{not json").is_err());
    assert!(w.push(f64::NAN).is_err());
    assert!(Trainer::from_checkpoint("{}").is_err());
    // Learner hyper-parameters: JSON of LearnerParams, validated.
    assert!(Trainer::new(&HT, LEVEL, 0, "averaged-td").is_err());
    assert!(Trainer::new(&HT, LEVEL, 0, r#"{"critic_rte": 1}"#).is_err());
    assert!(Trainer::new(&HT, LEVEL, 0, r#"{"trace_decay": 2}"#).is_err());
    // Test runs: at least one trial, a positive finite limit, a valid θ and model.
    assert!(TestRun::new(&HT, LEVEL, 0, 20.0, 1).is_err());
    assert!(TestRun::new(&HT, LEVEL, 10, 0.0, 1).is_err());
    assert!(TestRun::new(&HT, LEVEL, 10, f64::NAN, 1).is_err());
    assert!(TestRun::new(&HT, r#"{"u0": "fast"}"#, 10, 20.0, 1).is_err());
    assert!(TestRun::new(&[1.0; 9][..8], LEVEL, 10, 20.0, 1).is_err());
}

/// The page's CMA-ES, its walks run one by one through `runWalkJob` (as its workers do), is
/// `cpg-biped train --learner cma-es --from zero`'s: the same records and checkpoint.
#[wasm_bindgen_test]
fn learning_through_walk_jobs_is_the_cores_cma_es() {
    assert_eq!(batch_learners(), ["cma-es", "nac"]);
    let zero = [0.0; 9];
    let mut page = Learning::new("cma-es", &zero, LEVEL, 1).unwrap();
    let mut core = CmaEs::new(
        ModelParams::default(),
        CmaEsParams::default(),
        &Theta(zero),
        1,
    )
    .unwrap();
    for _ in 0..3 {
        let row = loop {
            let n = page.ask_walks().unwrap();
            let outcomes: Vec<String> = (0..n)
                .map(|i| run_walk_job(&page.walk_job(i).unwrap()).unwrap())
                .collect();
            if let Some(row) = page
                .tell_walks(&format!("[{}]", outcomes.join(",")))
                .unwrap()
            {
                break row;
            }
        };
        let row: IterationRecord = serde_json::from_str(&row).unwrap();
        let cpg_biped_core::learner::CurveRow::Iteration(expected) = core.iterate().unwrap() else {
            panic!("CMA-ES reports iterations")
        };
        assert_eq!(row, expected);
    }
    assert_eq!(page.checkpoint(), core.checkpoint_json());
    assert_eq!(page.episodes(), core.episodes() as f64);
    let resumed = Learning::from_checkpoint(&page.checkpoint()).unwrap();
    assert_eq!(resumed.recommended().unwrap(), page.recommended().unwrap());
    assert!(Learning::new("cma", &zero, LEVEL, 1).is_err());
    // The natural actor-critic's update through walk jobs is the core's too.
    let mut page = Learning::new("nac", &HT, LEVEL, 2).unwrap();
    let mut core =
        NaturalActorCritic::new(ModelParams::default(), NacParams::default(), &Theta(HT), 2)
            .unwrap();
    let n = page.ask_walks().unwrap();
    let outcomes: Vec<String> = (0..n)
        .map(|i| run_walk_job(&page.walk_job(i).unwrap()).unwrap())
        .collect();
    core.iterate().unwrap();
    if page
        .tell_walks(&format!("[{}]", outcomes.join(",")))
        .unwrap()
        .is_none()
    {
        // θ_HT's batch walked: its check.
        let n = page.ask_walks().unwrap();
        let outcomes: Vec<String> = (0..n)
            .map(|i| run_walk_job(&page.walk_job(i).unwrap()).unwrap())
            .collect();
        assert!(page
            .tell_walks(&format!("[{}]", outcomes.join(",")))
            .unwrap()
            .is_some());
    }
    assert_eq!(page.checkpoint(), core.checkpoint_json());
    let mut page = Learning::from_checkpoint(&core.checkpoint_json()).unwrap();
    assert_eq!(page.name(), "nac");
    assert!(
        page.walk_job(0).is_err(),
        "no walks out after a told iteration"
    );
    assert!(page.tell_walks("[1]").is_err());
    assert!(run_walk_job("{}").is_err());
}

/// The page's Push is the core's: the hip's forward velocity changes by Δv, and a bad Δv is
/// refused by name.
#[wasm_bindgen_test]
fn a_push_adds_to_the_hips_forward_velocity() {
    let mut w = Walker::new(&HT, LEVEL, 1, false).unwrap();
    let before = w.physical()[6];
    w.push(0.5).unwrap();
    assert_eq!(w.physical()[6], before + 0.5);
    assert!(w.push(f64::NAN).is_err());
    assert!(w.push(11.0).is_err());
}
