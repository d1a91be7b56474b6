//! Diagnostic: is the actor's update direction a descent direction of the cost?
//!
//! At a fixed θ it estimates, over N episodes (episode k on ChaCha stream k):
//! - J(θ) = E[Σ_t (c_t − α0)], the episodic differential cost the learner's TD targets
//!   (fall = end, α0 = pooled cost per step at θ), and the mean steps to failure;
//! - g_MC = E[Σ_t ψ_t·Σ_{k≥t}(c_k − α0)], the likelihood-ratio gradient of J (unbiased);
//! - d = E[Σ_t (r·ψ_t)·ψ_t], the actor's update direction (eq. 17) with the critic r of a
//!   checkpoint (if given);
//! - the finite difference of J along each direction with common random numbers;
//! - with `GC_LSTD=1`: the least-squares TD(λ) critic of the same episodes (LSTD, the fixed
//!   point the TD critic of eq. 14 tends to), for λ = 0.9, 0.99, 1, and how its actor
//!   direction and g_MC agree between the two halves of the episodes;
//! - with `GC_TD=1`: the episodes replayed in order through eq. 14's TD(λ) critic for several
//!   step sizes, and the actor direction of its last r and of r averaged over the last
//!   250, 1,000 and 4,000 episodes, against g_MC (the critic averaging of docs/ablations.md §5.8);
//! - with `GC_FALL_HEIGHT=H`: a fall at a hip height of H m instead of docs/model.md's 0.7 m.
//!
//! Usage: gradient_check SLOPE_DEG EPISODES H THETA1..THETA9 [CHECKPOINT...] (with several
//! checkpoints it prints only each critic's cosine with g_MC)
//! (`cargo run --release -p cpg-biped-core --example gradient_check -- 5.7 2000 0.05 1.5 1 1.5 1.5 3 1.5 3 1.5 0.01 runs/X/checkpoint.json`)
use cpg_biped_core::actor::{score_function, Theta, THETA_DIM};
use cpg_biped_core::evaluate::trial_start;
use cpg_biped_core::learner::{lstd_accumulate, solve_lstd, Checkpoint, ParamMatrix, ParamVector};
use cpg_biped_core::sim::Control;
use cpg_biped_core::{ModelParams, Terrain};
use rayon::prelude::*;

struct Episode {
    costs: Vec<f64>,
    psis: Vec<ParamVector>,
    fell: bool,
}

fn episode(model: &ModelParams, theta: &Theta, k: u64) -> Episode {
    let mut sim = trial_start(model, 1, k, true).unwrap();
    let control = Control::Stochastic(*theta);
    let (mut costs, mut psis, mut fell) = (Vec::new(), Vec::new(), false);
    for _ in 0..500 {
        let Ok(o) = sim.step(&control) else {
            fell = true;
            break;
        };
        costs.push(o.cost);
        psis.push(score_function(theta, &o.feedback, &o.action));
        if o.fallen {
            fell = true;
            break;
        }
    }
    Episode { costs, psis, fell }
}

/// g_MC = E[Σ_t ψ_t·Σ_{k≥t}(c_k − α0)] over `episodes`.
fn likelihood_ratio_gradient(episodes: &[Episode], alpha0: f64) -> ParamVector {
    let mut g = ParamVector::zeros();
    for e in episodes {
        let mut tail = 0.0;
        for t in (0..e.costs.len()).rev() {
            tail += e.costs[t] - alpha0;
            g += e.psis[t] * tail;
        }
    }
    g / episodes.len() as f64
}

/// The learnt transitions of an episode, (ψ_t, ψ_{t+1}, c_t): after a fall the last one has
/// ψ_{t+1} = 0 (terminal); at the time limit it is left out (truncation), as in the learner.
fn transitions(e: &Episode) -> impl Iterator<Item = (&ParamVector, ParamVector, f64)> + '_ {
    let n = e.costs.len();
    let learnt = if e.fell { n } else { n.saturating_sub(1) };
    (0..learnt).map(move |t| {
        let next = e
            .psis
            .get(t + 1)
            .copied()
            .unwrap_or_else(ParamVector::zeros);
        (&e.psis[t], next, e.costs[t])
    })
}

/// The LSTD(λ) solution r = A⁻¹b (with the learner's tiny ridge) of the compatible critic, A = Σ z_t(ψ_t − ψ_{t+1})ᵀ,
/// b = Σ z_t(c_t − α0), z_t = λz_{t−1} + ψ_t; a fall is terminal (ψ_{t+1} = 0), a
/// time-limit end a truncation (its last transition is left out), as in the learner.
fn lstd_critic(episodes: &[Episode], alpha0: f64, lambda: f64) -> Option<ParamVector> {
    let (mut a, mut b) = (ParamMatrix::zeros(), ParamVector::zeros());
    for e in episodes {
        let mut z = ParamVector::zeros();
        for (psi, next, cost) in transitions(e) {
            lstd_accumulate(&mut a, &mut b, &mut z, psi, &next, cost - alpha0, lambda);
        }
    }
    solve_lstd(&a, &b)
}

