//! The learner interface: every learner is deterministic under its seed whatever the thread
//! count, and a run saved and resumed equals an uninterrupted one, bit for bit.

use cpg_biped_core::learner::batch::run_walks;
use cpg_biped_core::learner::cma_es::{CmaEs, CmaEsParams, Objective, SearchSpace};
use cpg_biped_core::learner::natural_ac::{NacParams, NaturalActorCritic};
use cpg_biped_core::learner::{
    from_checkpoint_json, ActorCritic, BatchLearner, CurveRow, Learner, LearnerParams, WalkJob,
    WalkOutcome,
};
use cpg_biped_core::{ModelParams, ThetaPreset};

/// Short walks, so that each learner's few iterations take well under a second.
fn cma_es(seed: u64) -> CmaEs {
    let params = CmaEsParams {
        population: 6,
        trials: 2,
        episode_s: 1.0,
        check_trials: 3,
        check_s: 1.0,
        ..CmaEsParams::default()
    };
    CmaEs::new(
        ModelParams::default(),
        params,
        &ThetaPreset::Zero.theta(0.0),
        seed,
    )
    .unwrap()
}

fn nac(seed: u64) -> NaturalActorCritic {
    let params = NacParams {
        batch: 12,
        episode_s: 1.0,
        check_trials: 3,
        check_s: 1.0,
        ..NacParams::default()
    };
    NaturalActorCritic::new(
        ModelParams::default(),
        params,
        &ThetaPreset::Ht.theta(0.0),
        seed,
    )
    .unwrap()
}

fn actor_critic(seed: u64) -> ActorCritic {
    let params = LearnerParams {
        episode_s: 0.5,
        ..LearnerParams::default()
    };
    ActorCritic::new(
        ModelParams::default(),
        params,
        ThetaPreset::Ht.theta(0.02),
        seed,
    )
    .unwrap()
}

/// A learner made from its seed.
type MakeLearner = fn(u64) -> Box<dyn Learner>;
/// A batch learner made from its seed.
type MakeBatchLearner = fn(u64) -> Box<dyn BatchLearner>;

