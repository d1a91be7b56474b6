//! The CPG-coupled system (eq. 6): body, ground, passive elements and the basic CPG,
//! integrated by RK4 at `dt` (docs/model.md §7) and driven by an actor every control
//! interval with a zero-order hold (docs/model.md §6).
//!
//! Contract (Gymnasium-like): [`Simulation::reset`] lays the initial posture,
//! [`Simulation::step`] advances one control interval (0.01 s by default) under a
//! [`Control`] and returns the cost of eq. (21) of the state it ends in. Stepping is
//! deterministic: the whole dynamic state, RNG included, is [`SimState`], which
//! [`Simulation::snapshot`] and [`Simulation::restore`] copy out and back bit for bit.

use crate::actor::{policy_mean, sensory_feedback, Feedback, Theta};
use crate::body::{self, Leg, HIP_X, HIP_Y, QD};
use crate::contact::GroundForce;
use crate::cost::step_cost;
use crate::dynamics::{self, anchor_arrays, neuron_array, state_array, U};
use crate::error::{invalid, Error, Result};
use crate::oscillator::{action_to_inputs, NeuronVector, Oscillator, JOINTS, NEURONS};
use crate::params::ModelParams;
use nalgebra::{SVector, Vector2, Vector6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Entries of [`Simulation::observation`]: ω (8), the physical state (12), the neurons (12).
pub const OBSERVATION_SIZE: usize = 8 + 12 + NEURONS;

pub use crate::model::{Model, StateVector, MIN_SWING_TIME_S, STATE_DIM};

/// How the action u of one control interval is chosen (docs/model.md §6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// u = μ(θ, ω); θ9 is ignored. Taga's controller sampled every interval.
    Deterministic(Theta),
    /// u ~ N(μ(θ, ω), θ9), drawn from the simulation's RNG; θ9 = 0 draws nothing.
    Stochastic(Theta),
    /// u given by the caller, who plays the actor.
    External([f64; JOINTS]),
    /// The stochastic policy's u plus a caller's offset (e.g. FMU inputs on top of the
    /// internal actor).
    StochasticWithOffset(Theta, [f64; JOINTS]),
}

/// Why a run counts as fallen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FallCause {
    /// The hip dropped below `fall.min_hip_height` above the terrain.
    HipTooLow,
    /// A thigh turned further than `fall.max_thigh_angle` from the vertical.
    ThighOverturned,
    /// The state became non-finite.
    NonFinite,
}

impl FallCause {
    /// Why, for people: "the hip too low", "a thigh past the limit", "a non-finite state".
    pub fn describe(self) -> &'static str {
        match self {
            FallCause::HipTooLow => "the hip too low",
            FallCause::ThighOverturned => "a thigh past the limit",
            FallCause::NonFinite => "a non-finite state",
        }
    }
}

/// A fall: when and why.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fall {
    pub time_s: f64,
    pub cause: FallCause,
}

/// A foot touching down after a swing of at least [`MIN_SWING_TIME_S`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Touchdown {
    pub time_s: f64,
    pub ankle_x: f64,
}

/// The feet's contacts that began within one control interval.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Contacts {
    /// Right and left touch-downs, after a swing of at least [`MIN_SWING_TIME_S`].
    pub touchdowns: [Option<Touchdown>; 2],
    /// Contacts that began after less than [`MIN_SWING_TIME_S`] in the air: a foot that
    /// bounced off the ground or scuffed it in its swing.
    pub bounces: u32,
}

/// The complete dynamic state: with the same `Simulation` parameters, restoring it
/// continues a run bit-identically.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimState {
    /// (q, q̇, u, v).
    pub x: StateVector,
    /// Touch-down anchors (x_a0, y_a0) of the right and left ankle, m.
    pub anchors: [Vector2<f64>; 2],
    /// The action held over the current interval.
    pub held_action: [f64; JOINTS],
    /// a4, a5 at the previous observation, for the interval-averaged rates.
    pub prev_shank_angles: [f64; 2],
    /// Integration steps taken since reset.
    pub steps: u64,
    /// Integration steps each foot has been out of geometric contact.
    pub air_steps: [u64; 2],
    /// The first fall, if any.
    pub fall: Option<Fall>,
    /// The generator of perturbations and policy noise.
    pub rng: ChaCha8Rng,
}

