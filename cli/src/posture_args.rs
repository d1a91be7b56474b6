//! The initial-posture option shared by `simulate`, `train` and `evaluate`.

use cpg_biped_core::ModelParams;

/// `--leg-offsets DR,DL`: rad added to the right (front) and left (rear) leg angles of
/// MODEL.md's initial posture, each leg straight; the hip moves so that the lower ankle
/// keeps its clearance above the ground.
pub fn parse_leg_offsets(text: &str) -> Result<[f64; 2], String> {
    let values: Vec<&str> = text.split(',').collect();
    let [dr, dl] = values[..] else {
        return Err(format!("expected two numbers DR,DL in rad, got `{text}`"));
    };
    let parse = |v: &str, which: &str| match v.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x.abs() < 0.5 => Ok(x),
        _ => Err(format!(
            "{which} must be a number of rad within ±0.5, got `{v}`"
        )),
    };
    Ok([parse(dr, "DR (right leg)")?, parse(dl, "DL (left leg)")?])
}

/// Turns the legs of `model`'s posture by `offsets` (see [`parse_leg_offsets`]).
pub fn offset_legs(model: &mut ModelParams, offsets: Option<[f64; 2]>) {
    if let Some([dr, dl]) = offsets {
        let p = model.posture;
        model.posture =
            p.with_leg_angles(p.right_leg_angle + dr, p.left_leg_angle + dl, &model.body);
    }
}
