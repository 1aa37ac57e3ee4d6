//! Panda kinematics: FK against hand-computed poses and the DH table, the Jacobian
//! against finite differences, IK convergence and limits, URDF errors, reachability.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use std::time::Duration;

use hal::kinematics::{
    Chain, ChainError, IkConfig, IkError, IkSolver, PANDA_URDF, UnreachableReason,
    check_trajectory, ik_step, pose_distance, solve,
};
use hal::{CartesianTrajectory, JointVector, Pose, Vec3, Waypoint};
use nalgebra::{Matrix3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn panda() -> Chain {
    Chain::panda().expect("the embedded URDF loads")
}

fn ready() -> JointVector {
    JointVector::from_column_slice(&[
        0.0,
        -FRAC_PI_4,
        0.0,
        -3.0 * FRAC_PI_4,
        0.0,
        FRAC_PI_2,
        FRAC_PI_4,
    ])
}

/// Franka's modified-DH table (a, d, α), written out again here so that the URDF's
/// transcription is checked against the source, not against itself.
const DH: [(f64, f64, f64); 7] = [
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -FRAC_PI_2),
    (0.0, 0.316, FRAC_PI_2),
    (0.0825, 0.0, FRAC_PI_2),
    (-0.0825, 0.384, -FRAC_PI_2),
    (0.0, 0.0, FRAC_PI_2),
    (0.088, 0.0, FRAC_PI_2),
];
const FLANGE_D: f64 = 0.107;

/// T = Π RotX(α) TransX(a) RotZ(θ) TransZ(d), then TransZ(0.107) to the flange.
fn dh_flange(q: &JointVector) -> Pose {
    let mut t = Pose::identity();
    for (i, (a, d, alpha)) in DH.iter().enumerate() {
        t =
            t * Pose::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_euler_angles(*alpha, 0.0, 0.0),
            ) * Pose::translation(*a, 0.0, 0.0)
                * Pose::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, q[i]),
                )
                * Pose::translation(0.0, 0.0, *d);
    }
    t * Pose::translation(0.0, 0.0, FLANGE_D)
}

fn assert_pose_near(a: &Pose, b: &Pose, tol: f64) {
    let (p, o) = pose_distance(a, b);
    assert!(
        p < tol && o < tol,
        "poses differ by {p:e} m, {o:e} rad:\n{a}\n{b}"
    );
}

/// Joint configurations at least `inset` rad inside the limits.
fn config_inside(inset: f64) -> impl Strategy<Value = JointVector> {
    let chain = panda();
    let (lo, hi) = (chain.lower_limits(), chain.upper_limits());
    proptest::array::uniform7(0.0..1.0f64).prop_map(move |u| {
        JointVector::from_fn(|i, _| lo[i] + inset + (hi[i] - lo[i] - 2.0 * inset) * u[i])
    })
}

#[test]
fn ready_pose_flange_matches_the_hand_computed_pose() {
    // By hand from the DH table (q1 = q3 = q5 = 0 keeps the arm in the x-z plane), and
    // cross-checked with an independent matrix product of the table: flange at
    // (0.306891, 0, 0.590282) m, z axis straight down, x axis at −45° about z.
    let chain = panda();
    let f = chain.fk(&ready());
    let p = f.translation.vector;
    assert!(
        (p - Vec3::new(0.306890566593, 0.0, 0.590282052303)).norm() < 1e-9,
        "{p}"
    );
    let r: Matrix3<f64> = f.rotation.to_rotation_matrix().into_inner();
    let s = FRAC_PI_4.sin();
    let expected = Matrix3::new(s, -s, 0.0, -s, -s, 0.0, 0.0, 0.0, -1.0);
    assert!((r - expected).norm() < 1e-12, "{r}");
    assert!((r.column(2) - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
}

#[test]
fn zero_pose_stands_straight_up_with_the_flange_down() {
    // q = 0: the link lengths stack up to 0.333 + 0.316 + 0.384 = 1.033 m; the a = ±0.0825
    // elbow offsets cancel; J7's a = 0.088 sets x; the last two α = π/2 turn the flange
    // z axis down, so the 0.107 m flange offset lowers it to 0.926 m. R = RotX(π).
    let f = panda().fk(&JointVector::zeros());
    assert!((f.translation.vector - Vec3::new(0.088, 0.0, 0.926)).norm() < 1e-12);
    let r: Matrix3<f64> = f.rotation.to_rotation_matrix().into_inner();
    assert!(
        (r - Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0))).norm() < 1e-12,
        "{r}"
    );
}

