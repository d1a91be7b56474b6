//! Terrain as a height profile y_g(x) (docs/model.md §3). Heights in m, x in m.
//!
//! All heights are in the model frame. On an [`Terrain::Incline`] that frame is turned with
//! the ground, so the ground is level in it and gravity is tilted instead.

mod rough;
mod spec;

pub use rough::{
    RoughGround, RoughSpec, DEFAULT_ROUGH_SEED, DEFAULT_ROUGH_SPACING, MAX_ROUGH_AMPLITUDE,
    MIN_ROUGH_SPACING, ROUGH_END_X, ROUGH_START_X,
};
pub use spec::{parse_terrain, profile_from_csv, TERRAIN_SPEC_FORMS};

use crate::error::{check_finite, invalid, Result};
use crate::lanes::Real;
use serde::{Deserialize, Serialize};

/// A terrain height profile. Positive slope degrees climb in +x (an up-slope).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum Terrain {
    /// y_g = 0.
    #[default]
    Level,
    /// y_g = tan(degrees)·max(0, x − start_x); `start_x` defaults to 0.5 m (a choice).
    Slope { degrees: f64, start_x: f64 },
    /// Piecewise-linear through `points` (x, y), sorted by x; constant beyond both ends.
    Profile { points: Vec<(f64, f64)> },
    /// Rough ground ([`RoughGround`]): random heights every `spacing` m from x = 0.5 m.
    /// In a test task or a learner's walk each trial walks its own profile
    /// ([`RoughGround::for_trial`]).
    Rough(RoughGround),
    /// The whole world turned by `degrees`, the robot starting on the slope (a reading the
    /// paper leaves open; docs/ablations.md §1.2): y_g = 0 in the model frame, whose x runs up
    /// the slope and y along its normal, and gravity is tilted by `degrees` in that frame
    /// ([`Terrain::gravity_direction`]). Segment angles, and so the CPG's feedback and the
    /// hip's passive damping, are measured from the slope's normal, or from gravity's
    /// vertical (`vertical`); heights from its surface.
    Incline {
        degrees: f64,
        #[serde(default)]
        vertical: InclineVertical,
    },
}

/// On an [`Terrain::Incline`], the "vertical axis" that docs/model.md's angles a_i = φ_i − π/2 are
/// measured from, for the angles the model reads: the CPG's sensory feedback (section 6) and
/// the hip's passive damping (section 2). Both choices are readings the paper leaves open
/// (docs/ablations.md §1.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InclineVertical {
    /// The slope's normal: the robot reads its angles as on level ground.
    #[default]
    SlopeNormal,
    /// Gravity's direction, as on a real slope: then the incline is level ground turned by
    /// its angle in everything but where the ground is.
    Gravity,
}

/// Where a slope begins by default, m (docs/model.md §3, a choice).
pub const DEFAULT_SLOPE_START_X: f64 = 0.5;

impl Terrain {
    /// A slope of `degrees` starting at the default x_s = 0.5 m; 0° is `Level`.
    pub fn slope(degrees: f64) -> Self {
        Self::slope_from(degrees, DEFAULT_SLOPE_START_X)
    }

    /// A slope of `degrees` starting at x = `start_x`, m; 0° is `Level`.
    pub fn slope_from(degrees: f64, start_x: f64) -> Self {
        if degrees == 0.0 {
            Terrain::Level
        } else {
            Terrain::Slope { degrees, start_x }
        }
    }

    /// A slope of `degrees` made by tilting gravity ([`Terrain::Incline`]), its angles read
    /// from the slope's normal; 0° is `Level`.
    pub fn incline(degrees: f64) -> Self {
        Self::incline_from(degrees, InclineVertical::SlopeNormal)
    }

    /// A slope of `degrees` made by tilting gravity, its angles read from `vertical`; 0° is
    /// `Level`.
    pub fn incline_from(degrees: f64, vertical: InclineVertical) -> Self {
        if degrees == 0.0 {
            Terrain::Level
        } else {
            Terrain::Incline { degrees, vertical }
        }
    }

    /// (sin, cos) of the angle by which gravity is tilted in the model frame: gravity is
    /// g·(−sin, −cos). (0, 1), straight down, except on an [`Terrain::Incline`].
    pub fn gravity_direction(&self) -> (f64, f64) {
        match self {
            Terrain::Incline { degrees, .. } => libm::sincos(degrees.to_radians()),
            _ => (0.0, 1.0),
        }
    }

