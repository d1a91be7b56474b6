//! The tonic-drive option shared by `simulate`, `train` and `evaluate`.

use clap::Args;
use cpg_biped_core::params::OscillatorParams;
use cpg_biped_core::ModelParams;

/// `--u0 U0`.
#[derive(Args, Debug, Clone, Copy)]
pub struct DriveArgs {
    /// Tonic drive u0 of the oscillators, the gait's speed parameter (MODEL.md section 4).
    #[arg(long, default_value_t = OscillatorParams::default().u0, allow_negative_numbers = true)]
    pub u0: f64,
}

impl DriveArgs {
    /// Sets `model`'s u0; errors name `--u0`.
    pub fn apply(&self, model: &mut ModelParams) -> Result<(), String> {
        if !self.u0.is_finite() {
            return Err(format!("--u0: must be finite, got {}", self.u0));
        }
        model.oscillator.u0 = self.u0;
        Ok(())
    }
}
