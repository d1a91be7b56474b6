//! Physics of the CPG-coupled biped against docs/model.md (§1–§9, §11).

use cpg_biped_core::params::PostureParams;
use cpg_biped_core::run::{simulate, RunConfig};
use cpg_biped_core::sim::{FallCause, Model, StateVector};
use cpg_biped_core::terrain::InclineVertical;
use cpg_biped_core::{Control, KneeStop, ModelParams, Simulation, Terrain, Theta, ThetaPreset};
use nalgebra::Vector2;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;

const G: f64 = 9.8;

/// Gravity only: no ground forces, no passive elements, no torques.
fn gravity_only() -> ModelParams {
    let mut p = ModelParams::default();
    p.ground.stiffness = 0.0;
    p.ground.damping = 0.0;
    p.passive.hip_damping = 0.0;
    p.passive.knee_damping = 0.0;
    p.passive.knee_stop_damping = 0.0;
    p.passive.knee_stop_stiffness = 0.0;
    let t = &mut p.torque;
    t.hip_flexor = 0.0;
    t.hip_extensor = 0.0;
    t.knee_flexor = 0.0;
    t.knee_extensor = 0.0;
    t.ankle_flexor = 0.0;
    t.ankle_extensor = 0.0;
    p.fall.min_hip_height = 1e-9;
    p
}

fn ht() -> Theta {
    ThetaPreset::Ht.theta(0.0)
}

fn run(p: &ModelParams, theta: Theta, seconds: f64) -> cpg_biped_core::gait::RunSummary {
    simulate(
        p,
        &RunConfig {
            theta,
            seed: 0,
            perturb: false,
            duration_s: seconds,
            stop_on_fall: true,
        },
    )
    .unwrap()
}

/// Hip x after `steps` deterministic θ_HT control steps.
fn hip_trajectory(p: &ModelParams, steps: usize) -> Vec<[f64; 2]> {
    let mut sim = Simulation::new(p.clone(), 0).unwrap();
    let c = Control::Deterministic(ht());
    (0..steps)
        .map(|_| {
            sim.step(&c).unwrap();
            [sim.state().x[0], sim.state().x[1]]
        })
        .collect()
}

#[test]
fn flying_linkage_conserves_energy() {
    for terrain in [Terrain::Level, Terrain::incline(5.7)] {
        let mut p = gravity_only();
        p.terrain = terrain.clone();
        let mut sim = Simulation::new(p, 0).unwrap();
        // Give every coordinate a velocity so that all coupling terms act.
        let x = &mut sim.state_mut().x;
        for (i, v) in [0.7, 1.3, 2.0, -1.5, 3.0, -2.5].iter().enumerate() {
            x[6 + i] = *v;
        }
        let e0 = sim.mechanical_energy();
        let mut max_rel: f64 = 0.0;
        for _ in 0..100 {
            sim.step(&Control::External([0.0; 6])).unwrap();
            max_rel = max_rel.max(((sim.mechanical_energy() - e0) / e0).abs());
        }
        assert!((sim.time() - 1.0).abs() < 1e-12);
        assert!(
            max_rel < 1e-6,
            "{terrain:?}: energy drift {max_rel:e} over 1 s"
        );
        // The linkage did move: the thigh turned by more than a radian.
        assert!((sim.state().x[2] - ModelParams::default().posture.right_leg_angle).abs() > 1.0);
    }
}

#[test]
fn on_an_incline_a_body_at_rest_falls_along_tilted_gravity() {
    let mut p = gravity_only();
    p.terrain = Terrain::incline(5.7);
    let model = Model::new(p).unwrap();
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0);
    let x0: StateVector = model.initial_state(false, &mut rng);
    let (dx, _, _) = model.evaluate(&x0, &model.ankles(&x0), &Default::default());
    let (sin, cos) = 5.7f64.to_radians().sin_cos();
    assert!((dx[6] + G * sin).abs() < 1e-12, "along the slope {}", dx[6]);
    assert!(
        (dx[7] + G * cos).abs() < 1e-12,
        "along the normal {}",
        dx[7]
    );
    for i in 8..12 {
        assert!(dx[i].abs() < 1e-12, "angular acceleration {i}: {}", dx[i]);
    }
}

