//! Touch-down-anchored spring-damper ground contact (docs/model.md §3).
//!
//! Forces in N, positions in m, velocities in m/s. There is no Coulomb friction and no slip:
//! while in contact the ankle is tied to its touch-down anchor (x_a0, y_a0).

use crate::lanes::Real;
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
    let (force, touching) = ankle_force(
        g,
        terrain,
        [ankle.x, ankle.y],
        [ankle_velocity.x, ankle_velocity.y],
        [anchor.x, anchor.y],
    );
    GroundForce {
        force: Vector2::new(force[0], force[1]),
        touching,
        ankle,
    }
}

/// [`ground_force`] for one trial or several lane by lane: (Fx, Fy) in N and whether the
/// ankle is in geometric contact.
#[inline(always)]
pub fn ankle_force<T: Real>(
    g: &GroundParams,
    terrain: &Terrain,
    ankle: [T; 2],
    ankle_velocity: [T; 2],
    anchor: [T; 2],
) -> ([T; 2], T::Mask) {
    let touching = ankle[1].lt(terrain.height_of(ankle[0]));
    let (stiffness, damping) = (T::splat(g.stiffness), T::splat(g.damping));
    let fx = -stiffness * (ankle[0] - anchor[0]) - damping * ankle_velocity[0];
    let fy =
        -stiffness * (ankle[1] - anchor[1]) + damping * (-ankle_velocity[1]).max(T::splat(0.0));
    let zero = T::splat(0.0);
    (
        [T::select(touching, fx, zero), T::select(touching, fy, zero)],
        touching,
    )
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
