//! The model options besides the terrain, shared by `simulate`, `train` and `evaluate`:
//! `--u0` and `--leg-offsets`.

use crate::posture_args::{offset_legs, parse_leg_offsets};
use clap::Args;
use cpg_biped_core::params::OscillatorParams;
use cpg_biped_core::ModelParams;

/// `--u0 U0 [--leg-offsets DR,DL]`.
#[derive(Args, Debug, Clone, Copy)]
pub struct ModelArgs {
    /// Tonic drive u0 of the oscillators, the gait's speed parameter (MODEL.md section 4).
    #[arg(long, default_value_t = OscillatorParams::default().u0, allow_negative_numbers = true)]
    pub u0: f64,
    /// Turn the initial posture's right (front) and left (rear) legs by DR,DL rad, each leg
    /// straight, the hip moved to keep the lower ankle's clearance (docs/results.md §2).
    #[arg(long, value_name = "DR,DL", value_parser = parse_leg_offsets, allow_hyphen_values = true)]
    pub leg_offsets: Option<[f64; 2]>,
}

impl ModelArgs {
    /// Sets `model`'s u0 and turns its legs; errors name the option.
    pub fn apply(&self, model: &mut ModelParams) -> Result<(), String> {
        if !self.u0.is_finite() {
            return Err(format!("--u0: must be finite, got {}", self.u0));
        }
        model.oscillator.u0 = self.u0;
        offset_legs(model, self.leg_offsets)
    }
}