/// The largest difference, in the air, between the accelerations on an incline of 5.7° (hip
/// damping `hip_damping`, angles read from `vertical`) and those on level ground of the state
/// turned by α: hip vectors rotated by α and every segment angle φ (from the model's +x)
/// becoming φ − α; and between the feedback ω each reads. 20 random states; the knee's passive
/// elements act on relative angles and stay on. Also checks that the incline does feel the
/// tilt (its accelerations differ unturned).
fn incline_against_turned_level(hip_damping: f64, vertical: InclineVertical) -> (f64, f64) {
    let alpha = 5.7f64.to_radians();
    let mut level = ModelParams::default();
    level.ground.stiffness = 0.0;
    level.ground.damping = 0.0;
    level.passive.hip_damping = hip_damping;
    level.torque = gravity_only().torque;
    let mut inclined = level.clone();
    inclined.terrain = Terrain::incline_from(5.7, vertical);
    let (mut level_sim, mut inclined_sim) = (
        Simulation::new(level.clone(), 0).unwrap(),
        Simulation::new(inclined.clone(), 0).unwrap(),
    );
    let (level, inclined) = (Model::new(level).unwrap(), Model::new(inclined).unwrap());
    let turn = nalgebra::Rotation2::new(alpha);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3);
    let (mut worst_motion, mut worst_feedback) = (0.0f64, 0.0f64);
    for _ in 0..20 {
        let mut x: StateVector = inclined.initial_state(false, &mut rng);
        for i in 2..12 {
            x[i] += rand::RngExt::random_range(&mut rng, -0.5..0.5);
        }
        let mut turned = x;
        let hip = turn * Vector2::new(x[0], x[1]);
        let hip_v = turn * Vector2::new(x[6], x[7]);
        (turned[0], turned[1], turned[6], turned[7]) = (hip.x, hip.y, hip_v.x, hip_v.y);
        for i in 2..6 {
            turned[i] -= alpha;
        }
        let none = Default::default();
        let (dx, _, _) = inclined.evaluate(&x, &inclined.ankles(&x), &none);
        let (dx_level, _, _) = level.evaluate(&turned, &level.ankles(&turned), &none);
        let hip_a = turn * Vector2::new(dx[6], dx[7]);
        worst_motion = worst_motion.max((hip_a - Vector2::new(dx_level[6], dx_level[7])).norm());
        for i in 8..12 {
            worst_motion = worst_motion.max((dx[i] - dx_level[i]).abs());
        }
        let (dx_unturned, _, _) = level.evaluate(&x, &level.ankles(&x), &none);
        assert!((dx[6] - dx_unturned[6]).abs() > 0.5);
        // The feedback ω (thigh angles; in the air the contact terms are 0).
        inclined_sim.state_mut().x = x;
        level_sim.state_mut().x = turned;
        let (w, w_level) = (inclined_sim.feedback(), level_sim.feedback());
        for k in 0..2 {
            worst_feedback = worst_feedback.max((w[k] - w_level[k]).abs());
        }
    }
    (worst_motion, worst_feedback)
}

/// In the air, an incline moves as level ground turned by its angle. With the angles read
/// from the slope's normal that holds only without the hip's damping, which grows with the
/// thigh's angle from that normal; read from gravity it holds with everything on, and the
/// feedback is the turned body's too.
#[test]
fn an_incline_is_level_ground_turned_by_its_angle() {
    let (motion, _) = incline_against_turned_level(0.0, InclineVertical::SlopeNormal);
    assert!(motion < 1e-9, "slope normal, no hip damping: {motion}");
    let (motion, feedback) = incline_against_turned_level(10.0, InclineVertical::SlopeNormal);
    assert!(
        motion > 1e-2,
        "slope normal: the hip damping is the normal's: {motion}"
    );
    assert!((feedback - 5.7f64.to_radians()).abs() < 1e-12, "{feedback}");
    let (motion, feedback) = incline_against_turned_level(10.0, InclineVertical::Gravity);
    assert!(motion < 1e-9, "gravity: {motion}");
    assert!(feedback < 1e-12, "gravity: feedback differs by {feedback}");
}

