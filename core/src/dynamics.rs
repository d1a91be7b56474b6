//! The time derivative of the coupled system (eq. 6) and its RK4 step (docs/model.md §7),
//! for one trial (`T = f64`, [`crate::Simulation`]) or several side by side in SIMD lanes
//! (`T =` [`crate::lanes::F64x4`], [`crate::lane_trials`]): one implementation, the same IEEE
//! operations in every lane.

use crate::body::{self, Leg, QD};
use crate::contact::{ankle_force, GroundForce};
use crate::lanes::Real;
use crate::model::{Model, StateVector, STATE_DIM};
use crate::oscillator::{joint_torques_of, NeuronVector, Oscillator, JOINTS, NEURONS};
use crate::params::KneeStop;
use nalgebra::Vector2;

/// Where u and v start in a coupled state (q, q̇, u, v).
pub const U: usize = 12;
pub const V: usize = 24;

/// What one evaluation of eq. (6) found.
#[derive(Debug, Clone, Copy)]
pub struct Derivative<T: Real> {
    /// d/dt of (q, q̇, u, v).
    pub dx: [T; STATE_DIM],
    /// Ground forces (Fx, Fy) at the right and left ankle, N.
    pub forces: [[T; 2]; 2],
    /// Geometric contact of each ankle.
    pub touching: [T::Mask; 2],
    /// The ankles (x, y), m.
    pub ankles: [[T; 2]; 2],
    /// Joint torques, N·m ([`crate::oscillator::joint_torques_of`]).
    pub torques: [T; JOINTS],
}

/// The time derivative of the coupled state `x` (eq. 6) with the anchors and the neuron
/// inputs held.
#[inline(always)]
pub fn derivative<T: Real>(
    m: &Model,
    x: &[T; STATE_DIM],
    anchors: &[[T; 2]; 2],
    inputs: &[T; NEURONS],
) -> Derivative<T> {
    let p = &m.params;
    let s = T::splat;
    let legs = body::legs_kinematics(&m.body, x);
    let contact = |i: usize| {
        let k = &legs[i];
        ankle_force(&p.ground, &p.terrain, k.ankle, k.ankle_velocity, anchors[i])
    };
    let (right, left) = (contact(0), contact(1));
    let mut gen = [s(0.0); 6];
    body::add_ankle_force(&m.body, &legs[0], Leg::Right, right.0, &mut gen);
    body::add_ankle_force(&m.body, &legs[1], Leg::Left, left.0, &mut gen);
    let forces = [right.0, left.0];
    let touching = [right.1, left.1];
    let u: &[T; NEURONS] = x[U..U + NEURONS].try_into().expect("12 neurons");
    let v: &[T; NEURONS] = x[V..V + NEURONS].try_into().expect("12 neurons");
    let y = Oscillator::outputs_of(u);
    // Ξ = step(Fy), as 1 or 0.
    let gate = |f: &[T; 2]| T::select(f[1].gt(s(0.0)), s(1.0), s(0.0));
    let torques = joint_torques_of(&p.torque, &y, [gate(&forces[0]), gate(&forces[1])]);
    let pass = &p.passive;
    let vertical = s(m.vertical_angle);
    for leg in Leg::BOTH {
        let (t, sh) = (leg.thigh(), leg.shank());
        let i = leg as usize;
        // Active torques: hip +1 on the thigh; knee +1 thigh, −1 shank; ankle −1 shank.
        gen[t] += torques[i] + torques[2 + i];
        gen[sh] -= torques[2 + i] + torques[4 + i];
        // Passive hip damping on the absolute thigh rate.
        gen[t] -= s(pass.hip_damping) * (x[t] - vertical).abs() * x[QD + t];
        // Passive knee: damping, stop damping and the stop S(Δ).
        let hyperextension = x[t] - x[sh];
        let over = hyperextension.max(s(0.0));
        let stop = match pass.knee_stop {
            KneeStop::Smooth => over,
            KneeStop::AsPrinted => T::select(hyperextension.gt(s(0.0)), s(1.0), s(0.0)),
        };
        let knee = -(s(pass.knee_damping) + s(pass.knee_stop_damping) * over)
            * (x[QD + t] - x[QD + sh])
            - s(pass.knee_stop_stiffness) * stop;
        gen[t] += knee;
        gen[sh] -= knee;
    }
    let qdd = body::accelerations(&m.body, &legs, x, &gen);
    let mut dx = [s(0.0); STATE_DIM];
    dx[..QD].copy_from_slice(&x[QD..U]);
    dx[QD..U].copy_from_slice(&qdd);
    let (du, dv) = dx[U..].split_at_mut(NEURONS);
    m.oscillator.derivatives_into(
        u,
        v,
        &y,
        inputs,
        du.try_into().expect("12 neurons"),
        dv.try_into().expect("12 neurons"),
    );
    Derivative {
        dx,
        forces,
        touching,
        ankles: [legs[0].ankle, legs[1].ankle],
        torques,
    }
}

/// [`derivative`] as a function of its own, which [`rk4_step`] calls for its four stages.
///
/// Inlining the four stages made a step's code larger than the CPU's instruction caches
/// hold: a step with one out-of-line copy runs 1.24–1.29× faster (docs/usage.md,
/// "Implementation choices").
#[inline(never)]
pub fn derivative_out_of_line<T: Real>(
    m: &Model,
    x: &[T; STATE_DIM],
    anchors: &[[T; 2]; 2],
    inputs: &[T; NEURONS],
) -> Derivative<T> {
    derivative(m, x, anchors, inputs)
}

