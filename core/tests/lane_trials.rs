//! The batched simulator against the scalar one: every trial in a SIMD lane follows the
//! scalar trajectory bit for bit, including a lane refilled after a fall.

use cpg_biped_core::evaluate::{
    run_test_task, run_test_tasks, trial_start, TestTask, Trial, WalkEpisode,
};
use cpg_biped_core::lane_trials::{
    observe_stepped, run_episode, run_episodes, step_all, step_in_lanes,
};
use cpg_biped_core::learner::batch::{run_walks, WalkJob, WalkKind};
use cpg_biped_core::sim::OBSERVATION_SIZE;
use cpg_biped_core::{Control, ModelParams, Simulation, Terrain, Theta, ThetaPreset};

/// θ_HT, θ = 0 (falls within a second) and two learnt θ, with the test variance: lanes
/// whose trials end at very different times.
fn mixed_thetas() -> [Theta; 4] {
    [
        ThetaPreset::Ht.theta(0.01),
        ThetaPreset::Zero.theta(0.01),
        ThetaPreset::RlFlat.theta(0.01),
        ThetaPreset::RlSlope.theta(0.02),
    ]
}

fn bits(sim: &Simulation) -> Vec<u64> {
    let st = sim.state();
    st.x.iter()
        .chain(st.anchors.iter().flat_map(|a| [&a.x, &a.y]))
        .map(|v| v.to_bits())
        .collect()
}

/// Four lanes stepped together for 3 s equal four scalar runs, state and outcome, at every
/// control step; on level ground and on a slope.
#[test]
fn lanes_step_exactly_as_the_scalar_simulator() {
    for terrain in [Terrain::Level, Terrain::slope(-2.9)] {
        let mut model = ModelParams::default();
        model.terrain = terrain.clone();
        let start = |k: u64| trial_start(&model, 7, k, true).unwrap();
        let mut scalar: Vec<Simulation> = (0..4).map(start).collect();
        let mut lanes: Vec<Simulation> = (0..4).map(start).collect();
        let controls = mixed_thetas().map(Control::Stochastic);
        for step in 0..300 {
            let expected: Vec<_> = scalar
                .iter_mut()
                .zip(&controls)
                .map(|(s, c)| s.step(c).unwrap())
                .collect();
            let mut refs: Vec<&mut Simulation> = lanes.iter_mut().collect();
            let got = step_in_lanes(&mut refs, &controls);
            for k in 0..4 {
                assert_eq!(
                    got[k].as_ref().unwrap(),
                    &expected[k],
                    "{terrain:?} lane {k} step {step}"
                );
                assert_eq!(
                    bits(&lanes[k]),
                    bits(&scalar[k]),
                    "{terrain:?} lane {k} step {step}"
                );
                assert_eq!(lanes[k].state(), scalar[k].state());
            }
        }
        assert!(
            scalar[1].fallen() && !scalar[0].fallen(),
            "the lanes end apart"
        );
    }
}

