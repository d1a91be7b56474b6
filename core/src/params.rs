//! Every constant of the model as a serde-serialisable field with its default; docs/model.md §13
//! lists them all.
//!
//! Units are SI throughout: kg, m, s, rad, N, N·m. `validate` rejects non-finite values,
//! non-positive masses, lengths and time constants, and a `dt` that does not divide the
//! control interval, with an error naming the field by its dotted path.

use crate::error::{check_finite, check_non_negative, check_positive, invalid, Result};
use crate::terrain::Terrain;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Masses, lengths and gravity of the five-link biped (docs/model.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BodyParams {
    /// Upper body, a point mass at the hip, kg.
    pub upper_body_mass: f64,
    /// Each thigh, kg.
    pub thigh_mass: f64,
    /// Each thigh, hip to knee, m.
    pub thigh_length: f64,
    /// Each shank, kg (the foot is massless).
    pub shank_mass: f64,
    /// Each shank, knee to ankle, m.
    pub shank_length: f64,
    /// Gravitational acceleration, m/s², pointing −y.
    pub gravity: f64,
}

impl Default for BodyParams {
    fn default() -> Self {
        Self {
            upper_body_mass: 48.0,
            thigh_mass: 7.0,
            thigh_length: 0.5,
            shank_mass: 4.0,
            shank_length: 0.6,
            gravity: 9.8,
        }
    }
}

/// Variant of the knee stop S(Δ) (docs/model.md §2, a choice).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum KneeStop {
    /// S(Δ) = max(0, Δ): a stiff spring (default).
    #[default]
    Smooth,
    /// S(Δ) = step(Δ): the 1991 paper's 10 kN·m bang-bang torque; needs dt ≤ 1e-5 s.
    AsPrinted,
}

impl std::fmt::Display for KneeStop {
    /// The name `FromStr` reads back.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Smooth => "smooth",
            Self::AsPrinted => "as-printed",
        })
    }
}

impl std::str::FromStr for KneeStop {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "smooth" => Ok(Self::Smooth),
            "as-printed" => Ok(Self::AsPrinted),
            other => Err(format!(
                "unknown knee stop `{other}` (expected smooth or as-printed)"
            )),
        }
    }
}

/// Passive joint elements (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PassiveParams {
    /// b1: hip damping, N·m·s/rad per rad of thigh deviation from vertical.
    pub hip_damping: f64,
    /// b2: knee damping, N·m·s/rad.
    pub knee_damping: f64,
    /// bk: extra knee damping per rad of hyperextension, N·m·s/rad².
    pub knee_stop_damping: f64,
    /// kk: knee stop stiffness, N·m/rad (Smooth) or N·m (AsPrinted).
    pub knee_stop_stiffness: f64,
    /// Which knee stop S(Δ) to use.
    pub knee_stop: KneeStop,
}

impl Default for PassiveParams {
    fn default() -> Self {
        Self {
            hip_damping: 10.0,
            knee_damping: 10.0,
            knee_stop_damping: 1000.0,
            knee_stop_stiffness: 10000.0,
            knee_stop: KneeStop::Smooth,
        }
    }
}

/// Spring-damper ground contact (docs/model.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GroundParams {
    /// kg, N/m.
    pub stiffness: f64,
    /// bg, N·s/m.
    pub damping: f64,
}

impl Default for GroundParams {
    fn default() -> Self {
        Self {
            stiffness: 10000.0,
            damping: 1000.0,
        }
    }
}

/// The basic CPG: 12 Matsuoka neurons (docs/model.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OscillatorParams {
    /// τ of the hip neurons 1–4, s.
    pub tau_hip: f64,
    /// τ' of the hip neurons 1–4, s.
    pub tau_adapt_hip: f64,
    /// τ of the knee and ankle neurons 5–12, s.
    pub tau_distal: f64,
    /// τ' of the knee and ankle neurons 5–12, s.
    pub tau_adapt_distal: f64,
    /// β, the adaptation gain.
    pub beta: f64,
    /// u0, the tonic drive (the gait's speed parameter).
    pub u0: f64,
    /// Weight between the flexor and extensor of each pair.
    pub w_flexor_extensor: f64,
    /// Weight between the left and right hips.
    pub w_hip_hip: f64,
    /// Weight from each hip neuron to the same side's knee and ankle extensors.
    pub w_hip_to_extensor: f64,
}

