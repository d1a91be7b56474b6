//! The basic CPG: 12 Matsuoka neurons in flexor/extensor pairs (docs/model.md §4) and
//! the joint torques of eq. (18) (docs/model.md §5).
//!
//! Neuron order (0-based here, 1-based in docs/model.md): pairs (0,1) right hip, (2,3) left hip,
//! (4,5) right knee, (6,7) left knee, (8,9) right ankle, (10,11) left ankle; even indices
//! are flexors, odd ones extensors. Time constants in s; outputs are dimensionless.

use crate::lanes::Real;
use crate::params::{OscillatorParams, TorqueGains};
use nalgebra::{SMatrix, SVector};

/// Number of neurons (primary u; each has an adaptation state v).
pub const NEURONS: usize = 12;
/// Number of joints, and of flexor/extensor pairs.
pub const JOINTS: usize = 6;

pub type NeuronVector = SVector<f64, NEURONS>;

/// Which of the three weights of docs/model.md §4 a synapse carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Synapse {
    /// Between the flexor and extensor of one pair.
    FlexorExtensor,
    /// Between the left and right hips.
    HipHip,
    /// From a hip neuron to the same side's knee or ankle extensor.
    HipToExtensor,
}

/// The non-zero entries of W as (to, from, kind), 0-based (docs/model.md §4).
pub const TOPOLOGY: [(usize, usize, Synapse); 24] = {
    use Synapse::*;
    [
        (0, 1, FlexorExtensor),
        (1, 0, FlexorExtensor),
        (2, 3, FlexorExtensor),
        (3, 2, FlexorExtensor),
        (4, 5, FlexorExtensor),
        (5, 4, FlexorExtensor),
        (6, 7, FlexorExtensor),
        (7, 6, FlexorExtensor),
        (8, 9, FlexorExtensor),
        (9, 8, FlexorExtensor),
        (10, 11, FlexorExtensor),
        (11, 10, FlexorExtensor),
        // w13 = w31 = w24 = w42
        (0, 2, HipHip),
        (2, 0, HipHip),
        (1, 3, HipHip),
        (3, 1, HipHip),
        // w61 = w62 = w10,1 = w10,2 and w83 = w84 = w12,3 = w12,4
        (5, 0, HipToExtensor),
        (5, 1, HipToExtensor),
        (9, 0, HipToExtensor),
        (9, 1, HipToExtensor),
        (7, 2, HipToExtensor),
        (7, 3, HipToExtensor),
        (11, 2, HipToExtensor),
        (11, 3, HipToExtensor),
    ]
};

/// The fixed network: weights of W by synapse kind, time constants, β and u0.
#[derive(Debug, Clone, PartialEq)]
pub struct Oscillator {
    /// Weights indexed by `Synapse as usize`.
    pub synapse_weights: [f64; 3],
    pub inv_tau: NeuronVector,
    pub inv_tau_adapt: NeuronVector,
    pub beta: f64,
    pub u0: f64,
}

