//! The model choices a user makes without writing a whole [`ModelParams`], one description
//! for every front-end: the CLI fills [`ModelOptions`] from its flags, Python from keywords,
//! the page from JSON, the FMU from its parameters. Every other parameter keeps
//! docs/model.md's value. Errors ([`OptionError`]) name the option; each front-end writes
//! that name as its user typed it ([`Naming`]).
//!
//! Adding an option: a field here (its default in `Default`, its place in [`ModelOptions::model`]
//! and [`ModelOptions::of`], and the parameter fields it sets in `option_of_field`), then its
//! flag in `cli/src/model_args.rs`; Python and the page take it by its field name with no
//! change (docs/architecture.md).

use crate::params::{KneeStop, ModelParams};
use crate::terrain::{parse_terrain, InclineVertical, Terrain, DEFAULT_SLOPE_START_X};
use serde::{Deserialize, Serialize};

/// The choices; [`ModelOptions::default`] is docs/model.md's model. As JSON (the page's
/// `model`) or keywords (Python), members may be left out (their default) and an unknown one
/// is an error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModelOptions {
    /// The tonic drive u0 of the oscillators (docs/model.md §4).
    pub u0: f64,
    /// The terrain as text, [`parse_terrain`]'s `level | slope:DEG[:START_M] |
    /// rough:AMP_M[:SPACING_M[:SEED]] | FILE.csv`, in place of the slope's options (which must
    /// then keep their defaults); `None`: the slope's.
    pub terrain: Option<String>,
    /// The slope, degrees (positive: up).
    pub slope: f64,
    /// Where a height-profile slope begins, m of x; `None`: docs/model.md's 0.5 m, or no
    /// start on an incline (where the robot starts on the slope, and a start is an error).
    pub slope_start: Option<f64>,
    /// The slope made by tilting gravity ([`Terrain::Incline`]) instead of a height profile.
    pub incline: bool,
    /// On an incline, the vertical the robot reads its angles from.
    pub angles_from: InclineVertical,
    /// Right and left leg offsets of the start posture, rad (negative: forward).
    pub leg_offsets: [f64; 2],
    /// The RK4 step, s; it must divide the 0.01 s control interval (docs/model.md §7).
    pub dt: f64,
    /// The knee stop S(Δ) (docs/model.md §2).
    pub knee_stop: KneeStop,
    /// A fall: the hip below this height above the terrain, m.
    pub fall_height: f64,
    /// A fall also: a thigh turned further than this from the vertical, rad; `None`: none.
    pub fall_thigh_angle: Option<f64>,
}

/// Every option's name, as [`ModelOptions`]' fields (and Python's keywords) spell it.
pub const OPTION_NAMES: [&str; 11] = [
    "u0",
    "terrain",
    "slope",
    "slope_start",
    "incline",
    "angles_from",
    "leg_offsets",
    "dt",
    "knee_stop",
    "fall_height",
    "fall_thigh_angle",
];

impl Default for ModelOptions {
    fn default() -> Self {
        let m = ModelParams::default();
        Self {
            u0: m.oscillator.u0,
            terrain: None,
            slope: 0.0,
            slope_start: None,
            incline: false,
            angles_from: InclineVertical::SlopeNormal,
            leg_offsets: [0.0; 2],
            dt: m.timing.dt,
            knee_stop: m.passive.knee_stop,
            fall_height: m.fall.min_hip_height,
            fall_thigh_angle: m.fall.max_thigh_angle,
        }
    }
}

/// An option the model cannot be made with: which (a name of [`OPTION_NAMES`]) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct OptionError {
    /// The option, as [`ModelOptions`]' field; empty for the options as a whole.
    pub option: &'static str,
    /// What is wrong with it.
    pub reason: String,
}

/// How a front-end's user writes an option's name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Naming {
    /// The CLI's flags: `--slope-start`.
    Cli,
    /// Python's keywords: `slope_start`.
    Keyword,
    /// A member of a JSON object with this name: `model.slope_start`.
    Member(&'static str),
    /// The FMU's variables: `slope_start`, `step_size`, `leg_offset_right`.
    Fmu,
}

impl Naming {
    /// `option` (a name of [`OPTION_NAMES`]) as this front-end writes it.
    pub fn name(self, option: &str) -> String {
        match self {
            Naming::Cli => format!("--{}", option.replace('_', "-")),
            Naming::Keyword => option.to_string(),
            Naming::Member(object) => format!("{object}.{option}"),
            Naming::Fmu => match option {
                "slope" => "slope_deg".to_string(),
                "dt" => "step_size".to_string(),
                "incline" => "slope_incline".to_string(),
                "angles_from" => "slope_incline_from_gravity".to_string(),
                "leg_offsets" => "leg_offset_right, leg_offset_left".to_string(),
                "terrain" => "rough_amplitude, rough_spacing, rough_seed".to_string(),
                other => other.to_string(),
            },
        }
    }
}

