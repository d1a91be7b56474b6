//! The packaged cpg_biped.fmu loaded with rust-fmi's importer (and, for calls the importer
//! cannot make, with fmi-sys's raw binding).

use cpg_biped::fmi2_xml::MODEL_IDENTIFIER;
use cpg_biped::package::{write_fmu, Platform};
use cpg_biped_core::{Control, ModelParams, Simulation, ThetaPreset};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};
use fmi_sys::fmi2 as sys;
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

/// Log messages that reached the master's logger (via fmi-sys's C logger → `log`).
static MESSAGES: Mutex<Vec<String>> = Mutex::new(Vec::new());

struct Capture;
impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        MESSAGES.lock().unwrap().push(format!("{}", r.args()));
    }
    fn flush(&self) {}
}

fn logged(needle: &str) -> bool {
    MESSAGES.lock().unwrap().iter().any(|m| m.contains(needle))
}

/// Packs target/<profile>/libcpg_biped.so into a fresh FMU once per test run.
fn fmu_path() -> &'static PathBuf {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let _ = log::set_logger(&Capture).map(|()| log::set_max_level(log::LevelFilter::Trace));
        let exe = std::env::current_exe().unwrap();
        let profile_dir = exe.parent().unwrap().parent().unwrap();
        let so =
            std::fs::read(profile_dir.join("libcpg_biped.so")).expect("cdylib built by cargo test");
        let dir = std::env::temp_dir().join(format!("cpg-biped-fmu-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("cpg_biped.fmu");
        write_fmu(&[(Platform::Linux64, so)], &path).unwrap();
        path
    })
}

fn import() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(fmu_path()).expect("import the FMU")
}

fn vr(imp: &Fmi2Import, name: &str) -> u32 {
    imp.model_description()
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn started(imp: &Fmi2Import, name: &str, theta: Option<[f64; 8]>) -> InstanceCS {
    let mut inst = imp.instantiate_cs(name, false, true).expect("instantiate");
    inst.setup_experiment(None, 0.0, Some(20.0)).unwrap();
    if let Some(t) = theta {
        let vrs: Vec<u32> = (1..=8).map(|i| vr(imp, &format!("theta_{i}"))).collect();
        inst.set_real(&vrs, &t).unwrap();
    }
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

fn real(inst: &mut InstanceCS, vr: u32) -> f64 {
    let mut v = [0.0];
    inst.get_real(&[vr], &mut v).unwrap();
    v[0]
}

/// Steps `n` communication steps of 0.01 s from `t0`, returning hip x after each.
fn run(inst: &mut InstanceCS, x1: u32, t0: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            inst.do_step(t0 + i as f64 * 0.01, 0.01, true)
                .expect("step");
            real(inst, x1)
        })
        .collect()
}

#[test]
fn theta_ht_walks_20_s_exactly_as_the_core() {
    let imp = import();
    let (x1, fallen) = (vr(&imp, "x1"), vr(&imp, "fallen"));
    let mut inst = started(&imp, "walk", None);
    let xs = run(&mut inst, x1, 0.0, 2000);
    let mut f = [0];
    inst.get_boolean(&[fallen], &mut f).unwrap();
    assert_eq!(f[0], 0, "fell");
    assert!(xs[1999] > 20.0, "hip x {}", xs[1999]);
    // The FMU is the core: the same trajectory bit for bit.
    let mut sim = Simulation::new(ModelParams::default(), 0).unwrap();
    let c = Control::StochasticWithOffset(ThetaPreset::Ht.theta(0.0), [0.0; 6]);
    for _ in 0..2000 {
        sim.step(&c).unwrap();
    }
    assert_eq!(xs[1999].to_bits(), sim.state().x[0].to_bits());
    inst.terminate().unwrap();
}

