//! Touch-down-anchored spring-damper ground contact (docs/model.md §3).
//!
//! Forces in N, positions in m, velocities in m/s. There is no Coulomb friction and no slip:
//! while in contact the ankle is tied to its touch-down anchor (x_a0, y_a0).

use crate::params::GroundParams;
use crate::terrain::Terrain;
use nalgebra::Vector2;

/// Ground reaction at one ankle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundForce {
    /// (Fx, Fy), N.
    pub force: Vector2<f64>,
    /// Geometric contact: y_a < y_g(x_a).
    pub touching: bool,
    /// Where the ankle was, m (to move the anchor of an airborne foot).
    pub ankle: Vector2<f64>,
}

impl GroundForce {
    /// The contact indicator Ξ = step(Fy).
    #[inline]
    pub fn indicator(&self) -> bool {
        self.force.y > 0.0
    }
}

/// Fx = −kg(x_a − x_a0) − bg ẋ_a, Fy = −kg(y_a − y_a0) + bg max(0, −ẏ_a) while y_a < y_g(x_a).
#[inline]
pub fn ground_force(
    g: &GroundParams,
    terrain: &Terrain,
    ankle: Vector2<f64>,
    ankle_velocity: Vector2<f64>,
    anchor: Vector2<f64>,
) -> GroundForce {
    if ankle.y < terrain.height(ankle.x) {
        let fx = -g.stiffness * (ankle.x - anchor.x) - g.damping * ankle_velocity.x;
        let fy = -g.stiffness * (ankle.y - anchor.y) + g.damping * (-ankle_velocity.y).max(0.0);
        GroundForce {
            force: Vector2::new(fx, fy),
            touching: true,
            ankle,
        }
    } else {
        GroundForce {
            force: Vector2::zeros(),
            touching: false,
            ankle,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spring_pushes_up_and_damper_acts_only_downwards() {
        let g = GroundParams::default();
        let anchor = Vector2::new(0.0, 0.0);
        let pressed = ground_force(
            &g,
            &Terrain::Level,
            Vector2::new(0.0, -0.01),
            Vector2::zeros(),
            anchor,
        );
        assert!(pressed.touching);
        assert!((pressed.force.y - 100.0).abs() < 1e-12);
        let rising = ground_force(
            &g,
            &Terrain::Level,
            Vector2::new(0.0, -0.01),
            Vector2::new(0.0, 1.0),
            anchor,
        );
        assert!(
            (rising.force.y - 100.0).abs() < 1e-12,
            "no damping while rising"
        );
        let falling = ground_force(
            &g,
            &Terrain::Level,
            Vector2::new(0.0, -0.01),
            Vector2::new(0.0, -0.1),
            anchor,
        );
        assert!((falling.force.y - 200.0).abs() < 1e-12);
        let air = ground_force(
            &g,
            &Terrain::Level,
            Vector2::new(0.0, 0.01),
            Vector2::new(0.0, -1.0),
            anchor,
        );
        assert!(!air.touching && air.force == Vector2::zeros() && !air.indicator());
    }
}