#[test]
fn released_from_rest_every_point_falls_at_g() {
    let p = gravity_only();
    let model = Model::new(p.clone()).unwrap();
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0);
    let x0: StateVector = model.initial_state(false, &mut rng);
    let anchors = model.ankles(&x0);
    let (dx, _, _) = model.evaluate(&x0, &anchors, &Default::default());
    assert!(dx[6].abs() < 1e-12, "hip x acceleration {}", dx[6]);
    assert!((dx[7] + G).abs() < 1e-12, "hip y acceleration {}", dx[7]);
    for i in 8..12 {
        assert!(dx[i].abs() < 1e-12, "angular acceleration {i}: {}", dx[i]);
    }
    // Integrated: after 0.5 s every joint is g t²/2 lower, and nothing moved sideways.
    let mut sim = Simulation::new(p, 0).unwrap();
    let before = sim.outputs().joints;
    for _ in 0..50 {
        sim.step(&Control::External([0.0; 6])).unwrap();
    }
    let after = sim.outputs().joints;
    let drop = 0.5 * G * 0.25;
    for (b, a) in before.iter().zip(after.iter()) {
        assert!((b[0] - a[0]).abs() < 1e-12);
        assert!(
            ((b[1] - a[1]) - drop).abs() < 1e-9,
            "dropped {} not {drop}",
            b[1] - a[1]
        );
    }
}

#[test]
fn zero_neural_drive_collapses() {
    let mut p = ModelParams::default();
    p.oscillator.u0 = 0.0;
    let s = run(&p, ThetaPreset::Zero.theta(0.0), 3.0);
    assert!(s.fell, "no fall with u0 = 0: {s:?}");
    assert!(s.fall_time_s.unwrap() < 3.0);
}

#[test]
fn theta_ht_walks_with_the_reference_gait() {
    let s = run(&ModelParams::default(), ht(), 60.0);
    assert!(!s.fell, "θ_HT fell: {s:?}");
    let period = s.stride_period_s.unwrap();
    let speed = s.speed_mps.unwrap();
    assert!((period / 1.13 - 1.0).abs() < 0.05, "stride period {period}");
    assert!((speed / 1.31 - 1.0).abs() < 0.05, "speed {speed}");
    assert!(s.strides >= 20);
    // Average hip height of a walking gait, docs/model.md §11.
    assert!(
        (s.mean_hip_height_m - 1.025).abs() < 0.01,
        "{}",
        s.mean_hip_height_m
    );
}

#[test]
fn hip_x_matches_the_reference_implementations() {
    let traj = hip_trajectory(&ModelParams::default(), 200);
    let (x1, x2) = (traj[99][0], traj[199][0]);
    assert!((x1 - 1.4972).abs() < 1e-3, "x(1 s) = {x1}");
    assert!((x2 - 2.5094).abs() < 1e-3, "x(2 s) = {x2}");
}

#[test]
fn paper_thetas_walk_on_level_ground() {
    for preset in [
        ThetaPreset::Ht,
        ThetaPreset::Rl,
        ThetaPreset::RlFlat,
        ThetaPreset::RlSlope,
    ] {
        let s = run(&ModelParams::default(), preset.theta(0.0), 20.0);
        assert!(!s.fell, "{preset:?} fell at {:?}", s.fall_time_s);
        assert!(
            s.distance_m > 20.0,
            "{preset:?} only reached {} m",
            s.distance_m
        );
    }
}

/// θ1 ≈ −θ2 ≈ −30 feeds each hip about the sum of both thigh angles: the legs windmill round the
/// hip, which stays up, and docs/model.md's fall (the hip height) never comes. With
/// `fall.max_thigh_angle` it is a fall within the first swing, and the paper's θ walk on
/// bit for bit (docs/ablations.md §5.13).
#[test]
fn windmilling_legs_fall_only_with_the_thigh_limit() {
    let windmill = Theta::new([-30.0, 29.0, 0.24, 2.15, 0.03, 0.25, 0.08, 4.14], 0.0);
    let p = ModelParams::default();
    let s = run(&p, windmill, 5.0);
    assert!(
        !s.fell,
        "the windmill fell by the hip at {:?}",
        s.fall_time_s
    );
    assert!(
        s.distance_m > 100.0,
        "not a windmill: {} m in 5 s",
        s.distance_m
    );

    let mut limited = p.clone();
    limited.fall.max_thigh_angle = Some(std::f64::consts::FRAC_PI_2);
    let mut sim = Simulation::new(limited.clone(), 0).unwrap();
    while !sim.fallen() && sim.time() < 1.0 {
        sim.step(&Control::Deterministic(windmill)).unwrap();
    }
    let fall = sim.fall().expect("no fall within 1 s with the thigh limit");
    assert_eq!(fall.cause, FallCause::ThighOverturned);
    assert!(fall.time_s < 0.5, "fell only at {} s", fall.time_s);
    let thigh_from_vertical = sim.outputs().physical[2..4]
        .iter()
        .fold(0.0, |m: f64, a| m.max(a.abs()));
    assert!(thigh_from_vertical > std::f64::consts::FRAC_PI_2);

    for preset in [ThetaPreset::Ht, ThetaPreset::RlFlat, ThetaPreset::RlSlope] {
        let theta = preset.theta(0.0);
        assert_eq!(
            run(&limited, theta, 20.0),
            run(&p, theta, 20.0),
            "{preset:?}"
        );
    }
}

