//! The planar five-link biped in reduced coordinates (docs/model.md §1, §2).
//!
//! Generalized coordinates q = (x1, h1, φ2, φ3, φ4, φ5): the hip position in m and the
//! absolute segment angles in rad, Taga's convention (a segment points along
//! (cos φ, −sin φ) from its upper to its lower joint, so φ = π/2 hangs straight down).
//! Indices: 2 right thigh, 3 left thigh, 4 right shank, 5 left shank.

use crate::params::BodyParams;
use nalgebra::{Matrix2, Vector2, Vector6};

/// Index of the hip x coordinate in q.
pub const HIP_X: usize = 0;
/// Index of the hip height in q.
pub const HIP_Y: usize = 1;

/// One leg: right (links 2, 4) or left (links 3, 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Leg {
    Right = 0,
    Left = 1,
}

impl Leg {
    pub const BOTH: [Leg; 2] = [Leg::Right, Leg::Left];
    /// Index of this leg's thigh angle in q.
    #[inline]
    pub const fn thigh(self) -> usize {
        2 + self as usize
    }
    /// Index of this leg's shank angle in q.
    #[inline]
    pub const fn shank(self) -> usize {
        4 + self as usize
    }
}

/// Mass-matrix constants derived once from `BodyParams`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyConstants {
    pub thigh_length: f64,
    pub shank_length: f64,
    /// Gravity's component along −y of the model frame, g·cos α on an incline of α, m/s².
    pub gravity: f64,
    /// Gravity's component along +x of the model frame, −g·sin α on an incline of α (0 on
    /// level ground, where the sums of [`accelerations`] then round exactly as without it),
    /// m/s².
    pub gravity_x: f64,
    /// Total mass M + 2 m1 + 2 m2, kg.
    pub total_mass: f64,
    /// Hip–thigh coupling m1 l1/2 + m2 l1, kg·m.
    pub thigh_moment: f64,
    /// Hip–shank coupling m2 l2/2, kg·m.
    pub shank_moment: f64,
    /// Thigh–shank coupling m2 l1 l2/2, kg·m².
    pub thigh_shank_coupling: f64,
    /// Thigh inertia about the hip plus the shank as a point at the knee: m1 l1²/3 + m2 l1².
    pub thigh_inertia: f64,
    /// Shank inertia about the knee, m2 l2²/3.
    pub shank_inertia: f64,
    /// Masses: upper body, thigh, shank (for energy).
    pub masses: [f64; 3],
    /// Gravity's generalized-force factors, precomputed for the step: (along +x, along −y)
    /// times the total mass, the thigh moment and the shank moment.
    pub hip_weight: [f64; 2],
    pub thigh_weight: [f64; 2],
    pub shank_weight: [f64; 2],
}

impl BodyConstants {
    /// The constants of `b` under gravity tilted by (sin α, cos α) in the model frame
    /// ([`crate::Terrain::gravity_direction`]).
    pub fn new(b: &BodyParams, (sin_tilt, cos_tilt): (f64, f64)) -> Self {
        let (m1, l1, m2, l2) = (b.thigh_mass, b.thigh_length, b.shank_mass, b.shank_length);
        let gravity = b.gravity * cos_tilt;
        let gravity_x = -b.gravity * sin_tilt;
        let total_mass = b.upper_body_mass + 2.0 * (m1 + m2);
        let thigh_moment = m1 * l1 / 2.0 + m2 * l1;
        let shank_moment = m2 * l2 / 2.0;
        let weight = |m: f64| [m * gravity_x, m * gravity];
        Self {
            thigh_length: l1,
            shank_length: l2,
            gravity,
            gravity_x,
            total_mass,
            thigh_moment,
            shank_moment,
            thigh_shank_coupling: m2 * l1 * l2 / 2.0,
            thigh_inertia: m1 * l1 * l1 / 3.0 + m2 * l1 * l1,
            shank_inertia: m2 * l2 * l2 / 3.0,
            masses: [b.upper_body_mass, m1, m2],
            hip_weight: weight(total_mass),
            thigh_weight: weight(thigh_moment),
            shank_weight: weight(shank_moment),
        }
    }
}

/// Direction (cos φ, −sin φ) of a segment from its upper to its lower joint.
#[inline]
pub fn segment_direction(sin: f64, cos: f64) -> Vector2<f64> {
    Vector2::new(cos, -sin)
}

