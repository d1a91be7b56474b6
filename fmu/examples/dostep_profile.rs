//! 2 s of θ_HT through the built cdylib's fmi2DoStep, for instruction counts
//! (valgrind --tool=callgrind). Usage: dostep_profile [PATH_TO_libcpg_biped.so]
use fmi_sys::fmi2 as sys;
use std::ffi::CString;

fn main() {
    let lib = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "target/release/libcpg_biped.so".into());
    let b = unsafe { sys::Fmi2Binding::new(&lib) }.expect("load the cdylib");
    let callbacks = sys::fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let name = CString::new("profile").unwrap();
    let guid = CString::new(cpg_biped::variables::guid()).unwrap();
    let res = CString::new("file:///tmp").unwrap();
    unsafe {
        let c = b.fmi2Instantiate(
            name.as_ptr(),
            sys::fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            res.as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        b.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        b.fmi2EnterInitializationMode(c);
        b.fmi2ExitInitializationMode(c);
        let t0 = std::time::Instant::now();
        for i in 0..200 {
            assert_eq!(b.fmi2DoStep(c, i as f64 * 0.01, 0.01, 1), 0);
        }
        println!(
            "{:.1} ns per RK4 step",
            t0.elapsed().as_nanos() as f64 / 20_000.0
        );
        b.fmi2FreeInstance(c);
    }
}