#[test]
fn theta_ht_falls_uphill_and_walks_downhill() {
    for deg in [2.9, 5.7] {
        let mut p = ModelParams::default();
        p.terrain = Terrain::slope(deg);
        let up = run(&p, ht(), 10.0);
        assert!(
            up.fell && up.fall_time_s.unwrap() < 10.0,
            "{deg}° up: {up:?}"
        );
        p.terrain = Terrain::slope(-deg);
        let down = run(&p, ht(), 20.0);
        assert!(!down.fell, "{deg}° down fell at {:?}", down.fall_time_s);
        assert!(down.distance_m > 20.0);
    }
}

#[test]
fn finer_dt_agrees_after_five_seconds() {
    let coarse = *hip_trajectory(&ModelParams::default(), 500).last().unwrap();
    let mut fine_p = ModelParams::default();
    fine_p.timing.dt = 1e-5;
    let fine = *hip_trajectory(&fine_p, 500).last().unwrap();
    let d = Vector2::from(coarse) - Vector2::from(fine);
    assert!(d.norm() < 0.05, "hip at 5 s: {coarse:?} vs {fine:?}");
    assert!(coarse[0] > 5.5, "not walking: {coarse:?}");
}

#[test]
fn as_printed_knee_stop_walks_at_fine_dt() {
    let mut p = ModelParams::default();
    p.passive.knee_stop = KneeStop::AsPrinted;
    p.timing.dt = 1e-5;
    let s = run(&p, ht(), 10.0);
    assert!(!s.fell, "as-printed knee stop fell at {:?}", s.fall_time_s);
    assert!(s.distance_m > 10.0);
}

fn stochastic_run(seed: u64) -> Vec<f64> {
    let mut sim = Simulation::new(ModelParams::default(), seed).unwrap();
    sim.reset(Some(seed), true);
    let c = Control::Stochastic(ThetaPreset::Ht.theta(0.1));
    let mut out = Vec::new();
    for _ in 0..300 {
        sim.step(&c).unwrap();
        out.extend(sim.state().x.iter().copied());
    }
    out
}

#[test]
fn same_seed_is_bit_identical_and_other_seeds_differ() {
    let a = stochastic_run(7);
    let b = stochastic_run(7);
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    let c = stochastic_run(8);
    assert!(a.iter().zip(&c).any(|(x, y)| x != y));
}