impl Default for OscillatorParams {
    fn default() -> Self {
        Self {
            tau_hip: 0.05,
            tau_adapt_hip: 0.6,
            tau_distal: 0.025,
            tau_adapt_distal: 0.3,
            beta: 2.5,
            u0: 5.5,
            w_flexor_extensor: -2.0,
            w_hip_hip: -1.0,
            w_hip_to_extensor: -1.0,
        }
    }
}

/// Torque gains of eq. (18), N·m per unit neuron output (docs/model.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TorqueGains {
    pub hip_flexor: f64,
    pub hip_extensor: f64,
    pub knee_flexor: f64,
    pub knee_extensor: f64,
    pub ankle_flexor: f64,
    pub ankle_extensor: f64,
}

impl Default for TorqueGains {
    fn default() -> Self {
        Self {
            hip_flexor: 15.0,
            hip_extensor: 85.0,
            knee_flexor: 15.0,
            knee_extensor: 15.0,
            ankle_flexor: 100.0,
            ankle_extensor: 75.0,
        }
    }
}

/// Integration and control timing (docs/model.md §6, §7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TimingParams {
    /// RK4 step, s. Must divide `control_interval`.
    pub dt: f64,
    /// Δt_c: the actor observes and acts every this many seconds (zero-order hold).
    pub control_interval: f64,
}

impl Default for TimingParams {
    fn default() -> Self {
        Self {
            dt: 1e-4,
            control_interval: 0.01,
        }
    }
}

impl TimingParams {
    /// RK4 steps per control interval. Valid only after `validate`.
    pub fn steps_per_interval(&self) -> u32 {
        (self.control_interval / self.dt).round() as u32
    }
}

/// How the initial leg angles are perturbed (docs/model.md §8, a choice: the paper says
/// only that "the angles of the legs were selected randomly within a small range").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PerturbationShape {
    /// Each of φ2..φ5 on its own draw: the knees start slightly bent or hyperextended
    /// (default).
    #[default]
    Segments,
    /// One draw per leg, added to its thigh and shank alike: the legs stay straight.
    Legs,
}

/// Initial posture and its random perturbation (docs/model.md §8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PostureParams {
    /// Initial hip x, m.
    pub hip_x: f64,
    /// Initial hip height above level ground, m.
    pub hip_height: f64,
    /// φ2 = φ4, the right (forward) leg's segment angles, rad.
    pub right_leg_angle: f64,
    /// φ3 = φ5, the left (rear) leg's segment angles, rad.
    pub left_leg_angle: f64,
    /// Half-width of the uniform perturbation of each φ when perturbing, rad (a choice,
    /// calibrated with the test-task θ9 on the paper's level-ground cells; docs/results.md).
    pub perturbation: f64,
    /// Per segment or per leg (a choice).
    pub perturbation_shape: PerturbationShape,
}

impl Default for PostureParams {
    fn default() -> Self {
        Self {
            hip_x: 0.0,
            hip_height: 1.09,
            right_leg_angle: 0.45 * PI,
            left_leg_angle: 0.57 * PI,
            perturbation: 0.02,
            perturbation_shape: PerturbationShape::Segments,
        }
    }
}

/// The leg offsets (right, left), rad, calibrated on the paper's level-ground cells
/// (docs/results.md §2.2): the front leg 0.08 rad and the rear leg 0.04 rad further forward.
pub const CALIBRATED_LEG_OFFSETS: [f64; 2] = [-0.08, -0.04];

/// Largest turn of a leg from Taga's posture that [`PostureParams::with_leg_offsets`]
/// accepts, rad (either sign).
pub const MAX_LEG_OFFSET: f64 = 0.5;

