//! The CPG-actor-critic against its definitions (docs/model.md §10).

use cpg_biped_core::actor::{log_policy, score_function, Feedback, Theta};
use cpg_biped_core::evaluate::{run_test_task, run_trial, TestTally, TestTask, Trial};
use cpg_biped_core::learner::{
    actor_update, critic_update, lstd_accumulate, solve_lstd, td_error, ActorCritic, Checkpoint,
    LearnerParams, LearnerPreset, LearnerState, ParamMatrix, ParamVector, Phase, ValueVector,
};
use cpg_biped_core::{ModelParams, ThetaPreset};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn score_function_is_the_gradient_of_log_policy() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20 {
        let mut t = [0.0; 9];
        for v in t.iter_mut().take(8) {
            *v = rng.random_range(-3.0..3.0);
        }
        t[8] = rng.random_range(0.01..0.5);
        let theta = Theta(t);
        let mut w = [0.0; 8];
        for v in w.iter_mut().take(4) {
            *v = rng.random_range(-0.5..0.5);
        }
        w[4] = 1.0;
        w[5] = if rng.random_bool(0.5) { 1.0 } else { 0.0 };
        w[6] = rng.random_range(-3.0..3.0);
        w[7] = rng.random_range(-3.0..3.0);
        let omega = Feedback::from(w);
        let u: [f64; 6] = std::array::from_fn(|_| rng.random_range(-2.0..2.0));
        let psi = score_function(&theta, &omega, &u);
        for i in 0..9 {
            let h = 1e-6 * theta.0[i].abs().max(1e-2);
            let (mut plus, mut minus) = (theta, theta);
            plus.0[i] += h;
            minus.0[i] -= h;
            let fd = (log_policy(&plus, &omega, &u) - log_policy(&minus, &omega, &u)) / (2.0 * h);
            let tol = 1e-6 * fd.abs().max(1.0);
            assert!(
                (psi[i] - fd).abs() < tol,
                "ψ{} = {} but finite difference {}",
                i + 1,
                psi[i],
                fd
            );
        }
    }
}

/// A 3-state chain: transition matrix P, costs c, average cost ᾱ and the differential
/// values h1, h2 (with h0 = 0) that solve h(s) = c(s) − ᾱ + Σ P(s'|s) h(s') in closed form.
struct Chain {
    p: [[f64; 3]; 3],
    c: [f64; 3],
    avg: f64,
    h1: f64,
    h2: f64,
}

fn chain() -> Chain {
    let p = [[0.1, 0.6, 0.3], [0.5, 0.2, 0.3], [0.3, 0.3, 0.4]];
    let c = [1.0, 0.0, 3.0];
    // Stationary distribution: solve ηP = η by power iteration.
    let mut eta = [1.0 / 3.0; 3];
    for _ in 0..10_000 {
        let next: Vec<f64> = (0..3)
            .map(|j| (0..3).map(|i| eta[i] * p[i][j]).sum())
            .collect();
        eta.copy_from_slice(&next);
    }
    let avg: f64 = (0..3).map(|i| eta[i] * c[i]).sum();
    // Poisson equation with h(0) = 0: two linear equations in h1, h2.
    // s = 0: 0 = c0 − ᾱ + p01 h1 + p02 h2;  s = 1: h1 = c1 − ᾱ + p11 h1 + p12 h2.
    let (a11, a12, b1) = (p[0][1], p[0][2], avg - c[0]);
    let (a21, a22, b2) = (p[1][1] - 1.0, p[1][2], avg - c[1]);
    let det = a11 * a22 - a12 * a21;
    Chain {
        p,
        c,
        avg,
        h1: (b1 * a22 - a12 * b2) / det,
        h2: (a11 * b2 - b1 * a21) / det,
    }
}

/// The next state of `chain` from `s`.
fn chain_step(p: &[[f64; 3]; 3], s: usize, rng: &mut ChaCha8Rng) -> usize {
    let x: f64 = rng.random();
    if x < p[s][0] {
        0
    } else if x < p[s][0] + p[s][1] {
        1
    } else {
        2
    }
}

