//! The model options besides the terrain, shared by `simulate`, `train`, `evaluate`,
//! `robustness` and `stability`: `--u0`, `--leg-offsets`, `--dt`, `--knee-stop`,
//! `--fall-height` and `--fall-thigh-angle`. They fill the core's [`ModelOptions`], which
//! makes and checks the model; errors name the flag ([`Naming::Cli`]).

use crate::terrain_args::TerrainArgs;
use clap::Args;
use cpg_biped_core::options::{ModelOptions, Naming};
use cpg_biped_core::params::{
    check_leg_offset, FallParams, OscillatorParams, PassiveParams, TimingParams,
};
use cpg_biped_core::theta_file::{same_model, with_test_of};
use cpg_biped_core::{KneeStop, ModelParams};

/// `--u0 U0 [--leg-offsets DR,DL] --dt DT --knee-stop S --fall-height H [--fall-thigh-angle A]`.
#[derive(Args, Debug, Clone, Copy)]
pub struct ModelArgs {
    /// Tonic drive u0 of the oscillators, the gait's speed parameter (docs/model.md §4).
    #[arg(long, default_value_t = OscillatorParams::default().u0, allow_negative_numbers = true)]
    pub u0: f64,
    /// Turn the initial posture's right (front) and left (rear) legs by DR,DL rad, each leg
    /// straight, the hip moved to keep the lower ankle's clearance (docs/results.md §2.2).
    #[arg(long, value_name = "DR,DL", value_parser = parse_leg_offsets, allow_hyphen_values = true)]
    pub leg_offsets: Option<[f64; 2]>,
    /// RK4 step, s; must divide the 0.01 s control interval (docs/model.md §7).
    #[arg(long, default_value_t = TimingParams::default().dt, allow_negative_numbers = true)]
    pub dt: f64,
    /// Knee stop variant: smooth or as-printed (docs/model.md §2; as-printed needs
    /// `--dt 1e-5`).
    #[arg(long, default_value_t = PassiveParams::default().knee_stop)]
    pub knee_stop: KneeStop,
    /// A fall: the hip below this height above the terrain, m (docs/model.md §8).
    #[arg(long, value_name = "M", default_value_t = FallParams::default().min_hip_height, allow_negative_numbers = true)]
    pub fall_height: f64,
    /// A fall also: either thigh turned further than this from the vertical, rad (off by
    /// default, as in docs/model.md §8). π/2 is a horizontal thigh; walking thighs reach
    /// 1.1–1.33 rad. It stops counting legs that windmill round a held-up hip as walking
    /// (docs/ablations.md §5.13).
    #[arg(long, value_name = "RAD", allow_negative_numbers = true)]
    pub fall_thigh_angle: Option<f64>,
}

impl ModelArgs {
    /// These options, and `terrain`'s if given (else level ground), as the core's.
    pub fn options(&self, terrain: Option<&TerrainArgs>) -> ModelOptions {
        let mut o = ModelOptions {
            u0: self.u0,
            leg_offsets: self.leg_offsets.unwrap_or_default(),
            dt: self.dt,
            knee_stop: self.knee_stop,
            fall_height: self.fall_height,
            fall_thigh_angle: self.fall_thigh_angle,
            ..ModelOptions::default()
        };
        if let Some(terrain) = terrain {
            terrain.set(&mut o);
        }
        o
    }

    /// The model of these options on `terrain`'s ground (level ground if none); errors
    /// name the flag.
    pub fn model(&self, terrain: Option<&TerrainArgs>) -> Result<ModelParams, String> {
        model_of(&self.options(terrain))
    }

    /// These options for a human header: `u0 5.5, dt 0.0001 s, smooth knee stop, fall below
    /// 0.7 m` (and `or a thigh past 1.5708 rad` when set).
    pub fn describe(&self) -> String {
        let legs = match self.leg_offsets {
            Some([dr, dl]) => format!(", legs turned by {dr},{dl} rad"),
            None => String::new(),
        };
        let thigh = match self.fall_thigh_angle {
            Some(angle) => format!(" or a thigh past {angle} rad"),
            None => String::new(),
        };
        format!(
            "u0 {}, dt {} s, {} knee stop, fall below {} m{thigh}{legs}",
            self.u0, self.dt, self.knee_stop, self.fall_height
        )
    }

    /// Adds these options to a JSON result object: `u0`, `leg_offsets_rad` (null for
    /// Taga's posture), `dt_s`, `knee_stop`, `fall_height_m` and `fall_thigh_angle_rad`
    /// (null when off).
    pub fn add_to_json(&self, result: &mut serde_json::Value) {
        if let Some(members) = result.as_object_mut() {
            members.insert("u0".into(), self.u0.into());
            members.insert(
                "leg_offsets_rad".into(),
                serde_json::json!(self.leg_offsets),
            );
            members.insert("dt_s".into(), self.dt.into());
            members.insert("knee_stop".into(), self.knee_stop.to_string().into());
            members.insert("fall_height_m".into(), self.fall_height.into());
            members.insert(
                "fall_thigh_angle_rad".into(),
                serde_json::json!(self.fall_thigh_angle),
            );
        }
    }
}

