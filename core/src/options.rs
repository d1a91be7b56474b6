//! The model choices a user makes without writing a whole [`ModelParams`]: the tonic drive,
//! the slope and how it is made, the start posture's leg offsets and the fall. The page and
//! the Python package take these (the CLI's `--u0`, `--slope`, `--slope-start`, `--incline`,
//! `--angles-from`, `--leg-offsets`, `--fall-height` and `--fall-thigh-angle`); every other
//! parameter keeps docs/model.md's value.

use crate::params::ModelParams;
use crate::terrain::{InclineVertical, Terrain, DEFAULT_SLOPE_START_X};
use serde::{Deserialize, Serialize};

/// The choices; [`ModelOptions::default`] is docs/model.md's model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelOptions {
    /// The tonic drive u0.
    pub u0: f64,
    /// The terrain, in place of the slope's options (which must then keep their defaults);
    /// `None`: the slope's. Front-ends read it from text with
    /// [`crate::terrain::parse_terrain`].
    pub terrain: Option<Terrain>,
    /// The slope, degrees (positive: up).
    pub slope_deg: f64,
    /// Where a height-profile slope begins, m of x; `None` on an incline, where the robot
    /// starts on the slope.
    pub slope_start: Option<f64>,
    /// The slope made by tilting gravity ([`Terrain::Incline`]) instead of a height profile.
    pub incline: bool,
    /// On an incline, the vertical the robot reads its angles from.
    pub angles_from: InclineVertical,
    /// Right and left leg offsets of the start posture, rad (negative: forward).
    pub leg_offsets: [f64; 2],
    /// A fall: the hip below this height above the terrain, m.
    pub fall_height: f64,
    /// A fall also: a thigh turned further than this from the vertical, rad; `None`: none.
    pub fall_thigh_angle: Option<f64>,
}

impl Default for ModelOptions {
    fn default() -> Self {
        let m = ModelParams::default();
        Self {
            u0: m.oscillator.u0,
            terrain: None,
            slope_deg: 0.0,
            slope_start: Some(DEFAULT_SLOPE_START_X),
            incline: false,
            angles_from: InclineVertical::SlopeNormal,
            leg_offsets: [0.0; 2],
            fall_height: m.fall.min_hip_height,
            fall_thigh_angle: m.fall.max_thigh_angle,
        }
    }
}

impl ModelOptions {
    /// The model: docs/model.md's with these choices, checked. `name` turns an option's name
    /// (`"slope_start"`, `"leg_offsets[0]"`, ...) into the caller's for error messages.
    pub fn model(&self, name: impl Fn(&str) -> String) -> Result<ModelParams, String> {
        let mut m = ModelParams::default();
        m.oscillator.u0 = self.u0;
        m.fall.min_hip_height = self.fall_height;
        m.fall.max_thigh_angle = self.fall_thigh_angle;
        let legs = [
            format!("{} (right leg)", name("leg_offsets[0]")),
            format!("{} (left leg)", name("leg_offsets[1]")),
        ];
        m.posture = m
            .posture
            .with_leg_offsets(self.leg_offsets, [&legs[0], &legs[1]], &m.body)
            .map_err(|e| e.to_string())?;
        let slope = Self::default();
        if let Some(terrain) = &self.terrain {
            let defaults = self.slope_deg == slope.slope_deg
                && self.slope_start == slope.slope_start
                && self.incline == slope.incline
                && self.angles_from == slope.angles_from;
            if !defaults {
                return Err(format!(
                    "{}: give either it or {}, {}, {} and {}",
                    name("terrain"),
                    name("slope_deg"),
                    name("slope_start"),
                    name("incline"),
                    name("angles_from")
                ));
            }
            terrain.validate("terrain").map_err(|e| {
                e.to_string()
                    .replace("`terrain", &format!("`{}", name("terrain")))
            })?;
        }
        m.terrain = match (self.incline, self.slope_start) {
            _ if self.terrain.is_some() => self.terrain.clone().expect("checked"),
            (true, None) => Terrain::incline_from(self.slope_deg, self.angles_from),
            (true, Some(_)) => {
                return Err(format!(
                    "{}: must be none (null) with {} (the robot starts on the incline)",
                    name("slope_start"),
                    name("incline")
                ))
            }
            (false, _) if self.angles_from != InclineVertical::SlopeNormal => {
                return Err(format!(
                    "{}: \"gravity\" needs {}",
                    name("angles_from"),
                    name("incline")
                ))
            }
            (false, None) => {
                return Err(format!(
                    "{}: a height-profile slope needs its start, m of x",
                    name("slope_start")
                ))
            }
            (false, Some(start_x)) => Terrain::slope_from(self.slope_deg, start_x),
        };
        m.validate().map_err(|e| {
            e.to_string()
                .replace("oscillator.u0", &name("u0"))
                .replace("terrain.degrees", &name("slope_deg"))
                .replace("terrain.start_x", &name("slope_start"))
                .replace("fall.min_hip_height", &name("fall_height"))
                .replace("fall.max_thigh_angle", &name("fall_thigh_angle"))
        })?;
        Ok(m)
    }

    /// The choices that make `m`, if there are any: its terrain (level ground as a slope of
    /// 0° from the default x = 0.5 m; rough ground as `terrain`; no general profile), u0,
    /// fall and a posture with docs/model.md's legs turned, every other parameter at its
    /// default. `None` otherwise.
    pub fn of(m: &ModelParams) -> Option<Self> {
        let rough = matches!(m.terrain, Terrain::Rough(_)).then(|| m.terrain.clone());
        let (slope_deg, slope_start, incline, angles_from) = match &m.terrain {
            Terrain::Rough(_) => (
                0.0,
                Some(DEFAULT_SLOPE_START_X),
                false,
                InclineVertical::SlopeNormal,
            ),
            Terrain::Level => (
                0.0,
                Some(DEFAULT_SLOPE_START_X),
                false,
                InclineVertical::SlopeNormal,
            ),
            Terrain::Slope { degrees, start_x } => (
                *degrees,
                Some(*start_x),
                false,
                InclineVertical::SlopeNormal,
            ),
            Terrain::Incline { degrees, vertical } => (*degrees, None, true, *vertical),
            Terrain::Profile { .. } => return None,
        };
        // The offsets of m's legs from docs/model.md's, as short as still exact: the
        // calibrated [-0.08, -0.04], not their differences, which differ in the last bit.
        let options = Self {
            u0: m.oscillator.u0,
            terrain: rough,
            slope_deg,
            slope_start,
            incline,
            angles_from,
            leg_offsets: m.posture.leg_offsets(&m.body)?,
            fall_height: m.fall.min_hip_height,
            fall_thigh_angle: m.fall.max_thigh_angle,
        };
        options
            .model(str::to_string)
            .is_ok_and(|made| made == *m)
            .then_some(options)
    }
}
