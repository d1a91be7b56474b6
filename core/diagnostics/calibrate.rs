//! Grid over the two open test-task choices (docs/model.md §8): perturbation range and θ9.
//! Usage: calibrate PERTURB,... VARIANCE,... [SLOPE] [SHAPE: segments (default) | legs]
//! [KNEE STOP: smooth (default) | as-printed, which runs at dt = 1e-5 s]
use cpg_biped_core::evaluate::{run_test_task, TestTask};
use cpg_biped_core::params::PerturbationShape;
use cpg_biped_core::{KneeStop, ModelParams, Terrain, ThetaPreset};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let list = |s: &str| {
        s.split(',')
            .map(|v| v.parse::<f64>().unwrap())
            .collect::<Vec<_>>()
    };
    let slope: f64 = args.get(3).map_or(0.0, |s| s.parse().unwrap());
    let shape = match args.get(4).map(String::as_str) {
        None | Some("segments") => PerturbationShape::Segments,
        Some("legs") => PerturbationShape::Legs,
        Some(other) => panic!("SHAPE: segments or legs, got {other}"),
    };
    let knee_stop: KneeStop = args.get(5).map_or(KneeStop::Smooth, |s| s.parse().unwrap());
    for p in list(&args[1]) {
        for v in list(&args[2]) {
            let mut m = ModelParams::default();
            m.posture.perturbation = p;
            m.posture.perturbation_shape = shape;
            m.terrain = Terrain::slope(slope);
            m.passive.knee_stop = knee_stop;
            if knee_stop == KneeStop::AsPrinted {
                m.timing.dt = 1e-5;
            }
            let mut line = format!("perturb {p:<6} var {v:<7} slope {slope:<5}");
            for preset in [ThetaPreset::Ht, ThetaPreset::RlFlat, ThetaPreset::RlSlope] {
                let t = TestTask {
                    theta: preset.theta(v),
                    trials: 100,
                    limit_s: 20.0,
                    seed: 1,
                    perturb: true,
                    push: None,
                };
                let s = run_test_task(&m, &t).unwrap();
                line += &format!(
                    "  {}={:>3} ({:.1}s)",
                    preset.name(),
                    s.successes,
                    s.mean_walk_time_s
                );
            }
            println!("{line}");
        }
    }
}
