//! Independent trials of one model stepped together in SIMD lanes ([`crate::lanes`]).
//!
//! Each lane is a whole [`Simulation`]: the actor, the noise, the bookkeeping and the fall
//! stay the scalar code, once per control interval and lane; only the RK4 steps between
//! control instants run [`crate::dynamics`] on [`LANES`] trials at once. That code performs
//! the same IEEE operations in every lane as the scalar path, so a trial in a lane follows
//! the scalar simulator's trajectory bit for bit, whatever lane it runs in and whoever
//! shares the batch.
//!
//! [`run_episodes`] keeps the lanes full: when a trial ends, its lane takes the next one.

use crate::dynamics::{self, Derivative};
use crate::error::Result;
use crate::lanes::{mask_lane, F64x4, LANES};
use crate::oscillator::{action_to_inputs, NEURONS};
use crate::sim::{
    Contacts, Control, Model, SimState, Simulation, StepEnd, StepOutcome, OBSERVATION_SIZE,
    STATE_DIM,
};
use arrayvec::ArrayVec;
use nalgebra::Vector2;

/// Up to [`LANES`] values, held inline: the lanes' bookkeeping allocates nothing per
/// control step.
pub type PerLane<T> = ArrayVec<T, LANES>;

/// What the integration of one lane's control interval gives: its touch-downs, or the
/// error that stopped it.
type LaneIntegration = Result<Contacts>;

/// One control step of each simulation in `sims` (at most [`LANES`], all of the same
/// [`crate::ModelParams`]) under its control in `controls`: the same outcomes, bit for bit,
/// as [`Simulation::step`] of each.
pub fn step_in_lanes(
    sims: &mut [&mut Simulation],
    controls: &[Control],
) -> PerLane<Result<StepOutcome>> {
    let count = sims.len();
    assert!(count <= LANES && count == controls.len());
    let chosen: PerLane<_> = sims
        .iter_mut()
        .zip(controls)
        .map(|(sim, control)| sim.begin_interval(control))
        .collect();
    let mut integrated: [Option<LaneIntegration>; LANES] = Default::default();
    {
        let mut lanes: PerLane<(usize, &mut Simulation)> = PerLane::new();
        for (i, (sim, c)) in sims.iter_mut().zip(&chosen).enumerate() {
            if c.is_ok() {
                lanes.push((i, &mut **sim));
            }
        }
        if !lanes.is_empty() {
            let steps = lanes[0].1.model().steps_per_interval;
            let results = integrate_in_lanes(&mut lanes, steps);
            for ((i, _), r) in lanes.iter().zip(results) {
                integrated[*i] = Some(r);
            }
        }
    }
    sims.iter()
        .zip(chosen)
        .zip(integrated)
        .map(|((sim, chosen), contacts)| {
            let chosen = chosen?;
            let contacts = contacts.expect("integrated")?;
            Ok(sim.end_interval(chosen, contacts))
        })
        .collect()
}

/// One control step of every simulation in `sims` whose control in `controls` is `Some`
/// (all of the same [`crate::ModelParams`]), [`LANES`] neighbours at a time and, with the
/// `parallel` feature, those groups across rayon's threads: `outcomes[i]` becomes the
/// outcome of `sims[i]`, bit for bit that of [`Simulation::step`], or `None` for a
/// simulation left alone. Nothing is allocated; a single group runs on the calling thread.
pub fn step_all(
    sims: &mut [Simulation],
    controls: &[Option<Control>],
    outcomes: &mut [Option<Result<StepOutcome>>],
) {
    assert!(sims.len() == controls.len() && sims.len() == outcomes.len());
    let group =
        |(sims, (controls, outcomes)): (_, (_, &mut [_]))| step_group(sims, controls, outcomes);
    #[cfg(feature = "parallel")]
    if sims.len() > LANES {
        use rayon::prelude::*;
        sims.par_chunks_mut(LANES)
            .zip(
                controls
                    .par_chunks(LANES)
                    .zip(outcomes.par_chunks_mut(LANES)),
            )
            .for_each(group);
        return;
    }
    sims.chunks_mut(LANES)
        .zip(controls.chunks(LANES).zip(outcomes.chunks_mut(LANES)))
        .for_each(group);
}