impl Oscillator {
    /// Builds W and the time constants of docs/model.md §4.
    pub fn new(p: &OscillatorParams) -> Self {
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
            synapse_weights: [p.w_flexor_extensor, p.w_hip_hip, p.w_hip_to_extensor],
            inv_tau,
            inv_tau_adapt,
            beta: p.beta,
            u0: p.u0,
        }
    }

    /// The dense weight matrix W (row i = target neuron).
    pub fn weight_matrix(&self) -> SMatrix<f64, NEURONS, NEURONS> {
        let mut w = SMatrix::zeros();
        for (to, from, kind) in TOPOLOGY {
            w[(to, from)] = self.synapse_weights[kind as usize];
        }
        w
    }

    /// du += W·y, written out for the fixed [`TOPOLOGY`] (a test checks it against W).
    #[inline(always)]
    fn add_synaptic_drive<T: Real>(&self, y: &[T; NEURONS], du: &mut [T; NEURONS]) {
        let [w_pair, w_hips, w_ext] = self.synapse_weights;
        let (w_pair, w_hips, w_ext) = (T::splat(w_pair), T::splat(w_hips), T::splat(w_ext));
        for pair in 0..JOINTS {
            let (f, e) = (2 * pair, 2 * pair + 1);
            du[f] += w_pair * y[e];
            du[e] += w_pair * y[f];
        }
        du[0] += w_hips * y[2];
        du[2] += w_hips * y[0];
        du[1] += w_hips * y[3];
        du[3] += w_hips * y[1];
        let right_hip = w_ext * (y[0] + y[1]);
        let left_hip = w_ext * (y[2] + y[3]);
        du[5] += right_hip;
        du[9] += right_hip;
        du[7] += left_hip;
        du[11] += left_hip;
    }

    /// Outputs y_i = max(0, u_i).
    #[inline(always)]
    pub fn outputs(u: &NeuronVector) -> NeuronVector {
        let u: &[f64; NEURONS] = u.as_slice().try_into().expect("12 neurons");
        NeuronVector::from(Self::outputs_of(u))
    }

    /// [`Self::outputs`] for one trial or several lane by lane.
    #[inline(always)]
    pub fn outputs_of<T: Real>(u: &[T; NEURONS]) -> [T; NEURONS] {
        let mut y = *u;
        for yi in y.iter_mut() {
            *yi = yi.max(T::splat(0.0));
        }
        y
    }

    /// (u̇, v̇) for the membrane states `u`, adaptation states `v`, outputs `y` and the
    /// external inputs `external` (the indirect control signal, eq. 7):
    /// τ u̇ = −u + Σ w y − β v + u0 + I, τ' v̇ = −v + y.
    pub fn derivatives(
        &self,
        u: &NeuronVector,
        v: &NeuronVector,
        y: &NeuronVector,
        external: &NeuronVector,
    ) -> (NeuronVector, NeuronVector) {
        let array = |n: &NeuronVector| -> [f64; NEURONS] { n.as_slice().try_into().expect("12") };
        let (mut du, mut dv) = ([0.0; NEURONS], [0.0; NEURONS]);
        self.derivatives_into(
            &array(u),
            &array(v),
            &array(y),
            &array(external),
            &mut du,
            &mut dv,
        );
        (NeuronVector::from(du), NeuronVector::from(dv))
    }

    /// [`Self::derivatives`] for one trial or several lane by lane, written into `du` and
    /// `dv` (in place in the caller's state derivative, with no copy).
    #[inline(always)]
    pub fn derivatives_into<T: Real>(
        &self,
        u: &[T; NEURONS],
        v: &[T; NEURONS],
        y: &[T; NEURONS],
        external: &[T; NEURONS],
        du: &mut [T; NEURONS],
        dv: &mut [T; NEURONS],
    ) {
        let (beta, u0) = (T::splat(self.beta), T::splat(self.u0));
        for i in 0..NEURONS {
            du[i] = external[i] - u[i] - beta * v[i] + u0;
            dv[i] = (y[i] - v[i]) * T::splat(self.inv_tau_adapt[i]);
        }
        self.add_synaptic_drive(y, du);
        for (dui, inv_tau) in du.iter_mut().zip(self.inv_tau.iter()) {
            *dui *= T::splat(*inv_tau);
        }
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
/// knee L, ankle R, ankle L, for one trial or several lane by lane. The ankle torques are
/// gated by the contact flags Ξ4, Ξ5, given as `ankle_gate` (1 or 0).
#[inline(always)]
pub fn joint_torques_of<T: Real>(
    g: &TorqueGains,
    y: &[T; NEURONS],
    ankle_gate: [T; 2],
) -> [T; JOINTS] {
    let s = T::splat;
    [
        s(g.hip_extensor) * y[1] - s(g.hip_flexor) * y[0],
        s(g.hip_extensor) * y[3] - s(g.hip_flexor) * y[2],
        s(g.knee_extensor) * y[5] - s(g.knee_flexor) * y[4],
        s(g.knee_extensor) * y[7] - s(g.knee_flexor) * y[6],
        (s(g.ankle_extensor) * y[9] - s(g.ankle_flexor) * y[8]) * ankle_gate[0],
        (s(g.ankle_extensor) * y[11] - s(g.ankle_flexor) * y[10]) * ankle_gate[1],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_matrix_matches_model_section_4() {
        let osc = Oscillator::new(&OscillatorParams::default());
        let dense = osc.weight_matrix();
        let w = |i: usize, j: usize| dense[(i - 1, j - 1)];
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
        assert_eq!(dense.iter().filter(|x| **x != 0.0).count(), 24);
    }

    #[test]
    fn written_out_drive_equals_w_times_y() {
        let p = OscillatorParams {
            w_flexor_extensor: -2.1,
            w_hip_hip: -0.7,
            w_hip_to_extensor: -1.3,
            ..Default::default()
        };
        let osc = Oscillator::new(&p);
        let y = NeuronVector::from_fn(|i, _| 0.3 + 0.17 * i as f64);
        let mut du = [0.0; NEURONS];
        osc.add_synaptic_drive(&y.into(), &mut du);
        let du = NeuronVector::from(du);
        let dense = osc.weight_matrix() * y;
        assert!((du - dense).norm() < 1e-14, "{du} vs {dense}");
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
        let mut crossings = Vec::new();
        let mut prev = 0.0;
        for step in 0..100_000 {
            let y = Oscillator::outputs(&u);
            let (du, dv) = osc.derivatives(&u, &v, &y, &ext);
            u += du * dt;
            v += dv * dt;
            let diff = y[0] - y[1];
            if step > 20_000 && prev <= 0.0 && diff > 0.0 {
                crossings.push(step as f64 * dt);
            }
            prev = diff;
        }
        // A sustained rhythm (intrinsic period about 2.2 s, the body entrains it to 1.13 s).
        assert!(crossings.len() >= 3, "no sustained rhythm: {crossings:?}");
        let periods: Vec<f64> = crossings.windows(2).map(|w| w[1] - w[0]).collect();
        let lo = periods.iter().cloned().fold(f64::MAX, f64::min);
        let hi = periods.iter().cloned().fold(0.0, f64::max);
        assert!(hi - lo < 0.01 * hi, "irregular periods {periods:?}");
        assert!(lo > 0.3 && hi < 3.0, "implausible period {periods:?}");
    }
}
