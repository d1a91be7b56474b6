//! Gait stability: the Floquet multipliers of a walker's gait, the eigenvalues of its
//! stride-to-stride return map linearised by finite differences (docs/robustness.md §3).
//!
//! The section is the right foot's touch-down on level ground, located inside the RK4 step
//! (0.1 ms) where the ankle crosses the ground. The section point is the start of that step:
//! the foot still in the air, a fixed lead before the crossing. A stride ends at the point
//! the same lead before the next crossing, the quadratic through the last three step states
//! before it, so that it follows the smooth swing and not the impact; the map measured is
//! the section map conjugated by that short flow, with the same eigenvalues.
//!
//! The loop is sampled: the actor observes every 10 ms and holds its action, and its
//! feedback reads the shank rates from the angles of the last observation. So the map's
//! state is the body and neuron state (x1 left out: on level ground it is neutral), the
//! stance foot's contact anchor relative to the hip, the held action and the last observed
//! shank angles; a perturbed stride starts from the orbit's own snapshot with these set and
//! the control clock as it is. The map is smooth only piecewise ([`STABILITY_EPSILONS`]), and
//! it is differentiated on its smooth pieces ([`jacobian`]).

use crate::actor::Theta;
use crate::body::HIP_X;
use crate::error::{invalid, Error, Result};
use crate::oscillator::JOINTS;
use crate::params::ModelParams;
use crate::sim::{Control, SimState, Simulation, StateVector, STATE_DIM};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// The two perturbation sizes of the convergence check (each also at a tenth, for the
/// smooth side of a column, [`jacobian`]). The map jumps wherever a perturbation moves a
/// touch-down across a control instant (Ξ is read every 10 ms) or across an RK4 step (the
/// anchors move at steps only): from about 1e-5 on, most columns do.
pub const STABILITY_EPSILONS: [f64; 2] = [1e-6, 1e-7];
/// How far the two sizes' largest |λ| may differ, relative to max(1, |λ|), and still count
/// as converged.
pub const CONVERGENCE_TOLERANCE: f64 = 1e-3;
/// Walking before the section is taken, s: the gait settles onto its cycle.
pub const SETTLE_S: f64 = 20.0;

/// The Jacobian of `map` at `x0` by finite differences in every coordinate, columns in
/// parallel with the `parallel` feature. A map that is smooth only piecewise (the biped's,
/// see [`STABILITY_EPSILONS`]) is differentiated on a side where it is smooth: each side's
/// difference quotients at `eps` and `eps`/10 must agree within [`KINK_TOLERANCE`]
/// (relative); both sides smooth give the mean of the two at `eps`/10, one side that side's.
/// An error if a column jumps on both sides, or a map evaluation fails or is not finite.
pub fn jacobian<F>(map: F, x0: &[f64], eps: f64) -> Result<DMatrix<f64>>
where
    F: Fn(&[f64]) -> Result<Vec<f64>> + Sync,
{
    let centre = map(x0)?;
    let column = |j: usize| -> Result<Vec<f64>> {
        let at = |h: f64| {
            let mut x = x0.to_vec();
            x[j] += h;
            map(&x)
        };
        let quotient = |h: f64| -> Result<Vec<f64>> {
            Ok(at(h)?
                .iter()
                .zip(&centre)
                .map(|(p, c)| (p - c) / h)
                .collect())
        };
        let norm = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let agree = |a: &[f64], b: &[f64]| {
            let gap: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
            norm(&gap) <= KINK_TOLERANCE * (1.0 + norm(a).min(norm(b)))
        };
        // Each side at ε and ε/10: a side whose two quotients agree is smooth there.
        let (f1, f2) = (quotient(eps)?, quotient(eps / 10.0)?);
        let (b1, b2) = (quotient(-eps)?, quotient(-eps / 10.0)?);
        let (forward, backward) = (agree(&f1, &f2), agree(&b1, &b2));
        Ok(match (forward, backward) {
            (true, true) => f2.iter().zip(&b2).map(|(f, b)| 0.5 * (f + b)).collect(),
            (true, false) => f2,
            (false, true) => b2,
            (false, false) => {
                return Err(Error::InvalidState(format!(
                    "the return map jumps on both sides of coordinate {j} within ±{eps}"
                )))
            }
        })
    };
    let columns: Vec<Result<Vec<f64>>> = parallel_map(x0.len(), column);
    let n_out = centre.len();
    let mut j = DMatrix::zeros(n_out, x0.len());
    for (k, c) in columns.into_iter().enumerate() {
        let c = c?;
        if c.len() != n_out || c.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidState(format!(
                "the return map is not finite around coordinate {k}"
            )));
        }
        j.set_column(k, &DVector::from_vec(c));
    }
    Ok(j)
}

