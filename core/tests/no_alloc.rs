//! The control step (100 RK4 steps, contact, actor) performs no heap allocation.

use cpg_biped_core::{Control, ModelParams, Simulation, ThetaPreset};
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

#[test]
fn stepping_does_not_allocate() {
    let mut sim = Simulation::new(ModelParams::default(), 1).unwrap();
    sim.reset(Some(1), true);
    let stochastic = Control::Stochastic(ThetaPreset::Ht.theta(0.02));
    sim.step(&stochastic).unwrap();
    COUNTING.with(|c| c.set(true));
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for _ in 0..300 {
        sim.step(&stochastic).unwrap();
        sim.step(&Control::External([0.1; 6])).unwrap();
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(false));
    assert_eq!(
        after - before,
        0,
        "the step allocated {} times",
        after - before
    );
    assert!(sim.time() > 6.0);
}
