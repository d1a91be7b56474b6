//! Sensory feedback ω, the feedback pathway I(θ, ω) of eq. (19) and the Gaussian policy of
//! eq. (20) (docs/model.md §6).
//!
//! Angles a_i = φ_i − π/2 (rad, from the vertical); rates in rad/s.

use crate::error::{check_finite, invalid, Result};
use crate::oscillator::JOINTS;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Dimension of the sensory feedback ω.
pub const FEEDBACK_DIM: usize = 8;
/// Number of policy parameters θ1..θ9 (M = 9).
pub const THETA_DIM: usize = 9;

/// ω = (a2, a3, a4·Ξ4, a5·Ξ5, Ξ4, Ξ5, ȧ4·Ξ4, ȧ5·Ξ5).
pub type Feedback = SVector<f64, FEEDBACK_DIM>;
/// ∂μ_k/∂θ_i: μ = G(ω)·θ1..8 (eq. 19 is linear in θ).
pub type FeedbackMatrix = SMatrix<f64, JOINTS, FEEDBACK_DIM>;

/// The policy parameters: θ1..θ8 feedback weights and θ9 the policy *variance*.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Theta(pub [f64; THETA_DIM]);

impl Theta {
    /// θ1..θ8 with variance θ9.
    pub fn new(weights: [f64; 8], variance: f64) -> Self {
        let mut t = [0.0; THETA_DIM];
        t[..8].copy_from_slice(&weights);
        t[8] = variance;
        Theta(t)
    }
    /// θ1..θ8.
    pub fn weights(&self) -> SVector<f64, FEEDBACK_DIM> {
        SVector::from_column_slice(&self.0[..8])
    }
    /// θ9, the policy variance.
    pub fn variance(&self) -> f64 {
        self.0[8]
    }
    /// Rejects non-finite entries and a variance outside [0, [`MAX_POLICY_VARIANCE`]];
    /// `field` prefixes the name.
    pub fn validate(&self, field: &str) -> Result<()> {
        for (i, v) in self.0.iter().enumerate() {
            check_finite(&format!("{field}[{}] (theta_{})", i, i + 1), *v)?;
        }
        if !(0.0..=MAX_POLICY_VARIANCE).contains(&self.variance()) {
            return Err(invalid(
                format!("{field}[8] (theta_9)"),
                format!(
                    "the policy variance must lie in [0, {MAX_POLICY_VARIANCE}], got {}",
                    crate::error::Shown(self.variance())
                ),
            ));
        }
        Ok(())
    }
}

/// The largest policy variance θ9 a θ may hold: noise of standard deviation √10 ≈ 3.2 on
/// each u, thirty times the learners' largest (0.1, docs/model.md §9).
pub const MAX_POLICY_VARIANCE: f64 = 10.0;

/// Builds ω from the angles a2..a5, the contact flags Ξ4, Ξ5 and the interval-averaged
/// shank rates ȧ4, ȧ5.
#[inline]
pub fn sensory_feedback(angles: [f64; 4], contact: [bool; 2], shank_rates: [f64; 2]) -> Feedback {
    let xr = if contact[0] { 1.0 } else { 0.0 };
    let xl = if contact[1] { 1.0 } else { 0.0 };
    Feedback::from([
        angles[0],
        angles[1],
        angles[2] * xr,
        angles[3] * xl,
        xr,
        xl,
        shank_rates[0] * xr,
        shank_rates[1] * xl,
    ])
}

/// G(ω) with μ = G(ω)·(θ1..θ8): eq. (19) with Taga's sign of θ5 (docs/model.md §6).
/// Row k is the flexor input I_(2k−1); the extensor gets the negative.
#[inline]
pub fn feedback_matrix(w: &Feedback) -> FeedbackMatrix {
    let mut g = FeedbackMatrix::zeros();
    // I1 = θ1ω1 − θ2ω2 + θ3ω3 + θ4ω6 (right hip)
    g[(0, 0)] = w[0];
    g[(0, 1)] = -w[1];
    g[(0, 2)] = w[2];
    g[(0, 3)] = w[5];
    // I3 = θ1ω2 − θ2ω1 + θ3ω4 + θ4ω5 (left hip)
    g[(1, 0)] = w[1];
    g[(1, 1)] = -w[0];
    g[(1, 2)] = w[3];
    g[(1, 3)] = w[4];
    // I5 = −θ5ω4 (right knee, fed by the left shank); I7 = −θ5ω3
    g[(2, 4)] = -w[3];
    g[(3, 4)] = -w[2];
    // I9 = −θ6ω3 − θ7ω4 − θ8ω7; I11 = −θ6ω4 − θ7ω3 − θ8ω8
    g[(4, 5)] = -w[2];
    g[(4, 6)] = -w[3];
    g[(4, 7)] = -w[6];
    g[(5, 5)] = -w[3];
    g[(5, 6)] = -w[2];
    g[(5, 7)] = -w[7];
    g
}

/// The policy mean μ(θ, ω), one entry per joint (eq. 20).
#[inline]
///
/// Written out term by term, left to right as eq. (19) prints them, so that an external
/// actor (e.g. the Python example driving the FMU) can reproduce it bit for bit.
pub fn policy_mean(theta: &Theta, w: &Feedback) -> [f64; JOINTS] {
    let t = &theta.0;
    [
        t[0] * w[0] - t[1] * w[1] + t[2] * w[2] + t[3] * w[5],
        t[0] * w[1] - t[1] * w[0] + t[2] * w[3] + t[3] * w[4],
        -(t[4] * w[3]),
        -(t[4] * w[2]),
        -(t[5] * w[2]) - t[6] * w[3] - t[7] * w[6],
        -(t[5] * w[3]) - t[6] * w[2] - t[7] * w[7],
    ]
}

