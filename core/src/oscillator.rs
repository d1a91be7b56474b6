//! The basic CPG: 12 Matsuoka neurons in flexor/extensor pairs (MODEL.md section 4) and
//! the joint torques of eq. (18) (MODEL.md section 5).
//!
//! Neuron order (0-based here, 1-based in MODEL.md): pairs (0,1) right hip, (2,3) left hip,
//! (4,5) right knee, (6,7) left knee, (8,9) right ankle, (10,11) left ankle; even indices
//! are flexors, odd ones extensors. Time constants in s; outputs are dimensionless.

use crate::params::{OscillatorParams, TorqueGains};
use nalgebra::{SMatrix, SVector};

/// Number of neurons (primary u; each has an adaptation state v).
pub const NEURONS: usize = 12;
/// Number of joints, and of flexor/extensor pairs.
pub const JOINTS: usize = 6;

pub type NeuronVector = SVector<f64, NEURONS>;

/// The fixed network: weights w_ij (from j to i), time constants, β and u0.
#[derive(Debug, Clone, PartialEq)]
pub struct Oscillator {
    pub weights: SMatrix<f64, NEURONS, NEURONS>,
    pub inv_tau: NeuronVector,
    pub inv_tau_adapt: NeuronVector,
    pub beta: f64,
    pub u0: f64,
}

impl Oscillator {
    /// Builds W and the time constants of MODEL.md section 4.
    pub fn new(p: &OscillatorParams) -> Self {
        let mut w = SMatrix::<f64, NEURONS, NEURONS>::zeros();
        for pair in 0..JOINTS {
            let (f, e) = (2 * pair, 2 * pair + 1);
            w[(f, e)] = p.w_flexor_extensor;
            w[(e, f)] = p.w_flexor_extensor;
        }
        // Left–right hips: w13 = w31 = w24 = w42.
        for (i, j) in [(0, 2), (2, 0), (1, 3), (3, 1)] {
            w[(i, j)] = p.w_hip_hip;
        }
        // Each hip's neurons to the same side's knee and ankle extensors.
        for (hip_flexor, knee_extensor, ankle_extensor) in [(0, 5, 9), (2, 7, 11)] {
            for hip in [hip_flexor, hip_flexor + 1] {
                w[(knee_extensor, hip)] = p.w_hip_to_extensor;
                w[(ankle_extensor, hip)] = p.w_hip_to_extensor;
            }
        }
        let mut inv_tau = NeuronVector::zeros();
        let mut inv_tau_adapt = NeuronVector::zeros();
        for i in 0..NEURONS {
            let hip = i < 4;
            inv_tau[i] = 1.0 / if hip { p.tau_hip } else { p.tau_distal };
            inv_tau_adapt[i] = 1.0
                / if hip {
                    p.tau_adapt_hip
                } else {
                    p.tau_adapt_distal
                };
        }
        Self {
            weights: w,
            inv_tau,
            inv_tau_adapt,
            beta: p.beta,
            u0: p.u0,
        }
    }

    /// Outputs y_i = max(0, u_i).
    #[inline]
    pub fn outputs(u: &NeuronVector) -> NeuronVector {
        u.map(|x| x.max(0.0))
    }

    /// (u̇, v̇) for the membrane states `u`, adaptation states `v`, outputs `y` and the
    /// external inputs `external` (the indirect control signal, eq. 7).
    #[inline]
    pub fn derivatives(
        &self,
        u: &NeuronVector,
        v: &NeuronVector,
        y: &NeuronVector,
        external: &NeuronVector,
    ) -> (NeuronVector, NeuronVector) {
        let drive = self.weights * y - v * self.beta + external - u;
        let du = (drive.add_scalar(self.u0)).component_mul(&self.inv_tau);
        let dv = (y - v).component_mul(&self.inv_tau_adapt);
        (du, dv)
    }
}

/// Neuron inputs from the 6-dimensional action: +u_k to flexor 2k−1, −u_k to extensor 2k.
#[inline]
pub fn action_to_inputs(action: &[f64; JOINTS]) -> NeuronVector {
    let mut ext = NeuronVector::zeros();
    for (k, &a) in action.iter().enumerate() {
        ext[2 * k] = a;
        ext[2 * k + 1] = -a;
    }
    ext
}

/// Joint torques of eq. (18), N·m, positive = extensor, order: hip R, hip L, knee R,
/// knee L, ankle R, ankle L. The ankle torques are gated by the contact flags Ξ4, Ξ5.
#[inline]
pub fn joint_torques(g: &TorqueGains, y: &NeuronVector, contact: [bool; 2]) -> [f64; JOINTS] {
    let gate = |c: bool| if c { 1.0 } else { 0.0 };
    [
        g.hip_extensor * y[1] - g.hip_flexor * y[0],
        g.hip_extensor * y[3] - g.hip_flexor * y[2],
        g.knee_extensor * y[5] - g.knee_flexor * y[4],
        g.knee_extensor * y[7] - g.knee_flexor * y[6],
        (g.ankle_extensor * y[9] - g.ankle_flexor * y[8]) * gate(contact[0]),
        (g.ankle_extensor * y[11] - g.ankle_flexor * y[10]) * gate(contact[1]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_matrix_matches_model_section_4() {
        let osc = Oscillator::new(&OscillatorParams::default());
        let w = |i: usize, j: usize| osc.weights[(i - 1, j - 1)];
        assert_eq!(w(1, 2), -2.0);
        assert_eq!(w(12, 11), -2.0);
        assert_eq!(w(1, 3), -1.0);
        assert_eq!(w(4, 2), -1.0);
        assert_eq!(w(6, 1), -1.0);
        assert_eq!(w(10, 2), -1.0);
        assert_eq!(w(8, 3), -1.0);
        assert_eq!(w(12, 4), -1.0);
        assert_eq!(w(5, 1), 0.0);
        assert_eq!(w(2, 4 - 1), 0.0);
        // 12 pair weights + 4 hip-hip + 8 hip-to-extensor entries.
        assert_eq!(osc.weights.iter().filter(|x| **x != 0.0).count(), 24);
    }

    #[test]
    fn an_isolated_pair_oscillates_with_tonic_drive() {
        // Without any feedback the network must produce rhythm (Matsuoka oscillator).
        let osc = Oscillator::new(&OscillatorParams::default());
        let mut u = NeuronVector::zeros();
        u[0] = 0.1;
        let mut v = NeuronVector::zeros();
        let ext = NeuronVector::zeros();
        let dt = 1e-4;
        let mut crossings = 0;
        let mut prev = 0.0;
        for step in 0..50_000 {
            let y = Oscillator::outputs(&u);
            let (du, dv) = osc.derivatives(&u, &v, &y, &ext);
            u += du * dt;
            v += dv * dt;
            let diff = y[0] - y[1];
            if step > 10_000 && prev <= 0.0 && diff > 0.0 {
                crossings += 1;
            }
            prev = diff;
        }
        assert!(
            crossings >= 3,
            "hip pair did not oscillate: {crossings} cycles in 4 s"
        );
    }
}
