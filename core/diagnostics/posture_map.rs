//! Diagnostic: which initial leg angles a θ walks from (docs/model.md §8's posture).
//! For right/left leg offsets (dR, dL) on a grid (each leg straight, φ_thigh = φ_shank), runs
//! `TRIALS` stochastic trials of `LIMIT` s at θ9 = VARIANCE (0: one deterministic run) and
//! prints the share that walk to the limit. The hip is raised or lowered so that the lower
//! ankle keeps the default posture's clearance above the ground.
//! Usage: posture_map PRESET HALF_WIDTH POINTS VARIANCE TRIALS LIMIT [SLOPE]
use cpg_biped_core::evaluate::{run_test_task, TestTask};
use cpg_biped_core::{ModelParams, Terrain, ThetaPreset};
use rayon::prelude::*;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let preset: ThetaPreset = a[1].parse().unwrap();
    let (half, n): (f64, usize) = (a[2].parse().unwrap(), a[3].parse().unwrap());
    let (variance, trials, limit): (f64, u32, f64) = (
        a[4].parse().unwrap(),
        a[5].parse().unwrap(),
        a[6].parse().unwrap(),
    );
    let slope: f64 = a.get(7).map_or(0.0, |s| s.parse().unwrap());
    let offsets: Vec<f64> = (0..n)
        .map(|i| -half + 2.0 * half * i as f64 / (n - 1) as f64)
        .collect();
    print!("dL\\dR ");
    for d in &offsets {
        print!("{d:>6.3}");
    }
    println!();
    for &dl in offsets.iter().rev() {
        let row: Vec<f64> = offsets
            .par_iter()
            .map(|&dr| {
                let mut m = ModelParams::default();
                m.terrain = Terrain::slope(slope);
                m.posture = m
                    .posture
                    .with_leg_offsets([dr, dl], ["dR", "dL"], &m.body)
                    .unwrap();
                let task = TestTask {
                    theta: preset.theta(variance),
                    trials: if variance > 0.0 { trials } else { 1 },
                    limit_s: limit,
                    seed: 1,
                    perturb: false,
                    push: None,
                };
                let s = run_test_task(&m, &task).unwrap();
                s.successes as f64 / s.trials as f64
            })
            .collect();
        print!("{dl:>6.3}");
        for v in row {
            print!("{:>6.0}", 100.0 * v);
        }
        println!();
    }
}
