//! Hot-loop benchmarks: one RK4 step of the coupled system, one control step, one 5 s episode.

use cpg_biped_core::lane_trials::step_in_lanes;
use cpg_biped_core::oscillator::action_to_inputs;
use cpg_biped_core::{Control, ModelParams, Simulation, ThetaPreset};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn walking_simulation() -> Simulation {
    let mut sim = Simulation::new(ModelParams::default(), 0).unwrap();
    let c = Control::Deterministic(ThetaPreset::Ht.theta(0.0));
    for _ in 0..150 {
        sim.step(&c).unwrap();
    }
    sim
}

fn rk4_step(c: &mut Criterion) {
    let sim = walking_simulation();
    let model = sim.model();
    let st = sim.state();
    let inputs = action_to_inputs(&st.held_action);
    c.bench_function("rk4_step", |b| {
        b.iter(|| {
            let mut x = st.x;
            let mut anchors = st.anchors;
            model.rk4_step(black_box(&mut x), black_box(&mut anchors), &inputs, 1e-4);
            x
        })
    });
}

fn control_step(c: &mut Criterion) {
    let start = walking_simulation();
    let control = Control::Deterministic(ThetaPreset::Ht.theta(0.0));
    c.bench_function("control_step_100_rk4", |b| {
        b.iter_batched_ref(
            || start.clone(),
            |sim| sim.step(&control).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
}

/// Four trials' control steps: one after another on the scalar path, and side by side in
/// SIMD lanes (trial-steps per second: four divided by the time).
fn four_trials(c: &mut Criterion) {
    let start = walking_simulation();
    let thetas = [
        ThetaPreset::Ht,
        ThetaPreset::RlFlat,
        ThetaPreset::RlSlope,
        ThetaPreset::Ht,
    ];
    let controls = thetas.map(|t| Control::Stochastic(t.theta(0.01)));
    let sims = || {
        (0..4u64)
            .map(|k| {
                let mut s = start.clone();
                s.reset(Some(k), true);
                for _ in 0..150 {
                    s.step(&controls[k as usize]).unwrap();
                }
                s
            })
            .collect::<Vec<_>>()
    };
    let four = sims();
    c.bench_function("control_step_x4_scalar", |b| {
        b.iter_batched_ref(
            || four.clone(),
            |sims| {
                for (s, c) in sims.iter_mut().zip(&controls) {
                    s.step(c).unwrap();
                }
            },
            criterion::BatchSize::SmallInput,
        )
    });
    c.bench_function("control_step_x4_lanes", |b| {
        b.iter_batched_ref(
            || four.clone(),
            |sims| {
                let mut refs: Vec<&mut Simulation> = sims.iter_mut().collect();
                step_in_lanes(&mut refs, &controls)
            },
            criterion::BatchSize::SmallInput,
        )
    });
}

fn episode_5s(c: &mut Criterion) {
    let control = Control::Stochastic(ThetaPreset::Ht.theta(0.01));
    let mut sim = Simulation::new(ModelParams::default(), 0).unwrap();
    let mut group = c.benchmark_group("episode");
    group.sample_size(20);
    group.bench_function("episode_5s_dt1e-4", |b| {
        b.iter(|| {
            sim.reset(None, true);
            for _ in 0..500 {
                if sim.step(&control).unwrap().fallen {
                    break;
                }
            }
            black_box(sim.time())
        })
    });
    group.finish();
}

criterion_group!(benches, rk4_step, control_step, four_trials, episode_5s);
criterion_main!(benches);