fn one_hot(s: usize) -> ParamVector {
    let mut f = ParamVector::zeros();
    f[s] = 1.0;
    f
}

/// r's differences r_s − r_0 are the chain's differential values h1, h2 (to 0.05).
fn assert_differential_values(r: &ParamVector, h1: f64, h2: f64) {
    for (s, h) in [(1, h1), (2, h2)] {
        let got = r[s] - r[0];
        assert!((got - h).abs() < 0.05, "h{s}: {got} vs {h}");
    }
}

/// TD(λ) with one-hot features on `chain` learns ᾱ and h.
#[test]
fn td_lambda_with_average_cost_converges_on_a_markov_chain() {
    let Chain { p, c, avg, h1, h2 } = chain();

    let params = LearnerParams {
        critic_rate: 0.002,
        trace_decay: 0.5,
        average_cost_rate: 0.002,
        normalize_critic: false,
        ..Default::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut r, mut alpha, mut z) = (ParamVector::zeros(), 0.0, ParamVector::zeros());
    let mut s = 0;
    let (mut sum_r, mut sum_alpha, mut n) = (ParamVector::zeros(), 0.0, 0.0);
    for step in 0..400_000 {
        let next = chain_step(&p, s, &mut rng);
        let (q, q_next) = (r.dot(&one_hot(s)), r.dot(&one_hot(next)));
        let delta = td_error(c[s], q_next, q, alpha);
        critic_update(
            &mut r,
            &mut alpha,
            &mut z,
            &one_hot(s),
            delta,
            c[s],
            &params,
        );
        s = next;
        if step >= 200_000 {
            sum_r += r;
            sum_alpha += alpha;
            n += 1.0;
        }
    }
    let (r, alpha) = (sum_r / n, sum_alpha / n);
    assert!((alpha - avg).abs() < 0.02, "α = {alpha}, ᾱ = {avg}");
    assert_differential_values(&r, h1, h2);
}

/// The LSTD(λ) sums of the learner's `lstd_critic`, solved, give the same h on `chain`.
#[test]
fn lstd_critic_solves_the_markov_chain() {
    let Chain { p, c, avg, h1, h2 } = chain();
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let (mut a, mut b, mut z) = (
        ParamMatrix::zeros(),
        ParamVector::zeros(),
        ParamVector::zeros(),
    );
    let mut alpha = 0.0;
    let mut s = 0;
    for _ in 0..200_000 {
        let next = chain_step(&p, s, &mut rng);
        lstd_accumulate(
            &mut a,
            &mut b,
            &mut z,
            &one_hot(s),
            &one_hot(next),
            c[s] - alpha,
            0.5,
        );
        alpha += 0.002 * (c[s] - alpha);
        s = next;
    }
    let r = solve_lstd(&a, &b).expect("LSTD solve");
    // α's noise moves all r alike (one-hot features sum to 1): the differences are h.
    assert!((alpha - avg).abs() < 0.15, "α = {alpha}, ᾱ = {avg}");
    assert_differential_values(&r, h1, h2);
}

/// Saves `l` as a checkpoint, reloads it, and checks that the next `episodes` episodes and
/// the final states of both agree exactly.
fn assert_resumes_bit_identically(l: &mut ActorCritic, episodes: usize) {
    let saved = Checkpoint::of(l).to_json();
    let mut resumed = Checkpoint::from_json(&saved)
        .unwrap()
        .into_learner()
        .unwrap();
    for _ in 0..episodes {
        assert_eq!(l.run_episode().unwrap(), resumed.run_episode().unwrap());
    }
    assert_eq!(l.state(), resumed.state());
}