/// Rejects a leg offset that is non-finite or beyond ±[`MAX_LEG_OFFSET`]; `field` names it.
pub fn check_leg_offset(field: &str, offset: f64) -> Result<()> {
    check_finite(field, offset)?;
    if offset.abs() > MAX_LEG_OFFSET {
        return Err(invalid(
            field,
            format!("must lie within ±{MAX_LEG_OFFSET} rad, got {offset}"),
        ));
    }
    Ok(())
}

impl PostureParams {
    /// This posture with the right (front) and left (rear) legs turned by `offsets` rad
    /// (negative = forward) through [`Self::with_leg_angles`] (docs/results.md §2.2).
    /// `fields` name the two offsets in errors. Zero offsets return this posture exactly.
    pub fn with_leg_offsets(
        self,
        offsets: [f64; 2],
        fields: [&str; 2],
        body: &BodyParams,
    ) -> Result<Self> {
        check_leg_offset(fields[0], offsets[0])?;
        check_leg_offset(fields[1], offsets[1])?;
        if offsets == [0.0; 2] {
            return Ok(self);
        }
        Ok(self.with_leg_angles(
            self.right_leg_angle + offsets[0],
            self.left_leg_angle + offsets[1],
            body,
        ))
    }

    /// The offsets that [`Self::with_leg_offsets`] turns Taga's posture (with this one's
    /// perturbation) by to give this posture exactly, as short decimals as still do: [-0.08,
    /// -0.04], not their differences' -0.07999999999999996; `[0, 0]` for docs/model.md's own.
    /// `None` if no offsets give it (the hip moved, the legs bent, another body).
    pub fn leg_offsets(&self, body: &BodyParams) -> Option<[f64; 2]> {
        let taga = Self {
            perturbation: self.perturbation,
            ..Self::default()
        };
        let gives = |offsets: [f64; 2]| {
            taga.with_leg_offsets(offsets, ["right", "left"], body)
                .is_ok_and(|p| p == *self)
        };
        // The differences are exact (the angles lie within a factor of 2 of each other).
        let exact = [
            self.right_leg_angle - taga.right_leg_angle,
            self.left_leg_angle - taga.left_leg_angle,
        ];
        let shortest = (0..=17).find_map(|digits| {
            let round = |x: f64| format!("{x:.digits$}").parse::<f64>().ok();
            let offsets = [round(exact[0])?, round(exact[1])?];
            gives(offsets).then_some(offsets)
        });
        shortest.or_else(|| gives(exact).then_some(exact))
    }

    /// The same posture with the right and left legs at `right` and `left` rad (each leg
    /// straight, φ_thigh = φ_shank) and the hip raised or lowered so that the lower ankle
    /// keeps this posture's clearance above level ground.
    pub fn with_leg_angles(self, right: f64, left: f64, body: &BodyParams) -> Self {
        let leg = body.thigh_length + body.shank_length;
        let lowest = |r: f64, l: f64| leg * r.sin().max(l.sin());
        let clearance = self.hip_height - lowest(self.right_leg_angle, self.left_leg_angle);
        Self {
            right_leg_angle: right,
            left_leg_angle: left,
            hip_height: clearance + lowest(right, left),
            ..self
        }
    }
}

/// Fall detection (docs/model.md §8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FallParams {
    /// A fall is the hip's height above the terrain dropping below this, m (a choice).
    pub min_hip_height: f64,
    /// If set, a fall is also either thigh turning further than this from the model frame's
    /// vertical (the slope's normal on an incline), rad. `None`, docs/model.md's fall, counts legs
    /// that windmill with the hip held up as walking (docs/ablations.md §5.13).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_thigh_angle: Option<f64>,
}

impl Default for FallParams {
    fn default() -> Self {
        Self {
            min_hip_height: 0.7,
            max_thigh_angle: None,
        }
    }
}

/// The whole model: body, passive elements, ground, terrain, CPG, torques, timing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ModelParams {
    pub body: BodyParams,
    pub passive: PassiveParams,
    pub ground: GroundParams,
    pub terrain: Terrain,
    pub oscillator: OscillatorParams,
    pub torque: TorqueGains,
    pub timing: TimingParams,
    pub posture: PostureParams,
    pub fall: FallParams,
}

