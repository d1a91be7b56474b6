//! 200,000 RK4 steps of θ_HT walking, for instruction counts (perf stat / callgrind).
use cpg_biped_core::*;
fn main() {
    let mut sim = Simulation::new(ModelParams::default(), 0).unwrap();
    let c = Control::Deterministic(ThetaPreset::Ht.theta(0.0));
    let t = std::time::Instant::now();
    let n: usize = std::env::args().nth(1).map_or(2000, |a| a.parse().unwrap());
    for _ in 0..n {
        sim.step(&c).unwrap();
    }
    let e = t.elapsed();
    println!(
        "x={} {:.1} ns/step",
        sim.state().x[0],
        e.as_nanos() as f64 / (n as f64 * 100.0)
    );
}