/// How far one side's two difference quotients may differ, relative to the smaller, and the
/// side still count as smooth.
pub const KINK_TOLERANCE: f64 = 0.1;

#[cfg(feature = "parallel")]
fn parallel_map<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    use rayon::prelude::*;
    (0..n).into_par_iter().map(&f).collect()
}

#[cfg(not(feature = "parallel"))]
fn parallel_map<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    (0..n).map(f).collect()
}

/// The eigenvalues of a square `j` as (re, im), largest |λ| first.
pub fn eigenvalues(j: &DMatrix<f64>) -> Result<Vec<[f64; 2]>> {
    if !j.is_square() || j.iter().any(|v| !v.is_finite()) {
        return Err(Error::InvalidState(
            "the Jacobian is not a finite square matrix".into(),
        ));
    }
    let schur = nalgebra::linalg::Schur::try_new(j.clone(), f64::EPSILON, 100_000)
        .ok_or_else(|| Error::InvalidState("the eigenvalues did not converge".into()))?;
    let mut values: Vec<[f64; 2]> = schur
        .complex_eigenvalues()
        .iter()
        .map(|c| [c.re, c.im])
        .collect();
    values.sort_by(|a, b| modulus(*b).total_cmp(&modulus(*a)));
    Ok(values)
}

/// |λ| of (re, im).
pub fn modulus(l: [f64; 2]) -> f64 {
    l[0].hypot(l[1])
}

/// What [`multipliers`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Multipliers {
    /// The eigenvalues at the first ε, (re, im), largest |λ| first.
    pub multipliers: Vec<[f64; 2]>,
    /// Their largest |λ|.
    pub max_abs_multiplier: f64,
    /// Largest |λ| at each ε of [`STABILITY_EPSILONS`].
    pub max_abs_by_epsilon: [f64; 2],
    /// The two agree within [`CONVERGENCE_TOLERANCE`].
    pub converged: bool,
}

/// The multipliers of `map` at `x0` with each ε of [`STABILITY_EPSILONS`], and whether
/// they agree.
pub fn multipliers<F>(map: F, x0: &[f64]) -> Result<Multipliers>
where
    F: Fn(&[f64]) -> Result<Vec<f64>> + Sync,
{
    let mut found = Vec::new();
    for eps in STABILITY_EPSILONS {
        found.push(eigenvalues(&jacobian(&map, x0, eps)?)?);
    }
    let largest = |v: &[[f64; 2]]| v.first().map_or(0.0, |l| modulus(*l));
    let by_eps = [largest(&found[0]), largest(&found[1])];
    Ok(Multipliers {
        max_abs_multiplier: by_eps[0],
        max_abs_by_epsilon: by_eps,
        converged: (by_eps[0] - by_eps[1]).abs()
            <= CONVERGENCE_TOLERANCE * by_eps[0].max(by_eps[1]).max(1.0),
        multipliers: found.swap_remove(0),
    })
}

/// The coordinates of the map: the body and neuron state but x1 (35), each foot's contact
/// anchor relative to the hip (x − x1, y; 0 for a foot in the air, whose anchor follows its
/// ankle), the held action u (6) and the shank angles of the last observation (2): the
/// state of the sampled loop.
const COORDS: usize = STATE_DIM - 1 + 4 + JOINTS + 2;