/// Score function ψ = ∂ ln π_θ(u|s)/∂θ of the Gaussian policy N(μ, θ9·I) (docs/model.md §10).
/// Requires θ9 > 0.
pub fn score_function(
    theta: &Theta,
    w: &Feedback,
    action: &[f64; JOINTS],
) -> SVector<f64, THETA_DIM> {
    let g = feedback_matrix(w);
    let mu = g * theta.weights();
    let var = theta.variance();
    let residual = SVector::<f64, JOINTS>::from_column_slice(action) - mu;
    let weights_part = g.transpose() * residual / var;
    let mut psi = SVector::<f64, THETA_DIM>::zeros();
    psi.fixed_rows_mut::<FEEDBACK_DIM>(0)
        .copy_from(&weights_part);
    psi[8] = residual
        .iter()
        .map(|r| r * r / (2.0 * var * var) - 1.0 / (2.0 * var))
        .sum();
    psi
}

/// ln π_θ(u|s) of the Gaussian policy, for tests and diagnostics.
pub fn log_policy(theta: &Theta, w: &Feedback, action: &[f64; JOINTS]) -> f64 {
    let mu = policy_mean(theta, w);
    let var = theta.variance();
    mu.iter()
        .zip(action)
        .map(|(m, u)| {
            -(u - m) * (u - m) / (2.0 * var) - 0.5 * (2.0 * std::f64::consts::PI * var).ln()
        })
        .sum()
}

/// The θ sets of the paper (docs/model.md §11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ThetaPreset {
    /// Taga's hand-tuned θ_HT.
    Ht,
    /// θ_RL, learned from θ ≈ 0 and re-trained.
    Rl,
    /// θ_RL^flat, θ_HT trained 50,000 episodes on flat ground.
    RlFlat,
    /// θ_RL^slope, θ_HT trained 15,000 episodes on a 5.7° up-slope.
    RlSlope,
    /// All feedback weights zero.
    Zero,
}

impl ThetaPreset {
    pub const ALL: [ThetaPreset; 5] = [
        ThetaPreset::Ht,
        ThetaPreset::Rl,
        ThetaPreset::RlFlat,
        ThetaPreset::RlSlope,
        ThetaPreset::Zero,
    ];
    /// θ1..θ8 of the preset.
    pub fn weights(self) -> [f64; 8] {
        match self {
            ThetaPreset::Ht => [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5],
            ThetaPreset::Rl => [0.72, 0.73, 4.5, 1.3, 0.58, 3.7, 5.3, 2.3],
            ThetaPreset::RlFlat => [1.46, 0.96, 1.39, 1.49, 2.73, 1.33, 2.72, 1.23],
            ThetaPreset::RlSlope => [1.51, 1.00, 2.55, 1.51, 1.66, 1.39, 2.87, 1.47],
            ThetaPreset::Zero => [0.0; 8],
        }
    }
    /// The preset's name as the CLI and the page spell it.
    pub fn name(self) -> &'static str {
        match self {
            ThetaPreset::Ht => "ht",
            ThetaPreset::Rl => "rl",
            ThetaPreset::RlFlat => "rl-flat",
            ThetaPreset::RlSlope => "rl-slope",
            ThetaPreset::Zero => "zero",
        }
    }
    /// θ with the given variance θ9.
    pub fn theta(self, variance: f64) -> Theta {
        Theta::new(self.weights(), variance)
    }
    /// Every preset name, comma-separated, for error messages.
    pub fn names() -> String {
        ThetaPreset::ALL.map(ThetaPreset::name).join(", ")
    }
}

impl std::str::FromStr for ThetaPreset {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        ThetaPreset::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown θ preset `{s}` (expected one of {})",
                    ThetaPreset::names()
                )
            })
    }
}

/// Parses `ht|rl|rl-flat|rl-slope|zero` or eight comma-separated numbers into θ1..θ8.
pub fn parse_theta_weights(s: &str) -> std::result::Result<[f64; 8], String> {
    if let Ok(p) = s.parse::<ThetaPreset>() {
        return Ok(p.weights());
    }
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 8 {
        return Err(format!(
            "expected a preset ({}) or 8 comma-separated numbers, got `{s}`",
            ThetaPreset::names()
        ));
    }
    let mut w = [0.0; 8];
    for (i, p) in parts.iter().enumerate() {
        let v: f64 = p
            .parse()
            .map_err(|_| format!("theta_{}: `{p}` is not a number", i + 1))?;
        if !v.is_finite() {
            return Err(format!("theta_{}: must be finite, got `{p}`", i + 1));
        }
        w[i] = v;
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_out_mean_equals_the_feedback_matrix_product() {
        let theta = ThetaPreset::Rl.theta(0.1);
        let w = Feedback::from([0.1, -0.2, 0.05, -0.15, 1.0, 0.0, 1.7, -0.4]);
        let direct = policy_mean(&theta, &w);
        let product = feedback_matrix(&w) * theta.weights();
        for k in 0..JOINTS {
            assert!(
                (direct[k] - product[k]).abs() < 1e-14,
                "{k}: {direct:?} vs {product}"
            );
        }
    }
}
