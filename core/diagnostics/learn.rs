//! Quick learning probe: learn N episodes from a preset, print every K-th record.
use cpg_biped_core::learner::{ActorCritic, LearnerParams};
use cpg_biped_core::{ModelParams, Terrain, ThetaPreset};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: u64 = a[1].parse().unwrap();
    let preset: ThetaPreset = a[2].parse().unwrap();
    let var: f64 = a[3].parse().unwrap();
    let mut m = ModelParams::default();
    m.terrain = Terrain::slope(a.get(4).map_or(0.0, |s| s.parse().unwrap()));
    let mut lp = LearnerParams::default();
    if let Some(v) = a.get(5) {
        lp.actor_rate = v.parse().unwrap();
    }
    if let Some(v) = a.get(6) {
        lp.critic_rate = v.parse().unwrap();
    }
    let mut l = ActorCritic::new(m, lp, preset.theta(var), 1).unwrap();
    let (mut steps, mut cost, mut falls, mut crit) = (0u64, 0.0, 0, 0.0);
    let k = (n / 20).max(1);
    let t0 = std::time::Instant::now();
    for e in 1..=n {
        let r = l.run_episode().unwrap();
        steps += r.steps as u64;
        cost += r.mean_cost;
        falls += r.fell as u32;
        crit += r.mean_critic;
        if e % k == 0 {
            println!("ep {e:>6} steps {:>5.0} cost {:.4} falls {:>4} Q {:+.3e} α {:.3} θ {:?} ({:.0} ep/s)", steps as f64 / k as f64, cost / k as f64, falls, crit / k as f64, r.average_cost,
                r.theta.0.iter().map(|v| (v * 1000.0).round() / 1000.0).collect::<Vec<_>>(), e as f64 / t0.elapsed().as_secs_f64());
            steps = 0;
            cost = 0.0;
            falls = 0;
            crit = 0.0;
        }
    }
}
