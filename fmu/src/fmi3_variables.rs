//! The FMI 3.0 view of the variable table (`variables.rs`): the same rows, with θ, u and ω
//! as arrays, value references unique across types, and `time` as the independent variable.
//!
//! Each FMI 3.0 variable lists the FMI 2.0 rows it is made of, so the instance reads and
//! writes them as it does for FMI 2.0.

use crate::variables::{indexed, Binding, Causality, Fnv, VarType, Variability, Variable};

/// The value reference of `time`, the independent variable.
pub const TIME_VR: u32 = 0;

/// An array of the FMI 3.0 view: its name, which rows belong to it, its description.
type ArraySpec = (&'static str, fn(Binding) -> bool, &'static str);

/// The arrays of the FMI 3.0 view.
const ARRAYS: [ArraySpec; 3] = [
    (
        "theta",
        |b| matches!(b, Binding::Theta(_)),
        "θ1..θ9: the feedback weights θ1..θ8 of eq. (19) and the policy variance θ9 of eq. (20) (0 = deterministic actor); default θ_HT",
    ),
    (
        "u",
        |b| matches!(b, Binding::Input(_)),
        "the indirect control signals u1..u6 (hip R, hip L, knee R, knee L, ankle R, ankle L): added to the flexor's input and subtracted from the extensor's, sampled every 0.01 s; added to the internal actor's output when it is enabled",
    ),
    (
        "omega",
        |b| matches!(b, Binding::Omega(_)),
        "the sensory feedback ω1..ω8 (docs/model.md §6): a2, a3, a4·Ξ4, a5·Ξ5, Ξ4, Ξ5, ȧ4·Ξ4, ȧ5·Ξ5",
    ),
];

/// One FMI 3.0 variable: a row of the table, or an array of consecutive rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable3 {
    pub vr: u32,
    pub name: String,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub description: String,
    /// The rows it is made of, with their FMI 2.0 value references; one for a scalar.
    pub rows: Vec<(u32, Variable)>,
    /// Whether it is declared as an array (with a `<Dimension>`).
    pub is_array: bool,
}

impl Variable3 {
    /// The rows' common value of `f`, if they share one (an array's unit, min or max).
    pub fn common<T: PartialEq + Copy>(&self, f: impl Fn(&Variable) -> Option<T>) -> Option<T> {
        let first = f(&self.rows[0].1);
        self.rows
            .iter()
            .all(|(_, v)| f(v) == first)
            .then_some(first)
            .flatten()
    }
}

/// The FMI 3.0 variables in `<ModelVariables>` order, value references from 1 (`time` is 0).
pub fn variables3() -> Vec<Variable3> {
    let mut out: Vec<Variable3> = Vec::new();
    for iv in indexed() {
        let v = iv.var;
        let array = ARRAYS.iter().find(|(_, member, _)| member(v.binding));
        if let Some((name, _, description)) = array {
            if let Some(existing) = out.iter_mut().find(|x| x.name == *name) {
                existing.rows.push((iv.vr, v));
                continue;
            }
            out.push(Variable3 {
                vr: out.len() as u32 + 1,
                name: name.to_string(),
                var_type: v.var_type,
                causality: v.causality,
                variability: v.variability,
                description: description.to_string(),
                rows: vec![(iv.vr, v)],
                is_array: true,
            });
        } else {
            out.push(Variable3 {
                vr: out.len() as u32 + 1,
                name: v.name.clone(),
                var_type: v.var_type,
                causality: v.causality,
                variability: v.variability,
                description: v.description.clone(),
                rows: vec![(iv.vr, v)],
                is_array: false,
            });
        }
    }
    out
}

/// The instantiation token: a hash of the FMI 3.0 view, so any interface change changes it.
pub fn instantiation_token() -> String {
    let mut h = Fnv::new();
    h.feed(b"fmi3");
    h.feed(env!("CARGO_PKG_VERSION").as_bytes());
    for v in variables3() {
        h.feed(v.name.as_bytes());
        h.feed(&[v.var_type as u8, v.causality as u8, v.variability as u8]);
        h.feed(&v.vr.to_le_bytes());
        h.feed(&(v.rows.len() as u32).to_le_bytes());
    }
    h.guid()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_holds_every_row_once_with_three_arrays() {
        let view = variables3();
        let rows: usize = view.iter().map(|v| v.rows.len()).sum();
        assert_eq!(rows, indexed().len());
        let size = |name: &str| view.iter().find(|v| v.name == name).unwrap().rows.len();
        assert_eq!((size("theta"), size("u"), size("omega")), (9, 6, 8));
        assert_eq!(view.iter().filter(|v| v.is_array).count(), 3);
        // Value references are unique and dense from 1; time holds 0.
        let vrs: Vec<u32> = view.iter().map(|v| v.vr).collect();
        assert_eq!(vrs, (1..=view.len() as u32).collect::<Vec<_>>());
        // An array's rows are in element order and share type, causality and variability.
        for v in &view {
            for (_, r) in &v.rows {
                assert_eq!(
                    (r.var_type, r.causality, r.variability),
                    (v.var_type, v.causality, v.variability)
                );
            }
        }
        let theta = view.iter().find(|v| v.name == "theta").unwrap();
        assert_eq!(theta.rows[8].1.name, "theta_9");
        // θ9 alone has a minimum, so the array declares none (each element is still checked).
        assert_eq!(theta.common(|r| r.min), None);
        assert!(instantiation_token().starts_with('{') && instantiation_token().len() == 38);
        assert_ne!(instantiation_token(), crate::variables::guid());
    }
}
