//! Which of docs/model.md's constants do the 5.7° slope cells depend on? (docs/ablations.md §3.4)
//!
//! Usage: sensitivity SCALE,... TRIALS [turned] [CONSTANT,...]
//!
//! Each constant that docs/model.md reads off Taga's re-implementations (masses, passive elements,
//! ground, oscillator, torque gains; not the lengths, which the 2004 paper prints) is scaled by
//! each SCALE on its own, and the paper's θ_HT and θ_RL^slope are tested on level ground and on
//! docs/model.md's 5.7° up-slope: TRIALS trials of 20 s, θ9 = 0.01, ±0.02 rad starts, seed 1, from
//! Taga's posture or with `turned` from `--leg-offsets=-0.08,-0.04`'s. One line per
//! constant and scale: θ_HT flat / up, θ_RL^slope flat / up (paper: 96 / 13, 96 / 41 of 100).
//!
//! Usage: sensitivity down SCALE,... TRIALS [turned] [CONSTANT,...]
//!
//! The same on docs/model.md's 5.7° down-slope instead (paper: θ_HT 41, θ_RL^slope 98 of 100).
//!
//! Usage: sensitivity tables SCALE,... TRIALS [turned] CONSTANT,...
//!
//! The same scalings, each with Tables 1 and 2 whole, as `cpg-biped evaluate --table 1|2`: per
//! table θ_HT flat / up / down | the learned θ flat / up / down, and the cells within ±10 of the
//! paper's (per 100 trials) of twelve.
use cpg_biped_core::evaluate::{paper_table, run_test_task, TestTask, TEST_VARIANCE};
use cpg_biped_core::params::CALIBRATED_LEG_OFFSETS;
use cpg_biped_core::{ModelParams, Terrain, ThetaPreset};
use std::convert::Infallible;

type Scaler = fn(&mut ModelParams, f64);

/// The constants, each with a function that scales it.
const CONSTANTS: [(&str, Scaler); 23] = [
    ("upper_body_mass", |m, s| m.body.upper_body_mass *= s),
    ("thigh_mass", |m, s| m.body.thigh_mass *= s),
    ("shank_mass", |m, s| m.body.shank_mass *= s),
    ("hip_damping", |m, s| m.passive.hip_damping *= s),
    ("knee_damping", |m, s| m.passive.knee_damping *= s),
    ("knee_stop_damping", |m, s| m.passive.knee_stop_damping *= s),
    ("knee_stop_stiffness", |m, s| {
        m.passive.knee_stop_stiffness *= s
    }),
    ("ground_stiffness", |m, s| m.ground.stiffness *= s),
    ("ground_damping", |m, s| m.ground.damping *= s),
    ("tau_hip", |m, s| m.oscillator.tau_hip *= s),
    ("tau_adapt_hip", |m, s| m.oscillator.tau_adapt_hip *= s),
    ("tau_distal", |m, s| m.oscillator.tau_distal *= s),
    ("tau_adapt_distal", |m, s| {
        m.oscillator.tau_adapt_distal *= s
    }),
    ("beta", |m, s| m.oscillator.beta *= s),
    ("w_flexor_extensor", |m, s| {
        m.oscillator.w_flexor_extensor *= s
    }),
    ("w_hip_hip", |m, s| m.oscillator.w_hip_hip *= s),
    ("w_hip_to_extensor", |m, s| {
        m.oscillator.w_hip_to_extensor *= s
    }),
    ("hip_flexor", |m, s| m.torque.hip_flexor *= s),
    ("hip_extensor", |m, s| m.torque.hip_extensor *= s),
    ("knee_flexor", |m, s| m.torque.knee_flexor *= s),
    ("knee_extensor", |m, s| m.torque.knee_extensor *= s),
    ("ankle_flexor", |m, s| m.torque.ankle_flexor *= s),
    ("ankle_extensor", |m, s| m.torque.ankle_extensor *= s),
];

/// Successes of `preset` in `trials` test tasks of 20 s on `slope` degrees (docs/model.md §8).
fn successes(model: &ModelParams, preset: ThetaPreset, slope: f64, trials: u32) -> u32 {
    let mut m = model.clone();
    m.terrain = Terrain::slope(slope);
    let task = TestTask {
        theta: preset.theta(TEST_VARIANCE),
        trials,
        limit_s: 20.0,
        seed: 1,
        perturb: true,
        push: None,
    };
    run_test_task(&m, &task).unwrap().successes
}

/// Tables 1 and 2: `HT flat/up/down | learned flat/up/down` each, and the cells within ±10.
fn tables(model: &ModelParams, trials: u32) -> String {
    let mut line = String::new();
    let mut within = 0;
    for number in [1, 2] {
        let table = paper_table(number).unwrap();
        let ours = table
            .successes(|slope, p| Ok::<_, Infallible>(successes(model, p, slope, trials)))
            .unwrap();
        within += table.cells_within_tolerance(&ours, trials);
        let column = |i: usize| ours.map(|row| row[i].to_string()).join("/");
        line += &format!("  T{number} {} | {}", column(0), column(1));
    }
    format!("{line}  within ±10: {within} of 12")
}

fn main() {
    let mut args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).cloned().unwrap_or_default();
    let whole_tables = mode == "tables";
    let slope = if mode == "down" { -5.7 } else { 5.7 };
    if whole_tables || mode == "down" {
        args.remove(1);
    }
    let usage = "usage: sensitivity [down|tables] SCALE,... TRIALS [turned] [CONSTANT,...]";
    let scales: Vec<f64> = args
        .get(1)
        .expect(usage)
        .split(',')
        .map(|v| v.parse().expect("SCALE: a number"))
        .collect();
    let trials: u32 = args.get(2).expect(usage).parse().expect("TRIALS: a count");
    let turned = args.get(3).map(String::as_str) == Some("turned");
    let only: Option<Vec<&str>> = args
        .get(if turned { 4 } else { 3 })
        .map(|list| list.split(',').collect());
    for name in only.iter().flatten() {
        assert!(
            CONSTANTS.iter().any(|(known, _)| known == name),
            "CONSTANT: no constant `{name}`"
        );
    }
    let mut base = ModelParams::default();
    if turned {
        base.posture = base
            .posture
            .with_leg_offsets(CALIBRATED_LEG_OFFSETS, ["DR", "DL"], &base.body)
            .unwrap();
    }
    let cells = |model: &ModelParams| {
        if whole_tables {
            return tables(model, trials);
        }
        let mut line = String::new();
        for preset in [ThetaPreset::Ht, ThetaPreset::RlSlope] {
            for slope in [0.0, slope] {
                line += &format!(" {:>3}", successes(model, preset, slope, trials));
            }
            line += " |";
        }
        line
    };
    println!("{:<22} {:>5} {}", "as specified", 1.0, cells(&base));
    for (name, scale_it) in CONSTANTS {
        if only.as_ref().is_some_and(|o| !o.contains(&name)) {
            continue;
        }
        for &scale in &scales {
            let mut m = base.clone();
            scale_it(&mut m, scale);
            println!("{name:<22} {scale:>5} {}", cells(&m));
        }
    }
}