/// ∂/∂φ of `segment_direction`: (−sin φ, −cos φ).
#[inline]
pub fn segment_direction_derivative(sin: f64, cos: f64) -> Vector2<f64> {
    Vector2::new(-sin, -cos)
}

/// (sin φ, cos φ) evaluated through a = φ − π/2, the angle from the vertical: sin φ = cos a,
/// cos φ = −sin a. Legs stay near vertical, so `libm::sincos` takes its fast path without
/// range reduction. `libm` (pure Rust) gives the same bits natively and in wasm.
#[inline(always)]
pub fn sin_cos_near_vertical(phi: f64) -> (f64, f64) {
    let (sa, ca) = libm::sincos(phi - std::f64::consts::FRAC_PI_2);
    (ca, -sa)
}

/// Positions and velocities of one leg's joints, m and m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegKinematics {
    pub knee: Vector2<f64>,
    pub ankle: Vector2<f64>,
    pub ankle_velocity: Vector2<f64>,
    /// sin φ, cos φ of the thigh and shank.
    pub thigh_sin_cos: (f64, f64),
    pub shank_sin_cos: (f64, f64),
}

/// Joint positions and the ankle velocity of `leg`.
#[inline]
pub fn leg_kinematics(
    c: &BodyConstants,
    q: &Vector6<f64>,
    qd: &Vector6<f64>,
    leg: Leg,
) -> LegKinematics {
    let (st, ct) = sin_cos_near_vertical(q[leg.thigh()]);
    let (ss, cs) = sin_cos_near_vertical(q[leg.shank()]);
    let hip = Vector2::new(q[HIP_X], q[HIP_Y]);
    let knee = hip + segment_direction(st, ct) * c.thigh_length;
    let ankle = knee + segment_direction(ss, cs) * c.shank_length;
    let ankle_velocity = Vector2::new(qd[HIP_X], qd[HIP_Y])
        + segment_direction_derivative(st, ct) * (c.thigh_length * qd[leg.thigh()])
        + segment_direction_derivative(ss, cs) * (c.shank_length * qd[leg.shank()]);
    LegKinematics {
        knee,
        ankle,
        ankle_velocity,
        thigh_sin_cos: (st, ct),
        shank_sin_cos: (ss, cs),
    }
}

/// Generalized force of a force `f` (N) applied at the ankle of `leg`, via the ankle Jacobian.
#[inline]
pub fn add_ankle_force(
    c: &BodyConstants,
    k: &LegKinematics,
    leg: Leg,
    f: Vector2<f64>,
    gen: &mut Vector6<f64>,
) {
    let (st, ct) = k.thigh_sin_cos;
    let (ss, cs) = k.shank_sin_cos;
    gen[HIP_X] += f.x;
    gen[HIP_Y] += f.y;
    gen[leg.thigh()] += c.thigh_length * segment_direction_derivative(st, ct).dot(&f);
    gen[leg.shank()] += c.shank_length * segment_direction_derivative(ss, cs).dot(&f);
}