#[test]
fn a_generic_configuration_matches_an_independent_dh_product() {
    // Values from a separate script multiplying the DH table (not this crate's code).
    let q = JointVector::from_column_slice(&[0.3, -0.5, 0.2, -2.0, 0.4, 1.8, -0.6]);
    let m = panda().fk(&q).to_homogeneous();
    #[rustfmt::skip]
    let expected = [
        0.468014368767, 0.875982303874, 0.116694275466, 0.339647031508,
        0.789354585504, -0.473750290744, 0.390486876045, 0.249704810303,
        0.397343540241, -0.090640307363, -0.913182591659, 0.681516278965,
    ];
    for (k, e) in expected.iter().enumerate() {
        let v = m[(k / 4, k % 4)];
        assert!(
            (v - e).abs() < 1e-11,
            "entry ({}, {}): {v} vs {e}",
            k / 4,
            k % 4
        );
    }
}

#[test]
fn the_panda_chain_has_the_published_limits() {
    let chain = panda();
    let lo = [
        -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973,
    ];
    let hi = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973];
    let v = [2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100];
    for (i, j) in chain.joints().iter().enumerate() {
        assert_eq!(j.name, format!("panda_joint{}", i + 1));
        assert_eq!((j.lower, j.upper, j.max_velocity), (lo[i], hi[i], v[i]));
    }
    assert_eq!(chain.base_link(), "panda_link0");
    assert_eq!(chain.flange_link(), "panda_link8");
    assert_pose_near(
        chain.flange_offset(),
        &Pose::translation(0.0, 0.0, 0.107),
        1e-15,
    );
}

#[test]
fn the_tool_offset_is_applied_in_the_flange_frame() {
    let tool = Pose::from_parts(
        Translation3::new(0.0, 0.0, 0.1034),
        UnitQuaternion::from_euler_angles(0.0, 0.0, -FRAC_PI_4),
    );
    let chain = panda().with_tool(tool);
    let frames = chain.frames(&ready());
    assert_pose_near(&frames.tool, &(frames.flange * tool), 1e-15);
    assert_pose_near(&chain.fk(&ready()), &frames.tool, 1e-15);
    assert_pose_near(&chain.fk_flange(&ready()), &frames.flange, 1e-15);
    // With the flange pointing down, a 0.1034 m tool ends that much lower: libfranka's
    // ready pose for the Franka Hand, (0.3069, 0, 0.4869).
    let p = frames.tool.translation.vector;
    assert!((p - Vec3::new(0.306890566593, 0.0, 0.590282052303 - 0.1034)).norm() < 1e-9);
    assert_pose_near(
        &(frames.links[6] * chain.flange_offset()),
        &frames.flange,
        1e-15,
    );
}

