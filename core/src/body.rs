//! The planar five-link biped in reduced coordinates (docs/model.md §1, §2).
//!
//! Generalized coordinates q = (x1, h1, φ2, φ3, φ4, φ5): the hip position in m and the
//! absolute segment angles in rad, Taga's convention (a segment points along
//! (cos φ, −sin φ) from its upper to its lower joint, so φ = π/2 hangs straight down).
//! Indices: 2 right thigh, 3 left thigh, 4 right shank, 5 left shank.

use crate::lanes::Real;
use crate::params::BodyParams;
use nalgebra::{Vector2, Vector6};
use std::f64::consts::FRAC_PI_2;

/// Index of the hip x coordinate in q.
pub const HIP_X: usize = 0;
/// Index of the hip height in q.
pub const HIP_Y: usize = 1;
/// Where q̇ starts in a coupled state (q, q̇, …).
pub const QD: usize = 6;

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
pub fn sin_cos_near_vertical<T: Real>(phi: T) -> (T, T) {
    segment_sin_cos((phi - T::splat(FRAC_PI_2)).sin_cos())
}

/// (sin φ, cos φ) from (sin a, cos a) of a = φ − π/2: (cos a, −sin a).
#[inline(always)]
fn segment_sin_cos<T: Real>((sin_a, cos_a): (T, T)) -> (T, T) {
    (cos_a, -sin_a)
}

/// Positions and velocities of one leg's joints as (x, y), m and m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegKinematics<T = f64> {
    pub knee: [T; 2],
    pub ankle: [T; 2],
    pub ankle_velocity: [T; 2],
    /// sin φ, cos φ of the thigh and shank.
    pub thigh_sin_cos: (T, T),
    pub shank_sin_cos: (T, T),
}

/// Both legs' joint positions and ankle velocities, right then left, from q = `x[0..6]` and
/// q̇ = `x[6..12]` of a coupled state. The four segment angles' sin and cos are evaluated
/// together ([`Real::sin_cos_of_four`]).
#[inline(always)]
pub fn legs_kinematics<T: Real>(c: &BodyConstants, x: &[T]) -> [LegKinematics<T>; 2] {
    let (right, left) = (Leg::Right, Leg::Left);
    let segments = [right.thigh(), left.thigh(), right.shank(), left.shank()];
    let [right_thigh, left_thigh, right_shank, left_shank] =
        T::sin_cos_of_four(segments.map(|i| x[i] - T::splat(FRAC_PI_2)));
    [
        leg_kinematics(
            c,
            x,
            right,
            segment_sin_cos(right_thigh),
            segment_sin_cos(right_shank),
        ),
        leg_kinematics(
            c,
            x,
            left,
            segment_sin_cos(left_thigh),
            segment_sin_cos(left_shank),
        ),
    ]
}

/// Joint positions and the ankle velocity of `leg`, from q = `x[0..6]` and q̇ = `x[6..12]`
/// of a coupled state and (sin φ, cos φ) of the leg's thigh and shank.
#[inline(always)]
fn leg_kinematics<T: Real>(
    c: &BodyConstants,
    x: &[T],
    leg: Leg,
    (st, ct): (T, T),
    (ss, cs): (T, T),
) -> LegKinematics<T> {
    let (t, s) = (leg.thigh(), leg.shank());
    let (l1, l2) = (T::splat(c.thigh_length), T::splat(c.shank_length));
    let knee = [x[HIP_X] + ct * l1, x[HIP_Y] + (-st) * l1];
    let ankle = [knee[0] + cs * l2, knee[1] + (-ss) * l2];
    let (thigh_speed, shank_speed) = (l1 * x[QD + t], l2 * x[QD + s]);
    let ankle_velocity = [
        x[QD + HIP_X] + (-st) * thigh_speed + (-ss) * shank_speed,
        x[QD + HIP_Y] + (-ct) * thigh_speed + (-cs) * shank_speed,
    ];
    LegKinematics {
        knee,
        ankle,
        ankle_velocity,
        thigh_sin_cos: (st, ct),
        shank_sin_cos: (ss, cs),
    }
}

/// Adds to `gen` the generalized force of a force `f` (N) at the ankle of `leg`, via the
/// ankle Jacobian.
#[inline(always)]
pub fn add_ankle_force<T: Real>(
    c: &BodyConstants,
    k: &LegKinematics<T>,
    leg: Leg,
    f: [T; 2],
    gen: &mut [T; 6],
) {
    let (st, ct) = k.thigh_sin_cos;
    let (ss, cs) = k.shank_sin_cos;
    gen[HIP_X] += f[0];
    gen[HIP_Y] += f[1];
    gen[leg.thigh()] += T::splat(c.thigh_length) * ((-st) * f[0] + (-ct) * f[1]);
    gen[leg.shank()] += T::splat(c.shank_length) * ((-ss) * f[0] + (-cs) * f[1]);
}

