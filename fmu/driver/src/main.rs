//! `fmu-driver [--fmi3] FMU`: loads an FMU's binary for the platform this driver was built for
//! (rust-fmi's importer picks `binaries/linux64` or `binaries/win64`; with `--fmi3`,
//! `x86_64-linux` or `x86_64-windows`), walks its default θ (θ_HT) for 20 s in 0.01 s
//! communication steps, and checks one FMU-state round trip. It prints a report whose every
//! number is an f64's bits, so that the reports of two platforms compare as text: equal
//! reports mean bit-identical trajectories.
//!
//! The report: every Real output after the last step (name, value, bits), an FNV-1a hash of
//! the bits of every Real output after every step, the fallen flag, and the round trip's
//! hashes. Exit status 1 if the FMU fails a call or the round trip differs.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiStatus};
use std::ffi::CString;
use std::process::ExitCode;

const STEP_S: f64 = 0.01;
const STEPS: usize = 2000;
/// The round trip: the state at 10 s, then 2 s from it, twice.
const ROUND_TRIP_AT: usize = 1000;
const ROUND_TRIP_STEPS: usize = 200;

/// FNV-1a over 64-bit words.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn add(&mut self, bits: u64) {
        for byte in bits.to_le_bytes() {
            self.0 = (self.0 ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

fn fail(what: &str, e: impl std::fmt::Debug) -> String {
    format!("{what}: {e:?}")
}

/// Steps `n` communication steps from `t0`, hashing every Real output after each.
fn run(inst: &mut InstanceCS, outputs: &[u32], t0: f64, n: usize) -> Result<u64, String> {
    let mut hash = Fnv::new();
    let mut values = vec![0.0; outputs.len()];
    for i in 0..n {
        inst.do_step(t0 + i as f64 * STEP_S, STEP_S, true)
            .map_err(|e| fail("fmi2DoStep", e))?;
        inst.get_real(outputs, &mut values)
            .map_err(|e| fail("fmi2GetReal", e))?;
        values.iter().for_each(|v| hash.add(v.to_bits()));
    }
    Ok(hash.0)
}

fn drive(path: &str) -> Result<(String, bool), String> {
    let imp: Fmi2Import = fmi::import::from_path(path).map_err(|e| fail(path, e))?;
    let variables = &imp.model_description().model_variables.variables;
    let real_outputs: Vec<(&str, u32)> = variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .filter(|v| matches!(v.elem, ScalarVariableElement::Real(_)))
        .map(|v| (v.name.as_str(), v.value_reference))
        .collect();
    let fallen = variables
        .iter()
        .find(|v| v.name == "fallen")
        .ok_or("the FMU has no output `fallen`")?
        .value_reference;
    let refs: Vec<u32> = real_outputs.iter().map(|&(_, r)| r).collect();

    let mut inst = imp
        .instantiate_cs("driver", false, false)
        .map_err(|e| fail("fmi2Instantiate", e))?;
    inst.setup_experiment(None, 0.0, None)
        .map_err(|e| fail("fmi2SetupExperiment", e))?;
    inst.enter_initialization_mode()
        .map_err(|e| fail("fmi2EnterInitializationMode", e))?;
    inst.exit_initialization_mode()
        .map_err(|e| fail("fmi2ExitInitializationMode", e))?;

    let mut report = String::new();
    let first = run(&mut inst, &refs, 0.0, ROUND_TRIP_AT)?;
    let state = inst
        .get_fmu_state()
        .map_err(|e| fail("fmi2GetFMUstate", e))?;
    let bytes = inst
        .serialize_fmu_state(&state)
        .map_err(|e| fail("fmi2SerializeFMUstate", e))?;
    let t_state = ROUND_TRIP_AT as f64 * STEP_S;
    let after_state = run(&mut inst, &refs, t_state, ROUND_TRIP_STEPS)?;
    let rest = run(
        &mut inst,
        &refs,
        t_state + ROUND_TRIP_STEPS as f64 * STEP_S,
        STEPS - ROUND_TRIP_AT - ROUND_TRIP_STEPS,
    )?;
    let mut values = vec![0.0; refs.len()];
    inst.get_real(&refs, &mut values)
        .map_err(|e| fail("fmi2GetReal", e))?;
    let mut fell = [0];
    inst.get_boolean(&[fallen], &mut fell)
        .map_err(|e| fail("fmi2GetBoolean", e))?;
    report += &format!("steps {STEPS} of {STEP_S} s\n");
    for ((name, _), v) in real_outputs.iter().zip(&values) {
        report += &format!("{name} {v:.17e} {:016x}\n", v.to_bits());
    }
    report += &format!("fallen {}\n", fell[0] != 0);
    report += &format!("trajectory_hash {first:016x} {after_state:016x} {rest:016x}\n");

    // The round trip: back to the state at 10 s, from the live copy and from its bytes.
    let mut state_hash = Fnv::new();
    bytes.iter().for_each(|&b| state_hash.add(u64::from(b)));
    report += &format!("state_bytes {} hash {:016x}\n", bytes.len(), state_hash.0);
    inst.set_fmu_state(&state)
        .ok()
        .map_err(|e| fail("fmi2SetFMUstate", e))?;
    let from_state = run(&mut inst, &refs, t_state, ROUND_TRIP_STEPS)?;
    let restored = inst
        .deserialize_fmu_state(&bytes)
        .map_err(|e| fail("fmi2DeSerializeFMUstate", e))?;
    inst.set_fmu_state(&restored)
        .ok()
        .map_err(|e| fail("fmi2SetFMUstate", e))?;
    let from_bytes = run(&mut inst, &refs, t_state, ROUND_TRIP_STEPS)?;
    let identical = from_state == after_state && from_bytes == after_state;
    report += &format!("round_trip {from_state:016x} {from_bytes:016x} identical {identical}\n");
    inst.terminate().map_err(|e| fail("fmi2Terminate", e))?;
    Ok((report, identical))
}

/// The platform folder of FMI 3.0 binaries for this build.
const FMI3_PLATFORM: &str = if cfg!(windows) {
    "x86_64-windows"
} else {
    "x86_64-linux"
};

/// The FMI 3.0 drive: the same walk, round trip and report, through fmi-sys's raw fmi3
/// binding (rust-fmi 0.8's FMI 3.0 importer refuses a Float64's `unit` attribute, so the
/// archive is unpacked and its modelDescription.xml read here; arrays are read whole).
fn drive_fmi3(path: &str) -> Result<(String, bool), String> {
    use fmi_sys::fmi3::{fmi3FMUState, fmi3Instance, fmi3Status_fmi3OK, Fmi3Binding};
    let dir = std::env::temp_dir().join(format!("fmu-driver-{}", std::process::id()));
    let file = std::fs::File::open(path).map_err(|e| fail(path, e))?;
    zip::ZipArchive::new(file)
        .and_then(|mut z| z.extract(&dir))
        .map_err(|e| fail(path, e))?;
    let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
        .map_err(|e| fail("modelDescription.xml", e))?;
    let doc = roxmltree::Document::parse(&xml).map_err(|e| fail("modelDescription.xml", e))?;
    let root = doc.root_element();
    let token = root
        .attribute("instantiationToken")
        .ok_or("modelDescription.xml has no instantiationToken")?;
    let identifier = root
        .children()
        .find(|n| n.has_tag_name("CoSimulation"))
        .and_then(|n| n.attribute("modelIdentifier"))
        .ok_or("modelDescription.xml has no CoSimulation modelIdentifier")?;
    // Every Float64 output, with its number of elements.
    let mut outputs: Vec<(String, u32, usize)> = Vec::new();
    let mut fallen = None;
    let variables = root
        .descendants()
        .find(|n| n.has_tag_name("ModelVariables"))
        .ok_or("modelDescription.xml has no ModelVariables")?;
    for v in variables.children().filter(|n| n.is_element()) {
        let name = v.attribute("name").unwrap_or_default().to_string();
        let vr: u32 = v
            .attribute("valueReference")
            .and_then(|r| r.parse().ok())
            .ok_or_else(|| format!("{name}: no valueReference"))?;
        let output = v.attribute("causality") == Some("output");
        if v.has_tag_name("Float64") && output {
            let n: usize = v
                .children()
                .filter(|d| d.has_tag_name("Dimension"))
                .map(|d| {
                    d.attribute("start")
                        .and_then(|s| s.parse().ok())
                        .unwrap_or(1)
                })
                .product();
            outputs.push((name, vr, n));
        } else if v.has_tag_name("Boolean") && name == "fallen" {
            fallen = Some(vr);
        }
    }
    let fallen = fallen.ok_or("the FMU has no output `fallen`")?;
    let refs: Vec<u32> = outputs.iter().map(|o| o.1).collect();
    let n_values: usize = outputs.iter().map(|o| o.2).sum();
    let library = dir
        .join("binaries")
        .join(FMI3_PLATFORM)
        .join(format!("{identifier}{}", std::env::consts::DLL_SUFFIX));
    let b = unsafe { Fmi3Binding::new(&library) }.map_err(|e| fail("loading the library", e))?;
    let check = |status: u32, call: &str| {
        if status == fmi3Status_fmi3OK {
            Ok(())
        } else {
            Err(format!("{call} returned status {status}"))
        }
    };
    // Steps `n` communication steps from `t0`, hashing every Float64 output after each.
    let run = |inst: fmi3Instance, t0: f64, n: usize| -> Result<u64, String> {
        let mut hash = Fnv::new();
        let mut values = vec![0.0; n_values];
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        for i in 0..n {
            let t = t0 + i as f64 * STEP_S;
            let status = unsafe {
                b.fmi3DoStep(
                    inst,
                    t,
                    STEP_S,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut last,
                )
            };
            check(status, "fmi3DoStep")?;
            let status = unsafe {
                b.fmi3GetFloat64(
                    inst,
                    refs.as_ptr(),
                    refs.len(),
                    values.as_mut_ptr(),
                    n_values,
                )
            };
            check(status, "fmi3GetFloat64")?;
            values.iter().for_each(|v| hash.add(v.to_bits()));
        }
        Ok(hash.0)
    };
    let (name, token) = (
        CString::new("driver").expect("no NUL"),
        CString::new(token).map_err(|e| fail("token", e))?,
    );
    let resources = CString::new("").expect("no NUL");
    let inst = unsafe {
        b.fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            None,
        )
    };
    if inst.is_null() {
        return Err("fmi3InstantiateCoSimulation returned NULL".into());
    }
    let result = (|| {
        check(
            unsafe { b.fmi3EnterInitializationMode(inst, false, 0.0, 0.0, false, 0.0) },
            "fmi3EnterInitializationMode",
        )?;
        check(
            unsafe { b.fmi3ExitInitializationMode(inst) },
            "fmi3ExitInitializationMode",
        )?;
        let first = run(inst, 0.0, ROUND_TRIP_AT)?;
        let mut state: fmi3FMUState = std::ptr::null_mut();
        check(
            unsafe { b.fmi3GetFMUState(inst, &mut state) },
            "fmi3GetFMUState",
        )?;
        let mut size = 0;
        check(
            unsafe { b.fmi3SerializedFMUStateSize(inst, state, &mut size) },
            "fmi3SerializedFMUStateSize",
        )?;
        let mut bytes = vec![0u8; size];
        check(
            unsafe { b.fmi3SerializeFMUState(inst, state, bytes.as_mut_ptr(), size) },
            "fmi3SerializeFMUState",
        )?;
        let t_state = ROUND_TRIP_AT as f64 * STEP_S;
        let after_state = run(inst, t_state, ROUND_TRIP_STEPS)?;
        let rest = run(
            inst,
            t_state + ROUND_TRIP_STEPS as f64 * STEP_S,
            STEPS - ROUND_TRIP_AT - ROUND_TRIP_STEPS,
        )?;
        let mut values = vec![0.0; n_values];
        check(
            unsafe {
                b.fmi3GetFloat64(
                    inst,
                    refs.as_ptr(),
                    refs.len(),
                    values.as_mut_ptr(),
                    n_values,
                )
            },
            "fmi3GetFloat64",
        )?;
        let mut fell = [false];
        check(
            unsafe { b.fmi3GetBoolean(inst, &fallen, 1, fell.as_mut_ptr(), 1) },
            "fmi3GetBoolean",
        )?;
        let mut report = format!("steps {STEPS} of {STEP_S} s\n");
        let mut k = 0;
        for (name, _, n) in &outputs {
            for i in 0..*n {
                let v = values[k];
                let label = if *n > 1 {
                    format!("{name}[{i}]")
                } else {
                    name.clone()
                };
                report += &format!("{label} {v:.17e} {:016x}\n", v.to_bits());
                k += 1;
            }
        }
        report += &format!("fallen {}\n", fell[0]);
        report += &format!("trajectory_hash {first:016x} {after_state:016x} {rest:016x}\n");
        let mut state_hash = Fnv::new();
        bytes.iter().for_each(|&b| state_hash.add(u64::from(b)));
        report += &format!("state_bytes {} hash {:016x}\n", bytes.len(), state_hash.0);
        check(unsafe { b.fmi3SetFMUState(inst, state) }, "fmi3SetFMUState")?;
        let from_state = run(inst, t_state, ROUND_TRIP_STEPS)?;
        let mut restored: fmi3FMUState = std::ptr::null_mut();
        check(
            unsafe { b.fmi3DeserializeFMUState(inst, bytes.as_ptr(), size, &mut restored) },
            "fmi3DeserializeFMUState",
        )?;
        check(
            unsafe { b.fmi3SetFMUState(inst, restored) },
            "fmi3SetFMUState",
        )?;
        let from_bytes = run(inst, t_state, ROUND_TRIP_STEPS)?;
        let identical = from_state == after_state && from_bytes == after_state;
        report +=
            &format!("round_trip {from_state:016x} {from_bytes:016x} identical {identical}\n");
        unsafe {
            b.fmi3FreeFMUState(inst, &mut state);
            b.fmi3FreeFMUState(inst, &mut restored);
        }
        check(unsafe { b.fmi3Terminate(inst) }, "fmi3Terminate")?;
        Ok((report, identical))
    })();
    unsafe { b.fmi3FreeInstance(inst) };
    drop(b);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (fmi3, path) = match args.as_slice() {
        [flag, path] if flag == "--fmi3" => (true, path),
        [path] if !path.starts_with('-') => (false, path),
        _ => {
            eprintln!("usage: fmu-driver [--fmi3] FMU");
            return ExitCode::FAILURE;
        }
    };
    let driven = if fmi3 { drive_fmi3(path) } else { drive(path) };
    match driven {
        Ok((report, identical)) => {
            print!("{report}");
            if identical {
                ExitCode::SUCCESS
            } else {
                eprintln!("error: the FMU-state round trip did not continue identically");
                ExitCode::FAILURE
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
