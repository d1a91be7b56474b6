//! The FMI 3.0 modelDescription.xml, generated from the FMI 3.0 view of the variable table
//! (`fmi3_variables.rs`), with the units and log categories of the FMI 2.0 one (`fmi2_xml.rs`).

use crate::fmi2_xml::{
    documentation_page, escape, log_categories, number, unit_definitions, MODEL_DESCRIPTION,
    MODEL_IDENTIFIER,
};
use crate::fmi3_variables::{instantiation_token, variables3, TIME_VR};
use crate::variables::{Causality, VarType};
use std::fmt::Write;

/// The complete modelDescription.xml (FMI 3.0, Co-Simulation).
pub fn model_description3() -> String {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="cpg_biped" instantiationToken="{}" description="{MODEL_DESCRIPTION}" author="cpg-biped" version="{}" generationTool="cpg-biped-fmu {}" variableNamingConvention="structured">"#,
        instantiation_token(),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="true" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#
    );
    x.push_str(&unit_definitions());
    x.push_str(&log_categories());
    x.push_str("  <DefaultExperiment startTime=\"0.0\" stopTime=\"20.0\" stepSize=\"0.01\"/>\n");
    x.push_str("  <ModelVariables>\n");
    let _ = writeln!(
        x,
        r#"    <Float64 name="time" valueReference="{TIME_VR}" causality="independent" variability="continuous" unit="s" description="model time"/>"#
    );
    let vars = variables3();
    for v in &vars {
        let tag = match v.var_type {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
            VarType::Boolean => "Boolean",
        };
        let causality = v.causality.xml_name();
        let variability = v.variability.xml_name(v.var_type);
        let mut attrs = format!(
            r#" name="{}" valueReference="{}" description="{}" causality="{causality}" variability="{variability}""#,
            escape(&v.name),
            v.vr,
            escape(&v.description)
        );
        if v.causality == Causality::Parameter {
            attrs.push_str(r#" initial="exact""#);
        }
        if let Some(u) = v.common(|r| r.unit) {
            let _ = write!(attrs, r#" unit="{}""#, escape(u));
        }
        if let Some(m) = v.common(|r| r.min) {
            let _ = write!(attrs, r#" min="{}""#, number(m, v.var_type));
        }
        if let Some(m) = v.common(|r| r.max) {
            let _ = write!(attrs, r#" max="{}""#, number(m, v.var_type));
        }
        if v.rows.iter().all(|(_, r)| r.start.is_some()) {
            let starts: Vec<String> = v
                .rows
                .iter()
                .map(|(_, r)| number(r.start.expect("checked"), v.var_type))
                .collect();
            let _ = write!(attrs, r#" start="{}""#, starts.join(" "));
        }
        if v.is_array {
            let _ = writeln!(x, "    <{tag}{attrs}>");
            let _ = writeln!(x, r#"      <Dimension start="{}"/>"#, v.rows.len());
            let _ = writeln!(x, "    </{tag}>");
        } else {
            let _ = writeln!(x, "    <{tag}{attrs}/>");
        }
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let outputs: Vec<u32> = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.vr)
        .collect();
    for vr in &outputs {
        let _ = writeln!(x, r#"    <Output valueReference="{vr}"/>"#);
    }
    for vr in &outputs {
        let _ = writeln!(x, r#"    <InitialUnknown valueReference="{vr}"/>"#);
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// documentation/index.html of the FMI 3.0 FMU: what it is and every variable.
pub fn documentation3() -> String {
    let mut rows = String::new();
    for v in variables3() {
        let starts: Vec<String> = v
            .rows
            .iter()
            .filter_map(|(_, r)| r.start.map(|s| number(s, v.var_type)))
            .collect();
        let name = if v.is_array {
            format!("{}[{}]", v.name, v.rows.len())
        } else {
            v.name.clone()
        };
        let _ = writeln!(
            rows,
            "<tr><td><code>{}</code></td><td>{:?}</td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&name),
            v.var_type,
            v.vr,
            v.causality,
            v.variability,
            starts.join(" "),
            v.common(|r| r.unit).unwrap_or(""),
            escape(&v.description)
        );
    }
    documentation_page(
        "FMI 3.0",
        "<li>θ, u and ω are arrays (9, 6 and 8 values); value reference 0 is <code>time</code>.</li>\n<li>With <code>stop_on_fall = true</code> a fall ends the run: fmi3DoStep sets terminateSimulation; with earlyReturnAllowed it also returns early, at the fall (earlyReturn, lastSuccessfulTime).</li>",
        &format!("instantiationToken <code>{}</code>", instantiation_token()),
        &rows,
    )
}