/// Solves M(q)·q̈ = `gen_force` − (gravity-free velocity-product terms are added here),
/// given the generalized forces without the Coriolis/centrifugal part.
///
/// M has the block form [[m I, Bᵣᵀ, Bₗᵀ], [Bᵣ, Aᵣ, 0], [Bₗ, 0, Aₗ]], with a 2×2 block
/// per leg. It is solved exactly by a Schur complement on the hip block.
/// Gravity is included here. Returns q̈.
#[inline(always)]
pub fn accelerations(
    c: &BodyConstants,
    legs: &[LegKinematics; 2],
    qd: &Vector6<f64>,
    gen_force: &Vector6<f64>,
) -> Vector6<f64> {
    let mut schur = Matrix2::identity() * c.total_mass;
    let mut hip_rhs = Vector2::new(
        gen_force[HIP_X] + c.hip_weight[0],
        gen_force[HIP_Y] - c.hip_weight[1],
    );
    let mut leg_rhs = [Vector2::zeros(); 2];
    let mut leg_inv = [Matrix2::zeros(); 2];
    let mut coupling = [Matrix2::zeros(); 2];
    for leg in Leg::BOTH {
        let k = &legs[leg as usize];
        let (st, ct) = k.thigh_sin_cos;
        let (ss, cs) = k.shank_sin_cos;
        let wt = qd[leg.thigh()];
        let ws = qd[leg.shank()];
        // cos(φt − φs), sin(φt − φs)
        let cos_d = ct * cs + st * ss;
        let sin_d = st * cs - ct * ss;
        let j_ts = c.thigh_shank_coupling * cos_d;
        let a = Matrix2::new(c.thigh_inertia, j_ts, j_ts, c.shank_inertia);
        let inv_det = 1.0 / (c.thigh_inertia * c.shank_inertia - j_ts * j_ts);
        let a_inv = Matrix2::new(c.shank_inertia, -j_ts, -j_ts, c.thigh_inertia) * inv_det;
        debug_assert!((a * a_inv - Matrix2::identity()).norm() < 1e-9);
        // Rows: thigh, shank; columns: x, y.
        let b = Matrix2::new(
            -c.thigh_moment * st,
            -c.thigh_moment * ct,
            -c.shank_moment * ss,
            -c.shank_moment * cs,
        );
        // Velocity-product terms, moved to the right-hand side.
        hip_rhs.x += c.thigh_moment * ct * wt * wt + c.shank_moment * cs * ws * ws;
        hip_rhs.y -= c.thigh_moment * st * wt * wt + c.shank_moment * ss * ws * ws;
        let rhs = Vector2::new(
            gen_force[leg.thigh()] + c.thigh_weight[1] * ct
                - c.thigh_weight[0] * st
                - c.thigh_shank_coupling * sin_d * ws * ws,
            gen_force[leg.shank()] + c.shank_weight[1] * cs - c.shank_weight[0] * ss
                + c.thigh_shank_coupling * sin_d * wt * wt,
        );
        let a_inv_b = a_inv * b;
        schur -= b.transpose() * a_inv_b;
        hip_rhs -= a_inv_b.transpose() * rhs;
        leg_rhs[leg as usize] = rhs;
        leg_inv[leg as usize] = a_inv;
        coupling[leg as usize] = b;
    }
    let inv_det = 1.0 / (schur.m11 * schur.m22 - schur.m12 * schur.m21);
    let hip_acc = Vector2::new(
        (schur.m22 * hip_rhs.x - schur.m12 * hip_rhs.y) * inv_det,
        (schur.m11 * hip_rhs.y - schur.m21 * hip_rhs.x) * inv_det,
    );
    let mut qdd = Vector6::zeros();
    qdd[HIP_X] = hip_acc.x;
    qdd[HIP_Y] = hip_acc.y;
    for leg in Leg::BOTH {
        let i = leg as usize;
        let acc = leg_inv[i] * (leg_rhs[i] - coupling[i] * hip_acc);
        qdd[leg.thigh()] = acc.x;
        qdd[leg.shank()] = acc.y;
    }
    qdd
}

/// Total mechanical energy (kinetic + gravitational potential), J.
pub fn mechanical_energy(c: &BodyConstants, q: &Vector6<f64>, qd: &Vector6<f64>) -> f64 {
    let [m_body, m1, m2] = c.masses;
    let (l1, l2) = (c.thigh_length, c.shank_length);
    let hip = Vector2::new(q[HIP_X], q[HIP_Y]);
    let hip_v = Vector2::new(qd[HIP_X], qd[HIP_Y]);
    let mut kinetic = 0.5 * m_body * hip_v.norm_squared();
    let potential_per_kg = |p: Vector2<f64>| c.gravity * p.y - c.gravity_x * p.x;
    let mut potential = m_body * potential_per_kg(hip);
    for leg in Leg::BOTH {
        let (st, ct) = sin_cos_near_vertical(q[leg.thigh()]);
        let (ss, cs) = sin_cos_near_vertical(q[leg.shank()]);
        let (wt, ws) = (qd[leg.thigh()], qd[leg.shank()]);
        let dt_ = segment_direction_derivative(st, ct);
        let ds = segment_direction_derivative(ss, cs);
        let thigh_cm = hip + segment_direction(st, ct) * (l1 / 2.0);
        let thigh_v = hip_v + dt_ * (l1 / 2.0 * wt);
        let shank_cm =
            hip + segment_direction(st, ct) * l1 + segment_direction(ss, cs) * (l2 / 2.0);
        let shank_v = hip_v + dt_ * (l1 * wt) + ds * (l2 / 2.0 * ws);
        kinetic += 0.5 * m1 * thigh_v.norm_squared() + 0.5 * (m1 * l1 * l1 / 12.0) * wt * wt;
        kinetic += 0.5 * m2 * shank_v.norm_squared() + 0.5 * (m2 * l2 * l2 / 12.0) * ws * ws;
        potential += m1 * potential_per_kg(thigh_cm) + m2 * potential_per_kg(shank_cm);
    }
    kinetic + potential
}
