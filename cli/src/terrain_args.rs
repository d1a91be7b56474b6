//! The terrain options shared by `simulate`, `train` and `evaluate`.

use clap::{Args, ValueEnum};
use cpg_biped_core::terrain::{InclineVertical, Terrain, DEFAULT_SLOPE_START_X};

/// `--angles-from`: the vertical an incline's angles are read from ([`InclineVertical`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AnglesFrom {
    /// The slope's normal (the default).
    SlopeNormal,
    /// Gravity's vertical, as on a real slope.
    Gravity,
}

/// `--slope DEG [--slope-start M | --incline [--angles-from slope-normal|gravity]]`.
#[derive(Args, Debug, Clone, Copy)]
pub struct TerrainArgs {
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

impl TerrainArgs {
    /// The terrain of these options: level for 0°, else a slope from x = `--slope-start`, or
    /// an incline.
    pub fn terrain(&self) -> Result<Terrain, String> {
        self.terrain_with_slope(self.slope)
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
        (!self.incline).then_some(self.slope_start)
    }

    /// Adds these options to a JSON result object: `slope_deg` and the slope's form
    /// ([`Self::add_form_to_json`]).
    pub fn add_to_json(&self, result: &mut serde_json::Value) {
        if let Some(members) = result.as_object_mut() {
            members.insert("slope_deg".into(), self.slope.into());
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