    /// φ of a segment along the vertical that the model's angles are measured from, rad
    /// (a_i = φ_i − this): π/2, or π/2 + α on an incline of α read from gravity.
    pub fn vertical_angle(&self) -> f64 {
        match self {
            Terrain::Incline {
                degrees,
                vertical: InclineVertical::Gravity,
            } => std::f64::consts::FRAC_PI_2 + degrees.to_radians(),
            _ => std::f64::consts::FRAC_PI_2,
        }
    }

    /// Terrain height at `x`, m.
    #[inline(always)]
    pub fn height(&self, x: f64) -> f64 {
        self.height_of(x)
    }

    /// [`Self::height`] for one trial or several lane by lane.
    #[inline(always)]
    pub fn height_of<T: Real>(&self, x: T) -> T {
        match self {
            Terrain::Level | Terrain::Incline { .. } => T::splat(0.0),
            Terrain::Slope { degrees, start_x } => {
                T::splat(libm::tan(degrees.to_radians()))
                    * (x - T::splat(*start_x)).max(T::splat(0.0))
            }
            Terrain::Profile { points } => x.map(|x| profile_height(points, x)),
            Terrain::Rough(rough) => x.map(|x| rough.height(x)),
        }
    }

    /// The slope angle at the start, degrees (0 for level or profiles), for display.
    pub fn slope_degrees(&self) -> f64 {
        match self {
            Terrain::Slope { degrees, .. } | Terrain::Incline { degrees, .. } => *degrees,
            _ => 0.0,
        }
    }

    pub(crate) fn validate(&self, field: &str) -> Result<()> {
        match self {
            Terrain::Level => Ok(()),
            Terrain::Slope { degrees, start_x } => {
                check_finite(&format!("{field}.start_x"), *start_x)?;
                check_slope_degrees(field, *degrees)
            }
            Terrain::Incline { degrees, .. } => check_slope_degrees(field, *degrees),
            Terrain::Profile { points } => {
                if points.is_empty() {
                    return Err(invalid(
                        format!("{field}.points"),
                        "needs at least one point",
                    ));
                }
                for (i, &(x, y)) in points.iter().enumerate() {
                    check_finite(&format!("{field}.points[{i}].x"), x)?;
                    check_finite(&format!("{field}.points[{i}].y"), y)?;
                    if i > 0 && x <= points[i - 1].0 {
                        return Err(invalid(
                            format!("{field}.points[{i}].x"),
                            "points must be sorted by strictly increasing x",
                        ));
                    }
                }
                Ok(())
            }
            Terrain::Rough(rough) => rough::check_spec(field, &rough.spec()),
        }
    }

    /// This terrain as one trial of a run sees it: rough ground gets the trial's own profile
    /// ([`RoughGround::for_trial`]); every other terrain is the same for all trials.
    pub fn for_trial(&self, run_seed: u64, index: u64) -> Result<Terrain> {
        match self {
            Terrain::Rough(rough) => Ok(Terrain::Rough(rough.for_trial(run_seed, index)?)),
            other => Ok(other.clone()),
        }
    }

    /// The terrain in words, as [`parse_terrain`] reads it back where it can: `level`,
    /// `slope:5.7`, `slope:5.7:1.5`, `rough:0.03:0.3:1`, `incline:5.7` or `profile of N points`.
    pub fn describe(&self) -> String {
        match self {
            Terrain::Level => "level".into(),
            Terrain::Slope { degrees, start_x } if *start_x == DEFAULT_SLOPE_START_X => {
                format!("slope:{degrees}")
            }
            Terrain::Slope { degrees, start_x } => format!("slope:{degrees}:{start_x}"),
            Terrain::Incline { degrees, vertical } => match vertical {
                InclineVertical::SlopeNormal => format!("incline:{degrees}"),
                InclineVertical::Gravity => format!("incline:{degrees} (angles from gravity)"),
            },
            Terrain::Profile { points } => format!("profile of {} points", points.len()),
            Terrain::Rough(r) => r.spec().describe(),
        }
    }
}

fn check_slope_degrees(field: &str, degrees: f64) -> Result<()> {
    check_finite(&format!("{field}.degrees"), degrees)?;
    if degrees.abs() >= 45.0 {
        return Err(invalid(
            format!("{field}.degrees"),
            format!("must lie strictly between -45 and 45, got {degrees}"),
        ));
    }
    Ok(())
}

