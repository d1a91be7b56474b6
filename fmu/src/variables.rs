//! The FMU's variable table: the one source of `modelDescription.xml`, the documentation
//! page and the value-reference dispatch.
//!
//! Value references are numbered per type (Real, Integer, Boolean) in table order.

use cpg_biped_core::actor::ThetaPreset;
use cpg_biped_core::params::{FallParams, CALIBRATED_LEG_OFFSETS, MAX_LEG_OFFSET};
use cpg_biped_core::terrain::{
    DEFAULT_ROUGH_SEED, DEFAULT_ROUGH_SPACING, DEFAULT_SLOPE_START_X, MAX_ROUGH_AMPLITUDE,
    MIN_ROUGH_SPACING,
};

/// FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// FMI variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Set before initialisation only.
    Fixed,
    /// May also be set between communication steps.
    Tunable,
    Continuous,
}

impl Causality {
    /// The `causality` attribute of both model descriptions.
    pub fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

impl Variability {
    /// The `variability` attribute of both model descriptions for a variable of `var_type`:
    /// only Real (FMI 3.0: Float) variables are continuous, the others discrete.
    pub fn xml_name(self, var_type: VarType) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => match var_type {
                VarType::Real => "continuous",
                _ => "discrete",
            },
        }
    }
}

/// What a variable reads or writes in the instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binding {
    /// θ1..θ8 (index 0..7) and θ9 (index 8).
    Theta(usize),
    U0,
    SlopeDeg,
    SlopeStart,
    Seed,
    PerturbInitialPosture,
    ActorEnabled,
    KneeStop,
    StepSize,
    StopOnFall,
    /// Turn of the initial posture's right (0) or left (1) leg, rad.
    LegOffset(usize),
    SlopeIncline,
    SlopeInclineFromGravity,
    /// A fall: the hip below this height above the terrain, m.
    FallHeight,
    /// A fall also: a thigh turned further than this from the vertical, rad; 0 = off.
    FallThighAngle,
    /// Rough ground's amplitude A, m; 0 = none.
    RoughAmplitude,
    /// Rough ground's spacing, m.
    RoughSpacing,
    /// Rough ground's seed.
    RoughSeed,
    /// u_1..u_6.
    Input(usize),
    /// x1, h1, a2..a5 and their rates (docs/model.md §1).
    Physical(usize),
    Omega(usize),
    NeuronOutput(usize),
    Torque(usize),
    /// 0 right, 1 left.
    Contact(usize),
    Cost,
    Fallen,
    /// Joint j (hip, knee R, knee L, ankle R, ankle L), axis 0 = x, 1 = y.
    Joint(usize, usize),
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub binding: Binding,
    /// Start value (parameters and inputs), as FMI writes it.
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<&'static str>,
    pub description: String,
}

/// Units used by the table, with their SI base-unit exponents (kg, m, s, rad).
pub const UNITS: [(&str, [i32; 4]); 7] = [
    ("m", [0, 1, 0, 0]),
    ("s", [0, 0, 1, 0]),
    ("rad", [0, 0, 0, 1]),
    ("m/s", [0, 1, -1, 0]),
    ("rad/s", [0, 0, -1, 1]),
    ("N.m", [1, 2, -2, 0]),
    ("1", [0, 0, 0, 0]),
];

struct Builder(Vec<Variable>);

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        name: impl Into<String>,
        var_type: VarType,
        causality: Causality,
        variability: Variability,
        binding: Binding,
        start: Option<f64>,
        unit: Option<&'static str>,
        description: impl Into<String>,
    ) -> &mut Variable {
        self.0.push(Variable {
            name: name.into(),
            var_type,
            causality,
            variability,
            binding,
            start,
            min: None,
            max: None,
            unit,
            description: description.into(),
        });
        self.0.last_mut().unwrap()
    }
    fn output(
        &mut self,
        name: impl Into<String>,
        t: VarType,
        b: Binding,
        unit: Option<&'static str>,
        d: impl Into<String>,
    ) {
        self.add(
            name,
            t,
            Causality::Output,
            Variability::Continuous,
            b,
            None,
            unit,
            d,
        );
    }
}