/// Replays the episodes in order through eq. 14's TD(λ) critic (α learnt from 0 as in the
/// learner) for several step sizes, and prints the cosine with g_MC of the actor direction
/// of the last r and of r averaged per episode with a memory of M episodes
/// (r̄ ← r̄ + (r − r̄)/min(k, M)), after 1,000, 2,000, 4,000, … episodes.
fn td_replay(episodes: &[Episode], g_mc: &ParamVector) {
    let configs: &[(f64, f64, bool)] = &[
        (0.9, 0.05, true),
        (0.99, 0.05, true),
        (0.99, 0.01, true),
        (0.99, 0.002, true),
        (0.99, 0.0005, true),
        (0.99, 0.0002, true),
        (0.9, 0.002, true),
        (1.0, 0.01, true),
        (0.99, 1e-5, false),
        (0.99, 1e-6, false),
    ];
    const MEMORIES: [f64; 3] = [250.0, 1000.0, 4000.0];
    for &(lambda, rate, normalize) in configs {
        let (mut r, mut alpha) = (ParamVector::zeros(), 0.0);
        let mut r_mean = [ParamVector::zeros(); 3];
        let mut line = format!("TD λ = {lambda}, γ = {rate:e}, normalised {normalize}:");
        for (k, e) in episodes.iter().enumerate() {
            let mut z = ParamVector::zeros();
            for (psi, next, cost) in transitions(e) {
                let delta = cost + r.dot(&next) - r.dot(psi) - alpha;
                z = z * lambda + psi;
                let step = if normalize {
                    rate / (1.0 + z.norm_squared())
                } else {
                    rate
                };
                r += z * (step * delta);
                alpha += 1e-3 * (cost - alpha);
            }
            if !r.iter().all(|v| v.is_finite()) {
                line += " diverged";
                break;
            }
            for (mean, memory) in r_mean.iter_mut().zip(MEMORIES) {
                *mean += (r - *mean) / memory.min(k as f64 + 1.0);
            }
            let seen = k + 1;
            if seen % 1000 == 0 && (seen / 1000).is_power_of_two() {
                let cos = |r: &ParamVector| cos8(g_mc, &actor_direction(episodes, r));
                line += &format!(
                    " | {seen}: last {:+.2}, M250 {:+.2}, M1000 {:+.2}, M4000 {:+.2}",
                    cos(&r),
                    cos(&r_mean[0]),
                    cos(&r_mean[1]),
                    cos(&r_mean[2])
                );
            }
        }
        println!("{line}");
    }
}

fn cos8(u: &ParamVector, v: &ParamVector) -> f64 {
    let (u8, v8) = (u.rows(0, 8), v.rows(0, 8));
    u8.dot(&v8) / (u8.norm() * v8.norm())
}

/// d = E[Σ_t (r·ψ_t)·ψ_t], the actor's direction of eq. 17 under critic `r`.
fn actor_direction(episodes: &[Episode], r: &ParamVector) -> ParamVector {
    let sum: ParamVector = episodes
        .iter()
        .flat_map(|e| &e.psis)
        .map(|psi| psi * r.dot(psi))
        .sum();
    sum / episodes.len() as f64
}