/// The model of `options`, a terrain FILE.csv read from disk; errors name the flag.
pub fn model_of(options: &ModelOptions) -> Result<ModelParams, String> {
    options
        .model(|path| std::fs::read_to_string(path))
        .map_err(|e| e.named(Naming::Cli))
}

/// How errors name the two numbers of `--leg-offsets`.
const FIELDS: [&str; 2] = ["DR (right leg)", "DL (left leg)"];

/// `--leg-offsets DR,DL`: rad added to the right (front) and left (rear) leg angles of
/// Taga's initial posture, each leg straight; the hip moves so that the lower ankle
/// keeps its clearance above the ground (`PostureParams::with_leg_offsets`).
pub fn parse_leg_offsets(text: &str) -> Result<[f64; 2], String> {
    let values: Vec<&str> = text.split(',').collect();
    let [dr, dl] = values[..] else {
        return Err(format!("expected two numbers DR,DL in rad, got `{text}`"));
    };
    let parse = |v: &str, which: &str| {
        let x = v
            .trim()
            .parse::<f64>()
            .map_err(|_| format!("{which}: expected a number of rad, got `{v}`"))?;
        check_leg_offset(which, x).map_err(|e| e.to_string())?;
        Ok::<f64, String>(x)
    };
    Ok([parse(dr, FIELDS[0])?, parse(dl, FIELDS[1])?])
}

/// Checks that `here`, the model a command builds from its options, is the model `trained`
/// that a θ file (named by `source`, as `--theta FILE`) was trained or tested in, the
/// terrain and the initial perturbation aside: those are the test's own. The error names the
/// options that would make them equal, `--file-model` if the command `offers_file_model`, and
/// `--other-model`, which lets the command go on in its own model; with `other_model` (that
/// option given), a difference is a note on stderr.
pub fn check_trained_model(
    source: &str,
    trained: &ModelParams,
    here: &ModelParams,
    other_model: bool,
    offers_file_model: bool,
) -> Result<(), String> {
    if same_model(trained, here) {
        return Ok(());
    }
    let trained = with_test_of(trained, here);
    let differences = ModelDifferences::between(&trained, here);
    if other_model {
        crate::output::note(format_args!(
            "note: {source} is from another model: this command's {differences}; --other-model uses this command's"
        ));
        return Ok(());
    }
    let remedy = match (differences.unset.is_empty(), offers_file_model) {
        (true, true) => "give those options, --file-model to use the file's model, or --other-model to use this command's",
        (true, false) => "give those options, or --other-model to use this command's model",
        (false, true) => "give --file-model to use the file's model, or --other-model to use this command's",
        (false, false) => "give --other-model to use this command's model",
    };
    Err(format!(
        "{source} is from another model: this command's {differences}; {remedy}"
    ))
}

/// Which model a command runs a θ file in, when the file is from another: the flags of
/// `evaluate`, `simulate`, `robustness` and `stability`.
#[derive(Args, Debug, Clone, Copy)]
pub struct FileModelArgs {
    /// Use a θ file's θ in this command's model even where the file is from another (a
    /// checkpoint's, best.json's or tested.json's model, or with `evaluate --along` the
    /// run's). Without it that is refused, naming the options that give the file's model; the
    /// terrain and --perturbation are the command's own and never compared.
    #[arg(long)]
    pub other_model: bool,
    /// Use the θ file's own model (e.g. the constants a CPG search found), with this
    /// command's terrain and perturbation.
    #[arg(long, conflicts_with = "other_model")]
    pub file_model: bool,
}

impl FileModelArgs {
    /// The model a command runs a θ file (`--theta SPEC`) in: `here`, the command's own,
    /// checked against the file's ([`check_trained_model`]), or with `--file-model` the
    /// file's ([`file_model`]).
    pub fn model_for(
        self,
        spec: &str,
        file: &crate::files::ThetaFile,
        here: ModelParams,
    ) -> Result<ModelParams, String> {
        let source = format!("--theta {spec}");
        if self.file_model {
            return file_model(&source, file.model.as_ref(), &here);
        }
        if let Some(trained) = &file.model {
            check_trained_model(&source, trained, &here, self.other_model, true)?;
        }
        Ok(here)
    }
}