#[test]
fn every_paper_theta_walks_20_s() {
    let imp = import();
    let x1 = vr(&imp, "x1");
    for p in [
        ThetaPreset::Ht,
        ThetaPreset::Rl,
        ThetaPreset::RlFlat,
        ThetaPreset::RlSlope,
    ] {
        let mut inst = started(&imp, p.name(), Some(p.weights()));
        let xs = run(&mut inst, x1, 0.0, 2000);
        assert!(xs[1999] > 20.0, "{p:?} reached {} m", xs[1999]);
    }
}

#[test]
fn fmu_state_round_trips_bit_identically() {
    let imp = import();
    let x1 = vr(&imp, "x1");
    let mut inst = started(&imp, "state", None);
    run(&mut inst, x1, 0.0, 200);
    let state = inst.get_fmu_state().unwrap();
    let reference = run(&mut inst, x1, 2.0, 300);
    let bytes = inst.serialize_fmu_state(&state).unwrap();

    inst.set_fmu_state(&state).ok().unwrap();
    assert_eq!(run(&mut inst, x1, 2.0, 300), reference);

    let restored = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&restored).ok().unwrap();
    assert_eq!(run(&mut inst, x1, 2.0, 300), reference);

    // Another instance continues from the serialized bytes just the same.
    let mut other = started(&imp, "other", None);
    let s = other.deserialize_fmu_state(&bytes).unwrap();
    other.set_fmu_state(&s).ok().unwrap();
    assert_eq!(run(&mut other, x1, 2.0, 300), reference);

    // Foreign, truncated and corrupted buffers are rejected.
    assert!(inst
        .deserialize_fmu_state(b"definitely not a state")
        .is_err());
    assert!(inst
        .deserialize_fmu_state(&bytes[..bytes.len() / 2])
        .is_err());
    let mut flipped = bytes.clone();
    flipped[20] ^= 0x55;
    assert!(inst.deserialize_fmu_state(&flipped).is_err());
    assert!(logged("FMU state"));
}

#[test]
fn reset_and_rerun_give_identical_results() {
    let imp = import();
    let (x1, t1) = (vr(&imp, "x1"), vr(&imp, "theta_1"));
    let mut inst = started(&imp, "reset", None);
    let first = run(&mut inst, x1, 0.0, 300);
    // Reset from step mode, and after terminate; parameters return to their start values.
    for terminate in [false, true] {
        if terminate {
            inst.terminate().unwrap();
        }
        inst.reset().unwrap();
        inst.set_real(&[t1], &[1.5]).unwrap();
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        assert_eq!(run(&mut inst, x1, 0.0, 300), first);
    }
    // Reset in initialization mode works too.
    inst.reset().unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.reset().unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(run(&mut inst, x1, 0.0, 300), first);
}

#[test]
fn instances_in_two_threads_match_one() {
    let single = {
        let imp = import();
        let x1 = vr(&imp, "x1");
        let mut inst = started(&imp, "single", None);
        run(&mut inst, x1, 0.0, 500)
    };
    let threads: Vec<_> = (0..2)
        .map(|k| {
            std::thread::spawn(move || {
                let imp = import();
                let x1 = vr(&imp, "x1");
                let mut a = started(&imp, &format!("a{k}"), None);
                let mut b = started(&imp, &format!("b{k}"), None);
                let mut xa = Vec::new();
                let mut xb = Vec::new();
                for i in 0..500 {
                    let t = i as f64 * 0.01;
                    a.do_step(t, 0.01, true).unwrap();
                    b.do_step(t, 0.01, true).unwrap();
                    xa.push(real(&mut a, x1));
                    xb.push(real(&mut b, x1));
                }
                (xa, xb)
            })
        })
        .collect();
    for t in threads {
        let (xa, xb) = t.join().unwrap();
        assert_eq!(xa, single);
        assert_eq!(xb, single);
    }
}