#[test]
fn lstd_critic_learner_solves_after_each_critic_episode_and_resets() {
    let params = LearnerParams {
        lstd_critic: true,
        trace_decay: 0.99,
        critic_warmup_episodes: 3,
        ..LearnerParams::default()
    };
    let start = ThetaPreset::Ht.theta(0.02);
    let mut l = learner_with(params, 8);
    let mut critics = vec![];
    for _ in 0..3 {
        let rec = l.run_episode().unwrap();
        assert_eq!((rec.phase, rec.theta), (Phase::Critic, start));
        let st = l.state();
        assert_eq!(Some(st.critic), solve_lstd(&st.lstd_a, &st.lstd_b));
        critics.push(st.critic);
    }
    assert!(critics[0] != ParamVector::zeros() && critics[1] != critics[0]);
    // The actor then moves θ with this critic; A and b are part of the saved state.
    let rec = l.run_episode().unwrap();
    assert_eq!(rec.phase, Phase::Actor);
    assert_ne!(rec.theta, start);
    assert_resumes_bit_identically(&mut l, 4);
    l.reset_critic();
    let st = l.state();
    assert_eq!(
        (st.critic, st.lstd_a, st.lstd_b),
        (
            ParamVector::zeros(),
            ParamMatrix::zeros(),
            ParamVector::zeros()
        )
    );
    let bad = LearnerParams {
        lstd_critic: true,
        value_baseline: true,
        ..LearnerParams::default()
    };
    let err = ActorCritic::new(ModelParams::default(), bad, start, 8).expect_err("accepted");
    assert!(err.to_string().contains("learner.lstd_critic"), "{err}");
}

#[test]
fn critic_averaging_keeps_eq14_and_feeds_the_actor_the_mean() {
    const MEMORY: u64 = 3;
    let params = LearnerParams {
        critic_averaging_episodes: MEMORY,
        critic_warmup_episodes: 5,
        ..LearnerParams::default()
    };
    let mut averaged = learner_with(params, 9);
    let mut plain = learner_with(
        LearnerParams {
            critic_averaging_episodes: 0,
            ..params
        },
        9,
    );
    // r itself follows eq. 14 exactly as without averaging; r̄ is the running mean of the r
    // after each critic episode, then exponential with memory M.
    let mut expected_mean = ParamVector::zeros();
    for k in 1..=5u64 {
        let (a, b) = (
            averaged.run_episode().unwrap(),
            plain.run_episode().unwrap(),
        );
        assert_eq!((a, averaged.state().critic), (b, plain.state().critic));
        let r = averaged.state().critic;
        expected_mean += (r - expected_mean) / k.min(MEMORY) as f64;
        let st = averaged.state();
        assert_eq!(st.critic_mean_episodes, k);
        assert!((st.critic_mean - expected_mean).norm() <= 1e-15 * expected_mean.norm());
    }
    assert!(averaged.state().critic_mean != averaged.state().critic);
    // An actor episode reads r̄: with r = 0 and r̄ ≠ 0 it moves θ; without averaging r = 0
    // leaves θ exactly in place. Natural gradient: θ moves by exactly β·r̄ per update.
    let start = ThetaPreset::Ht.theta(0.02);
    let mean = ParamVector::from_fn(|i, _| (i as f64 - 3.5) * 1e-3);
    let actor_episode = |params: LearnerParams| {
        let state = LearnerState {
            theta: start,
            critic: ParamVector::zeros(),
            average_cost: 0.5,
            episodes: 7, // odd: an actor episode (critic first)
            rng: ChaCha8Rng::seed_from_u64(4),
            value_weights: ValueVector::zeros(),
            lstd_a: ParamMatrix::zeros(),
            lstd_b: ParamVector::zeros(),
            critic_mean: mean,
            critic_mean_episodes: 2,
            simulated_s: 0.0,
        };
        let mut l = ActorCritic::from_state(ModelParams::default(), params, state).unwrap();
        let record = l.run_episode().unwrap();
        assert_eq!(record.phase, Phase::Actor);
        assert_eq!(l.state().critic_mean, mean, "an actor episode changed r̄");
        record
    };
    let base = LearnerParams {
        actor_rate: 1e-3,
        ..LearnerParams::default()
    };
    assert_eq!(actor_episode(base).theta, start);
    let moved = actor_episode(LearnerParams {
        critic_averaging_episodes: MEMORY,
        ..base
    });
    assert!(
        (0..8).all(|i| moved.theta.0[i] != start.0[i]),
        "{:?}",
        moved.theta
    );
    let natural = LearnerParams {
        critic_averaging_episodes: MEMORY,
        natural_gradient: true,
        ..base
    };
    let record = actor_episode(natural);
    let updates = record.steps - 1 + record.fell as u32;
    for i in 0..8 {
        let expected = start.0[i] - updates as f64 * base.actor_rate * mean[i];
        assert!((record.theta.0[i] - expected).abs() < 1e-12, "θ{}", i + 1);
    }
    // Saved and resumed bit-identically, forgotten on re-training, refused with LSTD.
    assert_resumes_bit_identically(&mut averaged, 4);
    averaged.reset_critic();
    let st = averaged.state();
    assert_eq!(
        (st.critic_mean, st.critic_mean_episodes),
        (ParamVector::zeros(), 0)
    );
    let bad = LearnerParams {
        lstd_critic: true,
        critic_averaging_episodes: 10,
        ..LearnerParams::default()
    };
    let err = ActorCritic::new(ModelParams::default(), bad, start, 8).expect_err("accepted");
    assert!(
        err.to_string()
            .contains("learner.critic_averaging_episodes"),
        "{err}"
    );
}

