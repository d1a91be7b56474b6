//! The terrain options shared by `simulate`, `train` and `evaluate`.

use cpg_biped_core::terrain::Terrain;

/// The terrain of `--slope DEG --slope-start M`: level for 0°, else a slope from x = M.
pub fn slope_terrain(slope_deg: f64, slope_start_m: f64) -> Result<Terrain, String> {
    if !slope_deg.is_finite() {
        return Err(format!("--slope: must be finite, got {slope_deg}"));
    }
    if !slope_start_m.is_finite() {
        return Err(format!(
            "--slope-start: must be finite, got {slope_start_m}"
        ));
    }
    Ok(Terrain::slope_from(slope_deg, slope_start_m))
}
