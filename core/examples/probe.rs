use cpg_biped_core::*;
fn main() {
    let p = ModelParams::default();
    let mut sim = Simulation::new(p, 0).unwrap();
    let c = Control::Deterministic(ThetaPreset::Ht.theta(0.0));
    let t0 = std::time::Instant::now();
    for i in 1..=2000 {
        let o = sim.step(&c).unwrap();
        if i % 100 == 0 {
            println!(
                "t={:.2} x={:.6} h={:.4} fallen={}",
                o.time_s,
                sim.state().x[0],
                sim.state().x[1],
                o.fallen
            );
        }
    }
    println!("{:?}", t0.elapsed());
}
