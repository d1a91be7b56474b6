//! docs/model.md §13 lists every parameter of `ModelParams` and every constant of
//! `core/src/params.rs`, and nothing else: a field added to one and not the other fails here.

use cpg_biped_core::{ModelParams, Terrain};
use serde_json::Value;
use std::collections::BTreeSet;

/// The dotted paths of a serialised value's leaves (`body.thigh_mass`).
fn leaves(prefix: &str, value: &Value, out: &mut BTreeSet<String>) {
    match value {
        Value::Object(map) => {
            for (key, v) in map {
                let path = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                leaves(&path, v, out);
            }
        }
        _ => {
            out.insert(prefix.to_string());
        }
    }
}

/// Every parameter path, over each terrain kind and with the optional thigh limit set.
fn model_paths() -> BTreeSet<String> {
    let terrains = [
        Terrain::Level,
        Terrain::slope(5.7),
        Terrain::Profile {
            points: vec![(0.0, 0.0), (1.0, 0.1)],
        },
        Terrain::incline(5.7),
        cpg_biped_core::terrain::parse_terrain("rough:0.03", |_| unreachable!()).unwrap(),
    ];
    let mut paths = BTreeSet::new();
    for terrain in terrains {
        let mut model = ModelParams {
            terrain,
            ..ModelParams::default()
        };
        model.fall.max_thigh_angle = Some(1.5);
        leaves("", &serde_json::to_value(&model).unwrap(), &mut paths);
    }
    paths
}

/// The `pub const` names of params.rs.
fn params_constants() -> BTreeSet<String> {
    let source = include_str!("../src/params.rs");
    source
        .lines()
        .filter_map(|line| line.trim().strip_prefix("pub const "))
        .map(|rest| rest.split(':').next().unwrap().trim().to_string())
        .collect()
}

/// The first-column names of the table in docs/model.md §13.
fn documented() -> BTreeSet<String> {
    let doc = include_str!("../../docs/model.md");
    let section = doc
        .split("\n## 13. ")
        .nth(1)
        .expect("docs/model.md has a section 13");
    section
        .lines()
        .filter_map(|line| line.strip_prefix("| `"))
        .map(|rest| rest.split('`').next().unwrap().to_string())
        .collect()
}

#[test]
fn the_parameter_index_lists_every_parameter_and_constant() {
    let mut code = model_paths();
    code.extend(params_constants());
    let doc = documented();
    let missing: Vec<_> = code.difference(&doc).collect();
    let extra: Vec<_> = doc.difference(&code).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "docs/model.md §13 lacks {missing:?} and lists {extra:?}, which the code does not have"
    );
    assert!(code.len() > 40, "{code:?}");
}
