//! Diagnostic: the paper's Tables 1 and 2 from a shifted initial posture (docs/results.md §2).
//! The right (front) and left (rear) legs start DR and DL rad from MODEL.md's φ = 0.45π and
//! 0.57π, each leg straight, the hip placed so the lower ankle keeps the default clearance.
//! Usage: posture_tables DR DL [PERTURBATION=0.02] [VARIANCE=0.01] [TRIALS=100]
//! (`PT_FLAT_ONLY=1`: only the level-ground rows, the calibration cells)
use cpg_biped_core::evaluate::{paper_table, run_test_task, TestTask};
use cpg_biped_core::{ModelParams, Terrain, ThetaPreset};
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (dr, dl) = (a[0], a[1]);
    let perturbation = a.get(2).copied().unwrap_or(0.02);
    let variance = a.get(3).copied().unwrap_or(0.01);
    let trials = a.get(4).copied().unwrap_or(100.0) as u32;
    let mut within = 0;
    for n in [1, 2] {
        let table = paper_table(n).unwrap();
        let rows = if std::env::var_os("PT_FLAT_ONLY").is_some() {
            &table.rows[..1]
        } else {
            &table.rows[..]
        };
        for &(name, slope, paper_ht, paper_rl) in rows {
            let mut m = ModelParams::default();
            m.terrain = Terrain::slope(slope);
            m.posture.perturbation = perturbation;
            m.posture = m.posture.with_leg_angles(
                m.posture.right_leg_angle + dr,
                m.posture.left_leg_angle + dl,
                &m.body,
            );
            let mut line = format!("table {n} {name:<16}");
            for (preset, paper) in [(ThetaPreset::Ht, paper_ht), (table.learned, paper_rl)] {
                let task = TestTask {
                    theta: preset.theta(variance),
                    trials,
                    limit_s: 20.0,
                    seed: 1,
                    perturb: true,
                };
                let ours = run_test_task(&m, &task).unwrap().successes;
                within += (ours.abs_diff(paper) <= 10) as u32;
                line += &format!("  {:>9} {ours:>3} (paper {paper:>2})", preset.name());
            }
            println!("{line}");
        }
    }
    println!("cells within ±10 of the paper: {within}");
}
