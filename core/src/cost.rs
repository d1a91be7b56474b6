//! The immediate cost of eq. (21) (docs/model.md §9). Lower is better.

/// c = 0.1·c_h + c'_h + 0.0002·c_s for the hip height `hip_height` and the ankle heights
/// `ankle_heights` (m, all above the terrain) and the hip's forward velocity `hip_vx` (m/s).
#[inline]
pub fn step_cost(hip_height: f64, ankle_heights: [f64; 2], hip_vx: f64) -> f64 {
    let c_h = -(hip_height - 0.9 - ankle_heights[0].min(ankle_heights[1]));
    let fall_margin = 0.9 + c_h;
    let c_h_penalty = if fall_margin > 0.0 {
        fall_margin * fall_margin
    } else {
        0.0
    };
    let c_s = if hip_vx.abs() < 1.0 {
        -hip_vx
    } else {
        -hip_vx.signum()
    };
    0.1 * c_h + c_h_penalty + 0.0002 * c_s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cost_terms_follow_eq_21() {
        // Upright and fast: c_h = -(1.0 - 0.9) = -0.1, penalty (0.8)^2, c_s = -1.
        let c = step_cost(1.0, [0.0, 0.05], 2.0);
        assert!((c - (0.1 * -0.1 + 0.64 + -0.0002)).abs() < 1e-15);
        // Hip 1.8 m above the lower foot: the penalty vanishes.
        let c = step_cost(1.9, [0.1, 0.2], -0.5);
        assert!((c - (0.1 * -0.9 + 0.0 + 0.0002 * 0.5)).abs() < 1e-15);
        // Crouched: h1 = 0.5 -> c_h = 0.4, penalty (1.3)^2.
        let c = step_cost(0.5, [0.0, 0.0], 0.5);
        assert!((c - (0.04 + 1.69 - 0.0001)).abs() < 1e-12);
        // Lower hips cost more.
        assert!(step_cost(0.8, [0.0; 2], 1.0) > step_cost(1.0, [0.0; 2], 1.0));
    }
}