/// Fewer sims than lanes, and each lane's own errors: a non-finite action is refused for
/// its lane only.
#[test]
fn a_partial_batch_and_a_refused_action_stay_in_their_lanes() {
    let model = ModelParams::default();
    let mut a = trial_start(&model, 1, 0, true).unwrap();
    let mut b = trial_start(&model, 1, 1, true).unwrap();
    let mut a_scalar = a.clone();
    let good = Control::Stochastic(ThetaPreset::Ht.theta(0.01));
    let bad = Control::External([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let expected = a_scalar.step(&good).unwrap();
    let mut refs = vec![&mut a, &mut b];
    let got = step_in_lanes(&mut refs, &[good, bad]);
    assert_eq!(got[0].as_ref().unwrap(), &expected);
    let err = got[1].as_ref().unwrap_err().to_string();
    assert!(err.contains("action[0]"), "{err}");
    assert_eq!(bits(&a), bits(&a_scalar));
    assert_eq!(b.time(), 0.0, "the refused lane did not move");
}

/// Trials of very different lengths through four lanes: each refilled lane starts exactly
/// like a fresh scalar trial, so every result equals the scalar run's, with 1 and 2 threads.
#[test]
fn refilled_lanes_give_the_scalar_results_whatever_the_threads() {
    let model = ModelParams::default();
    let thetas = mixed_thetas();
    let start = |i: usize| {
        let theta = thetas[i % 4];
        WalkEpisode::start(
            &model,
            &theta,
            3,
            i as u64 / 4,
            4.0,
            i.is_multiple_of(3),
            None,
        )
    };
    let scalar: Vec<_> = (0..22)
        .map(|i| run_episode(start(i).unwrap()).unwrap())
        .collect();
    assert!(scalar.iter().any(|w| w.fell) && scalar.iter().any(|w| !w.fell));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let lanes: Vec<_> = pool.install(|| run_episodes(22, start));
        let lanes: Vec<_> = lanes.into_iter().map(|r| r.unwrap()).collect();
        assert_eq!(lanes, scalar, "{threads} threads");
    }
}

/// `step_all` of 11 simulations, some left alone at some steps, equals each stepped on its
/// own, state and outcome, at 1 and 2 threads; `observe_stepped` writes the stepped ones'
/// observations and leaves the others' rows alone.
#[test]
fn step_all_equals_each_simulation_stepped_alone_whatever_the_threads() {
    let model = ModelParams::default();
    let thetas = mixed_thetas();
    let start = || -> Vec<Simulation> {
        (0..11)
            .map(|k| trial_start(&model, 5, k, true).unwrap())
            .collect()
    };
    let control = |i: usize, step: usize| {
        // Every third simulation skips every fifth step.
        (!(i.is_multiple_of(3) && step.is_multiple_of(5)))
            .then(|| Control::Stochastic(thetas[i % 4]))
    };
    let mut alone = start();
    let mut expected = Vec::new();
    for step in 0..150 {
        let row: Vec<_> = alone
            .iter_mut()
            .enumerate()
            .map(|(i, s)| control(i, step).map(|c| s.step(&c)))
            .collect();
        expected.push(row);
    }
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut sims = start();
        let mut outcomes: Vec<_> = (0..11).map(|_| None).collect();
        for (step, expected_row) in expected.iter().enumerate() {
            let controls: Vec<_> = (0..11).map(|i| control(i, step)).collect();
            let mut observations = vec![f64::NAN; 11 * OBSERVATION_SIZE];
            pool.install(|| {
                step_all(&mut sims, &controls, &mut outcomes);
                observe_stepped(&sims, &controls, &mut observations);
            });
            for (i, row) in observations.chunks(OBSERVATION_SIZE).enumerate() {
                let want = controls[i].map(|_| sims[i].observation().map(f64::to_bits));
                let got: Vec<u64> = row.iter().map(|v| v.to_bits()).collect();
                match want {
                    Some(w) => assert_eq!(got, w, "observation {i}, step {step}"),
                    None => assert!(row.iter().all(|v| v.is_nan()), "row {i} left alone"),
                }
            }
            for i in 0..11 {
                assert_eq!(
                    format!("{:?}", outcomes[i]),
                    format!("{:?}", expected_row[i]),
                    "{threads} threads, simulation {i}, step {step}"
                );
            }
        }
        for (i, (got, want)) in sims.iter().zip(&alone).enumerate() {
            assert_eq!(bits(got), bits(want), "{threads} threads, simulation {i}");
        }
    }
    assert!(alone.iter().any(|s| s.fallen()) && alone.iter().any(|s| !s.fallen()));
}

/// A test task in lanes equals its trials run one by one on the scalar path.
#[test]
fn a_test_task_in_lanes_equals_its_trials_one_by_one() {
    let model = ModelParams::default();
    let task = TestTask {
        theta: ThetaPreset::RlFlat.theta(0.05),
        trials: 9,
        limit_s: 6.0,
        seed: 11,
        perturb: true,
        push: None,
    };
    let summary = run_test_task(&model, &task).unwrap();
    let mut total = 0.0;
    let mut successes = 0;
    for i in 0..task.trials {
        let r = run_episode(Trial::start(&model, &task, i).unwrap()).unwrap();
        total += r.walk_time_s;
        successes += r.success as u32;
    }
    assert_eq!(summary.successes, successes);
    assert_eq!(summary.mean_walk_time_s, total / task.trials as f64);
    assert!(successes > 0 && successes < task.trials, "{summary:?}");
}