fn profile_height(points: &[(f64, f64)], x: f64) -> f64 {
    let i = points.partition_point(|p| p.0 <= x);
    if i == 0 {
        return points[0].1;
    }
    if i == points.len() {
        return points[i - 1].1;
    }
    let (x0, y0) = points[i - 1];
    let (x1, y1) = points[i];
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_starts_at_start_x_and_rises_by_tan() {
        let t = Terrain::slope(5.7);
        assert_eq!(t.height(0.4), 0.0);
        let expect = libm::tan(5.7f64.to_radians()) * 1.5;
        assert!((t.height(2.0) - expect).abs() < 1e-15);
        assert!(Terrain::slope(-2.9).height(3.0) < 0.0);
    }

    #[test]
    fn incline_is_level_ground_under_tilted_gravity() {
        let t = Terrain::incline(5.7);
        assert_eq!(t.height(-3.0), 0.0);
        assert_eq!(t.height(7.0), 0.0);
        let (sin, cos) = t.gravity_direction();
        assert!((sin - 5.7f64.to_radians().sin()).abs() < 1e-15 && sin > 0.0);
        assert!((sin * sin + cos * cos - 1.0).abs() < 1e-15);
        assert_eq!(Terrain::incline(0.0), Terrain::Level);
        assert_eq!(Terrain::slope(5.7).gravity_direction(), (0.0, 1.0));
        assert_eq!(t.slope_degrees(), 5.7);
        let err = Terrain::incline(50.0).validate("terrain").unwrap_err();
        assert!(err.to_string().contains("terrain.degrees"), "{err}");
        let err = Terrain::incline(f64::NAN).validate("terrain").unwrap_err();
        assert!(err.to_string().contains("terrain.degrees"), "{err}");
    }

    #[test]
    fn an_incline_reads_its_angles_from_the_normal_unless_told_gravity() {
        use std::f64::consts::FRAC_PI_2;
        // Saved before the choice: the slope's normal.
        let old: Terrain = serde_json::from_str(r#"{"kind": "incline", "degrees": 5.7}"#).unwrap();
        assert_eq!(old, Terrain::incline(5.7));
        assert_eq!(old.vertical_angle(), FRAC_PI_2);
        let gravity = Terrain::incline_from(5.7, InclineVertical::Gravity);
        assert_eq!(gravity.vertical_angle(), FRAC_PI_2 + 5.7f64.to_radians());
        let json = serde_json::to_string(&gravity).unwrap();
        assert!(json.contains(r#""vertical":"gravity""#), "{json}");
        assert_eq!(serde_json::from_str::<Terrain>(&json).unwrap(), gravity);
        assert_eq!(Terrain::slope(5.7).vertical_angle(), FRAC_PI_2);
        assert_eq!(
            Terrain::incline_from(0.0, InclineVertical::Gravity),
            Terrain::Level
        );
    }

    #[test]
    fn rough_ground_round_trips_through_json_by_its_spec() {
        let t = parse_terrain("rough:0.02:0.4:3", |_| unreachable!()).unwrap();
        let json = serde_json::to_string(&t).unwrap();
        assert_eq!(
            json,
            r#"{"kind":"rough","amplitude":0.02,"spacing":0.4,"seed":3}"#
        );
        let back: Terrain = serde_json::from_str(&json).unwrap();
        assert_eq!(back, t);
        assert_eq!(back.height(7.3), t.height(7.3));
        assert_eq!(t.describe(), "rough:0.02:0.4:3");
        let bad = r#"{"kind":"rough","amplitude":-1,"spacing":0.4,"seed":3}"#;
        let e = serde_json::from_str::<Terrain>(bad)
            .unwrap_err()
            .to_string();
        assert!(e.contains("terrain.amplitude"), "{e}");
        let extra = r#"{"kind":"rough","amplitude":0.01,"spacing":0.4,"seed":3,"x":1}"#;
        assert!(serde_json::from_str::<Terrain>(extra).is_err());
    }

    #[test]
    fn profile_interpolates_and_is_flat_outside() {
        let t = Terrain::Profile {
            points: vec![(0.0, 0.0), (1.0, 0.1), (2.0, 0.1)],
        };
        assert_eq!(t.height(-5.0), 0.0);
        assert!((t.height(0.5) - 0.05).abs() < 1e-15);
        assert_eq!(t.height(9.0), 0.1);
        let bad = Terrain::Profile {
            points: vec![(1.0, 0.0), (0.5, 0.0)],
        };
        let err = bad.validate("terrain").unwrap_err().to_string();
        assert!(err.contains("terrain.points[1].x"), "{err}");
    }
}