const PHYSICAL: [(&str, &str, &str); 12] = [
    ("x1", "m", "hip x (forward)"),
    ("h1", "m", "hip height (y)"),
    ("a2", "rad", "right thigh angle from the vertical"),
    ("a3", "rad", "left thigh angle from the vertical"),
    ("a4", "rad", "right shank angle from the vertical"),
    ("a5", "rad", "left shank angle from the vertical"),
    ("x1_dot", "m/s", "hip x velocity"),
    ("h1_dot", "m/s", "hip vertical velocity"),
    ("a2_dot", "rad/s", "right thigh angular velocity"),
    ("a3_dot", "rad/s", "left thigh angular velocity"),
    ("a4_dot", "rad/s", "right shank angular velocity"),
    ("a5_dot", "rad/s", "left shank angular velocity"),
];

const OMEGA: [(&str, &str); 8] = [
    ("rad", "a2"),
    ("rad", "a3"),
    ("rad", "a4·Ξ4"),
    ("rad", "a5·Ξ5"),
    ("1", "Ξ4 (right foot contact)"),
    ("1", "Ξ5 (left foot contact)"),
    ("rad/s", "ȧ4·Ξ4, ȧ4 averaged over the last 0.01 s"),
    ("rad/s", "ȧ5·Ξ5, ȧ5 averaged over the last 0.01 s"),
];

const JOINTS: [&str; 5] = [
    "hip",
    "knee_right",
    "knee_left",
    "ankle_right",
    "ankle_left",
];
const TORQUES: [&str; 6] = [
    "right hip",
    "left hip",
    "right knee",
    "left knee",
    "right ankle",
    "left ankle",
];

