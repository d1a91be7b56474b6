//! A terrain written as text, as every front-end takes it (the CLI's `--terrain`, the page's
//! terrain, Python's `terrain=`): `level`, `slope:DEG[:START_M]`,
//! `rough:AMP_M[:SPACING_M[:SEED]]` or `FILE.csv` (x, height per line, m).

use super::rough::{RoughGround, RoughSpec, DEFAULT_ROUGH_SEED, DEFAULT_ROUGH_SPACING};
use super::{Terrain, DEFAULT_SLOPE_START_X};

/// The forms a terrain may be written in, for help texts.
pub const TERRAIN_SPEC_FORMS: &str =
    "level, slope:DEG[:START_M], rough:AMP_M[:SPACING_M[:SEED]] or FILE.csv";

/// The terrain `spec` describes; `read` gives the text of a `FILE.csv` (the front-end's I/O).
/// Errors say what is wrong with which part, for the caller to prefix with the argument's
/// name.
pub fn parse_terrain(
    spec: &str,
    read: impl FnOnce(&str) -> std::io::Result<String>,
) -> Result<Terrain, String> {
    let spec = spec.trim();
    if spec.to_ascii_lowercase().ends_with(".csv") {
        let text = read(spec).map_err(|e| format!("cannot read {spec}: {e}"))?;
        return profile_from_csv(&text).map_err(|e| format!("{spec}: {e}"));
    }
    let mut parts = spec.split(':');
    let kind = parts.next().unwrap_or_default();
    let args: Vec<&str> = parts.collect();
    let terrain = match kind {
        "level" => {
            at_most(spec, &args, 0)?;
            Terrain::Level
        }
        "slope" => {
            at_most(spec, &args, 2)?;
            let degrees = number(args.first(), "DEG", "degrees")?;
            let start = match args.get(1) {
                Some(s) => number(Some(s), "START_M", "m of x")?,
                None => DEFAULT_SLOPE_START_X,
            };
            Terrain::slope_from(degrees, start)
        }
        "rough" => {
            at_most(spec, &args, 3)?;
            let amplitude = number(args.first(), "AMP_M", "m")?;
            let spacing = match args.get(1) {
                Some(s) => number(Some(s), "SPACING_M", "m")?,
                None => DEFAULT_ROUGH_SPACING,
            };
            let seed = match args.get(2) {
                Some(s) => s
                    .trim()
                    .parse::<u64>()
                    .map_err(|_| format!("SEED: expected a whole number from 0, got `{s}`"))?,
                None => DEFAULT_ROUGH_SEED,
            };
            let spec = RoughSpec {
                amplitude,
                spacing,
                seed,
            };
            Terrain::Rough(RoughGround::new(spec).map_err(|e| spec_error(e, "terrain"))?)
        }
        other => {
            return Err(format!(
                "unknown terrain `{other}`: expected {TERRAIN_SPEC_FORMS}"
            ))
        }
    };
    terrain
        .validate("terrain")
        .map_err(|e| spec_error(e, "terrain"))?;
    Ok(terrain)
}

/// A core error about `{field}.x` as the spec's own words: "AMP_M: must lie in …".
fn spec_error(e: crate::Error, field: &str) -> String {
    match e {
        crate::Error::InvalidParameter { field: f, reason } => {
            let part = match f.strip_prefix(field).unwrap_or(&f) {
                ".amplitude" => "AMP_M",
                ".spacing" => "SPACING_M",
                ".degrees" => "DEG",
                ".start_x" => "START_M",
                other => other.trim_start_matches('.'),
            };
            format!("{part}: {reason}")
        }
        other => other.to_string(),
    }
}

fn at_most(spec: &str, args: &[&str], n: usize) -> Result<(), String> {
    if args.len() > n {
        return Err(format!(
            "`{spec}` has {} values after the kind, at most {n} (expected {TERRAIN_SPEC_FORMS})",
            args.len()
        ));
    }
    Ok(())
}

fn number(text: Option<&&str>, name: &str, unit: &str) -> Result<f64, String> {
    let text = text.ok_or_else(|| format!("{name}: missing (expected {TERRAIN_SPEC_FORMS})"))?;
    let x: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{name}: expected a number of {unit}, got `{text}`"))?;
    if !x.is_finite() {
        return Err(format!("{name}: must be finite, got {x}"));
    }
    Ok(x)
}