#[test]
fn stop_on_fall_discards_and_reports_termination() {
    let imp = import();
    let slope = vr(&imp, "slope_deg");
    let mut inst = imp.instantiate_cs("slope", false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.set_real(&[slope], &[5.7]).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut t = 0.0;
    let mut discarded = false;
    for _ in 0..1000 {
        match inst.do_step(t, 0.01, true) {
            Ok(_) => t += 0.01,
            Err(_) => {
                discarded = true;
                break;
            }
        }
    }
    assert!(discarded, "no discard on a 5.7° up-slope");
    assert!(inst.terminated().unwrap());
    let last = inst.last_successful_time().unwrap();
    assert!(last > 0.5 && last < 10.0, "{last}");
    assert!(logged("fell"));
    // Only terminate or reset are meaningful now; another step is an error.
    assert!(inst.do_step(last, 0.01, true).is_err());
    // Reset from the failed-step state starts over (slope back to its start value 0).
    inst.reset().unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let x1 = vr(&imp, "x1");
    let xs = run(&mut inst, x1, 0.0, 500);
    assert!(
        xs[499] > 5.0,
        "after reset the walker should walk on level ground: {}",
        xs[499]
    );
    inst.terminate().unwrap();
}

#[test]
fn leg_offsets_turn_the_initial_posture_as_the_core() {
    let imp = import();
    let offsets = [vr(&imp, "leg_offset_right"), vr(&imp, "leg_offset_left")];
    let (x1, h1, a2, a5) = (
        vr(&imp, "x1"),
        vr(&imp, "h1"),
        vr(&imp, "a2"),
        vr(&imp, "a5"),
    );
    let mut inst = imp.instantiate_cs("turned", false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    // Beyond ±0.5 rad is refused by name and leaves the start value in place.
    assert!(inst.set_real(&offsets[..1], &[0.6]).is_err());
    assert!(logged("leg_offset_right: 0.6 is above its maximum 0.5"));
    inst.set_real(&offsets, &[-0.08, -0.04]).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let taga = ModelParams::default();
    let mut turned = taga.clone();
    turned.posture = taga
        .posture
        .with_leg_offsets([-0.08, -0.04], ["right", "left"], &taga.body)
        .unwrap();
    let right = turned.posture.right_leg_angle - std::f64::consts::FRAC_PI_2;
    let left = turned.posture.left_leg_angle - std::f64::consts::FRAC_PI_2;
    assert!((real(&mut inst, a2) - right).abs() < 1e-12);
    assert!((real(&mut inst, a5) - left).abs() < 1e-12);
    assert!(
        (right - (0.45 * std::f64::consts::PI - std::f64::consts::FRAC_PI_2 - 0.08)).abs() < 1e-12
    );
    // The rear leg, now the more upright one, sets the hip 4 mm lower.
    let h = real(&mut inst, h1);
    assert!(
        (h - turned.posture.hip_height).abs() < 1e-12,
        "hip at {h} m"
    );
    assert!(h < taga.posture.hip_height - 0.003, "hip at {h} m");
    // The same trajectory as the core from the turned posture, bit for bit.
    let xs = run(&mut inst, x1, 0.0, 300);
    let mut sim = Simulation::new(turned, 0).unwrap();
    let c = Control::StochasticWithOffset(ThetaPreset::Ht.theta(0.0), [0.0; 6]);
    for _ in 0..300 {
        sim.step(&c).unwrap();
    }
    assert_eq!(xs[299].to_bits(), sim.state().x[0].to_bits());
    inst.terminate().unwrap();
}

/// Raw calls the importer does not offer: NULL arrays, wrong GUID, bad sequences.
#[test]
fn bad_calls_return_error_and_log_never_crash() {
    let imp = import();
    let lib = imp
        .archive_path()
        .join(imp.shared_lib_path(MODEL_IDENTIFIER).unwrap());
    let b = unsafe { sys::Fmi2Binding::new(&lib) }.unwrap();
    let callbacks = sys::fmi2CallbackFunctions {
        logger: Some(sys::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let name = CString::new("raw").unwrap();
    let guid = CString::new(imp.model_description().guid.clone()).unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let res = CString::new("file:///tmp").unwrap();
    unsafe {
        let bad = b.fmi2Instantiate(
            name.as_ptr(),
            sys::fmi2Type_fmi2CoSimulation,
            wrong.as_ptr(),
            res.as_ptr(),
            &callbacks,
            0,
            1,
        );
        assert!(bad.is_null());
        assert!(logged("does not match"));
        let me = b.fmi2Instantiate(
            name.as_ptr(),
            sys::fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            res.as_ptr(),
            &callbacks,
            0,
            1,
        );
        assert!(me.is_null());

        let c = b.fmi2Instantiate(
            name.as_ptr(),
            sys::fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            res.as_ptr(),
            &callbacks,
            0,
            1,
        );
        assert!(!c.is_null());
        let error = sys::fmi2Status_fmi2Error;
        // Out of sequence: stepping and reading before initialisation.
        assert_eq!(b.fmi2DoStep(c, 0.0, 0.01, 1), error);
        assert!(logged("fmi2DoStep is not allowed in state Instantiated"));
        let mut v = [0.0f64; 2];
        assert_eq!(b.fmi2GetReal(c, [0u32].as_ptr(), 1, v.as_mut_ptr()), error);
        // NaN into a parameter.
        let t9 = vr(&imp, "theta_9");
        assert_eq!(
            b.fmi2SetReal(c, [t9].as_ptr(), 1, [f64::NAN].as_ptr()),
            error
        );
        assert!(logged("theta_9: value must be finite"));
        assert_eq!(b.fmi2SetReal(c, [t9].as_ptr(), 1, [-1.0].as_ptr()), error);
        assert!(logged("below its minimum"));

        assert_eq!(b.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(b.fmi2EnterInitializationMode(c), 0);
        assert_eq!(b.fmi2ExitInitializationMode(c), 0);
        // Invalid value reference.
        assert_eq!(
            b.fmi2GetReal(c, [9999u32].as_ptr(), 1, v.as_mut_ptr()),
            error
        );
        assert!(logged("Real value reference 9999 does not exist"));
        // NULL arrays with a non-zero count.
        assert_eq!(b.fmi2GetReal(c, std::ptr::null(), 2, v.as_mut_ptr()), error);
        assert_eq!(
            b.fmi2SetReal(c, [0u32].as_ptr(), 1, std::ptr::null()),
            error
        );
        assert!(logged("value is NULL but holds 1 values"));
        // NULL component.
        assert_eq!(b.fmi2DoStep(std::ptr::null_mut(), 0.0, 0.01, 1), error);
        // A step that is not a multiple of step_size, and one from the wrong time.
        assert_eq!(b.fmi2DoStep(c, 0.0, 0.00015, 1), error);
        assert!(logged("is not a multiple of step_size"));
        assert_eq!(b.fmi2DoStep(c, 1.0, 0.01, 1), error);
        // A NaN input.
        let u1 = vr(&imp, "u_1");
        assert_eq!(
            b.fmi2SetReal(c, [u1].as_ptr(), 1, [f64::NAN].as_ptr()),
            error
        );
        // A fixed parameter after initialisation.
        let u0 = vr(&imp, "u0");
        assert_eq!(b.fmi2SetReal(c, [u0].as_ptr(), 1, [6.0].as_ptr()), error);
        assert!(logged(
            "u0 (Fixed Parameter) cannot be set in state StepComplete"
        ));
        // Setting an output.
        let x1 = vr(&imp, "x1");
        assert_eq!(b.fmi2SetReal(c, [x1].as_ptr(), 1, [1.0].as_ptr()), error);
        // Unsupported functions exist and refuse.
        assert_eq!(b.fmi2CancelStep(c), error);
        assert_eq!(b.fmi2SetTime(c, 0.0), error);
        assert!(logged("not supported"));
        // The instance is still healthy: a valid step succeeds.
        assert_eq!(b.fmi2DoStep(c, 0.0, 0.01, 1), 0);
        assert_eq!(b.fmi2GetReal(c, [x1].as_ptr(), 1, v.as_mut_ptr()), 0);
        assert!(v[0].is_finite());
        b.fmi2FreeInstance(c);
    }
}
