//! Rough ground: random heights at evenly spaced points, linear between (docs/model.md §3).
//! Heights and x in m.

use crate::error::{invalid, Result};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Where rough ground begins, m of x: flat (height 0) before, so that the robot starts on
/// level ground (the hip starts at x = 0).
pub const ROUGH_START_X: f64 = 0.5;
/// How far rough ground reaches, m of x: beyond it the ground keeps its last height. 3 km is
/// 1000 s of walking at 3 m/s; the walkers go 0.8–2.1 m/s.
pub const ROUGH_END_X: f64 = 3000.0;
/// The default distance between two random heights, m.
pub const DEFAULT_ROUGH_SPACING: f64 = 0.3;
/// The default seed of a rough profile.
pub const DEFAULT_ROUGH_SEED: u64 = 1;
/// The largest amplitude, m (a thigh is 0.5 m).
pub const MAX_ROUGH_AMPLITUDE: f64 = 0.5;
/// The shortest spacing, m: it bounds the profile at 300,000 points (2.4 MB).
pub const MIN_ROUGH_SPACING: f64 = 0.01;

/// What defines rough ground; [`RoughGround`] holds its heights too.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoughSpec {
    /// A: each height is uniform in [−A, A], m.
    pub amplitude: f64,
    /// Distance between two heights, m.
    pub spacing: f64,
    /// Seed of the heights (ChaCha8).
    pub seed: u64,
}

/// Rough ground: height 0 up to x = [`ROUGH_START_X`], then at x = start + i·spacing
/// (i = 1, 2, …) heights drawn uniformly from [−A, A], linear between, up to
/// [`ROUGH_END_X`]. The heights are drawn once when made; clones share them.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "RoughSpec", into = "RoughSpec")]
pub struct RoughGround {
    spec: RoughSpec,
    /// Height at start + i·spacing, m; the first is 0.
    heights: Arc<[f64]>,
}

impl PartialEq for RoughGround {
    /// Equal when made from the same spec (the heights follow from it).
    fn eq(&self, other: &Self) -> bool {
        self.spec == other.spec
    }
}

impl From<RoughGround> for RoughSpec {
    fn from(r: RoughGround) -> Self {
        r.spec
    }
}

impl TryFrom<RoughSpec> for RoughGround {
    type Error = crate::Error;
    fn try_from(spec: RoughSpec) -> Result<Self> {
        RoughGround::new(spec)
    }
}

impl RoughSpec {
    /// Checked as [`RoughGround::new`] checks it, without drawing the heights; the errors'
    /// fields are `field`'s members (`field.amplitude`, `field.spacing`).
    pub fn validate(&self, field: &str) -> Result<()> {
        check_spec(field, self)
    }

    /// The ground as terrain text, `rough:AMP_M:SPACING_M:SEED`, which
    /// [`super::parse_terrain`] reads back.
    pub fn describe(&self) -> String {
        format!("rough:{}:{}:{}", self.amplitude, self.spacing, self.seed)
    }
}

impl RoughGround {
    /// The ground of `spec`, checked: A in [0, [`MAX_ROUGH_AMPLITUDE`]], spacing in
    /// [[`MIN_ROUGH_SPACING`], ROUGH_END_X].
    pub fn new(spec: RoughSpec) -> Result<Self> {
        check_spec("terrain", &spec)?;
        let points = ((ROUGH_END_X - ROUGH_START_X) / spec.spacing).floor() as usize + 1;
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        let a = spec.amplitude;
        let heights: Arc<[f64]> = (0..points)
            .map(|i| {
                if i == 0 || a == 0.0 {
                    0.0
                } else {
                    rng.random_range(-a..=a)
                }
            })
            .collect();
        Ok(Self { spec, heights })
    }

    pub fn spec(&self) -> RoughSpec {
        self.spec
    }

    /// The same ground with the heights of trial `index` of a run seeded with `run_seed`:
    /// its seed is drawn from ChaCha8 keyed by (this seed, `run_seed`, `index`), so every
    /// trial of a test walks its own profile and a run's profiles follow from its seed.
    pub fn for_trial(&self, run_seed: u64, index: u64) -> Result<Self> {
        let seed =
            crate::keyed::keyed_rng([self.spec.seed, run_seed, index], b"rough-gd").random::<u64>();
        Self::new(RoughSpec { seed, ..self.spec })
    }