/// What [`SimState::book_step`] needs of the state an RK4 step ends in.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepEnd {
    /// Every entry is finite.
    pub finite: bool,
    /// (x1, h1), m.
    pub hip: [f64; 2],
    /// φ2, φ3, rad.
    pub thighs: [f64; 2],
    /// The anchors' x after the step's update (the touch-down points), m.
    pub anchors_x: [f64; 2],
}

impl SimState {
    /// Books one RK4 step that started at `self.x` and ended at `end`: swing times,
    /// touch-downs and bounces of the start state (`touching`; the anchors in `end`), the
    /// step count and the first fall. A non-finite end is an error, the step not counted; the
    /// caller then keeps `self.x`, else sets it to the end state.
    pub(crate) fn book_step(
        &mut self,
        m: &Model,
        end: &StepEnd,
        touching: [bool; 2],
        contacts: &mut Contacts,
    ) -> Result<()> {
        let dt = m.params.timing.dt;
        if !end.finite {
            let time_s = self.steps as f64 * dt;
            self.fall.get_or_insert(Fall {
                time_s,
                cause: FallCause::NonFinite,
            });
            return Err(Error::NonFinite { time_s });
        }
        for (i, touches) in touching.into_iter().enumerate() {
            if touches {
                if self.air_steps[i] >= m.min_swing_steps {
                    contacts.touchdowns[i] = Some(Touchdown {
                        time_s: self.steps as f64 * dt,
                        ankle_x: end.anchors_x[i],
                    });
                } else if self.air_steps[i] > 0 {
                    contacts.bounces += 1;
                }
                self.air_steps[i] = 0;
            } else {
                self.air_steps[i] += 1;
            }
        }
        self.steps += 1;
        if self.fall.is_none() {
            let cause = if end.hip[1] - m.params.terrain.height(end.hip[0])
                < m.params.fall.min_hip_height
            {
                Some(FallCause::HipTooLow)
            } else if m.thighs_overturned(end.thighs) {
                Some(FallCause::ThighOverturned)
            } else {
                None
            };
            self.fall = cause.map(|cause| Fall {
                time_s: self.steps as f64 * dt,
                cause,
            });
        }
        Ok(())
    }
}

/// What one control interval did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    /// Model time at the end of the interval, s.
    pub time_s: f64,
    /// Cost of eq. (21) of the state at the end of the interval.
    pub cost: f64,
    /// True once the robot has fallen (at any time up to the end of the interval).
    pub fallen: bool,
    /// ω observed at the start of the interval.
    pub feedback: Feedback,
    /// μ(θ, ω) (zero for an external actor).
    pub mean: [f64; JOINTS],
    /// The action u held over the interval.
    pub action: [f64; JOINTS],
    /// Right and left touch-downs within the interval.
    pub touchdowns: [Option<Touchdown>; 2],
    /// Bounces within the interval ([`Contacts::bounces`]).
    pub bounces: u32,
}

