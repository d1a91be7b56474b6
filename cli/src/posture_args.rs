//! The initial-posture option shared by `simulate`, `train` and `evaluate`.

use cpg_biped_core::params::check_leg_offset;
use cpg_biped_core::ModelParams;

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

/// Turns the legs of `model`'s posture by `offsets` (see [`parse_leg_offsets`]); errors name
/// `--leg-offsets`.
pub fn offset_legs(model: &mut ModelParams, offsets: Option<[f64; 2]>) -> Result<(), String> {
    if let Some(offsets) = offsets {
        model.posture = model
            .posture
            .with_leg_offsets(offsets, FIELDS, &model.body)
            .map_err(|e| format!("--leg-offsets: {e}"))?;
    }
    Ok(())
}