fn coords_of(x: &StateVector, st: &SimState) -> Vec<f64> {
    let mut c: Vec<f64> = (0..STATE_DIM)
        .filter(|&i| i != HIP_X)
        .map(|i| x[i])
        .collect();
    for foot in 0..2 {
        if st.air_steps[foot] == 0 {
            c.extend([st.anchors[foot].x - x[HIP_X], st.anchors[foot].y]);
        } else {
            c.extend([0.0, 0.0]);
        }
    }
    c.extend(st.held_action);
    c.extend(st.prev_shank_angles);
    c
}

/// `st` with the coordinates `c` ([`coords_of`]); a foot in the air gets its anchor at its
/// ankle, as the contact model keeps it (docs/model.md §3).
fn with_coords(model: &crate::sim::Model, st: &SimState, c: &[f64]) -> SimState {
    let mut out = st.clone();
    let others = (0..STATE_DIM).filter(|&i| i != HIP_X);
    for (i, v) in others.zip(c) {
        out.x[i] = *v;
    }
    let mut k = STATE_DIM - 1;
    let ankles = model.ankles(&out.x);
    for (foot, ankle) in ankles.into_iter().enumerate() {
        out.anchors[foot] = if st.air_steps[foot] == 0 {
            nalgebra::Vector2::new(c[k] + out.x[HIP_X], c[k + 1])
        } else {
            ankle
        };
        k += 2;
    }
    out.held_action.copy_from_slice(&c[k..k + JOINTS]);
    out.prev_shank_angles
        .copy_from_slice(&c[k + JOINTS..k + JOINTS + 2]);
    out
}

/// The right ankle's height above the terrain in `sim`, m.
fn right_ankle_height(sim: &Simulation) -> f64 {
    let a = sim.model().ankles(&sim.state().x)[0];
    a.y - sim.params().terrain.height(a.x)
}

/// The next right touch-down of a run: the state `before` s ahead of the crossing, the
/// crossing's own lead (how long after the start of its RK4 step it comes) and, if asked
/// for, the snapshot at the start of that step.
struct Crossing {
    x: StateVector,
    lead: f64,
    snapshot: SimState,
}

/// Runs `sim` RK4 step by RK4 step under `control` to the next right touch-down (the ankle
/// crossing the terrain after at least [`crate::sim::MIN_SWING_TIME_S`] in the air). The
/// state `before` s ahead of the crossing (default: the crossing's own lead, i.e. the start
/// of its step) is the quadratic through the last three step states before the crossing
/// step's end: all in the air, so it follows the smooth flight of the foot, not the impact.
/// An error if the walker falls or no touch-down comes within `within_s`.
fn to_touchdown(
    sim: &mut Simulation,
    control: &Control,
    before: Option<f64>,
    within_s: f64,
) -> Result<Crossing> {
    let dt = sim.params().timing.dt;
    let max_steps = (within_s / dt).ceil() as u64;
    let swing = sim.model().min_swing_steps;
    let mut air_steps = 0u64;
    let mut height = right_ankle_height(sim);
    // x at the last three step starts: [k − 2, k − 1, k].
    let mut history = [sim.state().x; 3];
    for _ in 0..max_steps {
        let snapshot = sim.snapshot();
        let start = sim.state().x;
        history = [history[1], history[2], start];
        sim.advance_steps(1, control)?;
        if sim.fallen() {
            return Err(invalid("theta", "the walker falls within its stride"));
        }
        let now = right_ankle_height(sim);
        if height > 0.0 && now <= 0.0 && air_steps >= swing {
            let s = height / (height - now);
            let lead = s * dt;
            // τ in steps from the step's start; nodes at τ = −2, −1, 0.
            let tau = (lead - before.unwrap_or(lead)) / dt;
            let [a, b, c] = history;
            let x = a * ((tau + 1.0) * tau / 2.0) - b * ((tau + 2.0) * tau)
                + c * ((tau + 2.0) * (tau + 1.0) / 2.0);
            return Ok(Crossing { x, lead, snapshot });
        }
        air_steps = if now > 0.0 { air_steps + 1 } else { 0 };
        height = now;
    }
    Err(invalid(
        "theta",
        format!("no right touch-down within {within_s} s"),
    ))
}

