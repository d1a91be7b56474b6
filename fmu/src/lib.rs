//! FMI Co-Simulation export of the CPG-coupled biped: `cpg_biped.fmu` (FMI 2.0) and
//! `cpg_biped_fmi3.fmu` (FMI 3.0), one shared library for both.
//!
//! The model logic lives in `cpg_biped_core`. Here: the variable table ([`variables`]) and
//! its FMI 3.0 view ([`fmi3_variables`]), the instance and its state machine ([`instance`]),
//! the C APIs ([`fmi2_ffi`], [`fmi3_ffi`], a few lines each over one instance, with the FMU
//! state functions once in `fmu_state`), the generated `modelDescription.xml` files
//! ([`fmi2_xml`], [`fmi3_xml`]) and the archives ([`package`]).

pub mod fmi2_ffi;
pub mod fmi2_xml;
pub mod fmi3_ffi;
pub mod fmi3_variables;
pub mod fmi3_xml;
mod fmu_state;
pub mod instance;
pub mod package;
pub mod variables;
