//! Tables 1 and 2 on a finite ramp: level ground, a slope from x_s for `L` m of x, then level
//! again (a reading the paper leaves open; docs/ablations.md §1.8).
//! Usage: finite_slope LENGTHS_M POSTURE(model|turned) [SEED] [SLOPE_START_M]
use cpg_biped_core::evaluate::{paper_table, run_test_task, TestTask, TEST_VARIANCE};
use cpg_biped_core::params::CALIBRATED_LEG_OFFSETS;
use cpg_biped_core::{ModelParams, Terrain, ThetaPreset};
use std::convert::Infallible;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let lengths: Vec<f64> = args[1].split(',').map(|v| v.parse().unwrap()).collect();
    let turned = match args[2].as_str() {
        "model" => false,
        "turned" => true,
        other => panic!("POSTURE: model or turned, got {other}"),
    };
    let seed: u64 = args.get(3).map_or(1, |s| s.parse().unwrap());
    let start: f64 = args.get(4).map_or(0.5, |s| s.parse().unwrap());
    let mut base = ModelParams::default();
    if turned {
        base.posture = base
            .posture
            .with_leg_offsets(CALIBRATED_LEG_OFFSETS, ["right", "left"], &base.body)
            .unwrap();
    }
    let successes = |terrain: Terrain, preset: ThetaPreset| {
        let model = ModelParams {
            terrain,
            ..base.clone()
        };
        let task = TestTask {
            theta: preset.theta(TEST_VARIANCE),
            trials: 100,
            limit_s: 20.0,
            seed,
            perturb: true,
            push: None,
        };
        run_test_task(&model, &task).unwrap().successes
    };
    // The level-ground cells do not depend on the ramp: each θ's runs once.
    let level: Vec<(ThetaPreset, u32)> =
        [ThetaPreset::Ht, ThetaPreset::RlFlat, ThetaPreset::RlSlope]
            .into_iter()
            .map(|preset| (preset, successes(Terrain::Level, preset)))
            .collect();
    for &length in &lengths {
        let mut line = format!("L {length:<5} x_s {start} seed {seed}");
        let mut cells = 0;
        for number in [1u8, 2] {
            let table = paper_table(number).unwrap();
            let ours = table
                .successes(|slope, preset| {
                    if slope == 0.0 {
                        let &(_, level) = level.iter().find(|(p, _)| *p == preset).unwrap();
                        return Ok::<_, Infallible>(level);
                    }
                    let rise = slope.to_radians().tan() * length;
                    let ramp = Terrain::Profile {
                        points: vec![(start, 0.0), (start + length, rise)],
                    };
                    Ok(successes(ramp, preset))
                })
                .unwrap();
            cells += table.cells_within_tolerance(&ours, 100);
            let row = |r: [u32; 2]| format!("{}/{}", r[0], r[1]);
            line += &format!(
                "  T{number} flat {} up {} down {}",
                row(ours[0]),
                row(ours[1]),
                row(ours[2])
            );
        }
        println!("{line}  cells {cells}/12");
    }
}