impl OptionError {
    fn new(option: &'static str, reason: impl Into<String>) -> Self {
        Self {
            option,
            reason: reason.into(),
        }
    }

    /// The error with the option named as `naming` writes it: "`--slope`: must be ...".
    pub fn named(&self, naming: Naming) -> String {
        match self.option {
            "" => self.reason.clone(),
            option => format!("`{}`: {}", naming.name(option), self.reason),
        }
    }
}

impl std::fmt::Display for OptionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.named(Naming::Keyword))
    }
}

impl std::error::Error for OptionError {}

/// The option that sets the model parameter `field` (a dotted path of a
/// [`crate::Error::InvalidParameter`]), given whether the terrain came from `terrain`.
fn option_of_field(field: &str, terrain_given: bool) -> Option<&'static str> {
    Some(match field {
        "oscillator.u0" => "u0",
        "timing.dt" => "dt",
        "fall.min_hip_height" => "fall_height",
        "fall.max_thigh_angle" => "fall_thigh_angle",
        f if f.starts_with("terrain") && terrain_given => "terrain",
        "terrain.start_x" => "slope_start",
        f if f.starts_with("terrain") => "slope",
        _ => return None,
    })
}

impl ModelOptions {
    /// Options from a JSON object (the page's `model`). Every error names its member: an
    /// unknown one, or one of the wrong type.
    pub fn from_json(value: serde_json::Value) -> Result<Self, OptionError> {
        match value {
            serde_json::Value::Object(members) => Self::from_members(members),
            other => Err(OptionError::new(
                "",
                format!("expected an object of options, got {other}"),
            )),
        }
    }

    /// Options from named members, each read by its own deserializer (a JSON value, a
    /// Python object); the others keep their defaults. Every error names its member.
    pub fn from_members<'de, D: serde::Deserializer<'de>>(
        members: impl IntoIterator<Item = (String, D)>,
    ) -> Result<Self, OptionError> {
        fn read<'de, T: Deserialize<'de>, D: serde::Deserializer<'de>>(
            option: &'static str,
            value: D,
        ) -> Result<T, OptionError> {
            T::deserialize(value).map_err(|e| OptionError::new(option, e.to_string()))
        }
        let mut o = Self::default();
        for (key, value) in members {
            match key.as_str() {
                "u0" => o.u0 = read("u0", value)?,
                "terrain" => o.terrain = read("terrain", value)?,
                "slope" => o.slope = read("slope", value)?,
                "slope_start" => o.slope_start = read("slope_start", value)?,
                "incline" => o.incline = read("incline", value)?,
                "angles_from" => o.angles_from = read("angles_from", value)?,
                "leg_offsets" => o.leg_offsets = read("leg_offsets", value)?,
                "dt" => o.dt = read("dt", value)?,
                "knee_stop" => o.knee_stop = read("knee_stop", value)?,
                "fall_height" => o.fall_height = read("fall_height", value)?,
                "fall_thigh_angle" => o.fall_thigh_angle = read("fall_thigh_angle", value)?,
                other => {
                    return Err(OptionError::new(
                        "",
                        format!(
                            "unknown option `{other}`: expected one of {}",
                            OPTION_NAMES.join(", ")
                        ),
                    ))
                }
            }
        }
        Ok(o)
    }

    /// The model: docs/model.md's with these choices, checked; `read` gives the text of a
    /// terrain `FILE.csv` (the front-end's I/O).
    pub fn model(
        &self,
        read: impl FnOnce(&str) -> std::io::Result<String>,
    ) -> Result<ModelParams, OptionError> {
        let mut m = ModelParams::default();
        m.oscillator.u0 = self.u0;
        m.timing.dt = self.dt;
        m.passive.knee_stop = self.knee_stop;
        m.fall.min_hip_height = self.fall_height;
        m.fall.max_thigh_angle = self.fall_thigh_angle;
        m.posture = m
            .posture
            .with_leg_offsets(self.leg_offsets, ["right leg", "left leg"], &m.body)
            .map_err(|e| OptionError::new("leg_offsets", reason_of(&e)))?;
        m.terrain = self.terrain(read)?;
        m.validate().map_err(|e| match &e {
            crate::Error::InvalidParameter { field, reason } => {
                match option_of_field(field, self.terrain.is_some()) {
                    Some(option) => OptionError::new(option, reason.clone()),
                    None => OptionError::new("", e.to_string()),
                }
            }
            other => OptionError::new("", other.to_string()),
        })?;
        Ok(m)
    }

    /// The terrain of these options (not yet checked against its domain).
    fn terrain(
        &self,
        read: impl FnOnce(&str) -> std::io::Result<String>,
    ) -> Result<Terrain, OptionError> {
        let slope = Self::default();
        if let Some(spec) = &self.terrain {
            let defaults = self.slope == slope.slope
                && matches!(self.slope_start, None | Some(DEFAULT_SLOPE_START_X))
                && self.incline == slope.incline
                && self.angles_from == slope.angles_from;
            if !defaults {
                return Err(OptionError::new(
                    "terrain",
                    "give either it or the slope's options (slope, slope_start, incline, angles_from)",
                ));
            }
            return parse_terrain(spec, read).map_err(|e| OptionError::new("terrain", e));
        }
        if let Some(start) = self.slope_start.filter(|s| !s.is_finite()) {
            return Err(OptionError::new(
                "slope_start",
                format!("must be finite, got {start}"),
            ));
        }
        match (self.incline, self.slope_start) {
            (true, None) => Ok(Terrain::incline_from(self.slope, self.angles_from)),
            (true, Some(_)) => Err(OptionError::new(
                "slope_start",
                "must be left out with incline (the robot starts on the incline)",
            )),
            (false, _) if self.angles_from != InclineVertical::SlopeNormal => {
                Err(OptionError::new("angles_from", "\"gravity\" needs incline"))
            }
            (false, start) => Ok(Terrain::slope_from(
                self.slope,
                start.unwrap_or(DEFAULT_SLOPE_START_X),
            )),
        }
    }

    /// These options with the slope `degrees` in place of theirs (a row of a paper table).
    pub fn with_slope(&self, degrees: f64) -> Self {
        Self {
            slope: degrees,
            ..self.clone()
        }
    }

    /// The choices that make `m`, if there are any: its terrain (level ground and slopes as
    /// the slope's options; rough ground as `terrain`; no general profile), u0, RK4 step,
    /// knee stop, fall and a posture with docs/model.md's legs turned, every other parameter
    /// at its default. `None` otherwise.
    pub fn of(m: &ModelParams) -> Option<Self> {
        let mut options = Self {
            u0: m.oscillator.u0,
            leg_offsets: m.posture.leg_offsets(&m.body)?,
            dt: m.timing.dt,
            knee_stop: m.passive.knee_stop,
            fall_height: m.fall.min_hip_height,
            fall_thigh_angle: m.fall.max_thigh_angle,
            ..Self::default()
        };
        match &m.terrain {
            Terrain::Rough(_) => options.terrain = Some(m.terrain.describe()),
            Terrain::Level => {}
            Terrain::Slope { degrees, start_x } => {
                options.slope = *degrees;
                options.slope_start = (*start_x != DEFAULT_SLOPE_START_X).then_some(*start_x);
            }
            Terrain::Incline { degrees, vertical } => {
                options.slope = *degrees;
                options.incline = true;
                options.angles_from = *vertical;
            }
            Terrain::Profile { .. } => return None,
        }
        // The offsets of m's legs from docs/model.md's are as short as still exact: the
        // calibrated [-0.08, -0.04], not their differences, which differ in the last bit.
        options
            .model(|_| Err(std::io::Error::other("no files")))
            .is_ok_and(|made| made == *m)
            .then_some(options)
    }
}