/// The table, in the order of `<ModelVariables>`.
pub fn variables() -> Vec<Variable> {
    use Binding as B;
    use Causality::*;
    use VarType::*;
    use Variability::*;
    let mut b = Builder(Vec::new());
    let ht = ThetaPreset::Ht.weights();
    for (i, w) in ht.iter().enumerate() {
        b.add(
            format!("theta_{}", i + 1),
            Real,
            Parameter,
            Tunable,
            B::Theta(i),
            Some(*w),
            None,
            format!("feedback weight θ{} of eq. (19); default θ_HT", i + 1),
        );
    }
    b.add(
        "theta_9",
        Real,
        Parameter,
        Tunable,
        B::Theta(8),
        Some(0.0),
        None,
        "policy variance θ9 of eq. (20); 0 = deterministic actor",
    )
    .min = Some(0.0);
    b.add(
        "u0",
        Real,
        Parameter,
        Fixed,
        B::U0,
        Some(5.5),
        None,
        "tonic drive of the oscillators (gait speed)",
    );
    let v = b.add(
        "slope_deg",
        Real,
        Parameter,
        Fixed,
        B::SlopeDeg,
        Some(0.0),
        None,
        "terrain slope in degrees from x = slope_start; positive = up-slope",
    );
    v.min = Some(-44.0);
    v.max = Some(44.0);
    b.add(
        "slope_start",
        Real,
        Parameter,
        Fixed,
        B::SlopeStart,
        Some(DEFAULT_SLOPE_START_X),
        Some("m"),
        "x at which the slope begins (the hip starts at x = 0)",
    );
    b.add(
        "seed",
        Integer,
        Parameter,
        Fixed,
        B::Seed,
        Some(0.0),
        None,
        "seed of every random draw (initial perturbation, policy noise)",
    )
    .min = Some(0.0);
    b.add(
        "perturb_initial_posture",
        Boolean,
        Parameter,
        Fixed,
        B::PerturbInitialPosture,
        Some(0.0),
        None,
        "randomise the initial leg angles (uniform within ±0.02 rad)",
    );
    b.add(
        "actor_enabled",
        Boolean,
        Parameter,
        Fixed,
        B::ActorEnabled,
        Some(1.0),
        None,
        "internal θ actor on; off: the master plays the actor through u_1..u_6",
    );
    let v = b.add(
        "knee_stop",
        Integer,
        Parameter,
        Fixed,
        B::KneeStop,
        Some(0.0),
        None,
        "knee stop S(Δ): 0 = smooth (max(0, Δ)), 1 = as printed (step, needs step_size <= 1e-5)",
    );
    v.min = Some(0.0);
    v.max = Some(1.0);
    b.add(
        "step_size",
        Real,
        Parameter,
        Fixed,
        B::StepSize,
        Some(1e-4),
        Some("s"),
        "internal RK4 step; must divide 0.01 s",
    )
    .min = Some(1e-7);
    b.add(
        "stop_on_fall",
        Boolean,
        Parameter,
        Fixed,
        B::StopOnFall,
        Some(1.0),
        None,
        "end the simulation when the robot falls (FMI 2.0: fmi2DoStep returns fmi2Discard and fmi2Terminated is true; FMI 3.0: fmi3DoStep sets terminateSimulation, and returns early at the fall when early return is allowed)",
    );
    for (k, joint) in TORQUES.iter().enumerate() {
        b.add(
            format!("u_{}", k + 1),
            Real,
            Input,
            Continuous,
            B::Input(k),
            Some(0.0),
            None,
            format!(
                "indirect control signal of the {} oscillator: added to flexor {}, subtracted from extensor {} (sampled every 0.01 s); added to the internal actor's output when it is enabled",
                joint,
                2 * k + 1,
                2 * k + 2
            ),
        );
    }
    for (i, (name, unit, d)) in PHYSICAL.iter().enumerate() {
        b.output(*name, Real, B::Physical(i), Some(unit), *d);
    }
    for (i, (unit, d)) in OMEGA.iter().enumerate() {
        b.output(
            format!("omega_{}", i + 1),
            Real,
            B::Omega(i),
            Some(unit),
            format!("sensory feedback ω{}: {d}", i + 1),
        );
    }
    for i in 0..12 {
        b.output(
            format!("y_{}", i + 1),
            Real,
            B::NeuronOutput(i),
            None,
            format!(
                "output of neuron {} ({})",
                i + 1,
                if i % 2 == 0 { "flexor" } else { "extensor" }
            ),
        );
    }
    for (i, d) in TORQUES.iter().enumerate() {
        b.output(
            format!("tau_{}", i + 1),
            Real,
            B::Torque(i),
            Some("N.m"),
            format!("{d} torque of eq. (18), positive = extensor"),
        );
    }
    b.output(
        "contact_right",
        Boolean,
        B::Contact(0),
        None,
        "Ξ4: the right foot's vertical ground force is positive",
    );
    b.output(
        "contact_left",
        Boolean,
        B::Contact(1),
        None,
        "Ξ5: the left foot's vertical ground force is positive",
    );
    b.output(
        "cost",
        Real,
        B::Cost,
        None,
        "immediate cost of eq. (21) of the current state",
    );
    b.output(
        "fallen",
        Boolean,
        B::Fallen,
        None,
        "the robot has fallen: the hip below fall_height above the terrain, or a thigh past fall_thigh_angle",
    );
    for (j, name) in JOINTS.iter().enumerate() {
        for (axis, a) in ["x", "y"].iter().enumerate() {
            b.output(
                format!("{name}_{a}"),
                Real,
                B::Joint(j, axis),
                Some("m"),
                format!("{} {a} position", name.replace('_', " ")),
            );
        }
    }
    // Appended last so that the value references of the earlier rows stay as they were.
    for (leg, (name, which)) in [
        ("leg_offset_right", "right (front)"),
        ("leg_offset_left", "left (rear)"),
    ]
    .into_iter()
    .enumerate()
    {
        let v = b.add(
            name,
            Real,
            Parameter,
            Fixed,
            B::LegOffset(leg),
            Some(0.0),
            Some("rad"),
            format!(
                "turn of the initial posture's {which} leg from Taga's posture (docs/model.md §8), negative = forward; the leg stays straight and the hip keeps the lower ankle's clearance (docs/results.md §2.2 calibrates {} right, {} left)",
                CALIBRATED_LEG_OFFSETS[0], CALIBRATED_LEG_OFFSETS[1]
            ),
        );
        v.min = Some(-MAX_LEG_OFFSET);
        v.max = Some(MAX_LEG_OFFSET);
    }
    b.add(
        "slope_incline",
        Boolean,
        Parameter,
        Fixed,
        B::SlopeIncline,
        Some(0.0),
        None,
        "make the slope_deg slope by tilting gravity: the robot starts on it, slope_start is unused, and positions and angles are in the slope's frame (x along it, y along its normal)",
    );
    b.add(
        "slope_incline_from_gravity",
        Boolean,
        Parameter,
        Fixed,
        B::SlopeInclineFromGravity,
        Some(0.0),
        None,
        "with slope_incline: the CPG's feedback and the hip's passive damping read their angles from gravity's vertical instead of the slope's normal (the CLI's --angles-from gravity)",
    );
    b.add(
        "fall_height",
        Real,
        Parameter,
        Fixed,
        B::FallHeight,
        Some(FallParams::default().min_hip_height),
        Some("m"),
        "the robot has fallen (fallen, stop_on_fall) once the hip is below this height above the terrain",
    )
    .min = Some(0.0);
    b.add(
        "fall_thigh_angle",
        Real,
        Parameter,
        Fixed,
        B::FallThighAngle,
        Some(0.0),
        Some("rad"),
        "if above 0, the robot has also fallen once a thigh is turned further than this from the vertical, so that legs windmilling round a held-up hip do not count as walking (the CLI's --fall-thigh-angle; 0 = off, the specified fall; docs/ablations.md §5.13)",
    )
    .min = Some(0.0);
    let v = b.add(
        "rough_amplitude",
        Real,
        Parameter,
        Fixed,
        B::RoughAmplitude,
        Some(0.0),
        Some("m"),
        "if above 0, the ground is rough instead of sloped (the CLI's --terrain rough:A:SPACING:SEED, docs/model.md §3): flat to x = 0.5 m, then heights uniform in ±rough_amplitude every rough_spacing m, linear between; needs slope_deg = 0",
    );
    v.min = Some(0.0);
    v.max = Some(MAX_ROUGH_AMPLITUDE);
    let v = b.add(
        "rough_spacing",
        Real,
        Parameter,
        Fixed,
        B::RoughSpacing,
        Some(DEFAULT_ROUGH_SPACING),
        Some("m"),
        "with rough_amplitude: the distance between two random heights",
    );
    v.min = Some(MIN_ROUGH_SPACING);
    b.add(
        "rough_seed",
        Integer,
        Parameter,
        Fixed,
        B::RoughSeed,
        Some(DEFAULT_ROUGH_SEED as f64),
        None,
        "with rough_amplitude: the seed of the rough ground's heights (ChaCha8)",
    )
    .min = Some(0.0);
    b.0
}