impl ModelParams {
    /// A model from its JSON (as a checkpoint's `model`), checked; the error says what is
    /// wrong with it.
    pub fn from_json(text: &str) -> Result<Self> {
        let model: Self = serde_json::from_str(text)
            .map_err(|e| crate::Error::InvalidState(format!("not a model: {e}")))?;
        model.validate()?;
        Ok(model)
    }

    /// Checks every field; the error names the first invalid one.
    pub fn validate(&self) -> Result<()> {
        let b = &self.body;
        check_positive("body.upper_body_mass", b.upper_body_mass)?;
        check_positive("body.thigh_mass", b.thigh_mass)?;
        check_positive("body.thigh_length", b.thigh_length)?;
        check_positive("body.shank_mass", b.shank_mass)?;
        check_positive("body.shank_length", b.shank_length)?;
        check_non_negative("body.gravity", b.gravity)?;

        let p = &self.passive;
        check_non_negative("passive.hip_damping", p.hip_damping)?;
        check_non_negative("passive.knee_damping", p.knee_damping)?;
        check_non_negative("passive.knee_stop_damping", p.knee_stop_damping)?;
        check_non_negative("passive.knee_stop_stiffness", p.knee_stop_stiffness)?;

        check_non_negative("ground.stiffness", self.ground.stiffness)?;
        check_non_negative("ground.damping", self.ground.damping)?;

        self.terrain.validate("terrain")?;

        let o = &self.oscillator;
        check_positive("oscillator.tau_hip", o.tau_hip)?;
        check_positive("oscillator.tau_adapt_hip", o.tau_adapt_hip)?;
        check_positive("oscillator.tau_distal", o.tau_distal)?;
        check_positive("oscillator.tau_adapt_distal", o.tau_adapt_distal)?;
        check_finite("oscillator.beta", o.beta)?;
        check_finite("oscillator.u0", o.u0)?;
        check_finite("oscillator.w_flexor_extensor", o.w_flexor_extensor)?;
        check_finite("oscillator.w_hip_hip", o.w_hip_hip)?;
        check_finite("oscillator.w_hip_to_extensor", o.w_hip_to_extensor)?;

        let t = &self.torque;
        for (name, v) in [
            ("torque.hip_flexor", t.hip_flexor),
            ("torque.hip_extensor", t.hip_extensor),
            ("torque.knee_flexor", t.knee_flexor),
            ("torque.knee_extensor", t.knee_extensor),
            ("torque.ankle_flexor", t.ankle_flexor),
            ("torque.ankle_extensor", t.ankle_extensor),
        ] {
            check_finite(name, v)?;
        }

        let tm = &self.timing;
        check_positive("timing.dt", tm.dt)?;
        check_positive("timing.control_interval", tm.control_interval)?;
        let ratio = tm.control_interval / tm.dt;
        if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-6 * ratio.max(1.0) {
            return Err(invalid(
                "timing.dt",
                format!(
                    "must divide timing.control_interval = {} s into whole steps, got {} s",
                    tm.control_interval, tm.dt
                ),
            ));
        }

        let ps = &self.posture;
        check_finite("posture.hip_x", ps.hip_x)?;
        check_positive("posture.hip_height", ps.hip_height)?;
        check_finite("posture.right_leg_angle", ps.right_leg_angle)?;
        check_finite("posture.left_leg_angle", ps.left_leg_angle)?;
        check_non_negative("posture.perturbation", ps.perturbation)?;
        if ps.perturbation >= 0.5 {
            return Err(invalid(
                "posture.perturbation",
                format!("must be below 0.5 rad, got {}", ps.perturbation),
            ));
        }

        check_positive("fall.min_hip_height", self.fall.min_hip_height)?;
        if let Some(angle) = self.fall.max_thigh_angle {
            check_positive("fall.max_thigh_angle", angle)?;
        }
        Ok(())
    }
}