#[test]
fn urdf_errors_say_what_is_wrong() {
    assert!(matches!(
        Chain::from_urdf_str("<robot", "a", "b"),
        Err(ChainError::Parse(_))
    ));
    match Chain::from_urdf_str(PANDA_URDF, "panda_link0", "panda_hand") {
        Err(ChainError::MissingLink { link, available }) => {
            assert_eq!(link, "panda_hand");
            assert!(available.contains("panda_link8"), "{available}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        Chain::from_urdf_str(PANDA_URDF, "panda_link8", "panda_link0"),
        Err(ChainError::NoPath {
            base: "panda_link8".into(),
            tip: "panda_link0".into()
        })
    );
    match Chain::from_urdf_str(PANDA_URDF, "panda_link0", "panda_link5") {
        Err(e @ ChainError::JointCount { found: 5, .. }) => {
            assert!(e.to_string().contains("panda_joint5"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let prismatic = PANDA_URDF.replacen(
        r#"<joint name="panda_joint3" type="revolute">"#,
        r#"<joint name="panda_joint3" type="prismatic">"#,
        1,
    );
    assert!(matches!(
        Chain::from_urdf_str(&prismatic, "panda_link0", "panda_link8"),
        Err(ChainError::UnsupportedJoint { joint, .. }) if joint == "panda_joint3"
    ));
    let inverted = PANDA_URDF.replacen(
        r#"lower="-1.7628" upper="1.7628""#,
        r#"lower="1" upper="-1""#,
        1,
    );
    assert!(matches!(
        Chain::from_urdf_str(&inverted, "panda_link0", "panda_link8"),
        Err(ChainError::BadJoint { joint, .. }) if joint == "panda_joint2"
    ));
}

#[test]
fn fixed_joints_fold_into_the_neighbouring_transforms() {
    // Base mounted 0.5 m up through a fixed joint, a fixed TCP link after the flange.
    let urdf = PANDA_URDF
        .replacen(
            "<link name=\"panda_link0\"/>",
            "<link name=\"world\"/><link name=\"panda_link0\"/><link name=\"tcp\"/>\n\
             <joint name=\"mount\" type=\"fixed\"><parent link=\"world\"/><child link=\"panda_link0\"/>\
             <origin xyz=\"0 0 0.5\" rpy=\"0 0 0\"/></joint>\n\
             <joint name=\"tcp_joint\" type=\"fixed\"><parent link=\"panda_link8\"/><child link=\"tcp\"/>\
             <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/></joint>",
            1,
        );
    let chain = Chain::from_urdf_str(&urdf, "world", "tcp").expect("loads");
    let expected =
        Pose::translation(0.0, 0.0, 0.5) * panda().fk(&ready()) * Pose::translation(0.0, 0.0, 0.1);
    assert_pose_near(&chain.fk(&ready()), &expected, 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn fk_matches_the_dh_table(q in config_inside(0.0)) {
        let a = panda().fk(&q);
        let b = dh_flange(&q);
        let (p, o) = pose_distance(&a, &b);
        prop_assert!(p < 1e-12 && o < 1e-12, "{p:e} m, {o:e} rad");
    }

    #[test]
    fn jacobian_matches_central_differences(q in config_inside(0.0)) {
        let chain = panda().with_tool(Pose::from_parts(
            Translation3::new(0.01, -0.02, 0.15),
            UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4),
        ));
        let jac = chain.jacobian(&q);
        let h = 1e-5;
        for i in 0..7 {
            let mut plus = q;
            plus[i] += h;
            let mut minus = q;
            minus[i] -= h;
            let (tp, tm) = (chain.fk(&plus), chain.fk(&minus));
            let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
            // dR/dq · Rᵀ = [ω]×, so R(q+h)·R(q−h)ᵀ is a rotation by 2h·ω.
            let w = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
            for r in 0..3 {
                prop_assert!((jac[(r, i)] - v[r]).abs() < 1e-6, "linear ({r}, {i}): {} vs {}", jac[(r, i)], v[r]);
                prop_assert!((jac[(3 + r, i)] - w[r]).abs() < 1e-6, "angular ({r}, {i}): {} vs {}", jac[(3 + r, i)], w[r]);
            }
        }
    }

    #[test]
    fn one_step_respects_position_and_velocity_limits(
        q in config_inside(0.0),
        target in config_inside(0.0),
        dt in 0.001..0.5f64,
    ) {
        let chain = panda();
        let cfg = IkConfig::default();
        // A goal far out of reach pushes joints into their limits as hard as possible.
        let goal = Pose::translation(1.5, -0.5, 0.2) * chain.fk(&target);
        let next = ik_step(&chain, &q, &goal, dt, &cfg).expect("a step always exists");
        prop_assert!(chain.within_limits(&next), "{next}");
        let v = chain.velocity_limits();
        for i in 0..7 {
            prop_assert!((next[i] - q[i]).abs() <= v[i] * dt + 1e-12);
            // Outside the margin band, the margin is kept too.
            let j = &chain.joints()[i];
            if q[i] >= j.lower + cfg.limit_margin && q[i] <= j.upper - cfg.limit_margin {
                prop_assert!(next[i] >= j.lower + cfg.limit_margin - 1e-12);
                prop_assert!(next[i] <= j.upper - cfg.limit_margin + 1e-12);
            }
        }
    }
}

proptest! {
    // A fixed seed: from a start within 0.3 rad of a solution, differential IK fails for
    // about 1 target in 30 000 (measured), each time with a joint pinned at its limit; a
    // seed keeps that rare local minimum from making CI flaky.
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: RngSeed::Fixed(20_260_101),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn ik_reaches_targets_from_a_different_configuration(
        q_target in config_inside(0.3),
        offset in proptest::array::uniform7(-0.3..0.3f64),
    ) {
        let chain = panda();
        let q0 = chain.clamp(&(q_target + JointVector::from_column_slice(&offset)));
        let target = chain.fk(&q_target);
        let sol = solve(&chain, &q0, &target, &IkConfig::default())
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let (p, o) = pose_distance(&chain.fk(&sol.q), &target);
        prop_assert!(p <= 1e-4, "{} mm", p * 1e3);
        prop_assert!(o <= 0.1f64.to_radians(), "{}°", o.to_degrees());
        prop_assert_eq!((p, o), (sol.position_error, sol.orientation_error));
        prop_assert!(chain.within_limits(&sol.q));
    }

    #[test]
    fn ik_results_always_respect_the_joint_limits(
        q0 in config_inside(0.0),
        x in -1.0..1.0f64, y in -1.0..1.0f64, z in -0.5..1.5f64,
        rpy in proptest::array::uniform3(-PI..PI),
    ) {
        let chain = panda();
        let target = Pose::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        );
        let cfg = IkConfig { max_iterations: 50, ..IkConfig::default() };
        let q = match solve(&chain, &q0, &target, &cfg) {
            Ok(sol) => sol.q,
            Err(IkError::Unreachable { closest, .. }) => closest,
            Err(e) => return Err(TestCaseError::fail(e.to_string())),
        };
        prop_assert!(chain.within_limits(&q), "{q}");
    }
}

#[test]
fn a_target_two_metres_away_is_unreachable_with_its_error() {
    let chain = panda();
    let start = chain.fk(&ready());
    let target = Pose::translation(2.0, 0.0, 0.0) * start;
    match solve(&chain, &ready(), &target, &IkConfig::default()) {
        Err(e @ IkError::Unreachable { .. }) => {
            let IkError::Unreachable {
                position_error,
                closest,
                iterations,
                ..
            } = e.clone()
            else {
                unreachable!()
            };
            // The Panda reaches about 0.855 m from joint 2; the closest point it gets to
            // is still well over a metre short of a target 2.3 m out.
            assert!(
                position_error > 1.0 && position_error < 2.0,
                "{position_error}"
            );
            assert!(chain.within_limits(&closest));
            assert!(iterations > 0);
            assert!(e.to_string().contains("mm"), "{e}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let chain = panda();
    let cfg = IkConfig::default();
    let target = chain.fk(&ready());
    let mut nan_q = ready();
    nan_q[2] = f64::NAN;
    assert_eq!(
        solve(&chain, &nan_q, &target, &cfg),
        Err(IkError::NonFinite("joint configuration"))
    );
    let mut nan_target = target;
    nan_target.translation.x = f64::INFINITY;
    assert_eq!(
        ik_step(&chain, &ready(), &nan_target, 0.01, &cfg),
        Err(IkError::NonFinite("target pose"))
    );
    let mut outside = ready();
    outside[3] = 0.1;
    assert!(matches!(
        solve(&chain, &outside, &target, &cfg),
        Err(IkError::OutsideLimits { joint: 3, .. })
    ));
    assert!(matches!(
        ik_step(&chain, &ready(), &target, 0.0, &cfg),
        Err(IkError::InvalidConfig(_))
    ));
    let bad = IkConfig {
        position_weight: -1.0,
        ..cfg
    };
    assert!(matches!(
        IkSolver::new(&chain, bad),
        Err(IkError::InvalidConfig(_))
    ));
    let bad = IkConfig {
        posture: Some(nan_q),
        ..cfg
    };
    assert!(matches!(
        IkSolver::new(&chain, bad),
        Err(IkError::NonFinite("posture"))
    ));
}

#[test]
fn a_reached_start_takes_no_steps() {
    let chain = panda();
    let sol = solve(&chain, &ready(), &chain.fk(&ready()), &IkConfig::default()).expect("reached");
    assert_eq!((sol.iterations, sol.q), (0, ready()));
}

#[test]
fn the_posture_task_moves_the_elbow_without_moving_the_tool() {
    let chain = panda();
    let target = chain.fk(&ready());
    // Along the Jacobian's null space at the ready pose: the elbow swings, the tool stays.
    let jac = chain.jacobian(&ready());
    let eig = (jac.transpose() * jac).symmetric_eigen();
    let null = eig.eigenvectors.column(eig.eigenvalues.imin()).into_owned();
    let nominal = ready() + null * 0.3;
    let cfg = IkConfig {
        posture: Some(nominal),
        ..IkConfig::default()
    };
    let mut solver = IkSolver::new(&chain, cfg).expect("valid");
    let mut q = ready();
    for _ in 0..100 {
        q = solver.step(&q, &target, 0.01).expect("step");
    }
    let (p, o) = pose_distance(&chain.fk(&q), &target);
    assert!(p < 1e-4 && o < 1e-3, "tool moved {p} m, {o} rad");
    assert!(
        (q - nominal).norm() < 0.1 * (ready() - nominal).norm(),
        "{q}"
    );
}

fn straight(from: Pose, to: Pose, secs: f64) -> CartesianTrajectory {
    CartesianTrajectory::straight(
        from,
        to,
        Duration::from_secs_f64(secs),
        Duration::from_millis(100),
    )
    .expect("valid trajectory")
}

#[test]
fn a_slow_straight_move_is_followed() {
    let chain = panda();
    let from = chain.fk(&ready());
    let to = Pose::translation(0.1, 0.15, -0.1) * from;
    let traj = straight(from, to, 2.0);
    let qs = check_trajectory(&chain, &ready(), traj.waypoints(), &IkConfig::default())
        .expect("reachable");
    assert_eq!(qs.len(), traj.waypoints().len());
    assert_eq!(
        qs[0],
        ready(),
        "the first waypoint is where the arm already is"
    );
    for (q, w) in qs.iter().zip(traj.waypoints()) {
        let (p, o) = pose_distance(&chain.fk(q), &w.pose);
        assert!(p <= 1e-4 && o <= 0.1f64.to_radians());
    }
}

#[test]
fn the_unreachable_waypoint_is_named() {
    let chain = panda();
    let from = chain.fk(&ready());
    let to = Pose::translation(0.0, 0.1, 0.0) * from;
    let mut waypoints = straight(from, to, 1.0).waypoints().to_vec();
    waypoints[6].pose = Pose::translation(2.0, 0.0, 0.0) * waypoints[6].pose;
    let err = check_trajectory(&chain, &ready(), &waypoints, &IkConfig::default()).unwrap_err();
    assert_eq!(err.index, 6);
    assert!(
        matches!(err.reason, UnreachableReason::OutOfReach { .. }),
        "{err}"
    );
    assert!(err.position_error > 1.0, "{err}");
    assert!(err.to_string().starts_with("waypoint 6 "), "{err}");
}

#[test]
fn a_move_faster_than_the_joints_allow_is_rejected() {
    let chain = panda();
    let from = chain.fk(&ready());
    // 40 cm in 0.1 s: 4 m/s, beyond what the joint velocity limits allow.
    let waypoints = [
        Waypoint {
            time: Duration::ZERO,
            pose: from,
        },
        Waypoint {
            time: Duration::from_millis(100),
            pose: Pose::translation(0.0, 0.4, 0.0) * from,
        },
    ];
    let err = check_trajectory(&chain, &ready(), &waypoints, &IkConfig::default()).unwrap_err();
    assert_eq!(err.index, 1);
    match err.reason {
        UnreachableReason::TooFast {
            required, limit, ..
        } => assert!(required > limit),
        other => panic!("{other:?}"),
    }
    // The same pose with time to get there is fine.
    let slow = [
        waypoints[0],
        Waypoint {
            time: Duration::from_secs(3),
            ..waypoints[1]
        },
    ];
    assert!(check_trajectory(&chain, &ready(), &slow, &IkConfig::default()).is_ok());
}

#[test]
fn a_first_waypoint_at_time_zero_elsewhere_is_not_later() {
    let chain = panda();
    let away = Pose::translation(0.0, 0.05, 0.0) * chain.fk(&ready());
    let err = check_trajectory(
        &chain,
        &ready(),
        &[Waypoint {
            time: Duration::ZERO,
            pose: away,
        }],
        &IkConfig::default(),
    )
    .unwrap_err();
    assert_eq!((err.index, err.reason), (0, UnreachableReason::NotLater));
}

#[test]
fn limit_clearance_is_the_distance_to_the_nearest_limit() {
    let chain = panda();
    // In the ready pose (q4 = −3π/4) the nearest limit is joint 4's lower one, −3.0718 rad.
    let q = ready();
    assert!((chain.limit_clearance(&q) - (3.0718 - 3.0 * FRAC_PI_4)).abs() < 1e-9);
    // Joint 7 a hair inside its lower limit is what is closest.
    let mut near = q;
    near[6] = chain.joints()[6].lower + 0.01;
    assert!((chain.limit_clearance(&near) - 0.01).abs() < 1e-12);
    // Outside a limit the clearance is negative.
    near[6] = chain.joints()[6].lower - 0.05;
    assert!((chain.limit_clearance(&near) + 0.05).abs() < 1e-12);
}
