//! FMI Co-Simulation export of the CPG-coupled biped: `cpg_biped.fmu` (FMI 2.0) and
//! `cpg_biped_fmi3.fmu` (FMI 3.0), one shared library for both.
//!
//! The model logic lives in `cpg_biped_core`. Here: the variable table ([`variables`]) and
//! its FMI 3.0 view ([`fmi3_variables`]), the instance and its state machine ([`instance`]),
//! the co-simulation layer both C APIs share (`cosim`: the component, argument checks,
//! logging, Get and Set, FMU states), the C APIs' entry points ([`fmi2_ffi`], [`fmi3_ffi`],
//! a few lines each over that layer), the generated `modelDescription.xml` files
//! ([`fmi2_xml`], [`fmi3_xml`]) and the archives ([`package`]).

mod cosim;
pub mod fmi2_ffi;
pub mod fmi2_xml;
pub mod fmi3_ffi;
pub mod fmi3_variables;
pub mod fmi3_xml;
pub mod instance;
pub mod package;
pub mod variables;