/// A variable with its value reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Indexed {
    pub vr: u32,
    pub var: Variable,
}

/// The table with value references assigned per type.
pub fn indexed() -> Vec<Indexed> {
    let mut counters = [0u32; 3];
    variables()
        .into_iter()
        .map(|var| {
            let c = &mut counters[var.var_type as usize];
            let vr = *c;
            *c += 1;
            Indexed { vr, var }
        })
        .collect()
}

/// Lookup tables from value reference to variable, one per type.
#[derive(Debug, Clone)]
pub struct Dispatch {
    pub reals: Vec<Variable>,
    pub integers: Vec<Variable>,
    pub booleans: Vec<Variable>,
}

impl Dispatch {
    pub fn new() -> Self {
        let mut d = Dispatch {
            reals: Vec::new(),
            integers: Vec::new(),
            booleans: Vec::new(),
        };
        for iv in indexed() {
            match iv.var.var_type {
                VarType::Real => d.reals.push(iv.var),
                VarType::Integer => d.integers.push(iv.var),
                VarType::Boolean => d.booleans.push(iv.var),
            }
        }
        d
    }

    pub fn of(&self, t: VarType) -> &[Variable] {
        match t {
            VarType::Real => &self.reals,
            VarType::Integer => &self.integers,
            VarType::Boolean => &self.booleans,
        }
    }
}

