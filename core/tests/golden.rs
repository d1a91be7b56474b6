//! The native core against the golden θ_HT trajectory (regenerate with UPDATE_GOLDEN=1
//! after an intended change of the physics; the wasm tests compare against the same file).

use cpg_biped_core::golden::{ht_5s_trajectory, to_hex_json};

#[test]
fn native_trajectory_matches_the_golden_file() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/ht_5s.json");
    let now = to_hex_json(&ht_5s_trajectory());
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(path, &now).unwrap();
    }
    let golden = std::fs::read_to_string(path).expect("golden file (UPDATE_GOLDEN=1 writes it)");
    assert_eq!(
        now, golden,
        "the θ_HT trajectory changed; if intended, regenerate with UPDATE_GOLDEN=1"
    );
    // Sanity: it is a walk (hip x at 5 s from docs/model.md §11, to 2 cm).
    let last = ht_5s_trajectory().pop().unwrap();
    assert!((last[0] - 5.974).abs() < 0.02, "x(5 s) = {}", last[0]);
}