    /// Height at `x`, m.
    #[inline]
    pub fn height(&self, x: f64) -> f64 {
        let s = (x - ROUGH_START_X) / self.spec.spacing;
        if s.is_nan() || s <= 0.0 {
            return 0.0;
        }
        let i = s.floor();
        let k = i as usize;
        let last = self.heights.len() - 1;
        if k >= last {
            return self.heights[last];
        }
        let (y0, y1) = (self.heights[k], self.heights[k + 1]);
        y0 + (y1 - y0) * (s - i)
    }
}

pub(crate) fn check_spec(field: &str, spec: &RoughSpec) -> Result<()> {
    let a = spec.amplitude;
    if !(0.0..=MAX_ROUGH_AMPLITUDE).contains(&a) {
        return Err(invalid(
            format!("{field}.amplitude"),
            format!("must lie in [0, {MAX_ROUGH_AMPLITUDE}] m, got {a}"),
        ));
    }
    let s = spec.spacing;
    if !(MIN_ROUGH_SPACING..=ROUGH_END_X).contains(&s) {
        return Err(invalid(
            format!("{field}.spacing"),
            format!("must lie in [{MIN_ROUGH_SPACING}, {ROUGH_END_X}] m, got {s}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rough(amplitude: f64, seed: u64) -> RoughGround {
        RoughGround::new(RoughSpec {
            amplitude,
            spacing: 0.3,
            seed,
        })
        .unwrap()
    }

    #[test]
    fn flat_before_the_start_and_within_the_amplitude_after() {
        let r = rough(0.03, 1);
        assert_eq!(r.height(-1.0), 0.0);
        assert_eq!(r.height(ROUGH_START_X), 0.0);
        let mut largest: f64 = 0.0;
        for i in 0..20_000 {
            let h = r.height(ROUGH_START_X + i as f64 * 0.0173);
            assert!(h.abs() <= 0.03, "{h}");
            largest = largest.max(h.abs());
        }
        assert!(largest > 0.025, "heights fill ±A: {largest}");
        // Linear between two points.
        let (x0, x1) = (ROUGH_START_X + 0.3 * 7.0, ROUGH_START_X + 0.3 * 8.0);
        let mid = r.height((x0 + x1) / 2.0);
        assert!((mid - (r.height(x0) + r.height(x1)) / 2.0).abs() < 1e-12);
        assert_eq!(r.height(1e6), r.height(ROUGH_END_X + 1.0));
    }

    #[test]
    fn the_same_seed_gives_the_same_profile_and_another_another() {
        let xs: Vec<f64> = (0..200).map(|i| 0.5 + 0.11 * i as f64).collect();
        let at = |r: &RoughGround| xs.iter().map(|&x| r.height(x)).collect::<Vec<_>>();
        assert_eq!(at(&rough(0.02, 7)), at(&rough(0.02, 7)));
        assert_ne!(at(&rough(0.02, 7)), at(&rough(0.02, 8)));
        let base = rough(0.02, 7);
        let (a, b) = (base.for_trial(1, 0).unwrap(), base.for_trial(1, 1).unwrap());
        assert_ne!(at(&a), at(&b));
        assert_ne!(at(&a), at(&base.for_trial(2, 0).unwrap()));
        assert_eq!(at(&a), at(&base.for_trial(1, 0).unwrap()));
    }

    #[test]
    fn bad_specs_name_the_field() {
        for (a, s, field) in [
            (-0.01, 0.3, "amplitude"),
            (f64::NAN, 0.3, "amplitude"),
            (0.6, 0.3, "amplitude"),
            (0.01, 0.0, "spacing"),
            (0.01, f64::INFINITY, "spacing"),
        ] {
            let spec = RoughSpec {
                amplitude: a,
                spacing: s,
                seed: 1,
            };
            let e = RoughGround::new(spec).unwrap_err().to_string();
            assert!(e.contains(&format!("terrain.{field}")), "{e}");
        }
    }
}