#[test]
fn actor_update_moves_theta_by_beta_q_psi() {
    let theta = ThetaPreset::Ht.theta(0.05);
    let psi = ParamVector::from_fn(|i, _| (i as f64 - 4.0) * 0.3);
    let (beta, q) = (1e-4, 2.5);
    let loose = LearnerParams {
        actor_rate: beta,
        max_actor_step: 1.0,
        max_variance_step: 1.0,
        ..Default::default()
    };
    let next = actor_update(&theta, q, &psi, &loose);
    for i in 0..9 {
        let moved = next.0[i] - theta.0[i];
        assert!(
            (moved + beta * q * psi[i]).abs() < 1e-15,
            "θ{}: moved {moved}",
            i + 1
        );
    }
    // The per-step bounds and the variance range hold.
    let tight = LearnerParams {
        actor_rate: 1.0,
        ..Default::default()
    };
    let clamped = actor_update(&theta, 100.0, &psi, &tight);
    assert!((clamped.0[0] - theta.0[0] - tight.max_actor_step).abs() < 1e-15);
    assert!((clamped.0[8] - theta.0[8] * (1.0 - tight.max_variance_step)).abs() < 1e-15);
    let floored = actor_update(&ThetaPreset::Ht.theta(0.001), 100.0, &psi, &tight);
    assert_eq!(floored.0[8], tight.variance_floor);
}

fn learner(seed: u64) -> ActorCritic {
    learner_with(LearnerParams::default(), seed)
}

/// A learner on level ground from θ_HT with θ9 = 0.02.
fn learner_with(params: LearnerParams, seed: u64) -> ActorCritic {
    learner_from(params, ThetaPreset::Ht, seed)
}

/// A learner on level ground from `preset` with θ9 = 0.02.
fn learner_from(params: LearnerParams, preset: ThetaPreset, seed: u64) -> ActorCritic {
    ActorCritic::new(ModelParams::default(), params, preset.theta(0.02), seed).unwrap()
}

#[test]
fn training_is_bit_identical_repeated_and_resumed() {
    let episodes = 200;
    let mut a = learner(21);
    let rec_a: Vec<_> = (0..episodes).map(|_| a.run_episode().unwrap()).collect();
    let mut b = learner(21);
    let rec_b: Vec<_> = (0..episodes).map(|_| b.run_episode().unwrap()).collect();
    assert_eq!(rec_a, rec_b);
    assert_eq!(a.state(), b.state());
    // Interrupted after 77 episodes, saved as JSON, resumed.
    let mut c = learner(21);
    let mut rec_c: Vec<_> = (0..77).map(|_| c.run_episode().unwrap()).collect();
    let saved = serde_json::to_string(c.state()).unwrap();
    let state: LearnerState = serde_json::from_str(&saved).unwrap();
    let mut d =
        ActorCritic::from_state(ModelParams::default(), LearnerParams::default(), state).unwrap();
    rec_c.extend((77..episodes).map(|_| d.run_episode().unwrap()));
    assert_eq!(rec_a, rec_c);
    assert_eq!(a.state(), d.state());
    // The learner did learn something: θ moved and the critic is non-zero.
    assert_ne!(a.theta(), ThetaPreset::Ht.theta(0.02));
    assert!(a.state().critic.norm() > 0.0);
}

