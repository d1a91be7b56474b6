//! Hot-loop benchmarks: one RK4 step of the coupled system, one control step, one 5 s episode.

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

criterion_group!(benches, rk4_step, control_step, episode_5s);
criterion_main!(benches);
