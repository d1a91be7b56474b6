//! A reference trajectory for cross-platform checks: θ_HT, deterministic, level ground,
//! 5 s, the 12 physical state values every 0.1 s, as f64 bit patterns (hex). The native
//! test suite checks the core against `tests/golden/ht_5s.json`, and the wasm bindings'
//! tests check the wasm build against the same file: together, wasm equals native bit for
//! bit.

use crate::{Control, ModelParams, Simulation, ThetaPreset};

/// Rows of 12 physical values (docs/model.md §1) after every 10 control steps.
pub fn ht_5s_trajectory() -> Vec<[f64; 12]> {
    let mut sim = Simulation::new(ModelParams::default(), 0).expect("default parameters are valid");
    let control = Control::Deterministic(ThetaPreset::Ht.theta(0.0));
    let mut rows = Vec::with_capacity(50);
    for step in 1..=500 {
        sim.step(&control).expect("θ_HT stays finite");
        if step % 10 == 0 {
            rows.push(sim.outputs().physical);
        }
    }
    rows
}

/// The trajectory as JSON: an array of rows of 16-digit hex bit patterns.
pub fn to_hex_json(rows: &[[f64; 12]]) -> String {
    let body: Vec<String> = rows
        .iter()
        .map(|r| {
            let cells: Vec<String> = r
                .iter()
                .map(|v| format!("\"{:016x}\"", v.to_bits()))
                .collect();
            format!("  [{}]", cells.join(", "))
        })
        .collect();
    format!("[\n{}\n]\n", body.join(",\n"))
}