impl Default for Dispatch {
    fn default() -> Self {
        Self::new()
    }
}

/// FNV-1a, for the GUID and the instantiation token.
pub(crate) struct Fnv(u64);

impl Fnv {
    pub(crate) fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    pub(crate) fn feed(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= *b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    /// The hash as a GUID string, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
    pub(crate) fn guid(&self) -> String {
        let h = self.0;
        let h2 = h.rotate_left(29) ^ 0x9e37_79b9_7f4a_7c15;
        format!(
            "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
            (h >> 32) as u32,
            (h >> 16) as u16,
            h as u16,
            (h2 >> 48) as u16,
            h2 & 0xffff_ffff_ffff
        )
    }
}

/// The GUID: a hash of the table, so any interface change changes it.
pub fn guid() -> String {
    // Every row's name, type, causality and value reference.
    let mut h = Fnv::new();
    h.feed(env!("CARGO_PKG_VERSION").as_bytes());
    for iv in indexed() {
        h.feed(iv.var.name.as_bytes());
        h.feed(&[
            iv.var.var_type as u8,
            iv.var.causality as u8,
            iv.var.variability as u8,
        ]);
        h.feed(&iv.vr.to_le_bytes());
    }
    h.guid()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_vrs_dense_per_type() {
        let all = indexed();
        let mut names: Vec<&str> = all.iter().map(|v| v.var.name.as_str()).collect();
        names.sort();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n, "duplicate variable names");
        let d = Dispatch::new();
        assert_eq!(d.reals.len() + d.integers.len() + d.booleans.len(), n);
        // 9 θ + u0 + slope + slope start + step_size + 6 inputs + 12 + 8 + 12 + 6 + cost
        // + 10 joints + 2 leg offsets + fall_height + fall_thigh_angle + rough_amplitude and
        // rough_spacing.
        assert_eq!(
            d.reals.len(),
            9 + 4 + 6 + 12 + 8 + 12 + 6 + 1 + 10 + 2 + 1 + 1 + 2
        );
        // The leg offsets come last, after the joints, so earlier value references are kept.
        let joint_vr = |name: &str| all.iter().find(|v| v.var.name == name).unwrap().vr;
        assert_eq!(joint_vr("leg_offset_right"), joint_vr("ankle_left_y") + 1);
        // And fall_height after them.
        assert_eq!(joint_vr("fall_height"), joint_vr("leg_offset_left") + 1);
        assert_eq!(joint_vr("fall_thigh_angle"), joint_vr("fall_height") + 1);
        // And rough ground's after them (its seed the last Integer).
        assert_eq!(
            joint_vr("rough_amplitude"),
            joint_vr("fall_thigh_angle") + 1
        );
        assert_eq!(joint_vr("rough_spacing"), joint_vr("rough_amplitude") + 1);
        assert_eq!(joint_vr("rough_seed"), joint_vr("knee_stop") + 1);
        assert_eq!(d.integers.len(), 3);
        assert_eq!(d.booleans.len(), 8);
        // So are slope_incline and slope_incline_from_gravity, after the outputs.
        assert_eq!(joint_vr("slope_incline"), joint_vr("fallen") + 1);
        assert_eq!(
            joint_vr("slope_incline_from_gravity"),
            joint_vr("slope_incline") + 1
        );
        assert!(guid().starts_with('{') && guid().len() == 38);
    }
}