/// What `cpg-biped stability` reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaitStability {
    #[serde(flatten)]
    pub multipliers: Multipliers,
    /// The stride the map was taken over, s.
    pub stride_period_s: f64,
}

/// The Floquet multipliers of θ's gait (the policy's mean, no noise) in `model`, from the
/// unperturbed start after [`SETTLE_S`] of walking. An error if θ falls first.
pub fn gait_multipliers(model: &ModelParams, theta: &Theta) -> Result<GaitStability> {
    theta.validate("theta")?;
    if model.terrain != crate::Terrain::Level {
        return Err(invalid(
            "terrain",
            "the return map needs level ground, where the forward position is neutral",
        ));
    }
    let control = Control::Deterministic(Theta::new(
        theta.0[..8].try_into().expect("eight weights"),
        0.0,
    ));
    let mut sim = Simulation::new(model.clone(), 0)?;
    sim.reset(Some(0), false);
    let settle = (SETTLE_S / model.timing.control_interval).round() as u64;
    for _ in 0..settle {
        sim.step(&control)?;
        if sim.fallen() {
            return Err(invalid(
                "theta",
                format!("the walker falls within {SETTLE_S} s, so it has no gait"),
            ));
        }
    }
    // The section point: the start of a touch-down's RK4 step, `lead` s before the crossing.
    let first = to_touchdown(&mut sim, &control, None, 5.0)?;
    let (lead, start) = (first.lead, first.snapshot);
    sim.restore(start.clone())?;
    let start_time = sim.time();
    let stride = |coords: Option<&[f64]>| -> Result<(Vec<f64>, f64)> {
        let s = match coords {
            Some(c) => with_coords(sim.model(), &start, c),
            None => start.clone(),
        };
        let mut run = sim.clone();
        run.restore(s)?;
        let next = to_touchdown(&mut run, &control, Some(lead), 5.0)?;
        Ok((coords_of(&next.x, &next.snapshot), run.time() - start_time))
    };
    let (_, period) = stride(None)?;
    let map = |coords: &[f64]| stride(Some(coords)).map(|(c, _)| c);
    let x0 = coords_of(&start.x, &start);
    debug_assert_eq!(x0.len(), COORDS);
    Ok(GaitStability {
        multipliers: multipliers(map, &x0)?,
        stride_period_s: period,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear map's multipliers are its eigenvalues, a complex pair among them.
    #[test]
    fn the_multipliers_of_a_linear_map_are_its_eigenvalues() {
        // Blocks: a rotation by 0.7 rad scaled by 0.9, and 0.5; then conjugated.
        let (c, s) = (0.9 * 0.7f64.cos(), 0.9 * 0.7f64.sin());
        let block = DMatrix::from_row_slice(3, 3, &[c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 0.5]);
        let p = DMatrix::from_row_slice(3, 3, &[1.0, 0.2, 0.0, 0.0, 1.0, 0.3, 0.1, 0.0, 1.0]);
        let a = &p * block * p.clone().try_inverse().unwrap();
        let map = |x: &[f64]| Ok((&a * DVector::from_column_slice(x)).as_slice().to_vec());
        let m = multipliers(map, &[0.3, -0.2, 0.1]).unwrap();
        assert!(m.converged);
        assert!((m.max_abs_multiplier - 0.9).abs() < 1e-6, "{m:?}");
        let l = m.multipliers;
        assert!(
            (l[0][0] - c).abs() < 1e-6 && (l[0][1].abs() - s).abs() < 1e-6,
            "{l:?}"
        );
        assert!(
            (l[2][0] - 0.5).abs() < 1e-6 && l[2][1].abs() < 1e-9,
            "{l:?}"
        );
    }

    /// The return map of a limit cycle, found as the biped's is (RK4, the crossing inside a
    /// step), gives the cycle's known multiplier: ṙ = μr(1 − r²), φ̇ = 1 has e^(−4πμ) on the
    /// section φ = 0 (here 0.2846 for μ = 0.1).
    #[test]
    fn the_return_map_of_a_limit_cycle_gives_its_known_multiplier() {
        let mu = 0.1;
        let f = |p: [f64; 2]| {
            let r2 = p[0] * p[0] + p[1] * p[1];
            let g = mu * (1.0 - r2);
            [g * p[0] - p[1], g * p[1] + p[0]]
        };
        let rk4 = |p: [f64; 2], h: f64| {
            let add = |a: [f64; 2], b: [f64; 2], k: f64| [a[0] + k * b[0], a[1] + k * b[1]];
            let k1 = f(p);
            let k2 = f(add(p, k1, h / 2.0));
            let k3 = f(add(p, k2, h / 2.0));
            let k4 = f(add(p, k3, h));
            [
                p[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
                p[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
            ]
        };
        // From a point on the section (y = 0, x > 0) once round to the next upward crossing.
        let map = |x: &[f64]| -> Result<Vec<f64>> {
            let (mut p, h) = ([x[0], 0.0], 1e-3);
            for step in 0..20_000 {
                let q = rk4(p, h);
                if step > 100 && p[1] < 0.0 && q[1] >= 0.0 {
                    let s = -p[1] / (q[1] - p[1]);
                    return Ok(vec![p[0] + s * (q[0] - p[0])]);
                }
                p = q;
            }
            Err(invalid("map", "no crossing"))
        };
        // The fixed point r = 1 on the section.
        let m = multipliers(map, &[1.0]).unwrap();
        let expected = (-4.0 * std::f64::consts::PI * mu).exp();
        assert!(m.converged, "{m:?}");
        assert!(
            (m.max_abs_multiplier - expected).abs() < 1e-4,
            "{m:?} against {expected}"
        );
    }

    /// A map with a jump just beside the point is differentiated on its smooth side.
    #[test]
    fn a_jump_on_one_side_is_left_out() {
        let map = |x: &[f64]| {
            Ok(vec![
                0.5 * x[0] + if x[0] > 1.0 + 3e-7 { 1e-3 } else { 0.0 },
            ])
        };
        let m = multipliers(map, &[1.0]).unwrap();
        assert!((m.max_abs_multiplier - 0.5).abs() < 1e-6, "{m:?}");
        let both = |x: &[f64]| {
            Ok(vec![
                x[0] + if (x[0] - 1.0).abs() > 3e-7 { 1e-3 } else { 0.0 },
            ])
        };
        let e = multipliers(both, &[1.0]).unwrap_err().to_string();
        assert!(e.contains("jumps on both sides of coordinate 0"), "{e}");
    }

    /// θ_HT's gait: every multiplier converges, the map has the sampled loop's 45
    /// coordinates, and the stride is the gait's 1.126 s.
    #[test]
    fn theta_hts_gait_has_converged_multipliers() {
        let s =
            gait_multipliers(&ModelParams::default(), &crate::ThetaPreset::Ht.theta(0.0)).unwrap();
        assert_eq!(s.multipliers.multipliers.len(), COORDS);
        assert!(s.multipliers.converged, "{:?}", s.multipliers);
        assert!(
            (s.stride_period_s - 1.126).abs() < 0.01,
            "{}",
            s.stride_period_s
        );
        let e = gait_multipliers(
            &ModelParams::default(),
            &crate::ThetaPreset::Zero.theta(0.0),
        )
        .unwrap_err();
        assert!(e.to_string().contains("falls within 20 s"), "{e}");
    }
}