/// q̈ from M(q)·q̈ = `gen_force` + gravity − the velocity-product terms, with q̇ =
/// `x[6..12]` of a coupled state.
///
/// M has the block form [[m I, Bᵣᵀ, Bₗᵀ], [Bᵣ, Aᵣ, 0], [Bₗ, 0, Aₗ]], with a 2×2 block
/// per leg. It is solved exactly by a Schur complement on the hip block, written out entry
/// by entry (products summed column by column, as nalgebra's 2×2 products do).
#[inline(always)]
pub fn accelerations<T: Real>(
    c: &BodyConstants,
    legs: &[LegKinematics<T>; 2],
    x: &[T],
    gen_force: &[T; 6],
) -> [T; 6] {
    let zero = T::splat(0.0);
    let thigh_moment = T::splat(c.thigh_moment);
    let shank_moment = T::splat(c.shank_moment);
    let coupling_k = T::splat(c.thigh_shank_coupling);
    let (thigh_inertia, shank_inertia) = (T::splat(c.thigh_inertia), T::splat(c.shank_inertia));
    // The Schur complement S = m I − Σ Bᵀ A⁻¹ B, as [[s11, s12], [s21, s22]].
    let mut schur = [T::splat(c.total_mass), zero, zero, T::splat(c.total_mass)];
    let mut hip_rhs = [
        gen_force[HIP_X] + T::splat(c.hip_weight[0]),
        gen_force[HIP_Y] - T::splat(c.hip_weight[1]),
    ];
    let mut leg_rhs = [[zero; 2]; 2];
    let mut leg_inv = [[zero; 4]; 2];
    let mut coupling = [[zero; 4]; 2];
    for leg in Leg::BOTH {
        let k = &legs[leg as usize];
        let (st, ct) = k.thigh_sin_cos;
        let (ss, cs) = k.shank_sin_cos;
        let wt = x[QD + leg.thigh()];
        let ws = x[QD + leg.shank()];
        // cos(φt − φs), sin(φt − φs)
        let cos_d = ct * cs + st * ss;
        let sin_d = st * cs - ct * ss;
        let j_ts = coupling_k * cos_d;
        // A⁻¹ of A = [[I_t, j], [j, I_s]], as [[a11, a12], [a21, a22]].
        let inv_det = T::splat(1.0) / (thigh_inertia * shank_inertia - j_ts * j_ts);
        let a = [
            shank_inertia * inv_det,
            (-j_ts) * inv_det,
            (-j_ts) * inv_det,
            thigh_inertia * inv_det,
        ];
        // B: rows thigh, shank; columns x, y.
        let b = [
            (-thigh_moment) * st,
            (-thigh_moment) * ct,
            (-shank_moment) * ss,
            (-shank_moment) * cs,
        ];
        // Velocity-product terms, moved to the right-hand side.
        hip_rhs[0] += thigh_moment * ct * wt * wt + shank_moment * cs * ws * ws;
        hip_rhs[1] -= thigh_moment * st * wt * wt + shank_moment * ss * ws * ws;
        let rhs = [
            gen_force[leg.thigh()] + T::splat(c.thigh_weight[1]) * ct
                - T::splat(c.thigh_weight[0]) * st
                - coupling_k * sin_d * ws * ws,
            gen_force[leg.shank()] + T::splat(c.shank_weight[1]) * cs
                - T::splat(c.shank_weight[0]) * ss
                + coupling_k * sin_d * wt * wt,
        ];
        // P = A⁻¹ B; S −= Bᵀ P; hip_rhs −= Pᵀ rhs.
        let p = [
            a[0] * b[0] + a[1] * b[2],
            a[0] * b[1] + a[1] * b[3],
            a[2] * b[0] + a[3] * b[2],
            a[2] * b[1] + a[3] * b[3],
        ];
        schur[0] -= b[0] * p[0] + b[2] * p[2];
        schur[1] -= b[0] * p[1] + b[2] * p[3];
        schur[2] -= b[1] * p[0] + b[3] * p[2];
        schur[3] -= b[1] * p[1] + b[3] * p[3];
        hip_rhs[0] -= p[0] * rhs[0] + p[2] * rhs[1];
        hip_rhs[1] -= p[1] * rhs[0] + p[3] * rhs[1];
        leg_rhs[leg as usize] = rhs;
        leg_inv[leg as usize] = a;
        coupling[leg as usize] = b;
    }
    let inv_det = T::splat(1.0) / (schur[0] * schur[3] - schur[1] * schur[2]);
    let hip_acc = [
        (schur[3] * hip_rhs[0] - schur[1] * hip_rhs[1]) * inv_det,
        (schur[0] * hip_rhs[1] - schur[2] * hip_rhs[0]) * inv_det,
    ];
    let mut qdd = [zero; 6];
    qdd[HIP_X] = hip_acc[0];
    qdd[HIP_Y] = hip_acc[1];
    for leg in Leg::BOTH {
        let i = leg as usize;
        let (a, b, r) = (&leg_inv[i], &coupling[i], &leg_rhs[i]);
        let d = [
            r[0] - (b[0] * hip_acc[0] + b[1] * hip_acc[1]),
            r[1] - (b[2] * hip_acc[0] + b[3] * hip_acc[1]),
        ];
        qdd[leg.thigh()] = a[0] * d[0] + a[1] * d[1];
        qdd[leg.shank()] = a[2] * d[0] + a[3] * d[1];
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
