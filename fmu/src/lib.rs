//! FMI 2.0 Co-Simulation export of the CPG-coupled biped (`cpg_biped.fmu`).
//!
//! The model logic lives in `cpg_biped_core`. Here: the variable table
//! ([`variables`]), the instance and its state machine ([`instance`]), the C API
//! ([`ffi`]), and the generated `modelDescription.xml` ([`xml`]).

pub mod ffi;
pub mod instance;
pub mod package;
pub mod variables;
pub mod xml;