/// Several tasks of one model in one batch (a table's row): each summary as its task alone
/// gives it, and a bad task is refused by name.
#[test]
fn test_tasks_in_one_batch_each_equal_their_task_alone() {
    let model = ModelParams::default();
    let task = |preset: ThetaPreset, trials, seed| TestTask {
        theta: preset.theta(0.05),
        trials,
        limit_s: 4.0,
        seed,
        perturb: true,
        push: None,
    };
    let tasks = [
        task(ThetaPreset::RlFlat, 5, 3),
        task(ThetaPreset::Ht, 1, 4),
        task(ThetaPreset::RlSlope, 6, 3),
    ];
    let together = run_test_tasks(&model, &tasks).unwrap();
    let alone: Vec<_> = tasks
        .iter()
        .map(|t| run_test_task(&model, t).unwrap())
        .collect();
    assert_eq!(together, alone);
    let times: Vec<f64> = alone.iter().map(|s| s.mean_walk_time_s).collect();
    assert!(times[0] != times[2], "the tasks must differ: {times:?}");
    let mut bad = tasks;
    bad[1].trials = 0;
    let err = run_test_tasks(&model, &bad).unwrap_err().to_string();
    assert!(err.contains("trials"), "{err}");
}

/// Walk jobs of two models in one batch: each runs as alone.
#[test]
fn walk_jobs_of_different_models_each_run_as_alone() {
    let level = ModelParams::default();
    let mut slope = ModelParams::default();
    slope.terrain = Terrain::slope(2.9);
    let jobs: Vec<WalkJob> = (0..7u64)
        .map(|i| WalkJob {
            model: if i.is_multiple_of(2) {
                level.clone()
            } else {
                slope.clone()
            },
            theta: ThetaPreset::Ht.theta(0.01),
            seed: 5,
            stream: i,
            limit_s: 3.0,
            kind: if i == 3 {
                WalkKind::ScoredEpisode
            } else {
                WalkKind::Walk
            },
            push: None,
        })
        .collect();
    let batched = run_walks(&jobs).unwrap();
    let alone: Vec<_> = jobs.iter().map(|j| j.run().unwrap()).collect();
    assert_eq!(batched, alone);
}

/// A push changes the hip's forward velocity by Δv and nothing else, at the control step
/// its draw gives, within [5 s, 5 s + window].
#[test]
fn a_push_changes_exactly_the_hips_forward_velocity() {
    use cpg_biped_core::body::{HIP_X, QD};
    use cpg_biped_core::evaluate::{Push, PUSH_EARLIEST_S};
    let model = ModelParams::default();
    let push = Push {
        delta_v_mps: 0.8,
        window_s: 1.1,
    };
    let dtc = model.timing.control_interval;
    let mut steps = Vec::new();
    for index in 0..40 {
        let step = push.control_step(7, index, dtc);
        let at = step as f64 * dtc;
        assert!(
            (PUSH_EARLIEST_S..=PUSH_EARLIEST_S + 1.1 + dtc).contains(&at),
            "{at}"
        );
        steps.push(step);
    }
    steps.sort_unstable();
    steps.dedup();
    assert!(steps.len() > 20, "the push times spread: {steps:?}");
    let mut sim = Simulation::new(model, 1).unwrap();
    let before = sim.snapshot();
    push.apply(&mut sim);
    let after = sim.snapshot();
    for j in 0..before.x.len() {
        let expected = before.x[j] + if j == QD + HIP_X { 0.8 } else { 0.0 };
        assert_eq!(after.x[j], expected, "state entry {j}");
    }
    assert_eq!(after.anchors, before.anchors);
    assert_eq!(after.steps, before.steps);
}

/// On rough ground every trial walks its own profile, drawn from the run's seed: the counts
/// are the same at 1 and 2 threads and differ from another seed's; a pushed test too.
#[test]
fn rough_ground_and_pushes_do_not_depend_on_the_thread_count() {
    use cpg_biped_core::evaluate::Push;
    use cpg_biped_core::terrain::parse_terrain;
    let mut model = ModelParams::default();
    model.terrain = parse_terrain("rough:0.03", |_| unreachable!()).unwrap();
    let task = |seed| TestTask {
        theta: ThetaPreset::Ht.theta(0.01),
        trials: 12,
        limit_s: 8.0,
        seed,
        perturb: true,
        push: None,
    };
    let pushed = TestTask {
        push: Some(Push {
            delta_v_mps: -1.0,
            window_s: 0.5,
        }),
        ..task(1)
    };
    let level = ModelParams::default();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            (
                run_test_task(&model, &task(1)).unwrap(),
                run_test_task(&model, &task(2)).unwrap(),
                run_test_task(&level, &pushed).unwrap(),
            )
        })
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one, two);
    assert_ne!(one.0.mean_walk_time_s, one.1.mean_walk_time_s);
    let unpushed = run_test_task(&level, &task(1)).unwrap();
    assert_ne!(one.2.mean_walk_time_s, unpushed.mean_walk_time_s);
}
