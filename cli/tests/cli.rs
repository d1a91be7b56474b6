//! The `cpg-biped` binary from outside: JSON summary, CSV rows, argument errors.

use std::process::Command;

fn cpg_biped(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cpg-biped"))
        .args(args)
        .output()
        .expect("run cpg-biped")
}

#[test]
fn simulate_json_is_one_object_with_the_gait() {
    let out = cpg_biped(&["simulate", "--duration", "20", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1, "{text}");
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    for key in [
        "fell",
        "fall_time_s",
        "duration_s",
        "distance_m",
        "stride_period_s",
        "stride_length_m",
        "speed_mps",
        "mean_hip_height_m",
        "mean_cost",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    assert_eq!(v["fell"], false);
    assert!(v["fall_time_s"].is_null());
    assert!(v["distance_m"].as_f64().unwrap() > 20.0);
    let period = v["stride_period_s"].as_f64().unwrap();
    assert!((period - 1.126).abs() < 0.02, "{period}");
}

#[test]
fn simulate_reports_a_fall_uphill() {
    let out = cpg_biped(&["simulate", "--slope", "5.7", "--duration", "10", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["fell"], true);
    assert!(v["fall_time_s"].as_f64().unwrap() < 10.0);
}

#[test]
fn csv_has_one_row_per_control_step() {
    let dir = std::env::temp_dir().join(format!("cpg-biped-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let out = cpg_biped(&[
        "simulate",
        "--duration",
        "1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 101, "header + 100 control steps");
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(header.len(), 1 + 12 + 2 + 6 + 1);
    assert_eq!(header[0], "time_s");
    let last: Vec<f64> = lines[100].split(',').map(|s| s.parse().unwrap()).collect();
    assert!((last[0] - 1.0).abs() < 1e-9);
    assert!((last[1] - 1.4972).abs() < 1e-3, "x1 at 1 s = {}", last[1]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_arguments_name_the_argument_and_fail() {
    let cases: [(&[&str], &str); 6] = [
        (&["simulate", "--dt", "0.003"], "timing.dt"),
        (&["simulate", "--theta", "1,2,3"], "--theta"),
        (&["simulate", "--theta", "1,2,3,4,5,6,7,x"], "theta_8"),
        (&["simulate", "--variance", "-1"], "theta_9"),
        (&["simulate", "--duration", "-2"], "--duration"),
        (&["simulate", "--knee-stop", "soft"], "--knee-stop"),
    ];
    for (args, needle) in cases {
        let out = cpg_biped(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle),
            "{args:?}: `{err}` does not name {needle}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}