impl StepOutcome {
    /// A step's result for a run that ends where the state turns non-finite: the outcome of a
    /// step that ran, `None` for a non-finite state, and any other error as it is.
    pub fn unless_non_finite(result: Result<StepOutcome>) -> Result<Option<StepOutcome>> {
        match result {
            Ok(o) => Ok(Some(o)),
            Err(Error::NonFinite { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    }
}

/// Instantaneous quantities of a state, for output and drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// x = (x1, h1, a2, a3, a4, a5, ẋ1, ḣ1, ȧ2, ȧ3, ȧ4, ȧ5); a_i = φ_i − π/2.
    pub physical: [f64; 12],
    /// Neuron outputs y1..y12.
    pub neuron_outputs: [f64; NEURONS],
    /// Joint torques (hip R, hip L, knee R, knee L, ankle R, ankle L), N·m.
    pub torques: [f64; JOINTS],
    /// Ξ4, Ξ5 = step(Fy).
    pub contact: [bool; 2],
    /// Ground forces (Fx, Fy) at the right and left ankle, N.
    pub ground_forces: [[f64; 2]; 2],
    /// Hip, right knee, left knee, right ankle, left ankle, (x, y) in m.
    pub joints: [[f64; 2]; 5],
    /// Hip height above the terrain under it, m.
    pub hip_height: f64,
    /// Ankle heights above the terrain under them, m.
    pub ankle_heights: [f64; 2],
}

/// Entries `start..start + N` of a state, copied.
#[inline(always)]
fn segment<const N: usize>(x: &StateVector, start: usize) -> SVector<f64, N> {
    let mut out = [0.0; N];
    out.copy_from_slice(&x.as_slice()[start..start + N]);
    SVector::from(out)
}

/// Rejects a non-finite action, naming its index.
fn check_action(u: &[f64; JOINTS]) -> Result<()> {
    for (k, uk) in u.iter().enumerate() {
        if !uk.is_finite() {
            return Err(invalid(
                format!("action[{k}]"),
                format!("must be finite, got {uk}"),
            ));
        }
    }
    Ok(())
}

/// The CPG-coupled biped: a [`Model`] and its dynamic [`SimState`].
#[derive(Debug, Clone)]
pub struct Simulation {
    model: Model,
    state: SimState,
}

impl Simulation {
    /// A simulation at the unperturbed initial posture, its RNG seeded with `seed`.
    pub fn new(params: ModelParams, seed: u64) -> Result<Self> {
        let model = Model::new(params)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let state = Self::initial(&model, false, &mut rng);
        Ok(Self { model, state })
    }

    fn initial(model: &Model, perturb: bool, rng: &mut ChaCha8Rng) -> SimState {
        let x = model.initial_state(perturb, rng);
        SimState {
            anchors: model.ankles(&x),
            prev_shank_angles: model.shank_angles(&x),
            x,
            held_action: [0.0; JOINTS],
            steps: 0,
            air_steps: [0; 2],
            fall: None,
            rng: rng.clone(),
        }
    }

    /// Back to the initial posture. `seed: Some(s)` reseeds the RNG first; `None` goes on
    /// with the current RNG stream (successive episodes). `perturb` draws the leg angles.
    pub fn reset(&mut self, seed: Option<u64>, perturb: bool) {
        let mut rng = match seed {
            Some(s) => ChaCha8Rng::seed_from_u64(s),
            None => self.state.rng.clone(),
        };
        self.state = Self::initial(&self.model, perturb, &mut rng);
    }

    /// Back to the initial posture with the given generator (which then drives the run).
    pub fn reset_with_rng(&mut self, mut rng: ChaCha8Rng, perturb: bool) {
        self.state = Self::initial(&self.model, perturb, &mut rng);
    }

    pub fn model(&self) -> &Model {
        &self.model
    }
    pub fn params(&self) -> &ModelParams {
        &self.model.params
    }
    pub fn state(&self) -> &SimState {
        &self.state
    }
    /// A copy of the whole dynamic state.
    pub fn snapshot(&self) -> SimState {
        self.state.clone()
    }
    /// Restores a snapshot taken from a simulation with the same parameters.
    pub fn restore(&mut self, snapshot: SimState) -> Result<()> {
        if snapshot.x.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidState(
                "snapshot holds a non-finite state".into(),
            ));
        }
        self.state = snapshot;
        Ok(())
    }

    /// Model time, s.
    pub fn time(&self) -> f64 {
        self.state.steps as f64 * self.model.params.timing.dt
    }
    /// True once the robot has fallen.
    pub fn fallen(&self) -> bool {
        self.state.fall.is_some()
    }
    pub fn fall(&self) -> Option<Fall> {
        self.state.fall
    }

    /// The feedback ω the actor would observe now (docs/model.md §6).
    pub fn feedback(&self) -> Feedback {
        let x = &self.state.x;
        let a = |i: usize| x[i] - self.model.vertical_angle;
        let contact = self.contact_indicators();
        let dtc = self.model.params.timing.control_interval;
        let rates = [
            (a(Leg::Right.shank()) - self.state.prev_shank_angles[0]) / dtc,
            (a(Leg::Left.shank()) - self.state.prev_shank_angles[1]) / dtc,
        ];
        sensory_feedback(
            [
                a(Leg::Right.thigh()),
                a(Leg::Left.thigh()),
                a(Leg::Right.shank()),
                a(Leg::Left.shank()),
            ],
            contact,
            rates,
        )
    }