#[test]
fn evaluation_does_not_depend_on_the_thread_count() {
    let task = TestTask {
        theta: ThetaPreset::Ht.theta(0.05),
        trials: 12,
        limit_s: 4.0,
        seed: 9,
        perturb: true,
        push: None,
    };
    let m = ModelParams::default();
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run_test_task(&m, &task).unwrap())
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one, two);
    assert_eq!(one.trials, 12);
    assert!(one.mean_walk_time_s > 0.0 && one.mean_walk_time_s <= 4.0);
}

#[test]
fn a_test_task_run_trial_by_trial_sums_as_the_whole() {
    let task = TestTask {
        theta: ThetaPreset::RlFlat.theta(0.01),
        trials: 6,
        limit_s: 4.0,
        seed: 3,
        perturb: true,
        push: None,
    };
    let m = ModelParams::default();
    let whole = run_test_task(&m, &task).unwrap();
    let mut tally = TestTally::default();
    assert_eq!(tally.summary(), None);
    for i in 0..task.trials {
        let result = run_trial(&m, &task, i).unwrap();
        // The same trial run 13 control steps at a time ends the same, bit for bit.
        let mut trial = Trial::start(&m, &task, i).unwrap();
        let mut calls = 1;
        let stepped = loop {
            match trial.advance(13).unwrap() {
                Some(r) => break r,
                None => calls += 1,
            }
        };
        assert_eq!(stepped, result);
        // It ran up to the control step in which it fell, or to the limit.
        let run_s = trial.steps_run() as f64 * 0.01;
        assert!(result.walk_time_s <= run_s + 1e-9 && result.walk_time_s > run_s - 0.01 - 1e-9);
        assert_eq!(calls, trial.steps_run().div_ceil(13));
        tally.add(result);
    }
    assert_eq!(tally.trials(), 6);
    assert_eq!(tally.summary(), Some(whole.clone()));
    // Some trials fall and some walk, so both branches of the count are used.
    assert!(whole.successes > 0 && whole.successes < 6, "{whole:?}");
}

#[test]
fn learner_presets_parse_by_name_and_validate() {
    for p in LearnerPreset::ALL {
        assert_eq!(p.name().parse::<LearnerPreset>(), Ok(p));
        p.params().validate().unwrap();
    }
    assert_eq!(LearnerPreset::Default.params(), LearnerParams::default());
    let err = "averaged".parse::<LearnerPreset>().unwrap_err();
    assert!(
        err.contains("`averaged`") && err.contains("averaged-td"),
        "{err}"
    );
    // "averaged-td" starts with critic-only episodes and keeps θ9 at 0.1.
    let start = ThetaPreset::Ht.theta(0.1);
    let params = LearnerPreset::AveragedTd.params();
    let mut l = ActorCritic::new(ModelParams::default(), params, start, 4).unwrap();
    for _ in 0..3 {
        let r = l.run_episode().unwrap();
        assert_eq!((r.phase, r.theta), (Phase::Critic, start));
    }
    assert!(l.state().critic.norm() > 0.0);
    // "slow-td" is docs/model.md §10's learner with other rates: eq. 14's critic read
    // directly, no averaged or least-squares critic, no extra terms (docs/ablations.md §5.12).
    let slow = LearnerPreset::SlowTd.params();
    let file = r#"{"trace_decay":0.99,"critic_rate":0.002,"variance_floor":0.1,"variance_ceiling":0.1,"critic_warmup_episodes":1000,"actor_rate":3e-5}"#;
    assert_eq!(slow, serde_json::from_str::<LearnerParams>(file).unwrap());
    assert!(!slow.lstd_critic && slow.critic_averaging_episodes == 0);
    assert!(!slow.natural_gradient && !slow.value_baseline && slow.fall_penalty == 0.0);
    // "slow-td-retrain" is the file docs/ablations.md §5.12's re-trainings read: slow-td with a 4,000-episode
    // warm-up, and nothing else changed.
    let retrain = LearnerPreset::SlowTdRetrain.params();
    let file = r#"{"trace_decay":0.99,"critic_rate":0.002,"variance_floor":0.1,"variance_ceiling":0.1,"critic_warmup_episodes":4000,"actor_rate":3e-5}"#;
    assert_eq!(
        retrain,
        serde_json::from_str::<LearnerParams>(file).unwrap()
    );
}

