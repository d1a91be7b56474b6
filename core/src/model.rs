//! The model's constants, derived once from [`ModelParams`]: the body's, the oscillator's,
//! the step counts; and what they say about a state (the initial posture, ankles, hip
//! height, an overturned thigh). [`crate::dynamics`] integrates it; [`crate::sim`] drives it.

use crate::body::{self, BodyConstants, Leg, LegKinematics, HIP_X, HIP_Y};
use crate::error::Result;
use crate::oscillator::Oscillator;
use crate::params::{ModelParams, PerturbationShape};
use nalgebra::{SVector, Vector2};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::FRAC_PI_2;

/// Length of the coupled state: q (6), q̇ (6), u (12), v (12).
pub const STATE_DIM: usize = 36;
/// The coupled state vector (x, ν).
pub type StateVector = SVector<f64, STATE_DIM>;

/// A foot must have been in the air this long before a contact counts as a touch-down
/// for gait metrics, s (filters the grazes at lift-off; a choice).
pub const MIN_SWING_TIME_S: f64 = 0.1;

/// Immutable model data derived from `ModelParams`.
#[derive(Debug, Clone)]
pub struct Model {
    pub params: ModelParams,
    pub body: BodyConstants,
    pub oscillator: Oscillator,
    pub steps_per_interval: u32,
    /// φ of the vertical the angles the model reads are measured from, rad
    /// ([`crate::Terrain::vertical_angle`]).
    pub vertical_angle: f64,
    /// [`MIN_SWING_TIME_S`] in integration steps.
    pub min_swing_steps: u64,
}

impl Model {
    /// Validates `params` and derives the constants.
    pub fn new(params: ModelParams) -> Result<Self> {
        params.validate()?;
        Ok(Self {
            body: BodyConstants::new(&params.body, params.terrain.gravity_direction()),
            oscillator: Oscillator::new(&params.oscillator),
            steps_per_interval: params.timing.steps_per_interval(),
            vertical_angle: params.terrain.vertical_angle(),
            min_swing_steps: (MIN_SWING_TIME_S / params.timing.dt).round() as u64,
            params,
        })
    }

    /// The initial posture of docs/model.md §8, perturbed uniformly within
    /// ±`posture.perturbation` per segment or per leg (`posture.perturbation_shape`) when
    /// `perturb` is set; neurons zero, at rest.
    pub fn initial_state(&self, perturb: bool, rng: &mut ChaCha8Rng) -> StateVector {
        let p = &self.params.posture;
        let mut x = StateVector::zeros();
        x[HIP_X] = p.hip_x;
        x[HIP_Y] = p.hip_height + self.params.terrain.height(p.hip_x);
        x[Leg::Right.thigh()] = p.right_leg_angle;
        x[Leg::Right.shank()] = p.right_leg_angle;
        x[Leg::Left.thigh()] = p.left_leg_angle;
        x[Leg::Left.shank()] = p.left_leg_angle;
        if perturb && p.perturbation > 0.0 {
            match p.perturbation_shape {
                PerturbationShape::Segments => {
                    for i in 2..6 {
                        x[i] += rng.random_range(-p.perturbation..=p.perturbation);
                    }
                }
                PerturbationShape::Legs => {
                    for leg in [Leg::Right, Leg::Left] {
                        let d = rng.random_range(-p.perturbation..=p.perturbation);
                        x[leg.thigh()] += d;
                        x[leg.shank()] += d;
                    }
                }
            }
        }
        x
    }

    /// The right and left shanks' angles from the vertical the model reads, a4 and a5, rad.
    pub(crate) fn shank_angles(&self, x: &StateVector) -> [f64; 2] {
        [
            x[Leg::Right.shank()] - self.vertical_angle,
            x[Leg::Left.shank()] - self.vertical_angle,
        ]
    }

    /// Both legs' kinematics in state `x`.
    #[inline]
    pub(crate) fn legs(&self, x: &StateVector) -> [LegKinematics; 2] {
        body::legs_kinematics(&self.body, x.as_slice())
    }

    /// Ankle positions of a state, m.
    #[inline]
    pub fn ankles(&self, x: &StateVector) -> [Vector2<f64>; 2] {
        self.legs(x)
            .map(|leg| Vector2::new(leg.ankle[0], leg.ankle[1]))
    }

    /// Hip height above the terrain under it, m.
    #[inline]
    pub fn hip_height(&self, x: &StateVector) -> f64 {
        x[HIP_Y] - self.params.terrain.height(x[HIP_X])
    }

    /// True if `fall.max_thigh_angle` is set and a thigh is turned further than it from
    /// the model frame's vertical (φ = π/2).
    #[inline]
    pub fn thigh_overturned(&self, x: &StateVector) -> bool {
        self.thighs_overturned([x[Leg::Right.thigh()], x[Leg::Left.thigh()]])
    }

    /// [`Self::thigh_overturned`] of the thigh angles φ2, φ3.
    #[inline]
    pub(crate) fn thighs_overturned(&self, thighs: [f64; 2]) -> bool {
        self.params
            .fall
            .max_thigh_angle
            .is_some_and(|limit| thighs.iter().any(|phi| (phi - FRAC_PI_2).abs() > limit))
    }
}