    fn contact_indicators(&self) -> [bool; 2] {
        let (_, forces, _) = self.evaluate_now();
        [forces[0].indicator(), forces[1].indicator()]
    }

    fn evaluate_now(&self) -> (StateVector, [GroundForce; 2], [f64; JOINTS]) {
        let inputs = action_to_inputs(&self.state.held_action);
        self.model
            .evaluate(&self.state.x, &self.state.anchors, &inputs)
    }

    /// Advances one control interval under `control`.
    ///
    /// Errors: a non-finite external action (naming `action[k]`), or a state that became
    /// non-finite (the state is left at the last finite step and the run counts as fallen).
    pub fn step(&mut self, control: &Control) -> Result<StepOutcome> {
        let chosen = self.begin_interval(control)?;
        let contacts = self.integrate(self.model.steps_per_interval)?;
        Ok(self.end_interval(chosen, contacts))
    }

    /// The outcome of the interval that began with `chosen` (ω, μ, u) and found
    /// `contacts`, at its end.
    pub(crate) fn end_interval(
        &self,
        (feedback, mean, action): (Feedback, [f64; JOINTS], [f64; JOINTS]),
        contacts: Contacts,
    ) -> StepOutcome {
        StepOutcome {
            time_s: self.time(),
            cost: self.cost(),
            fallen: self.fallen(),
            feedback,
            mean,
            action,
            touchdowns: contacts.touchdowns,
            bounces: contacts.bounces,
        }
    }

    /// True when the model time is a control instant (the actor acts at the next step).
    pub fn at_control_instant(&self) -> bool {
        self.state
            .steps
            .is_multiple_of(self.model.steps_per_interval as u64)
    }

    /// Advances `n` RK4 steps. At every control instant on the way the actor observes and
    /// chooses the action held until the next one (for co-simulation with communication
    /// steps that are not whole control intervals).
    pub fn advance_steps(&mut self, mut n: u64, control: &Control) -> Result<()> {
        let spi = self.model.steps_per_interval as u64;
        while n > 0 {
            if self.at_control_instant() {
                self.begin_interval(control)?;
            }
            let left = spi - self.state.steps % spi;
            let k = n.min(left);
            self.integrate(k as u32)?;
            n -= k;
        }
        Ok(())
    }

    /// Cost of eq. (21) of the current state.
    pub fn cost(&self) -> f64 {
        let x = &self.state.x;
        let ankles = self.model.ankles(x);
        let terrain = &self.model.params.terrain;
        step_cost(
            self.model.hip_height(x),
            [
                ankles[0].y - terrain.height(ankles[0].x),
                ankles[1].y - terrain.height(ankles[1].x),
            ],
            x[QD + HIP_X],
        )
    }

    /// Observes ω, chooses the action of the interval starting now and holds it.
    pub(crate) fn begin_interval(
        &mut self,
        control: &Control,
    ) -> Result<(Feedback, [f64; JOINTS], [f64; JOINTS])> {
        let feedback = self.feedback();
        let (mean, action) = match control {
            Control::Deterministic(theta) => {
                let m = policy_mean(theta, &feedback);
                (m, m)
            }
            Control::Stochastic(theta) | Control::StochasticWithOffset(theta, _) => {
                let m = policy_mean(theta, &feedback);
                let sd = theta.variance().sqrt();
                let mut u = m;
                if sd > 0.0 {
                    for uk in u.iter_mut() {
                        let z: f64 = self.state.rng.sample(StandardNormal);
                        *uk += sd * z;
                    }
                }
                if let Control::StochasticWithOffset(_, offset) = control {
                    check_action(offset)?;
                    for (uk, o) in u.iter_mut().zip(offset) {
                        *uk += o;
                    }
                }
                (m, u)
            }
            Control::External(u) => {
                check_action(u)?;
                ([0.0; JOINTS], *u)
            }
        };
        let st = &mut self.state;
        st.held_action = action;
        st.prev_shank_angles = self.model.shank_angles(&st.x);
        Ok((feedback, mean, action))
    }

