//! `fmu-driver FMU`: loads an FMU's binary for the platform this driver was built for
//! (rust-fmi's importer picks `binaries/linux64` or `binaries/win64`), walks its default θ
//! (θ_HT) for 20 s in 0.01 s communication steps, and checks one FMU-state round trip. It
//! prints a report whose every number is an f64's bits, so that the reports of two platforms
//! compare as text: equal reports mean bit-identical trajectories.
//!
//! The report: every Real output after the last step (name, value, bits), an FNV-1a hash of
//! the bits of every Real output after every step, the fallen flag, and the round trip's
//! hashes. Exit status 1 if the FMU fails a call or the round trip differs.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiStatus};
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

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: fmu-driver FMU");
        return ExitCode::FAILURE;
    };
    match drive(&path) {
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