/// One classical RK4 step of `dt` with the inputs held (docs/model.md §7).
///
/// The anchors are discrete state, updated between steps only (docs/model.md §3): a foot in
/// the air at the step's start state gets its anchor moved to its ankle (an airborne foot
/// exerts no force, so k1 is unaffected), then all four stages use the same anchors.
/// The step goes from `x` to `next`. Returns which feet touched the ground at the start
/// state.
#[inline(always)]
pub fn rk4_step<T: Real>(
    m: &Model,
    x: &[T; STATE_DIM],
    next: &mut [T; STATE_DIM],
    anchors: &mut [[T; 2]; 2],
    inputs: &[T; NEURONS],
    dt: f64,
) -> [T::Mask; 2] {
    rk4_step_with(
        |x, anchors| derivative_out_of_line(m, x, anchors, inputs),
        x,
        next,
        anchors,
        dt,
    )
}

/// [`rk4_step`] with eq. (6) evaluated by `derive(state, anchors)`: [`derivative`] of the
/// model and the held inputs, compiled where the caller chooses (the lanes' AVX2 copy,
/// [`crate::lane_trials`]).
#[inline(always)]
pub fn rk4_step_with<T: Real>(
    derive: impl Fn(&[T; STATE_DIM], &[[T; 2]; 2]) -> Derivative<T>,
    x: &[T; STATE_DIM],
    next: &mut [T; STATE_DIM],
    anchors: &mut [[T; 2]; 2],
    dt: f64,
) -> [T::Mask; 2] {
    let k1 = derive(x, anchors);
    for (anchor, (&touching, ankle)) in anchors.iter_mut().zip(k1.touching.iter().zip(k1.ankles)) {
        for c in 0..2 {
            anchor[c] = T::select(touching, anchor[c], ankle[c]);
        }
    }
    let half = T::splat(0.5 * dt);
    // One buffer holds each stage's state in turn.
    let mut at = [T::splat(0.0); STATE_DIM];
    stage(x, half, &k1.dx, &mut at);
    let k2 = derive(&at, anchors).dx;
    stage(x, half, &k2, &mut at);
    let k3 = derive(&at, anchors).dx;
    stage(x, T::splat(dt), &k3, &mut at);
    let k4 = derive(&at, anchors).dx;
    let h = T::splat(dt / 6.0);
    let two = T::splat(2.0);
    for i in 0..STATE_DIM {
        next[i] = x[i] + h * (k1.dx[i] + two * (k2[i] + k3[i]) + k4[i]);
    }
    k1.touching
}

/// Whether every entry of `x` is finite (lane by lane): v·0 is ±0 for a finite v and NaN
/// otherwise, and a sum of those is 0 only if every term is.
#[inline(always)]
pub fn all_finite<T: Real>(x: &[T; STATE_DIM]) -> T::Mask {
    let zero = T::splat(0.0);
    let mut partial = [zero; 4];
    for (j, v) in x.iter().enumerate() {
        partial[j % 4] += *v * zero;
    }
    ((partial[0] + partial[1]) + (partial[2] + partial[3])).equals(zero)
}

/// An RK4 stage's state x + h·k into `out`, element by element.
#[inline(always)]
fn stage<T: Real>(x: &[T; STATE_DIM], h: T, k: &[T; STATE_DIM], out: &mut [T; STATE_DIM]) {
    for i in 0..STATE_DIM {
        out[i] = x[i] + h * k[i];
    }
}

/// The model's derivative and RK4 step in the nalgebra types of [`crate::sim`].
impl Model {
    /// The time derivative of the coupled state (eq. 6) with the anchors and the neuron
    /// inputs held; also returns the ground forces and joint torques it used.
    #[inline]
    pub fn evaluate(
        &self,
        x: &StateVector,
        anchors: &[Vector2<f64>; 2],
        inputs: &NeuronVector,
    ) -> (StateVector, [GroundForce; 2], [f64; JOINTS]) {
        let d = derivative(
            self,
            state_array(x),
            &anchor_arrays(anchors),
            neuron_array(inputs),
        );
        let force = |i: usize| GroundForce {
            force: Vector2::new(d.forces[i][0], d.forces[i][1]),
            touching: d.touching[i],
            ankle: Vector2::new(d.ankles[i][0], d.ankles[i][1]),
        };
        (StateVector::from(d.dx), [force(0), force(1)], d.torques)
    }

    /// One classical RK4 step of `dt` with the inputs held ([`rk4_step`]).
    /// Returns which feet touched the ground at the start state.
    ///
    /// Always inlined: in the FMU's shared library the compiler otherwise kept it a separate
    /// function and copied the state in and out with memcpy, 25 % slower than in the core.
    #[inline(always)]
    pub fn rk4_step(
        &self,
        x: &mut StateVector,
        anchors: &mut [Vector2<f64>; 2],
        inputs: &NeuronVector,
        dt: f64,
    ) -> [bool; 2] {
        let next: &mut [f64; STATE_DIM] = x.as_mut_slice().try_into().expect("36 states");
        let start = *next;
        let mut a = anchor_arrays(anchors);
        let touching = rk4_step(self, &start, next, &mut a, neuron_array(inputs), dt);
        *anchors = a.map(|[x, y]| Vector2::new(x, y));
        touching
    }
}

/// A state as the array the derivative takes.
#[inline(always)]
pub(crate) fn state_array(x: &StateVector) -> &[f64; STATE_DIM] {
    x.as_slice().try_into().expect("36 states")
}

/// Neuron inputs as the array the derivative takes.
#[inline(always)]
pub(crate) fn neuron_array(n: &NeuronVector) -> &[f64; NEURONS] {
    n.as_slice().try_into().expect("12 neurons")
}

/// Anchors as (x, y) arrays.
#[inline(always)]
pub(crate) fn anchor_arrays(anchors: &[Vector2<f64>; 2]) -> [[f64; 2]; 2] {
    anchors.map(|a| [a.x, a.y])
}