    /// Integrates `n` RK4 steps with the held action, updating anchors between steps
    /// (never inside RK4 stages), and detecting falls, touch-downs and bounces.
    fn integrate(&mut self, n: u32) -> Result<Contacts> {
        let m = &self.model;
        let dt = m.params.timing.dt;
        let st = &mut self.state;
        let inputs = action_to_inputs(&st.held_action);
        let mut contacts = Contacts::default();
        let inputs = neuron_array(&inputs);
        let mut next = [0.0; STATE_DIM];
        for _ in 0..n {
            let mut anchors = anchor_arrays(&st.anchors);
            let touching =
                dynamics::rk4_step(m, state_array(&st.x), &mut next, &mut anchors, inputs, dt);
            st.anchors = anchors.map(|[x, y]| Vector2::new(x, y));
            let end = StepEnd {
                finite: dynamics::all_finite(&next),
                hip: [next[HIP_X], next[HIP_Y]],
                thighs: [next[Leg::Right.thigh()], next[Leg::Left.thigh()]],
                anchors_x: [anchors[0][0], anchors[1][0]],
            };
            st.book_step(m, &end, touching, &mut contacts)?;
            st.x = StateVector::from(next);
        }
        Ok(contacts)
    }

    /// The learner's view of the current state, the observation of Python's
    /// `CpgBiped-v0`: ω (8, [`Self::feedback`]), then [`Outputs::physical`] (12: x1, h1 in
    /// m, a2..a5 in rad, their rates), then the 12 neurons' outputs.
    pub fn observation(&self) -> [f64; OBSERVATION_SIZE] {
        let (feedback, out) = (self.feedback(), self.outputs());
        let mut observation = [0.0; OBSERVATION_SIZE];
        let values = feedback
            .iter()
            .chain(&out.physical)
            .chain(&out.neuron_outputs);
        for (o, v) in observation.iter_mut().zip(values) {
            *o = *v;
        }
        observation
    }

    /// Outputs of the current state.
    pub fn outputs(&self) -> Outputs {
        let x = &self.state.x;
        let (_, forces, torques) = self.evaluate_now();
        let q: Vector6<f64> = segment::<6>(x, 0);
        let qd: Vector6<f64> = segment::<6>(x, QD);
        let legs = self.model.legs(x);
        let terrain = &self.model.params.terrain;
        let mut physical = [0.0; 12];
        for i in 0..6 {
            physical[i] = q[i] - if i >= 2 { FRAC_PI_2 } else { 0.0 };
            physical[6 + i] = qd[i];
        }
        let u: NeuronVector = segment::<NEURONS>(x, U);
        let y = Oscillator::outputs(&u);
        let p = |v: Vector2<f64>| [v.x, v.y];
        Outputs {
            physical,
            neuron_outputs: y.into(),
            torques,
            contact: [forces[0].indicator(), forces[1].indicator()],
            ground_forces: [p(forces[0].force), p(forces[1].force)],
            joints: [
                [q[HIP_X], q[HIP_Y]],
                legs[0].knee,
                legs[1].knee,
                legs[0].ankle,
                legs[1].ankle,
            ],
            hip_height: self.model.hip_height(x),
            ankle_heights: [
                legs[0].ankle[1] - terrain.height(legs[0].ankle[0]),
                legs[1].ankle[1] - terrain.height(legs[1].ankle[0]),
            ],
        }
    }

    /// Total mechanical energy of the linkage, J (for tests and diagnostics).
    pub fn mechanical_energy(&self) -> f64 {
        let x = &self.state.x;
        body::mechanical_energy(&self.model.body, &segment::<6>(x, 0), &segment::<6>(x, QD))
    }

    /// Mutable access to the coupled state, for tests and for impulses (e.g. a push on the
    /// hip). Anchors are kept; the caller keeps the state finite.
    pub fn state_mut(&mut self) -> &mut SimState {
        &mut self.state
    }

    /// The model beside the mutable state, for the lanes, which read the one while they
    /// write the other.
    pub(crate) fn model_and_state_mut(&mut self) -> (&Model, &mut SimState) {
        (&self.model, &mut self.state)
    }
}