fn rows(learner: &mut dyn Learner, n: usize) -> Vec<CurveRow> {
    (0..n).map(|_| learner.iterate().unwrap()).collect()
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn the_same_seed_gives_the_same_run_with_one_and_two_threads() {
    let makers: [(&str, MakeLearner); 2] = [
        ("cma-es", |s| Box::new(cma_es(s))),
        ("nac", |s| Box::new(nac(s))),
    ];
    for (name, make) in makers {
        let one = in_pool(1, || {
            let mut l = make(5);
            (rows(l.as_mut(), 4), l.checkpoint_json())
        });
        let two = in_pool(2, || {
            let mut l = make(5);
            (rows(l.as_mut(), 4), l.checkpoint_json())
        });
        assert_eq!(one, two, "{name}");
        // A different seed is a different run.
        let mut other = make(6);
        assert_ne!(rows(other.as_mut(), 4), one.0, "{name}");
    }
}

#[test]
fn a_resumed_run_equals_an_uninterrupted_one() {
    let makers: [(&str, MakeLearner); 3] = [
        ("cma-es", |s| Box::new(cma_es(s))),
        ("nac", |s| Box::new(nac(s))),
        ("actor-critic", |s| Box::new(actor_critic(s))),
    ];
    for (name, make) in makers {
        let mut whole = make(9);
        let all = rows(whole.as_mut(), 6);
        let mut first = make(9);
        let mut resumed_rows = rows(first.as_mut(), 3);
        // "Killed" here: only the checkpoint's JSON survives.
        let text = first.checkpoint_json();
        drop(first);
        let mut resumed = from_checkpoint_json(&text).unwrap();
        assert_eq!(resumed.name(), whole.name());
        resumed_rows.extend(rows(resumed.as_mut(), 3));
        assert_eq!(resumed_rows, all, "{name}");
        assert_eq!(resumed.checkpoint_json(), whole.checkpoint_json(), "{name}");
        assert_eq!(resumed.episodes(), whole.episodes());
        assert!(whole.simulated_s() > 0.0);
    }
}

#[test]
fn every_walk_counts_as_an_episode() {
    let mut l = cma_es(2);
    let mut episodes = 0;
    for _ in 0..5 {
        let CurveRow::Iteration(r) = l.iterate().unwrap() else {
            panic!("CMA-ES reports iterations")
        };
        let checked = r.check.map_or(0, |[_, n]| n as u64);
        episodes += 6 * 2 + checked;
        assert_eq!(r.episode, episodes);
        assert_eq!(l.episodes(), episodes);
        assert!(r.simulated_s <= episodes as f64 * 1.0 + 1e-9);
    }
}

#[test]
fn the_cpg_search_changes_the_model_it_recommends() {
    let params = CmaEsParams {
        population: 6,
        trials: 1,
        episode_s: 0.5,
        check_trials: 1,
        check_s: 0.5,
        search: SearchSpace::FeedbackAndCpg,
        objective: Objective::Speed,
        ..CmaEsParams::default()
    };
    let model = ModelParams::default();
    let mut l = CmaEs::new(model.clone(), params, &ThetaPreset::Ht.theta(0.0), 1).unwrap();
    assert_eq!(l.state().optimizer.mean.len(), 18);
    l.iterate().unwrap();
    let r = l.recommended().unwrap();
    assert_ne!(r.model.oscillator.u0, model.oscillator.u0);
    assert_ne!(r.model.torque, model.torque);
    // The feedback search keeps the model.
    let mut plain = cma_es(1);
    plain.iterate().unwrap();
    assert_eq!(plain.recommended().unwrap().model, model);
    assert_eq!(plain.recommended().unwrap().theta.variance(), 0.01);
}

/// A mean whose CPG genes scale a constant out of range is an error naming the constant,
/// not a silent fallback: a checkpoint holding one is refused.
#[test]
fn a_cpg_gene_out_of_range_is_an_error_naming_its_constant() {
    let params = CmaEsParams {
        search: SearchSpace::FeedbackAndCpg,
        ..CmaEsParams::default()
    };
    let l = CmaEs::new(
        ModelParams::default(),
        params,
        &ThetaPreset::Ht.theta(0.0),
        1,
    )
    .unwrap();
    let mut checkpoint: serde_json::Value = serde_json::from_str(&l.checkpoint_json()).unwrap();
    // nalgebra writes a vector as [entries, rows, columns]; gene 8 scales u0.
    checkpoint["state"]["optimizer"]["mean"][0][8] = serde_json::json!(1e6);
    let err = CmaEs::from_checkpoint_json(&checkpoint.to_string()).unwrap_err();
    assert!(err.to_string().contains("oscillator.u0"), "{err}");
}

/// A check walk of `check_s` counts one episode per `episode_s` it starts, and a run whose
/// checks keep failing starts again from its first mean.
#[test]
fn long_checks_count_their_episodes_and_failed_checks_restart_the_search() {
    let params = CmaEsParams {
        population: 4,
        trials: 1,
        episode_s: 0.3,
        check_trials: 2,
        check_s: 3.0,
        // So noisy that θ_HT's 3 s check walks fall.
        check_variance: 4.0,
        restart_after_failed_checks: 1,
        ..CmaEsParams::default()
    };
    // θ_HT walks its 0.3 s walks at once, so every generation checks it on 3 s walks.
    let mut l = CmaEs::new(
        ModelParams::default(),
        params,
        &ThetaPreset::Ht.theta(0.0),
        4,
    )
    .unwrap();
    let mut episodes = 0;
    for _ in 0..4 {
        let before = l.state().restarts;
        let CurveRow::Iteration(r) = l.iterate().unwrap() else {
            panic!("CMA-ES reports iterations")
        };
        let [passed, of] = r.check.expect("θ_HT's candidates walk 0.3 s");
        assert_eq!(of, 2);
        // Each check walk counts ⌈t / 0.3 s⌉ episodes: at least 1, at most 10.
        let counted = r.episode - episodes - 4;
        assert!((2..=20).contains(&counted), "{counted}");
        assert!(passed < of, "a check at θ9 = 4 passed");
        episodes = r.episode;
        assert_eq!(l.state().restarts, before + 1);
        assert_eq!(l.state().optimizer.sigma, params.sigma0);
        assert_eq!(l.state().optimizer.mean.as_slice(), &l.state().start[..]);
        assert!(!l.finished());
        // With no check passed, the run recommends its best checked mean, not the restarted
        // one.
        let (genome, walked, _) = l.state().best_check.clone().expect("a check failed");
        let r = l.recommended().unwrap();
        assert!(
            r.selected_by.contains("best check so far"),
            "{}",
            r.selected_by
        );
        assert_eq!(r.theta.0[..8], genome[..8]);
        assert!(walked < 2);
    }
}

/// A search that stalls, no candidate ever walking all its walks and so no check, starts
/// again from its first mean after `restart_after_generations_without_check` generations.
#[test]
fn a_search_without_checks_restarts_after_its_limit() {
    let params = CmaEsParams {
        population: 4,
        trials: 1,
        episode_s: 2.0,
        sigma0: 1e-6,
        restart_after_generations_without_check: 3,
        ..CmaEsParams::default()
    };
    // θ = 0 with a tiny σ falls within 2 s in every walk.
    let mut l = CmaEs::new(
        ModelParams::default(),
        params,
        &ThetaPreset::Zero.theta(0.0),
        4,
    )
    .unwrap();
    for generation in 1..=6 {
        let CurveRow::Iteration(r) = l.iterate().unwrap() else {
            panic!("CMA-ES reports iterations")
        };
        assert!(r.check.is_none(), "θ ≈ 0 walked 2 s");
        assert_eq!(
            l.state().restarts,
            generation / 3,
            "generation {generation}"
        );
        assert_eq!(l.state().generations_without_check, generation % 3);
    }
    assert_eq!(l.state().optimizer.sigma, params.sigma0);
    assert_eq!(l.state().optimizer.mean.as_slice(), &l.state().start[..]);
}

/// The page runs a batch learner's walks one job at a time in Web Workers, from the jobs'
/// JSON: in any order, given back in job order, the run is the same as `iterate`'s on rayon.
#[test]
fn walks_run_one_by_one_from_json_give_the_same_run() {
    let makers: [(&str, MakeBatchLearner); 2] = [
        ("cma-es", |s| Box::new(cma_es(s))),
        ("nac", |s| Box::new(nac(s))),
    ];
    for (name, make) in makers {
        let mut whole = make(3);
        let expected: Vec<CurveRow> = (0..4).map(|_| whole.iterate().unwrap()).collect();
        let mut piecewise = make(3);
        let mut got = Vec::new();
        let mut checks = 0;
        while got.len() < expected.len() {
            let jobs = piecewise.ask_walks().unwrap();
            // Asking again before telling gives the same walks.
            assert_eq!(piecewise.ask_walks().unwrap(), jobs, "{name}");
            let mut outcomes: Vec<Option<WalkOutcome>> = vec![None; jobs.len()];
            for i in (0..jobs.len()).rev() {
                let job: WalkJob =
                    serde_json::from_str(&serde_json::to_string(&jobs[i]).unwrap()).unwrap();
                let text = serde_json::to_string(&job.run().unwrap()).unwrap();
                outcomes[i] = Some(serde_json::from_str(&text).unwrap());
            }
            let outcomes: Vec<WalkOutcome> = outcomes.into_iter().map(Option::unwrap).collect();
            match piecewise.tell_walks(&outcomes).unwrap() {
                Some(row) => got.push(row),
                None => checks += 1,
            }
        }
        assert_eq!(got, expected, "{name}");
        assert_eq!(
            piecewise.checkpoint_json(),
            whole.checkpoint_json(),
            "{name}"
        );
        let checked = expected
            .iter()
            .filter(|r| matches!(r, CurveRow::Iteration(r) if r.check.is_some()))
            .count();
        assert_eq!(checks, checked, "{name}: one more ask per check");
    }
}

/// A checkpoint taken while a generation's walks are out is the state before it: resumed, it
/// runs that generation again, as an uninterrupted run does. Outcomes of the wrong number
/// are refused by name and leave the learner as it was.
#[test]
fn a_checkpoint_between_ask_and_tell_resumes_the_generation() {
    let makers: [(&str, MakeBatchLearner); 2] = [
        ("cma-es", |s| Box::new(cma_es(s))),
        ("nac", |s| Box::new(nac(s))),
    ];
    for (name, make) in makers {
        let mut whole = make(4);
        let expected: Vec<CurveRow> = (0..3).map(|_| whole.iterate().unwrap()).collect();
        let mut first = make(4);
        let mut got = vec![first.iterate().unwrap()];
        let jobs = first.ask_walks().unwrap();
        let text = first.checkpoint_json();
        let outcomes = run_walks(&jobs[..1]).unwrap();
        let err = first.tell_walks(&outcomes).unwrap_err().to_string();
        assert!(err.contains("outcomes"), "{name}: {err}");
        assert_eq!(first.checkpoint_json(), text, "{name}");
        let mut resumed = from_checkpoint_json(&text).unwrap();
        got.extend((0..2).map(|_| resumed.iterate().unwrap()));
        assert_eq!(got, expected, "{name}");
        // The refused learner goes on as the uninterrupted one.
        let again: Vec<CurveRow> = (0..2).map(|_| first.iterate().unwrap()).collect();
        assert_eq!(again, expected[1..], "{name}");
        assert!(first
            .tell_walks(&[])
            .unwrap_err()
            .to_string()
            .contains("no walks"));
    }
}

/// Every row names the θ of its best walker; CMA-ES's is its best candidate, which walked
/// the row's best walking time.
#[test]
fn each_row_names_its_best_walker() {
    let mut l = cma_es(2);
    for _ in 0..3 {
        let CurveRow::Iteration(r) = l.iterate().unwrap() else {
            panic!("CMA-ES reports iterations")
        };
        let best = r.best_theta.expect("recorded");
        assert_eq!(best.variance(), 0.01);
        assert_eq!(r.check.is_some(), r.check_mean_walk_s.is_some());
        assert!(r.best_walk_s > 0.0 && r.best_walk_s <= 1.0);
    }
}

/// A training set: every walk of a batch walks a condition drawn from the set (CMA-ES's
/// candidates share walk k's), the same at 1 and 2 threads; the check walks each condition;
/// a resumed run keeps its set.
#[test]
fn a_training_set_draws_the_same_conditions_at_one_and_two_threads() {
    use cpg_biped_core::learner::training_set::TrainingSet;
    use cpg_biped_core::Terrain;
    let set = TrainingSet::parse(
        "level,slope:-5.7,rough:0.02,push:1",
        &ModelParams::default(),
        |_| unreachable!(),
    )
    .unwrap();
    type Make<'a> = Box<dyn Fn() -> Box<dyn BatchLearner> + Sync + 'a>;
    let learners: [(&str, Make); 2] = [
        (
            "cma-es",
            Box::new(|| Box::new(cma_es(3).with_training_set(set.clone()).unwrap())),
        ),
        (
            "nac",
            Box::new(|| Box::new(nac(3).with_training_set(set.clone()).unwrap())),
        ),
    ];
    for (name, make) in learners {
        let run = |threads| {
            in_pool(threads, || {
                let mut l = make();
                let jobs = l.ask_walks().unwrap();
                let rows = rows(l.as_mut(), 4);
                (jobs, rows, l.checkpoint_json())
            })
        };
        let (one, two) = (run(1), run(2));
        assert_eq!(one, two, "{name}");
        let (jobs, _, checkpoint) = one;
        let kind = |j: &WalkJob| match (&j.model.terrain, j.push) {
            (_, Some(_)) => "push",
            (Terrain::Level, None) => "level",
            (Terrain::Slope { .. }, None) => "slope",
            (Terrain::Rough(_), None) => "rough",
            _ => "other",
        };
        let kinds: std::collections::BTreeSet<_> = jobs.iter().map(kind).collect();
        if name == "cma-es" {
            // Walk k of every candidate walks the same condition.
            for pair in jobs.chunks(2).collect::<Vec<_>>().windows(2) {
                assert_eq!(kind(&pair[0][0]), kind(&pair[1][0]));
                assert_eq!(kind(&pair[0][1]), kind(&pair[1][1]));
            }
        } else {
            assert_eq!(kinds.len(), 4, "{kinds:?}");
        }
        assert!(!kinds.contains("other"));
        let resumed = cpg_biped_core::learner::from_checkpoint_json(&checkpoint).unwrap();
        assert_eq!(resumed.checkpoint_json(), checkpoint, "{name}");
        assert!(checkpoint.contains("\"terrains\""), "{name}");
        // A checkpoint whose set is broken is refused by name.
        let mut broken: serde_json::Value = serde_json::from_str(&checkpoint).unwrap();
        broken["terrains"]["conditions"] = serde_json::json!([]);
        let e = cpg_biped_core::learner::from_checkpoint_json(&broken.to_string())
            .err()
            .expect("an empty set is refused");
        assert!(e.to_string().contains("checkpoint.terrains"), "{name}: {e}");
    }
    // A check walks every condition: at least one walk of each.
    let mut l = cma_es(3).with_training_set(set).unwrap();
    for _ in 0..40 {
        let jobs = l.ask_walks().unwrap();
        let outcomes = run_walks(&jobs).unwrap();
        if l.tell_walks(&outcomes).unwrap().is_none() {
            let check = l.ask_walks().unwrap();
            assert_eq!(check.len(), 4);
            assert!(check.iter().any(|j| j.push.is_some()));
            assert!(check
                .iter()
                .any(|j| matches!(j.model.terrain, Terrain::Rough(_))));
            return;
        }
    }
    panic!("no check in 40 generations");
}