/// Writes [`Simulation::observation`] of each `sims[i]` whose `controls[i]` is `Some` (the
/// ones [`step_all`] stepped) into `observations[i * OBSERVATION_SIZE..]`, groups of
/// neighbours across rayon's threads (with the `parallel` feature).
pub fn observe_stepped(
    sims: &[Simulation],
    controls: &[Option<Control>],
    observations: &mut [f64],
) {
    assert!(sims.len() == controls.len() && observations.len() == sims.len() * OBSERVATION_SIZE);
    let observe =
        |(sims, (controls, rows)): (_, (_, &mut [f64]))| observe_group(sims, controls, rows);
    #[cfg(feature = "parallel")]
    if sims.len() > LANES {
        use rayon::prelude::*;
        sims.par_chunks(LANES)
            .zip(
                controls
                    .par_chunks(LANES)
                    .zip(observations.par_chunks_mut(LANES * OBSERVATION_SIZE)),
            )
            .for_each(observe);
        return;
    }
    observe((sims, (controls, observations)));
}

/// [`observe_stepped`] of a group of neighbours.
fn observe_group(sims: &[Simulation], controls: &[Option<Control>], rows: &mut [f64]) {
    let rows = rows.chunks_exact_mut(OBSERVATION_SIZE);
    for ((sim, control), row) in sims.iter().zip(controls).zip(rows) {
        if control.is_some() {
            row.copy_from_slice(&sim.observation());
        }
    }
}

/// Groups of at most this many simulations to step run on the scalar path: four trials in
/// lanes take about twice one scalar control step (the README's performance table).
const SCALAR_UP_TO: usize = 2;

/// [`step_all`] of at most [`LANES`] neighbours.
fn step_group(
    sims: &mut [Simulation],
    controls: &[Option<Control>],
    outcomes: &mut [Option<Result<StepOutcome>>],
) {
    let mut stepped: PerLane<usize> = PerLane::new();
    let mut lanes: PerLane<&mut Simulation> = PerLane::new();
    let mut chosen: PerLane<Control> = PerLane::new();
    for (i, (sim, control)) in sims.iter_mut().zip(controls).enumerate() {
        outcomes[i] = None;
        if let Some(control) = control {
            stepped.push(i);
            lanes.push(sim);
            chosen.push(*control);
        }
    }
    if lanes.len() <= SCALAR_UP_TO {
        // Lanes cost about two scalar steps, whatever their count.
        for ((i, sim), control) in stepped.into_iter().zip(lanes).zip(&chosen) {
            outcomes[i] = Some(sim.step(control));
        }
        return;
    }
    for (i, outcome) in stepped.into_iter().zip(step_in_lanes(&mut lanes, &chosen)) {
        outcomes[i] = Some(outcome);
    }
}

/// `n` RK4 steps of every simulation in `lanes` with its held action, as
/// [`Simulation`]'s own integration does them; a lane whose state turns non-finite stops
/// there with the error, as the scalar path does.
fn integrate_in_lanes(lanes: &mut [(usize, &mut Simulation)], n: u32) -> PerLane<LaneIntegration> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2.
        return unsafe { integrate_in_lanes_avx2(lanes, n) };
    }
    integrate_in_lanes_portable(lanes, n, dynamics::derivative_out_of_line)
}

/// [`integrate_in_lanes_portable`] compiled for AVX2 (the same operations: AVX2 brings no
/// fused multiply-add).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn integrate_in_lanes_avx2(
    lanes: &mut [(usize, &mut Simulation)],
    n: u32,
) -> PerLane<LaneIntegration> {
    integrate_in_lanes_portable(lanes, n, |m, x, anchors, inputs| {
        derivative_avx2(m, x, anchors, inputs)
    })
}

/// [`dynamics::derivative`] compiled for AVX2, out of line as
/// [`dynamics::derivative_out_of_line`] is.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
fn derivative_avx2(
    m: &Model,
    x: &[F64x4; STATE_DIM],
    anchors: &[[F64x4; 2]; 2],
    inputs: &[F64x4; NEURONS],
) -> Derivative<F64x4> {
    dynamics::derivative(m, x, anchors, inputs)
}