fn objective(model: &ModelParams, theta: &Theta, n: u64, alpha0: f64) -> (f64, f64) {
    let (sum, steps) = (0..n)
        .into_par_iter()
        .map(|k| {
            let e = episode(model, theta, k);
            (
                e.costs.iter().map(|c| c - alpha0).sum::<f64>(),
                e.costs.len() as f64,
            )
        })
        .reduce(|| (0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    (sum / n as f64, steps / n as f64)
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let slope: f64 = a[1].parse().unwrap();
    let n: u64 = a[2].parse().unwrap();
    let h: f64 = a[3].parse().unwrap();
    let mut th = [0.0; THETA_DIM];
    for (i, v) in th.iter_mut().enumerate() {
        *v = a[4 + i].parse().unwrap();
    }
    let theta = Theta(th);
    let critics: Vec<ParamVector> = a[13.min(a.len())..]
        .iter()
        .map(|p| {
            Checkpoint::from_json(&std::fs::read_to_string(p).unwrap())
                .unwrap()
                .state
                .critic
        })
        .collect();
    let critic = critics.first().copied();
    let mut model = ModelParams::default();
    model.terrain = Terrain::slope(slope);
    if let Some(h) = std::env::var_os("GC_FALL_HEIGHT") {
        model.fall.min_hip_height = h.to_str().and_then(|h| h.parse().ok()).unwrap();
        model.validate().unwrap();
    }

    let episodes: Vec<Episode> = (0..n)
        .into_par_iter()
        .map(|k| episode(&model, &theta, k))
        .collect();
    let total_steps: usize = episodes.iter().map(|e| e.costs.len()).sum();
    let alpha0 = episodes.iter().flat_map(|e| e.costs.iter()).sum::<f64>() / total_steps as f64;
    let g_mc = likelihood_ratio_gradient(&episodes, alpha0);
    if std::env::var_os("GC_LSTD").is_some() {
        let (first, second) = episodes.split_at(episodes.len() / 2);
        let (g1, g2) = (
            likelihood_ratio_gradient(first, alpha0),
            likelihood_ratio_gradient(second, alpha0),
        );
        println!(
            "α0 = {alpha0:.5}; g_MC: cos(half 1, half 2) = {:+.3}",
            cos8(&g1, &g2)
        );
        for lambda in [0.9, 0.99, 1.0] {
            let direction = |eps: &[Episode]| {
                lstd_critic(eps, alpha0, lambda).map(|r| actor_direction(eps, &r))
            };
            match (direction(&episodes), direction(first), direction(second)) {
                (Some(d), Some(d1), Some(d2)) => println!(
                    "LSTD λ = {lambda}: cos(g_MC, d) = {:+.3}; halves: cos(g_MC1, d1) = {:+.3}, \
                     cos(g_MC2, d2) = {:+.3}, cos(d1, d2) = {:+.3}",
                    cos8(&g_mc, &d),
                    cos8(&g1, &d1),
                    cos8(&g2, &d2),
                    cos8(&d1, &d2)
                ),
                _ => println!("LSTD λ = {lambda}: singular"),
            }
        }
        return;
    }
    if std::env::var_os("GC_TD").is_some() {
        td_replay(&episodes, &g_mc);
        return;
    }
    // With several checkpoints: the cosine of each one's actor direction with g_MC.
    if critics.len() > 1 {
        for (path, r) in a[13..].iter().zip(&critics) {
            let d = actor_direction(&episodes, r);
            println!("cos(g_MC, d) = {:+.3}  {path}", cos8(&g_mc, &d));
        }
        return;
    }
    let d_actor = critic.map_or(ParamVector::zeros(), |r| actor_direction(&episodes, &r));
    let j0 = episodes
        .iter()
        .flat_map(|e| &e.costs)
        .map(|c| c - alpha0)
        .sum::<f64>()
        / n as f64;
    let s0 = total_steps as f64 / n as f64;
    println!("θ = {th:?}\nα0 = {alpha0:.5}, J = {j0:.4}, steps = {s0:.1}");
    let show = |v: &ParamVector| {
        v.iter()
            .map(|x| format!("{x:+.3e}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    println!("g_MC    = {}", show(&g_mc));
    if critic.is_some() {
        println!("d_actor = {}", show(&d_actor));
        println!(
            "cos(g_MC, d_actor) over θ1..θ8 = {:+.3}, θ9 signs {:+e} {:+e}",
            cos8(&g_mc, &d_actor),
            g_mc[8],
            d_actor[8]
        );
    }
    // Finite differences of J along θ1..θ8 directions (θ9 fixed); GC_NO_FD=1 skips them.
    if std::env::var_os("GC_NO_FD").is_some() {
        return;
    }
    let mut dirs: Vec<(String, ParamVector)> = vec![("g_MC".into(), g_mc)];
    if critic.is_some() {
        dirs.push(("d_actor".into(), d_actor));
    }
    for i in 0..8 {
        let mut e = ParamVector::zeros();
        e[i] = 1.0;
        dirs.push((format!("e{}", i + 1), e));
    }
    for (name, mut v) in dirs {
        v[8] = 0.0;
        let v = v / v.norm();
        let shift = |s: f64| {
            let mut t = theta;
            for i in 0..8 {
                t.0[i] += s * h * v[i];
            }
            t
        };
        let (jp, sp) = objective(&model, &shift(1.0), n, alpha0);
        let (jm, sm) = objective(&model, &shift(-1.0), n, alpha0);
        println!(
            "{name:>8}: dJ/dv FD = {:+.3e} (g_MC·v = {:+.3e}), d steps/dv = {:+.2}",
            (jp - jm) / (2.0 * h),
            g_mc.rows(0, 8).dot(&v.rows(0, 8)),
            (sp - sm) / (2.0 * h)
        );
    }
}