#[test]
fn critic_warmup_updates_only_the_critic_then_alternates() {
    let params = LearnerParams {
        critic_warmup_episodes: 5,
        ..LearnerParams::default()
    };
    let start = ThetaPreset::Ht.theta(0.02);
    let mut l = ActorCritic::new(ModelParams::default(), params, start, 3).unwrap();
    let records: Vec<_> = (0..9).map(|_| l.run_episode().unwrap()).collect();
    for r in &records[..5] {
        assert_eq!(r.phase, Phase::Critic, "episode {}", r.episode);
        assert_eq!(r.theta, start, "the actor moved during the warm-up");
    }
    let after: Vec<Phase> = records[5..].iter().map(|r| r.phase).collect();
    assert_eq!(
        after,
        [Phase::Actor, Phase::Critic, Phase::Actor, Phase::Critic]
    );
    assert_ne!(
        records[5].theta, start,
        "the actor did not learn after the warm-up"
    );
    // Re-training does not repeat the warm-up: the count is of the run's episodes.
    l.reset_critic();
    assert_eq!(l.next_phase(), Phase::Actor);
}

#[test]
fn natural_gradient_ablation_steps_along_the_critic_weights() {
    let params = LearnerParams {
        natural_gradient: true,
        actor_rate: 1e-3,
        ..LearnerParams::default()
    };
    let start = ThetaPreset::Ht.theta(0.02);
    let critic = ParamVector::from_fn(|i, _| (i as f64 - 3.5) * 1e-3);
    let state = LearnerState {
        theta: start,
        critic,
        average_cost: 0.5,
        episodes: 1, // odd: an actor episode (critic first)
        rng: ChaCha8Rng::seed_from_u64(4),
        value_weights: ValueVector::zeros(),
        lstd_a: ParamMatrix::zeros(),
        lstd_b: ParamVector::zeros(),
        critic_mean: ParamVector::zeros(),
        critic_mean_episodes: 0,
        simulated_s: 0.0,
    };
    let mut l = ActorCritic::from_state(ModelParams::default(), params, state).unwrap();
    let record = l.run_episode().unwrap();
    assert_eq!(record.phase, Phase::Actor);
    // One update per learnt transition: steps − 1, plus the terminal one after a fall.
    let updates = record.steps - 1 + record.fell as u32;
    for i in 0..8 {
        let expected = start.0[i] - updates as f64 * params.actor_rate * critic[i];
        assert!(
            (record.theta.0[i] - expected).abs() < 1e-12,
            "θ{}: {} vs {expected}",
            i + 1,
            record.theta.0[i]
        );
    }
    assert_eq!(
        l.state().critic,
        critic,
        "the critic learnt in an actor episode"
    );
}

