//! modelDescription.xml and documentation/index.html, both generated from the variable
//! table (`variables.rs`).

use crate::cosim::LOG_CATEGORIES;
use crate::variables::{guid, indexed, Causality, VarType, UNITS};
use std::fmt::Write;

/// The model identifier: the shared library is `binaries/<platform>/cpg_biped.so`.
pub const MODEL_IDENTIFIER: &str = "cpg_biped";

/// The model's description attribute, in both modelDescription files.
pub const MODEL_DESCRIPTION: &str = "CPG-coupled Taga (1991) five-link biped driven by a 24-neuron oscillator network with the sensory-feedback actor of Mori et al. (AAAI 2004)";

pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub(crate) fn number(v: f64, t: VarType) -> String {
    match t {
        VarType::Real => format!("{v:?}"),
        VarType::Integer => format!("{}", v as i64),
        VarType::Boolean => (if v != 0.0 { "true" } else { "false" }).to_string(),
    }
}

/// `<UnitDefinitions>`, the same in FMI 2.0 and 3.0.
pub(crate) fn unit_definitions() -> String {
    let mut x = String::from("  <UnitDefinitions>\n");
    for (name, [kg, m, s, rad]) in UNITS {
        let mut attrs = String::new();
        for (k, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if e != 0 {
                let _ = write!(attrs, r#" {k}="{e}""#);
            }
        }
        let _ = writeln!(
            x,
            r#"    <Unit name="{}"><BaseUnit{attrs}/></Unit>"#,
            escape(name)
        );
    }
    x.push_str("  </UnitDefinitions>\n");
    x
}

/// `<LogCategories>`, the same in FMI 2.0 and 3.0.
pub(crate) fn log_categories() -> String {
    let mut x = String::from("  <LogCategories>\n");
    for (name, d) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            r#"    <Category name="{name}" description="{}"/>"#,
            escape(d)
        );
    }
    x.push_str("  </LogCategories>\n");
    x
}

/// The complete modelDescription.xml (FMI 2.0, Co-Simulation).
pub fn model_description() -> String {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="cpg_biped" guid="{}" description="{MODEL_DESCRIPTION}" author="cpg-biped" version="{}" generationTool="cpg-biped-fmu {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        guid(),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    x.push_str(&unit_definitions());
    x.push_str(&log_categories());
    x.push_str(r#"  <DefaultExperiment startTime="0.0" stopTime="20.0" stepSize="0.01"/>"#);
    x.push('\n');
    x.push_str("  <ModelVariables>\n");
    let vars = indexed();
    let mut outputs = Vec::new();
    for (i, iv) in vars.iter().enumerate() {
        let v = &iv.var;
        let causality = v.causality.xml_name();
        let variability = v.variability.xml_name(v.var_type);
        let initial = match v.causality {
            Causality::Parameter => r#" initial="exact""#,
            _ => "",
        };
        if v.causality == Causality::Output {
            outputs.push(i + 1);
        }
        let _ = writeln!(
            x,
            r#"    <!-- index {} --><ScalarVariable name="{}" valueReference="{}" description="{}" causality="{causality}" variability="{variability}"{initial}>"#,
            i + 1,
            escape(&v.name),
            iv.vr,
            escape(&v.description)
        );
        let tag = match v.var_type {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        };
        let mut attrs = String::new();
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{}""#, escape(u));
        }
        if let Some(m) = v.min {
            let _ = write!(attrs, r#" min="{}""#, number(m, v.var_type));
        }
        if let Some(m) = v.max {
            let _ = write!(attrs, r#" max="{}""#, number(m, v.var_type));
        }
        if let Some(s) = v.start {
            let _ = write!(attrs, r#" start="{}""#, number(s, v.var_type));
        }
        let _ = writeln!(x, "      <{tag}{attrs}/>");
        x.push_str("    </ScalarVariable>\n");
    }
    x.push_str("  </ModelVariables>\n");
    x.push_str("  <ModelStructure>\n    <Outputs>\n");
    for i in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}"/>"#);
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}"/>"#);
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// documentation/index.html: what the FMU is and every variable.
pub fn documentation() -> String {
    let mut rows = String::new();
    for iv in indexed() {
        let v = &iv.var;
        let _ = writeln!(
            rows,
            "<tr><td><code>{}</code></td><td>{:?}</td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&v.name),
            v.var_type,
            iv.vr,
            v.causality,
            v.variability,
            v.start.map_or(String::new(), |s| number(s, v.var_type)),
            v.unit.unwrap_or(""),
            escape(&v.description)
        );
    }
    documentation_page(
        "FMI 2.0",
        "<li>With <code>stop_on_fall = true</code> a fall ends the run: fmi2DoStep returns fmi2Discard,\nfmi2GetBooleanStatus(fmi2Terminated) is true and fmi2GetRealStatus(fmi2LastSuccessfulTime) gives the time.</li>",
        &format!("GUID <code>{}</code>", guid()),
        &rows,
    )
}

/// The documentation page of either FMU: its FMI version, the notes that differ, the
/// GUID or instantiation token, and the variables' table rows.
pub(crate) fn documentation_page(version: &str, notes: &str, token: &str, rows: &str) -> String {
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>cpg_biped FMU</title>
<style>body{{font-family:sans-serif;max-width:72em;margin:2em auto;padding:0 1em}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}</style></head>
<body>
<h1>cpg_biped — {version} Co-Simulation FMU</h1>
<p>The planar five-link biped of Taga, Yamaguchi &amp; Shimizu (1991) driven by 12 Matsuoka
oscillator pairs, with the sensory-feedback actor of Mori, Nakamura, Sato &amp; Ishii (AAAI 2004).
Internal RK4 at <code>step_size</code> (default 1e-4 s); the actor observes every 0.01 s of model time
and holds its output (zero-order hold). Communication steps must be multiples of <code>step_size</code>.</p>
<ul>
<li><code>fmpy simulate</code> runs 20 s of θ_HT walking (DefaultExperiment).</li>
<li>With <code>actor_enabled = false</code> the master is the actor: read ω, write u every 0.01 s.</li>
{notes}
<li>FMU state can be saved, restored and serialized (a versioned byte format checked against the GUID).</li>
</ul>
<p>{token}</p>
<h2>Variables</h2>
<table><tr><th>name</th><th>type</th><th>vr</th><th>causality</th><th>variability</th><th>start</th><th>unit</th><th>description</th></tr>
{rows}</table>
</body></html>
"#
    )
}