/// A [`Terrain::Profile`] from CSV text: one `x,height` pair per line, m, x strictly
/// increasing; blank lines, lines starting with `#` and a first line that is not numbers (a
/// header) are skipped. Errors name the line.
pub fn profile_from_csv(text: &str) -> Result<Terrain, String> {
    let mut points = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed = match fields[..] {
            [x, y] => x.parse::<f64>().ok().zip(y.parse::<f64>().ok()),
            _ => None,
        };
        let Some((x, y)) = parsed else {
            if points.is_empty() && i == 0 {
                continue; // a header
            }
            return Err(format!(
                "line {}: expected `x,height` (two numbers, m), got `{line}`",
                i + 1
            ));
        };
        if !x.is_finite() || !y.is_finite() {
            return Err(format!("line {}: must be finite, got `{line}`", i + 1));
        }
        if let Some(&(previous, _)) = points.last() {
            if x <= previous {
                return Err(format!(
                    "line {}: x must increase strictly, got {x} after {previous}",
                    i + 1
                ));
            }
        }
        points.push((x, y));
    }
    if points.is_empty() {
        return Err("no `x,height` lines".into());
    }
    Ok(Terrain::Profile { points })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(spec: &str) -> Result<Terrain, String> {
        parse_terrain(spec, |_| Err(std::io::ErrorKind::NotFound.into()))
    }

    #[test]
    fn every_form_parses_with_its_defaults() {
        assert_eq!(parse("level").unwrap(), Terrain::Level);
        assert_eq!(parse("slope:5.7").unwrap(), Terrain::slope(5.7));
        assert_eq!(
            parse("slope:-2.9:1.5").unwrap(),
            Terrain::slope_from(-2.9, 1.5)
        );
        assert_eq!(parse("slope:0").unwrap(), Terrain::Level);
        let Terrain::Rough(r) = parse("rough:0.03").unwrap() else {
            panic!("rough")
        };
        assert_eq!(
            r.spec(),
            RoughSpec {
                amplitude: 0.03,
                spacing: 0.3,
                seed: 1
            }
        );
        let Terrain::Rough(r) = parse("rough:0.02:0.5:9").unwrap() else {
            panic!("rough")
        };
        assert_eq!((r.spec().spacing, r.spec().seed), (0.5, 9));
        let csv = parse_terrain("steps.csv", |path| {
            assert_eq!(path, "steps.csv");
            Ok("x,height\n0,0\n1, 0.05\n# a note\n\n2,0.05\n".into())
        })
        .unwrap();
        assert_eq!(
            csv,
            Terrain::Profile {
                points: vec![(0.0, 0.0), (1.0, 0.05), (2.0, 0.05)]
            }
        );
    }

    #[test]
    fn bad_specs_say_which_part_is_wrong() {
        for (spec, says) in [
            ("hills", "unknown terrain `hills`"),
            ("slope", "DEG: missing"),
            ("slope:abc", "DEG: expected a number of degrees, got `abc`"),
            ("slope:95", "DEG: must lie strictly between -45 and 45"),
            ("slope:nan", "DEG: must be finite"),
            ("slope:5:1:2", "at most 2"),
            ("rough:-0.01", "AMP_M: must lie in [0, 0.5] m"),
            ("rough:0.01:0", "SPACING_M: must lie in"),
            ("rough:0.01:0.3:-1", "SEED: expected a whole number"),
            ("level:1", "at most 0"),
            ("gone.csv", "cannot read gone.csv"),
        ] {
            let e = parse(spec).unwrap_err();
            assert!(e.contains(says), "{spec}: {e}");
        }
        for (text, says) in [
            ("0,0\n1\n", "line 2: expected `x,height`"),
            ("0,0\n0,1\n", "line 2: x must increase strictly"),
            ("0,0\n1,inf\n", "line 2: must be finite"),
            ("# nothing\n", "no `x,height` lines"),
        ] {
            let e = profile_from_csv(text).unwrap_err();
            assert!(e.contains(says), "{text:?}: {e}");
        }
    }
}