/// `--file-model`: the θ file's own model (a CPG search's constants included) with this
/// command's terrain and perturbation; an error if the file has none.
pub fn file_model(
    source: &str,
    file: Option<&ModelParams>,
    here: &ModelParams,
) -> Result<ModelParams, String> {
    let file = file.ok_or_else(|| format!("--file-model: {source} holds no model"))?;
    let m = with_test_of(file, here);
    m.validate()
        .map_err(|e| format!("--file-model: {source}: {e}"))?;
    Ok(m)
}

/// How a θ file's model differs from a command's: the `ModelArgs` it would take, and
/// the sections that no option sets.
struct ModelDifferences {
    give: Vec<String>,
    leave_out: Vec<&'static str>,
    unset: Vec<&'static str>,
}

/// "with --u0 6 --leg-offsets=-0.08,-0.04, without --fall-thigh-angle, with another body,
/// which no option sets".
impl std::fmt::Display for ModelDifferences {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let mut parts = Vec::new();
        if !self.give.is_empty() {
            parts.push(format!("with {}", self.give.join(" ")));
        }
        if !self.leave_out.is_empty() {
            parts.push(format!("without {}", self.leave_out.join(" and ")));
        }
        if !self.unset.is_empty() {
            parts.push(format!(
                "with another {}, which no option sets",
                self.unset.join(" and ")
            ));
        }
        write!(f, "{}", parts.join(", "))
    }
}

impl ModelDifferences {
    /// What makes `trained` differ from `here`.
    fn between(trained: &ModelParams, here: &ModelParams) -> Self {
        let mut give = Vec::new();
        let mut leave_out = Vec::new();
        let options = [
            ("--u0", trained.oscillator.u0, here.oscillator.u0),
            ("--dt", trained.timing.dt, here.timing.dt),
            (
                "--fall-height",
                trained.fall.min_hip_height,
                here.fall.min_hip_height,
            ),
        ];
        for (option, trained, here) in options {
            if trained != here {
                give.push(format!("{option} {trained}"));
            }
        }
        if trained.passive.knee_stop != here.passive.knee_stop {
            give.push(format!("--knee-stop {}", trained.passive.knee_stop));
        }
        if trained.fall.max_thigh_angle != here.fall.max_thigh_angle {
            match trained.fall.max_thigh_angle {
                Some(angle) => give.push(format!("--fall-thigh-angle {angle}")),
                None => leave_out.push("--fall-thigh-angle"),
            }
        }
        // `here` with what the options set taken from `trained`: the rest differs unset.
        let mut settable = here.clone();
        settable.oscillator.u0 = trained.oscillator.u0;
        settable.timing.dt = trained.timing.dt;
        settable.passive.knee_stop = trained.passive.knee_stop;
        settable.fall.min_hip_height = trained.fall.min_hip_height;
        settable.fall.max_thigh_angle = trained.fall.max_thigh_angle;
        if trained.posture != here.posture {
            if let Some(offsets) = trained.posture.leg_offsets(&ModelParams::default().body) {
                match offsets {
                    [0.0, 0.0] => leave_out.push("--leg-offsets"),
                    [dr, dl] => give.push(format!("--leg-offsets={dr},{dl}")),
                }
                settable.posture = trained.posture;
            }
        }
        let sections = [
            ("body", settable.body != trained.body),
            ("passive elements", settable.passive != trained.passive),
            ("ground", settable.ground != trained.ground),
            ("CPG", settable.oscillator != trained.oscillator),
            ("torque gains", settable.torque != trained.torque),
            ("timing", settable.timing != trained.timing),
            ("initial posture", settable.posture != trained.posture),
            ("fall", settable.fall != trained.fall),
        ];
        let unset = sections
            .iter()
            .filter(|(_, differs)| *differs)
            .map(|(name, _)| *name)
            .collect();
        Self {
            give,
            leave_out,
            unset,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model differs by the options that make it, or by a section no option sets.
    #[test]
    fn differences_name_the_options_or_the_unset_section() {
        let taga = ModelParams::default();
        let mut turned = taga.clone();
        turned.posture = turned
            .posture
            .with_leg_offsets([-0.08, -0.04], ["r", "l"], &taga.body)
            .unwrap();
        turned.fall.max_thigh_angle = Some(1.5);
        let between = |trained: &ModelParams, here: &ModelParams| {
            ModelDifferences::between(trained, here).to_string()
        };
        assert_eq!(
            between(&turned, &taga),
            "with --fall-thigh-angle 1.5 --leg-offsets=-0.08,-0.04"
        );
        assert_eq!(
            between(&taga, &turned),
            "without --fall-thigh-angle and --leg-offsets"
        );
        let mut moved = taga.clone();
        moved.posture.hip_x = 0.5;
        moved.body.thigh_mass *= 2.0;
        assert_eq!(
            between(&moved, &taga),
            "with another body and initial posture, which no option sets"
        );
    }
}
