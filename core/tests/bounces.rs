//! Bounces: feet that touch the ground after less than the least swing time
//! (`sim::Contacts::bounces`), counted the same by the scalar simulator, the SIMD lanes, a
//! learning walk and a run's summary.

use cpg_biped_core::evaluate::{walk, WalkEpisode};
use cpg_biped_core::lane_trials::{run_episode, run_episodes};
use cpg_biped_core::run::{simulate, RunConfig};
use cpg_biped_core::{ModelParams, Theta, ThetaPreset};

/// A walker CMA-ES found from θ = 0 (seed 7 before the check counted bounces): its feet
/// chatter on the ground, and it walks 1000 s in 71 of 100 trials (docs/robustness.md §5).
fn chattering(variance: f64) -> Theta {
    Theta::new(
        [
            7.414994927897072,
            -1.3235430304137625,
            1.5737132476537188,
            4.124942098946658,
            2.992809393324003,
            9.5899037102534,
            -0.02256928782898099,
            3.1201949437485132,
        ],
        variance,
    )
}

/// thetas/cma-es-zero.json, a walker whose feet do not bounce.
fn clean_walker(variance: f64) -> Theta {
    Theta::new(
        [
            3.4684402731483823,
            -0.17305513310910087,
            2.012087199428595,
            3.052263719434377,
            1.5253819139664933,
            3.118814018777307,
            0.8040574994735785,
            2.4950535593693206,
        ],
        variance,
    )
}

/// The chattering walker bounces more often than it touches down; θ_HT bounces at most
/// once in 30 s. A run's summary and a learning walk count alike.
#[test]
fn a_chattering_gait_bounces_and_a_clean_one_does_not() {
    let model = ModelParams::default();
    let config = |theta| RunConfig {
        theta,
        seed: 0,
        perturb: false,
        duration_s: 30.0,
        stop_on_fall: true,
    };
    let chatter = simulate(&model, &config(chattering(0.0))).unwrap();
    assert!(!chatter.fell);
    assert!(chatter.touchdowns > 40, "{chatter:?}");
    assert!(chatter.bounces > chatter.touchdowns, "{chatter:?}");
    let clean = simulate(&model, &config(ThetaPreset::Ht.theta(0.0))).unwrap();
    assert!(!clean.fell);
    assert!(clean.touchdowns > 40, "{clean:?}");
    assert!(clean.bounces <= 1, "{clean:?}");

    // The check's walks: 100 s at θ9 = 0.05.
    for index in 0..3 {
        let w = walk(&model, &chattering(0.05), 1, index, 100.0, false).unwrap();
        assert!(w.walked(), "walk {index}: {w:?}");
        assert!(
            w.bounces > w.touchdowns && w.touchdowns > 100,
            "walk {index}: {w:?}"
        );
        assert!(!w.walked_cleanly(1.0) && w.walked_cleanly(f64::from(w.bounces)));
        let w = walk(&model, &clean_walker(0.05), 1, index, 100.0, false).unwrap();
        assert!(w.walked_cleanly(0.05), "clean walk {index}: {w:?}");
    }
}

/// Walks in SIMD lanes count the bounces of the scalar walks, with 1 and 2 threads.
#[test]
fn lanes_count_the_bounces_of_the_scalar_walks() {
    let model = ModelParams::default();
    let thetas = [chattering(0.05), ThetaPreset::Ht.theta(0.01)];
    let start =
        |i: usize| WalkEpisode::start(&model, &thetas[i % 2], 2, i as u64, 12.0, false, None);
    let scalar: Vec<_> = (0..6)
        .map(|i| run_episode(start(i).unwrap()).unwrap())
        .collect();
    assert!(scalar.iter().step_by(2).all(|w| w.bounces > 0));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let lanes: Vec<_> = pool.install(|| run_episodes(6, start));
        for (i, (l, s)) in lanes.into_iter().zip(&scalar).enumerate() {
            assert_eq!(&l.unwrap(), s, "walk {i}, {threads} threads");
        }
    }
}