/// An error's reason without its field: a leg's, named by the leg.
fn reason_of(e: &crate::Error) -> String {
    match e {
        crate::Error::InvalidParameter { field, reason } => format!("{field}: {reason}"),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_files(_: &str) -> std::io::Result<String> {
        Err(std::io::Error::other("no files here"))
    }

    /// The defaults are docs/model.md's model; every option reaches its parameter.
    #[test]
    fn options_make_the_model_they_name() {
        assert_eq!(
            ModelOptions::default().model(no_files).unwrap(),
            ModelParams::default()
        );
        let json = serde_json::json!({"u0": 6.0, "dt": 5e-5, "knee_stop": "as-printed",
            "slope": 2.9, "slope_start": 1.0, "fall_height": 0.6, "fall_thigh_angle": 1.5,
            "leg_offsets": [-0.08, -0.04]});
        let m = ModelOptions::from_json(json)
            .unwrap()
            .model(no_files)
            .unwrap();
        assert_eq!(m.oscillator.u0, 6.0);
        assert_eq!(m.timing.dt, 5e-5);
        assert_eq!(m.passive.knee_stop, KneeStop::AsPrinted);
        assert_eq!(m.terrain, Terrain::slope_from(2.9, 1.0));
        assert_eq!(m.fall.min_hip_height, 0.6);
        assert_eq!(m.fall.max_thigh_angle, Some(1.5));
        assert_eq!(m.posture.leg_offsets(&m.body), Some([-0.08, -0.04]));
        let incline = ModelOptions {
            incline: true,
            slope: -2.9,
            angles_from: InclineVertical::Gravity,
            ..Default::default()
        };
        assert_eq!(
            incline.model(no_files).unwrap().terrain,
            Terrain::incline_from(-2.9, InclineVertical::Gravity)
        );
    }

    /// Every error names the option, as each front-end writes it.
    #[test]
    fn errors_name_the_option_as_the_user_wrote_it() {
        let bad = |options: ModelOptions| options.model(no_files).unwrap_err();
        let steep = bad(ModelOptions {
            slope: 95.0,
            ..Default::default()
        });
        assert_eq!(steep.option, "slope");
        assert!(
            steep.named(Naming::Cli).starts_with("`--slope`:"),
            "{steep:?}"
        );
        assert!(steep.named(Naming::Fmu).starts_with("`slope_deg`:"));
        let dt = bad(ModelOptions {
            dt: 3e-3,
            ..Default::default()
        });
        assert_eq!(dt.named(Naming::Cli).split(':').next(), Some("`--dt`"));
        assert_eq!(dt.named(Naming::Fmu).split(':').next(), Some("`step_size`"));
        let start = bad(ModelOptions {
            slope_start: Some(f64::NAN),
            ..Default::default()
        });
        assert!(start
            .named(Naming::Member("model"))
            .starts_with("`model.slope_start`:"));
        for (options, option) in [
            (
                ModelOptions {
                    u0: f64::INFINITY,
                    ..Default::default()
                },
                "u0",
            ),
            (
                ModelOptions {
                    fall_height: -1.0,
                    ..Default::default()
                },
                "fall_height",
            ),
            (
                ModelOptions {
                    fall_thigh_angle: Some(0.0),
                    ..Default::default()
                },
                "fall_thigh_angle",
            ),
            (
                ModelOptions {
                    leg_offsets: [0.0, 2.0],
                    ..Default::default()
                },
                "leg_offsets",
            ),
            (
                ModelOptions {
                    terrain: Some("rough:0.9".into()),
                    ..Default::default()
                },
                "terrain",
            ),
            (
                ModelOptions {
                    terrain: Some("slope:60".into()),
                    ..Default::default()
                },
                "terrain",
            ),
            (
                ModelOptions {
                    terrain: Some("level".into()),
                    slope: 2.0,
                    ..Default::default()
                },
                "terrain",
            ),
            (
                ModelOptions {
                    incline: true,
                    slope_start: Some(1.0),
                    ..Default::default()
                },
                "slope_start",
            ),
            (
                ModelOptions {
                    angles_from: InclineVertical::Gravity,
                    ..Default::default()
                },
                "angles_from",
            ),
        ] {
            assert_eq!(bad(options.clone()).option, option, "{options:?}");
        }
        let left = bad(ModelOptions {
            leg_offsets: [0.0, 2.0],
            ..Default::default()
        });
        assert!(left.reason.starts_with("left leg"), "{left:?}");
    }

    /// JSON names an unknown member and a member of the wrong type.
    #[test]
    fn json_errors_name_the_member() {
        let unknown =
            ModelOptions::from_json(serde_json::json!({"u0": 5.5, "slop": 1})).unwrap_err();
        assert!(unknown.reason.contains("`slop`"), "{unknown:?}");
        assert!(unknown.reason.contains("slope_start"), "{unknown:?}");
        let typed =
            ModelOptions::from_json(serde_json::json!({"u0": 5.5, "incline": "yes"})).unwrap_err();
        assert_eq!(typed.option, "incline");
        let short = ModelOptions::from_json(serde_json::json!({"leg_offsets": [0.1]})).unwrap_err();
        assert_eq!(short.option, "leg_offsets");
        let knee = ModelOptions::from_json(serde_json::json!({"knee_stop": "hard"})).unwrap_err();
        assert_eq!(knee.option, "knee_stop");
    }

    /// The names are the fields, and every one is read back.
    #[test]
    fn option_names_are_the_fields() {
        let json = serde_json::to_value(ModelOptions::default()).unwrap();
        let fields: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        let mut names = OPTION_NAMES.to_vec();
        names.sort_unstable();
        let mut sorted = fields.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, names);
        assert_eq!(
            ModelOptions::from_json(json).unwrap(),
            ModelOptions::default()
        );
    }

    /// `of` gives back the options of a model they made, rough ground included.
    #[test]
    fn of_inverts_model() {
        for options in [
            ModelOptions::default(),
            ModelOptions {
                slope: 5.7,
                slope_start: Some(2.0),
                ..Default::default()
            },
            ModelOptions {
                slope: -2.9,
                incline: true,
                ..Default::default()
            },
            ModelOptions {
                terrain: Some("rough:0.03".into()),
                leg_offsets: [-0.08, -0.04],
                dt: 5e-5,
                ..Default::default()
            },
        ] {
            let m = options.model(no_files).unwrap();
            let back = ModelOptions::of(&m).expect("options made it");
            assert_eq!(back.model(no_files).unwrap(), m, "{options:?}");
        }
    }
}
