//! 20 s of θ_HT walking through the packaged FMU's fmi2DoStep (0.01 s steps), through the
//! same `Instance` linked as an rlib (no dlopen, one 20 s step), and in the core's own control
//! step loop. The first against the second isolates what the shared-library build costs.

use cpg_biped::package::{write_fmu, Platform};
use cpg_biped_core::{Control, ModelParams, Simulation, ThetaPreset};
use criterion::{criterion_group, criterion_main, Criterion};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};

fn bench(c: &mut Criterion) {
    let exe = std::env::current_exe().unwrap();
    let so = std::fs::read(
        exe.parent()
            .unwrap()
            .parent()
            .unwrap()
            .join("libcpg_biped.so"),
    )
    .expect("build the cdylib first: cargo build --release -p cpg-biped-fmu");
    let path = std::env::temp_dir().join(format!("cpg-biped-bench-{}.fmu", std::process::id()));
    write_fmu(&[(Platform::Linux64, so)], &path).unwrap();
    let imp: Fmi2Import = fmi::import::from_path(&path).unwrap();
    let mut group = c.benchmark_group("walk_20s");
    group.sample_size(10);
    group.bench_function("fmu_do_step", |b| {
        b.iter(|| {
            let mut inst = imp.instantiate_cs("bench", false, false).unwrap();
            inst.setup_experiment(None, 0.0, None).unwrap();
            inst.enter_initialization_mode().unwrap();
            inst.exit_initialization_mode().unwrap();
            for i in 0..2000 {
                inst.do_step(i as f64 * 0.01, 0.01, true).unwrap();
            }
        })
    });
    group.bench_function("instance_rlib", |b| {
        b.iter(|| {
            let mut inst = cpg_biped::instance::Instance::new("bench", false);
            inst.setup_experiment(0.0, None).unwrap();
            inst.enter_initialization().unwrap();
            inst.exit_initialization().unwrap();
            inst.do_step(0.0, 20.0, true).unwrap();
        })
    });
    group.bench_function("core_step", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(ModelParams::default(), 0).unwrap();
            let control = Control::Deterministic(ThetaPreset::Ht.theta(0.0));
            for _ in 0..2000 {
                sim.step(&control).unwrap();
            }
        })
    });
    group.finish();
    let _ = std::fs::remove_file(&path);
}

criterion_group!(benches, bench);
criterion_main!(benches);
