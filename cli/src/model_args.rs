//! The model options besides the terrain, shared by `simulate`, `train` and `evaluate`:
//! `--u0`, `--leg-offsets`, `--dt`, `--knee-stop`, `--fall-height` and `--fall-thigh-angle`.

use crate::posture_args::{offset_legs, parse_leg_offsets};
use clap::Args;
use cpg_biped_core::params::{FallParams, OscillatorParams, PassiveParams, TimingParams};
use cpg_biped_core::{KneeStop, ModelParams};

/// `--u0 U0 [--leg-offsets DR,DL] --dt DT --knee-stop S --fall-height H [--fall-thigh-angle A]`.
#[derive(Args, Debug, Clone, Copy)]
pub struct ModelArgs {
    /// Tonic drive u0 of the oscillators, the gait's speed parameter (MODEL.md section 4).
    #[arg(long, default_value_t = OscillatorParams::default().u0, allow_negative_numbers = true)]
    pub u0: f64,
    /// Turn the initial posture's right (front) and left (rear) legs by DR,DL rad, each leg
    /// straight, the hip moved to keep the lower ankle's clearance (docs/results.md §2).
    #[arg(long, value_name = "DR,DL", value_parser = parse_leg_offsets, allow_hyphen_values = true)]
    pub leg_offsets: Option<[f64; 2]>,
    /// RK4 step, s; must divide the 0.01 s control interval (MODEL.md section 7).
    #[arg(long, default_value_t = TimingParams::default().dt, allow_negative_numbers = true)]
    pub dt: f64,
    /// Knee stop variant: smooth or as-printed (MODEL.md section 2; as-printed needs
    /// `--dt 1e-5`).
    #[arg(long, default_value_t = PassiveParams::default().knee_stop)]
    pub knee_stop: KneeStop,
    /// A fall: the hip below this height above the terrain, m (MODEL.md section 8).
    #[arg(long, value_name = "M", default_value_t = FallParams::default().min_hip_height, allow_negative_numbers = true)]
    pub fall_height: f64,
    /// A fall also: either thigh turned further than this from the vertical, rad (off by
    /// default, as in MODEL.md section 8). π/2 is a horizontal thigh; walking thighs reach
    /// 1.1–1.33 rad. It stops counting legs that windmill round a held-up hip as walking
    /// (docs/results.md §3.21).
    #[arg(long, value_name = "RAD", allow_negative_numbers = true)]
    pub fall_thigh_angle: Option<f64>,
}

impl ModelArgs {
    /// Sets `model`'s u0, RK4 step, knee stop and fall height, and turns its legs; errors name
    /// the option. `ModelParams::validate` then checks the step and the fall height, and
    /// [`name_options`] names their options in its error.
    pub fn apply(&self, model: &mut ModelParams) -> Result<(), String> {
        if !self.u0.is_finite() {
            return Err(format!("--u0: must be finite, got {}", self.u0));
        }
        model.oscillator.u0 = self.u0;
        model.timing.dt = self.dt;
        model.passive.knee_stop = self.knee_stop;
        model.fall.min_hip_height = self.fall_height;
        model.fall.max_thigh_angle = self.fall_thigh_angle;
        offset_legs(model, self.leg_offsets)
    }

    /// These options for a human header: `u0 5.5, dt 0.0001 s, smooth knee stop, fall below
    /// 0.7 m` (and `or a thigh past 1.5708 rad` when set).
    pub fn describe(&self) -> String {
        let legs = match self.leg_offsets {
            Some([dr, dl]) => format!(", legs turned by {dr},{dl} rad"),
            None => String::new(),
        };
        let thigh = match self.fall_thigh_angle {
            Some(angle) => format!(" or a thigh past {angle} rad"),
            None => String::new(),
        };
        format!(
            "u0 {}, dt {} s, {} knee stop, fall below {} m{thigh}{legs}",
            self.u0, self.dt, self.knee_stop, self.fall_height
        )
    }

    /// Adds these options to a JSON result object: `u0`, `leg_offsets_rad` (null for
    /// MODEL.md's posture), `dt_s`, `knee_stop`, `fall_height_m` and `fall_thigh_angle_rad`
    /// (null when off).
    pub fn add_to_json(&self, result: &mut serde_json::Value) {
        if let Some(members) = result.as_object_mut() {
            members.insert("u0".into(), self.u0.into());
            members.insert(
                "leg_offsets_rad".into(),
                serde_json::json!(self.leg_offsets),
            );
            members.insert("dt_s".into(), self.dt.into());
            members.insert("knee_stop".into(), self.knee_stop.to_string().into());
            members.insert("fall_height_m".into(), self.fall_height.into());
            members.insert(
                "fall_thigh_angle_rad".into(),
                serde_json::json!(self.fall_thigh_angle),
            );
        }
    }
}

/// A `ModelParams::validate` error with the options of [`ModelArgs`] named beside the
/// fields they set: `timing.dt` → `--dt (timing.dt)`, `fall.min_hip_height` →
/// `--fall-height (fall.min_hip_height)`, `fall.max_thigh_angle` → `--fall-thigh-angle
/// (fall.max_thigh_angle)`.
pub fn name_options(error: impl std::fmt::Display) -> String {
    error
        .to_string()
        .replace("`timing.dt`", "`--dt (timing.dt)`")
        .replace(
            "`fall.min_hip_height`",
            "`--fall-height (fall.min_hip_height)`",
        )
        .replace(
            "`fall.max_thigh_angle`",
            "`--fall-thigh-angle (fall.max_thigh_angle)`",
        )
}