#[test]
fn actor_rate_schedule_decays_as_one_over_episodes() {
    let params = LearnerParams {
        actor_rate: 1e-5,
        actor_rate_decay_episodes: 2,
        ..LearnerParams::default()
    };
    let mut l = learner_with(params, 5);
    assert_eq!(l.actor_rate_now(), 1e-5);
    l.run_episode().unwrap();
    l.run_episode().unwrap();
    assert_eq!(l.actor_rate_now(), 1e-5 / 2.0);
    l.run_episode().unwrap();
    l.run_episode().unwrap();
    assert_eq!(l.actor_rate_now(), 1e-5 / 3.0);
    // The schedule is what the actor uses: the same episode with β/3 fixed gives the same θ.
    let fixed = LearnerParams {
        actor_rate: 1e-5 / 3.0,
        actor_rate_decay_episodes: 0,
        ..params
    };
    let mut twin =
        ActorCritic::from_state(ModelParams::default(), fixed, l.state().clone()).unwrap();
    assert_eq!(l.next_phase(), Phase::Critic);
    l.run_episode().unwrap();
    twin.run_episode().unwrap();
    let (a, b) = (l.run_episode().unwrap(), twin.run_episode().unwrap());
    assert_eq!(a.phase, Phase::Actor);
    assert_ne!(a.theta, b.theta, "episode 6 uses β/(1 + 5/2), not β/3");
    let constant = LearnerParams {
        actor_rate: 1e-5 / (1.0 + 5.0 / 2.0),
        actor_rate_decay_episodes: 0,
        ..params
    };
    let mut l2 = learner_with(params, 5);
    for _ in 0..5 {
        l2.run_episode().unwrap();
    }
    let mut twin2 =
        ActorCritic::from_state(ModelParams::default(), constant, l2.state().clone()).unwrap();
    assert_eq!(l2.run_episode().unwrap(), twin2.run_episode().unwrap());
}

#[test]
fn value_baseline_ablation_learns_w_in_critic_episodes_only() {
    let params = LearnerParams {
        value_baseline: true,
        ..LearnerParams::default()
    };
    let mut l = learner_with(params, 6);
    assert_eq!(l.run_episode().unwrap().phase, Phase::Critic);
    let w = l.state().value_weights;
    assert!(w.iter().any(|v| *v != 0.0) && w.iter().all(|v| v.is_finite()));
    assert_eq!(l.run_episode().unwrap().phase, Phase::Actor);
    assert_eq!(l.state().value_weights, w, "w moved in an actor episode");
    // It is part of the saved state, and a critic reset forgets it.
    let saved: LearnerState =
        serde_json::from_str(&serde_json::to_string(l.state()).unwrap()).unwrap();
    assert_eq!(saved.value_weights, w);
    l.reset_critic();
    assert_eq!(l.state().value_weights, ValueVector::zeros());
    // Off (the default), w stays zero.
    let mut off = learner(6);
    off.run_episode().unwrap();
    assert_eq!(off.state().value_weights, ValueVector::zeros());
}

#[test]
fn fall_penalty_ablation_costs_only_the_falling_transition() {
    let penalty = 10.0;
    let with = LearnerParams {
        fall_penalty: penalty,
        ..LearnerParams::default()
    };
    // θ = 0 falls within 0.3 s: the first (critic) episode ends in a fall.
    let mut plain = learner_from(LearnerParams::default(), ThetaPreset::Zero, 5);
    let mut penalised = learner_from(with, ThetaPreset::Zero, 5);
    let (a, b) = (
        plain.run_episode().unwrap(),
        penalised.run_episode().unwrap(),
    );
    assert!(a.fell && a.phase == Phase::Critic);
    assert_eq!(
        (a.steps, a.mean_cost),
        (b.steps, b.mean_cost),
        "eq. 21 as recorded"
    );
    let kappa = LearnerParams::default().average_cost_rate;
    let d_alpha = b.average_cost - a.average_cost;
    assert!((d_alpha - kappa * penalty).abs() < 1e-12, "Δα = {d_alpha}");
    assert_ne!(plain.state().critic, penalised.state().critic);
    // θ_HT walks the full 5 s: no fall, no penalty, bit-identical.
    let mut plain = learner_with(LearnerParams::default(), 5);
    let mut penalised = learner_with(with, 5);
    let (a, b) = (
        plain.run_episode().unwrap(),
        penalised.run_episode().unwrap(),
    );
    assert!(!a.fell);
    assert_eq!(a, b);
    assert_eq!(plain.state().critic, penalised.state().critic);
    // A negative penalty is refused by name.
    let bad = LearnerParams {
        fall_penalty: -1.0,
        ..LearnerParams::default()
    };
    let err = ActorCritic::new(ModelParams::default(), bad, ThetaPreset::Ht.theta(0.02), 5)
        .expect_err("a negative fall penalty was accepted");
    assert!(err.to_string().contains("learner.fall_penalty"), "{err}");
}