#[test]
fn snapshot_restore_continues_bit_identically() {
    let c = Control::Stochastic(ThetaPreset::Ht.theta(0.05));
    let mut sim = Simulation::new(ModelParams::default(), 3).unwrap();
    sim.reset(Some(3), true);
    for _ in 0..200 {
        sim.step(&c).unwrap();
    }
    let snap = sim.snapshot();
    let json = serde_json::to_string(&snap).unwrap();
    let mut reference = Vec::new();
    for _ in 0..300 {
        reference.push(sim.step(&c).unwrap().cost);
    }
    let end = sim.snapshot();
    for restored in [snap.clone(), serde_json::from_str(&json).unwrap()] {
        let mut other = Simulation::new(ModelParams::default(), 99).unwrap();
        other.restore(restored).unwrap();
        let costs: Vec<f64> = (0..300).map(|_| other.step(&c).unwrap().cost).collect();
        assert!(costs
            .iter()
            .zip(&reference)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(other.snapshot(), end);
    }
}

#[test]
fn invalid_parameters_name_their_field() {
    type Mutation = Box<dyn Fn(&mut ModelParams)>;
    let cases: Vec<(Mutation, &str)> = vec![
        (Box::new(|p| p.body.thigh_mass = -1.0), "body.thigh_mass"),
        (Box::new(|p| p.body.shank_length = 0.0), "body.shank_length"),
        (
            Box::new(|p| p.oscillator.tau_hip = f64::NAN),
            "oscillator.tau_hip",
        ),
        (
            Box::new(|p| p.oscillator.u0 = f64::INFINITY),
            "oscillator.u0",
        ),
        (Box::new(|p| p.timing.dt = 3e-3), "timing.dt"),
        (Box::new(|p| p.timing.dt = 0.02), "timing.dt"),
        (Box::new(|p| p.ground.stiffness = -5.0), "ground.stiffness"),
        (
            Box::new(|p| p.terrain = Terrain::slope(f64::NAN)),
            "terrain.degrees",
        ),
        (
            Box::new(|p| p.posture.perturbation = -0.1),
            "posture.perturbation",
        ),
        (
            Box::new(|p| p.fall.min_hip_height = 0.0),
            "fall.min_hip_height",
        ),
        (
            Box::new(|p| p.fall.max_thigh_angle = Some(f64::NAN)),
            "fall.max_thigh_angle",
        ),
    ];
    for (mutate, field) in cases {
        let mut p = ModelParams::default();
        mutate(&mut p);
        let err = Simulation::new(p, 0).unwrap_err().to_string();
        assert!(
            err.contains(&format!("`{field}`")),
            "{err} should name {field}"
        );
    }
    // Unknown fields in a JSON parameter file are rejected too.
    let err = serde_json::from_str::<ModelParams>(r#"{"body": {"thigh_mas": 7}}"#).unwrap_err();
    assert!(err.to_string().contains("thigh_mas"), "{err}");
    // A non-finite external action names its index.
    let mut sim = Simulation::new(ModelParams::default(), 0).unwrap();
    let err = sim
        .step(&Control::External([0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0]))
        .unwrap_err();
    assert!(err.to_string().contains("action[2]"), "{err}");
}

#[test]
fn leg_offsets_turn_straight_legs_and_are_bounded_by_name() {
    let p = ModelParams::default();
    let turned = p
        .posture
        .with_leg_offsets([-0.08, -0.04], ["right", "left"], &p.body)
        .unwrap();
    assert_eq!(turned.right_leg_angle, p.posture.right_leg_angle - 0.08);
    assert_eq!(turned.left_leg_angle, p.posture.left_leg_angle - 0.04);
    // Zero offsets are Taga's posture exactly (the hip height is not recomputed).
    let same = p
        .posture
        .with_leg_offsets([0.0; 2], ["right", "left"], &p.body);
    assert_eq!(same.unwrap(), p.posture);
    // The lower ankle keeps its clearance above level ground.
    let model = |posture| {
        let mut q = p.clone();
        q.posture = posture;
        Model::new(q).unwrap()
    };
    let lowest = |m: &Model| {
        let x = m.initial_state(false, &mut ChaCha8Rng::seed_from_u64(0));
        let [r, l] = m.ankles(&x);
        r.y.min(l.y)
    };
    let (before, after) = (lowest(&model(p.posture)), lowest(&model(turned)));
    assert!((before - after).abs() < 1e-12, "{before} vs {after}");
    assert!(before > 0.0 && before < 0.01, "{before}");
    for (offsets, field) in [([0.6, 0.0], "right"), ([0.0, f64::NAN], "left")] {
        let err = p
            .posture
            .with_leg_offsets(offsets, ["right", "left"], &p.body)
            .unwrap_err()
            .to_string();
        assert!(err.contains(&format!("`{field}`")), "{err}");
    }
}

/// `leg_offsets` reads back the shortest offsets that give a turned posture exactly, so
/// that a model can be named by the `--leg-offsets` that make it.
#[test]
fn leg_offsets_are_read_back_exactly_and_short() {
    let p = ModelParams::default();
    for offsets in [[-0.08, -0.04], [0.1, 0.0], [0.0, -0.3], [0.123456789, -0.5]] {
        let turned = p
            .posture
            .with_leg_offsets(offsets, ["right", "left"], &p.body)
            .unwrap();
        assert_ne!(turned, p.posture);
        assert_eq!(turned.leg_offsets(&p.body), Some(offsets));
    }
    // -0.08 is not the difference of the angles, but gives the same one.
    let calibrated = p.posture.right_leg_angle - 0.08;
    assert_ne!(calibrated - p.posture.right_leg_angle, -0.08);
    assert_eq!(p.posture.leg_offsets(&p.body), Some([0.0, 0.0]));
    // The perturbation is not the posture's shape; a moved hip or a bent knee is.
    let wider = PostureParams {
        perturbation: 0.05,
        ..p.posture
    };
    assert_eq!(wider.leg_offsets(&p.body), Some([0.0, 0.0]));
    let moved = PostureParams {
        hip_x: 0.5,
        ..p.posture
    };
    assert_eq!(moved.leg_offsets(&p.body), None);
    let bent = PostureParams {
        hip_height: 1.0,
        ..p.posture
    };
    assert_eq!(bent.leg_offsets(&p.body), None);
}

/// A model round-trips through its JSON; a member it does not have or an invalid value is
/// an error naming it.
#[test]
fn a_model_reads_back_from_its_json_or_names_the_problem() {
    let mut turned = ModelParams::default();
    turned.fall.max_thigh_angle = Some(1.5);
    turned.terrain = Terrain::slope(2.9);
    let text = serde_json::to_string(&turned).unwrap();
    assert_eq!(ModelParams::from_json(&text).unwrap(), turned);
    let unknown = text.replace("\"fall\":{", "\"fall\":{\"max_hip\":1,");
    let err = ModelParams::from_json(&unknown).unwrap_err().to_string();
    assert!(err.contains("unknown field `max_hip`"), "{err}");
    let negative = text.replace("\"max_thigh_angle\":1.5", "\"max_thigh_angle\":-1");
    let err = ModelParams::from_json(&negative).unwrap_err().to_string();
    assert!(err.contains("`fall.max_thigh_angle`"), "{err}");
}

#[test]
fn divergent_state_is_reported_not_returned() {
    let mut sim = Simulation::new(ModelParams::default(), 0).unwrap();
    // An absurd action drives the neurons and torques to overflow.
    let mut result = Ok(());
    for _ in 0..100 {
        match sim.step(&Control::External([1e300; 6])) {
            Ok(_) => {}
            Err(e) => {
                result = Err(e);
                break;
            }
        }
    }
    let err = result.expect_err("a 1e300 drive must overflow");
    assert!(
        matches!(err, cpg_biped_core::Error::NonFinite { .. }),
        "{err}"
    );
    assert!(sim.fallen());
    assert!(
        sim.state().x.iter().all(|v| v.is_finite()),
        "state left non-finite"
    );
}

#[test]
fn sub_interval_stepping_equals_whole_intervals() {
    let c = Control::Stochastic(ThetaPreset::Ht.theta(0.02));
    let mut whole = Simulation::new(ModelParams::default(), 4).unwrap();
    whole.reset(Some(4), true);
    let mut pieces = whole.clone();
    for _ in 0..150 {
        whole.step(&c).unwrap();
    }
    let mut left = 15_000u64;
    for chunk in [37u64, 100, 1, 263].iter().cycle() {
        let k = (*chunk).min(left);
        pieces.advance_steps(k, &c).unwrap();
        left -= k;
        if left == 0 {
            break;
        }
    }
    assert_eq!(whole.snapshot(), pieces.snapshot());
}

/// The observation is ω, then the physical state, then the neurons' outputs, as its doc says.
#[test]
fn the_observation_is_feedback_then_physical_state_then_neurons() {
    let mut sim = Simulation::new(ModelParams::default(), 3).unwrap();
    sim.reset(Some(3), true);
    for _ in 0..37 {
        sim.step(&Control::Deterministic(ThetaPreset::Ht.theta(0.0)))
            .unwrap();
    }
    let (observation, out) = (sim.observation(), sim.outputs());
    let expected: Vec<f64> = sim
        .feedback()
        .iter()
        .chain(&out.physical)
        .chain(&out.neuron_outputs)
        .copied()
        .collect();
    assert_eq!(observation.to_vec(), expected);
    assert_eq!(
        observation[8],
        sim.state().x[0],
        "x1, the hip's forward position"
    );
}
