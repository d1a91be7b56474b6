#![cfg(target_arch = "wasm32")]
//! wasm-bindgen tests of the bindings (run in Node by wasm-bindgen-test-runner).

use cpg_biped_core::golden::{ht_5s_trajectory, to_hex_json};
use cpg_biped_wasm::{calibrated_leg_offsets, learner_presets, presets, Trainer, Walker};
use wasm_bindgen_test::*;

const GOLDEN: &str = include_str!("../../core/tests/golden/ht_5s.json");
const HT: [f64; 9] = [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.0];

/// Bit-identical to native: the same file the native suite checks (core/tests/golden.rs).
#[wasm_bindgen_test]
fn core_in_wasm_reproduces_the_native_golden_trajectory() {
    assert_eq!(to_hex_json(&ht_5s_trajectory()), GOLDEN);
}

#[wasm_bindgen_test]
fn walker_binding_follows_the_same_trajectory() {
    let mut w = Walker::new(&HT, 5.5, 0.0, &[0.0, 0.0], 0, false).unwrap();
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
        5.5,
        0.0,
        &[0.0, 0.0],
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
        5.5,
        0.0,
        &[0.0, 0.0],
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

#[wasm_bindgen_test]
fn trainer_takes_the_learner_presets_hyper_parameters() {
    let presets: serde_json::Value = serde_json::from_str(&learner_presets()).unwrap();
    assert_eq!(presets["default"]["critic_averaging_episodes"], 0);
    let averaged = &presets["averaged-td"];
    assert_eq!(averaged["critic_warmup_episodes"], 4000);
    let start = [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5, 0.1];
    let json = averaged.to_string();
    let mut t = Trainer::new(&start, 5.5, 0.0, &[0.0, 0.0], 1, &json).unwrap();
    t.run_episodes(2).unwrap();
    assert_eq!(t.theta(), start, "the actor moved during the warm-up");
    let checkpoint: serde_json::Value = serde_json::from_str(&t.checkpoint()).unwrap();
    assert_eq!(&checkpoint["learner"], averaged);
    let json = presets["default"].to_string();
    let mut d = Trainer::new(&start, 5.5, 0.0, &[0.0, 0.0], 1, &json).unwrap();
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
    let taga = Walker::new(&HT, 5.5, 0.0, &[0.0, 0.0], 0, false).unwrap();
    let turned = Walker::new(&HT, 5.5, 0.0, &offsets, 0, false).unwrap();
    // physical = x1, h1, a2, a3, a4, a5, ...: the right leg 0.08 rad, the left 0.04 further
    // forward, the hip 4 mm lower.
    let (p, q) = (taga.physical(), turned.physical());
    assert!((q[2] - (p[2] - 0.08)).abs() < 1e-12 && (q[4] - (p[4] - 0.08)).abs() < 1e-12);
    assert!((q[3] - (p[3] - 0.04)).abs() < 1e-12 && (q[5] - (p[5] - 0.04)).abs() < 1e-12);
    assert!(q[1] < p[1] - 0.003, "{} vs {}", q[1], p[1]);
}

// Error paths (they return JsError, which is only constructible on a wasm target).
#[wasm_bindgen_test]
fn bad_input_is_an_error_not_a_panic() {
    assert!(Walker::new(&[1.0; 3], 5.5, 0.0, &[0.0, 0.0], 0, false).is_err());
    assert!(Walker::new(&HT, f64::NAN, 0.0, &[0.0, 0.0], 0, false).is_err());
    assert!(Walker::new(&HT, 5.5, f64::INFINITY, &[0.0, 0.0], 0, false).is_err());
    // Leg offsets: two numbers within ±0.5 rad.
    assert!(Walker::new(&HT, 5.5, 0.0, &[0.0], 0, false).is_err());
    assert!(Walker::new(&HT, 5.5, 0.0, &[0.6, 0.0], 0, false).is_err());
    assert!(Walker::new(&HT, 5.5, 0.0, &[0.0, f64::NAN], 0, false).is_err());
    let mut w = Walker::new(&HT, 5.5, 0.0, &[0.0, 0.0], 0, false).unwrap();
    assert!(w.restore("{not json").is_err());
    assert!(w.push(f64::NAN).is_err());
    assert!(Trainer::from_checkpoint("{}").is_err());
    // Learner hyper-parameters: JSON of LearnerParams, validated.
    assert!(Trainer::new(&HT, 5.5, 0.0, &[0.0, 0.0], 0, "averaged-td").is_err());
    assert!(Trainer::new(&HT, 5.5, 0.0, &[0.0, 0.0], 0, r#"{"critic_rte": 1}"#).is_err());
    assert!(Trainer::new(&HT, 5.5, 0.0, &[0.0, 0.0], 0, r#"{"trace_decay": 2}"#).is_err());
}