/// The lanes' integration with eq. (6) evaluated by `derive` (a copy of
/// [`dynamics::derivative`]).
#[inline(always)]
fn integrate_in_lanes_portable(
    lanes: &mut [(usize, &mut Simulation)],
    n: u32,
    derive: impl Fn(
        &Model,
        &[F64x4; STATE_DIM],
        &[[F64x4; 2]; 2],
        &[F64x4; NEURONS],
    ) -> Derivative<F64x4>,
) -> PerLane<LaneIntegration> {
    let count = lanes.len();
    let mut model = None;
    let mut states: PerLane<&mut SimState> = PerLane::new();
    for (_, sim) in lanes.iter_mut() {
        let (m, st) = sim.model_and_state_mut();
        model.get_or_insert(m);
        states.push(st);
    }
    let model = model.expect("at least one lane");
    let dt = model.params.timing.dt;
    // Gather; an unused lane repeats lane 0, so that it computes finite numbers.
    let lane_of = |k: usize| k.min(count - 1);
    let mut x = [F64x4::splat(0.0); STATE_DIM];
    let mut anchors = [[F64x4::splat(0.0); 2]; 2];
    let mut inputs = [F64x4::splat(0.0); NEURONS];
    {
        let states: [&SimState; LANES] = std::array::from_fn(|k| &*states[lane_of(k)]);
        for (j, xj) in x.iter_mut().enumerate() {
            *xj = F64x4::new([0, 1, 2, 3].map(|k| states[k].x[j]));
        }
        for (leg, anchor) in anchors.iter_mut().enumerate() {
            anchor[0] = F64x4::new([0, 1, 2, 3].map(|k| states[k].anchors[leg].x));
            anchor[1] = F64x4::new([0, 1, 2, 3].map(|k| states[k].anchors[leg].y));
        }
        let held = states.map(|s| action_to_inputs(&s.held_action));
        for j in 0..NEURONS {
            inputs[j] = F64x4::new([0, 1, 2, 3].map(|k| held[k][j]));
        }
    }
    let mut results: [Option<LaneIntegration>; LANES] = Default::default();
    let mut contacts = [Contacts::default(); LANES];
    let mut live = [false; LANES];
    live[..count].fill(true);
    // The step goes from `x` to `next`, then the two buffers swap roles (no copy of the
    // state).
    let mut buffers = [x, [F64x4::splat(0.0); STATE_DIM]];
    let (first, second) = buffers.split_at_mut(1);
    let (mut x, mut next) = (&mut first[0], &mut second[0]);
    for _ in 0..n {
        let touching = dynamics::rk4_step_with(
            |x, anchors| derive(model, x, anchors, &inputs),
            x,
            next,
            &mut anchors,
            dt,
        );
        let finite = dynamics::all_finite(next);
        let hip = [next[0].to_array(), next[1].to_array()];
        let thighs = [next[2].to_array(), next[3].to_array()];
        let anchors_x = [anchors[0][0].to_array(), anchors[1][0].to_array()];
        for k in 0..count {
            if !live[k] {
                continue;
            }
            let st = &mut *states[k];
            let end = StepEnd {
                finite: mask_lane(finite, k),
                hip: [hip[0][k], hip[1][k]],
                thighs: [thighs[0][k], thighs[1][k]],
                anchors_x: [anchors_x[0][k], anchors_x[1][k]],
            };
            let touching = [mask_lane(touching[0], k), mask_lane(touching[1], k)];
            if let Err(e) = st.book_step(model, &end, touching, &mut contacts[k]) {
                // The scalar path keeps the state the step started from, with the anchors
                // updated.
                scatter(x, k, &mut st.x);
                scatter_anchors(&anchors, k, &mut st.anchors);
                results[k] = Some(Err(e));
                live[k] = false;
            }
        }
        if !live[..count].iter().all(|&l| l) {
            // A lane that has stopped keeps its state.
            let keep = F64x4::new(live.map(|l| if l { 0.0 } else { f64::from_bits(u64::MAX) }));
            for j in 0..STATE_DIM {
                next[j] = keep.select(x[j], next[j]);
            }
        }
        std::mem::swap(&mut x, &mut next);
    }
    for k in 0..count {
        if live[k] {
            let st = &mut *states[k];
            scatter(x, k, &mut st.x);
            scatter_anchors(&anchors, k, &mut st.anchors);
            results[k] = Some(Ok(contacts[k]));
        }
    }
    results
        .into_iter()
        .take(count)
        .map(|r| r.expect("every lane settled"))
        .collect()
}

/// Lane `k` of `x` into a scalar state.
fn scatter(x: &[F64x4; STATE_DIM], k: usize, out: &mut crate::sim::StateVector) {
    for j in 0..STATE_DIM {
        out[j] = x[j].to_array()[k];
    }
}

/// Lane `k` of `anchors` into a scalar state's anchors.
fn scatter_anchors(anchors: &[[F64x4; 2]; 2], k: usize, out: &mut [Vector2<f64>; 2]) {
    for (leg, anchor) in anchors.iter().enumerate() {
        out[leg] = Vector2::new(anchor[0].to_array()[k], anchor[1].to_array()[k]);
    }
}

