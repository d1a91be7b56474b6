//! The terrain options shared by `simulate`, `train` and `evaluate`.

use clap::{Args, ValueEnum};
use cpg_biped_core::terrain::{parse_terrain, InclineVertical, Terrain, DEFAULT_SLOPE_START_X};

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
        value_parser = parse_terrain_arg,
        conflicts_with_all = ["slope", "slope_start", "incline"],
        allow_hyphen_values = true
    )]
    pub terrain: Option<Terrain>,
    /// Terrain slope in degrees (positive = up-slope).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub slope: f64,
    /// Where the slope begins, m of x (the hip starts at x = 0).
    #[arg(long, default_value_t = DEFAULT_SLOPE_START_X, allow_negative_numbers = true)]
    pub slope_start: f64,
    /// Make the slope by tilting gravity instead: the robot starts on it and its joint angles
    /// are measured from the slope's normal (docs/ablations.md §1.2).
    #[arg(long, conflicts_with = "slope_start")]
    pub incline: bool,
    /// On an incline, what the angles the model reads (the CPG's feedback, the hip's passive
    /// damping) are measured from: the slope's normal (default) or gravity's vertical.
    #[arg(long, value_enum, value_name = "VERTICAL", requires = "incline")]
    pub angles_from: Option<AnglesFrom>,
}

/// `--terrain`'s parser: the core's [`parse_terrain`], reading a FILE.csv from disk.
fn parse_terrain_arg(spec: &str) -> Result<Terrain, String> {
    parse_terrain(spec, |path| std::fs::read_to_string(path))
}

impl TerrainArgs {
    /// The terrain of these options: `--terrain`'s, else level for 0°, else a slope from
    /// x = `--slope-start`, or an incline.
    pub fn terrain(&self) -> Result<Terrain, String> {
        match &self.terrain {
            Some(t) => Ok(t.clone()),
            None => self.terrain_with_slope(self.slope),
        }
    }

    /// The same with `slope_deg` in place of `--slope` (a row of a paper table).
    pub fn terrain_with_slope(&self, slope_deg: f64) -> Result<Terrain, String> {
        if !slope_deg.is_finite() {
            return Err(format!("--slope: must be finite, got {slope_deg}"));
        }
        if self.incline {
            return Ok(Terrain::incline_from(slope_deg, self.vertical()));
        }
        if !self.slope_start.is_finite() {
            return Err(format!(
                "--slope-start: must be finite, got {}",
                self.slope_start
            ));
        }
        Ok(Terrain::slope_from(slope_deg, self.slope_start))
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

    /// `--slope` for a summary line: "5.7°", "5.7° incline" or "5.7° incline (angles from
    /// gravity)".
    pub fn slope_label(&self) -> String {
        if let Some(t) = &self.terrain {
            return t.describe();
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
            format!("slopes from x = {} m", self.slope_start)
        }
    }

    /// Where the slope begins, m; none on an incline (for JSON output).
    pub fn slope_start_m(&self) -> Option<f64> {
        match &self.terrain {
            Some(Terrain::Slope { start_x, .. }) => Some(*start_x),
            Some(_) => None,
            None => (!self.incline).then_some(self.slope_start),
        }
    }

    /// Adds these options to a JSON result object: `terrain` (as `--terrain` writes it),
    /// `slope_deg` and the slope's form ([`Self::add_form_to_json`]).
    pub fn add_to_json(&self, result: &mut serde_json::Value) {
        let terrain = self.terrain().ok();
        if let Some(members) = result.as_object_mut() {
            let slope = terrain.as_ref().map_or(self.slope, Terrain::slope_degrees);
            members.insert("slope_deg".into(), slope.into());
            let described = terrain.as_ref().map(Terrain::describe);
            members.insert("terrain".into(), described.into());
        }
        self.add_form_to_json(result);
    }

    /// Adds how the slope is made to a JSON result object: `slope_start_m` (null on an
    /// incline), `incline` and `angles_from` (the core's `InclineVertical` name, null unless
    /// on an incline).
    pub fn add_form_to_json(&self, result: &mut serde_json::Value) {
        if let Some(members) = result.as_object_mut() {
            members.insert("slope_start_m".into(), self.slope_start_m().into());
            members.insert("incline".into(), self.incline.into());
            let angles_from = self.incline.then(|| self.vertical());
            members.insert("angles_from".into(), serde_json::json!(angles_from));
        }
    }
}
