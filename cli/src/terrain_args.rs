//! The terrain options shared by `simulate`, `train` and `evaluate`.

use clap::{Args, ValueEnum};
use cpg_biped_core::options::ModelOptions;
use cpg_biped_core::terrain::{InclineVertical, Terrain, DEFAULT_SLOPE_START_X};

/// `--angles-from`: the vertical an incline's angles are read from ([`InclineVertical`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AnglesFrom {
    /// The slope's normal (the default).
    SlopeNormal,
    /// Gravity's vertical, as on a real slope.
    Gravity,
}

/// `--terrain SPEC`, or `--slope DEG [--slope-start M | --incline [--angles-from
/// slope-normal|gravity]]`.
#[derive(Args, Debug, Clone)]
pub struct TerrainArgs {
    /// The terrain: level, slope:DEG[:START_M] (START_M defaults to 0.5), rough:AMP_M[:SPACING_M[:SEED]]
    /// (heights uniform in ±AMP_M every SPACING_M m from x = 0.5 m, linear between; defaults
    /// 0.3 m and seed 1; in evaluate and train each trial draws its own profile from its
    /// seed), or FILE.csv (x,height per line, m). Instead of --slope and its options.
    #[arg(
        long,
        value_name = "SPEC",
        conflicts_with_all = ["slope", "slope_start", "incline"],
        allow_hyphen_values = true
    )]
    pub terrain: Option<String>,
    /// Terrain slope in degrees (positive = up-slope).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub slope: f64,
    /// Where the slope begins, m of x (the hip starts at x = 0) [default: 0.5].
    #[arg(long, allow_negative_numbers = true)]
    pub slope_start: Option<f64>,
    /// Make the slope by tilting gravity instead: the robot starts on it and its joint angles
    /// are measured from the slope's normal (docs/ablations.md §1.2).
    #[arg(long, conflicts_with = "slope_start")]
    pub incline: bool,
    /// On an incline, what the angles the model reads (the CPG's feedback, the hip's passive
    /// damping) are measured from: the slope's normal (default) or gravity's vertical.
    #[arg(long, value_enum, value_name = "VERTICAL", requires = "incline")]
    pub angles_from: Option<AnglesFrom>,
}

impl TerrainArgs {
    /// Sets the terrain options of `o` to these.
    pub fn set(&self, o: &mut ModelOptions) {
        o.terrain = self.terrain.clone();
        o.slope = self.slope;
        o.slope_start = self.slope_start;
        o.incline = self.incline;
        o.angles_from = self.vertical();
    }

    /// The vertical an incline reads its angles from (`--angles-from`; the slope's normal
    /// by default).
    fn vertical(&self) -> InclineVertical {
        match self.angles_from {
            Some(AnglesFrom::Gravity) => InclineVertical::Gravity,
            Some(AnglesFrom::SlopeNormal) | None => InclineVertical::SlopeNormal,
        }
    }

    /// " (angles from gravity)" if so, else nothing.
    fn angles_note(&self) -> &'static str {
        match self.vertical() {
            InclineVertical::Gravity => " (angles from gravity)",
            InclineVertical::SlopeNormal => "",
        }
    }

    /// The terrain `terrain` of these options for a summary line: `--terrain`'s in words,
    /// or "5.7°", "5.7° incline" or "5.7° incline (angles from gravity)".
    pub fn slope_label(&self, terrain: &Terrain) -> String {
        if self.terrain.is_some() {
            return terrain.describe();
        }
        if self.incline {
            format!("{}° incline{}", self.slope, self.angles_note())
        } else {
            format!("{}°", self.slope)
        }
    }

    /// How a table's slopes are made, for its header.
    pub fn describe(&self) -> String {
        if self.incline {
            format!("slopes by tilted gravity (--incline){}", self.angles_note())
        } else {
            format!("slopes from x = {} m", self.start_x())
        }
    }

    /// Where a height-profile slope begins, m.
    fn start_x(&self) -> f64 {
        self.slope_start.unwrap_or(DEFAULT_SLOPE_START_X)
    }

    /// Where the slope of `terrain` begins, m; none on an incline (for JSON output).
    fn slope_start_m(&self, terrain: Option<&Terrain>) -> Option<f64> {
        match (&self.terrain, terrain) {
            (Some(_), Some(Terrain::Slope { start_x, .. })) => Some(*start_x),
            (Some(_), _) => None,
            (None, _) => (!self.incline).then_some(self.start_x()),
        }
    }

    /// Adds these options on `terrain` (the model's) to a JSON result object: `terrain` (as
    /// `--terrain` writes it), `slope_deg` and the slope's form ([`Self::add_form_to_json`]).
    pub fn add_to_json(&self, terrain: &Terrain, result: &mut serde_json::Value) {
        if let Some(members) = result.as_object_mut() {
            members.insert("slope_deg".into(), terrain.slope_degrees().into());
            members.insert("terrain".into(), terrain.describe().into());
        }
        self.add_form(Some(terrain), result);
    }

    /// Adds how the slope is made to a JSON result object: `slope_start_m` (null on an
    /// incline), `incline` and `angles_from` (the core's `InclineVertical` name, null unless
    /// on an incline).
    pub fn add_form_to_json(&self, result: &mut serde_json::Value) {
        self.add_form(None, result);
    }

    fn add_form(&self, terrain: Option<&Terrain>, result: &mut serde_json::Value) {
        if let Some(members) = result.as_object_mut() {
            members.insert("slope_start_m".into(), self.slope_start_m(terrain).into());
            members.insert("incline".into(), self.incline.into());
            let angles_from = self.incline.then(|| self.vertical());
            members.insert("angles_from".into(), serde_json::json!(angles_from));
        }
    }
}
