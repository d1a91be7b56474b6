//! The control step (100 RK4 steps, contact, actor) performs no heap allocation, scalar or
//! in SIMD lanes, on level ground and on a terrain profile (whose model holds a Vec); nor do
//! many simulations stepped and observed across rayon's threads (Python's vector env).

use cpg_biped_core::evaluate::trial_start;
use cpg_biped_core::lane_trials::{observe_stepped, step_all, step_in_lanes};
use cpg_biped_core::sim::OBSERVATION_SIZE;
use cpg_biped_core::{Control, ModelParams, Simulation, Terrain, ThetaPreset};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Allocations are counted on the stepping thread only: the test harness's own threads
    /// allocate at times of their own (once 4 times during the loop, in CI).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// One test at a time: a pool's threads count into the one counter.
static ALONE: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The allocations this thread makes while `f` runs.
fn allocations_of(f: impl FnOnce()) -> usize {
    COUNTING.with(|c| c.set(true));
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    f();
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(false));
    after - before
}

fn models() -> [ModelParams; 2] {
    let profile = ModelParams {
        terrain: Terrain::Profile {
            points: vec![(0.0, 0.0), (5.0, 0.1), (50.0, 0.1)],
        },
        ..ModelParams::default()
    };
    [ModelParams::default(), profile]
}

#[test]
fn stepping_does_not_allocate() {
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    for model in models() {
        let mut sim = Simulation::new(model.clone(), 1).unwrap();
        sim.reset(Some(1), true);
        let stochastic = Control::Stochastic(ThetaPreset::Ht.theta(0.02));
        sim.step(&stochastic).unwrap();
        let n = allocations_of(|| {
            for _ in 0..300 {
                sim.step(&stochastic).unwrap();
                sim.step(&Control::External([0.1; 6])).unwrap();
            }
        });
        assert_eq!(n, 0, "{:?}: the step allocated {n} times", model.terrain);
        assert!(sim.time() > 6.0);
    }
}

#[test]
fn stepping_in_lanes_does_not_allocate() {
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    for model in models() {
        let mut sims: Vec<Simulation> = (0..4)
            .map(|k| trial_start(&model, 3, k, true).unwrap())
            .collect();
        let controls = [
            ThetaPreset::Ht,
            ThetaPreset::RlFlat,
            ThetaPreset::Ht,
            ThetaPreset::Rl,
        ]
        .map(|p| Control::Stochastic(p.theta(0.01)));
        let [a, b, c, d] = &mut sims[..] else {
            unreachable!("four simulations")
        };
        let mut lanes = [a, b, c, d];
        step_in_lanes(&mut lanes, &controls);
        let n = allocations_of(|| {
            for _ in 0..300 {
                for outcome in step_in_lanes(&mut lanes, &controls) {
                    outcome.unwrap();
                }
            }
        });
        assert_eq!(n, 0, "{:?}: 4 lanes allocated {n} times", model.terrain);
        assert!(sims.iter().all(|s| s.time() > 3.0));
    }
}

#[test]
fn stepping_and_observing_many_across_threads_does_not_allocate() {
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    // The pool's threads count too: the work runs there.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .start_handler(|_| COUNTING.with(|c| c.set(true)))
        .build()
        .unwrap();
    for model in models() {
        let mut sims: Vec<Simulation> = (0..10)
            .map(|k| trial_start(&model, 4, k, true).unwrap())
            .collect();
        let controls: Vec<_> = (0..10)
            .map(|i| (i != 3).then(|| Control::Stochastic(ThetaPreset::Ht.theta(0.01))))
            .collect();
        let mut outcomes: Vec<_> = (0..10).map(|_| None).collect();
        let mut observations = vec![0.0; 10 * OBSERVATION_SIZE];
        let mut run = || {
            step_all(&mut sims, &controls, &mut outcomes);
            observe_stepped(&sims, &controls, &mut observations);
        };
        pool.install(&mut run);
        // The steps run inside the pool: a call from outside it (one `install` a step, as
        // Python's vector env makes) also costs rayon's injector a queue block per 63 calls.
        let n = allocations_of(|| {
            pool.install(|| {
                for _ in 0..300 {
                    run();
                }
            })
        });
        let errors: Vec<_> = outcomes
            .iter()
            .flatten()
            .filter_map(|o| o.as_ref().err())
            .collect();
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(n, 0, "{:?}: step_all allocated {n} times", model.terrain);
        assert!(outcomes[3].is_none() && sims[0].time() > 1.0);
    }
    // The pool's threads stop counting before they wind down beside another test.
    pool.broadcast(|_| COUNTING.with(|c| c.set(false)));
    drop(pool);
}