/// A trial run control step by control step: a test task's trial, a learner's walk.
pub trait Episode {
    type Output;
    /// The simulation the episode runs.
    fn simulation(&mut self) -> &mut Simulation;
    /// The control of the next control step; `None` once the episode is over.
    fn next_control(&mut self) -> Option<Control>;
    /// Takes the outcome of the step run under the last control.
    fn record(&mut self, outcome: Result<StepOutcome>) -> Result<()>;
    /// What the episode found, once over.
    fn finish(self) -> Self::Output;
}

/// Runs `episode` to its end on the scalar simulator.
pub fn run_episode<E: Episode>(mut episode: E) -> Result<E::Output> {
    while let Some(control) = episode.next_control() {
        let outcome = episode.simulation().step(&control);
        episode.record(outcome)?;
    }
    Ok(episode.finish())
}

/// Runs episodes `0..n`, each started by `start(i)`, in SIMD lanes: on every rayon thread
/// (with the `parallel` feature) [`LANES`] episodes at a time, a lane refilled with the next
/// episode as soon as its own ends. Results in index order, the same as [`run_episode`] of
/// each, whatever the thread count. Episodes must share their model parameters with the
/// first one a thread starts; one that does not runs alone on the scalar path.
pub fn run_episodes<E, F>(n: usize, start: F) -> Vec<Result<E::Output>>
where
    E: Episode + Send,
    E::Output: Send,
    F: Fn(usize) -> Result<E> + Sync,
{
    let next = std::sync::atomic::AtomicUsize::new(0);
    let work = || run_lanes(n, &next, &start);
    let parts: Vec<Vec<(usize, Result<E::Output>)>> = workers(work);
    let mut results: Vec<Option<Result<E::Output>>> = (0..n).map(|_| None).collect();
    for (i, r) in parts.into_iter().flatten() {
        results[i] = Some(r);
    }
    results
        .into_iter()
        .map(|r| r.expect("every episode ran"))
        .collect()
}

/// `work` on each of rayon's threads, their results.
#[cfg(feature = "parallel")]
fn workers<T: Send>(work: impl Fn() -> T + Sync) -> Vec<T> {
    use rayon::prelude::*;
    (0..rayon::current_num_threads())
        .into_par_iter()
        .map(|_| work())
        .collect()
}

/// `work` once, on this thread.
#[cfg(not(feature = "parallel"))]
fn workers<T: Send>(work: impl Fn() -> T + Sync) -> Vec<T> {
    vec![work()]
}

/// One thread's share of [`run_episodes`]: episodes taken from `next` until none is left.
fn run_lanes<E: Episode, F: Fn(usize) -> Result<E>>(
    n: usize,
    next: &std::sync::atomic::AtomicUsize,
    start: &F,
) -> Vec<(usize, Result<E::Output>)> {
    use std::sync::atomic::Ordering;
    let mut done = Vec::new();
    let mut lanes: PerLane<(usize, E, Control)> = PerLane::new();
    let mut params = None;
    loop {
        // Fill the lanes with episodes that have a step to run.
        while lanes.len() < LANES {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= n {
                break;
            }
            let mut episode = match start(i) {
                Ok(e) => e,
                Err(e) => {
                    done.push((i, Err(e)));
                    continue;
                }
            };
            let own = episode.simulation().params().clone();
            if *params.get_or_insert_with(|| own.clone()) != own {
                done.push((i, run_episode(episode)));
                continue;
            }
            match episode.next_control() {
                Some(control) => lanes.push((i, episode, control)),
                None => done.push((i, Ok(episode.finish()))),
            }
        }
        if lanes.is_empty() {
            return done;
        }
        let controls: PerLane<Control> = lanes.iter().map(|l| l.2).collect();
        let outcomes = {
            let mut sims: PerLane<&mut Simulation> =
                lanes.iter_mut().map(|l| l.1.simulation()).collect();
            step_in_lanes(&mut sims, &controls)
        };
        let mut kept = PerLane::new();
        for ((i, mut episode, _), outcome) in lanes.drain(..).zip(outcomes) {
            if let Err(e) = episode.record(outcome) {
                done.push((i, Err(e)));
                continue;
            }
            match episode.next_control() {
                Some(control) => kept.push((i, episode, control)),
                None => done.push((i, Ok(episode.finish()))),
            }
        }
        lanes = kept;
    }
}
