//! Cost of checking and retiming a path: the IK along a 1 s, 101-waypoint straight move
//! (what every skill move now does before it is commanded), and the retiming of two
//! arms' placement-length paths (1200 waypoints each) on one time warp.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use hal::kinematics::{
    Chain, IkConfig, SegmentNeed, check_trajectory, retime, segment_needs, solve_path,
};
use hal::{CartesianTrajectory, Waypoint};
use nalgebra::{Translation3, UnitQuaternion};

fn paths(c: &mut Criterion) {
    let chain = Chain::panda().expect("the embedded URDF loads");
    let cfg = IkConfig::default();
    let q0 = hal::kinematics::ready_pose();
    let start = chain.fk(&q0);
    let to = hal::Pose::from_parts(
        Translation3::from(start.translation.vector + hal::Vec3::new(0.05, 0.08, -0.05)),
        UnitQuaternion::from_euler_angles(0.1, -0.1, 0.05) * start.rotation,
    );
    let line =
        CartesianTrajectory::straight(start, to, Duration::from_secs(1), Duration::from_millis(10))
            .expect("a valid line");
    let w = line.waypoints().to_vec();
    check_trajectory(&chain, &q0, &w, &cfg).expect("followable");
    c.bench_function("check_trajectory_101_waypoints", |b| {
        b.iter(|| black_box(check_trajectory(&chain, black_box(&q0), &w, &cfg)))
    });
    c.bench_function("solve_path_and_needs_101_waypoints", |b| {
        b.iter(|| {
            let qs = solve_path(&chain, black_box(&q0), &w, &cfg).expect("reachable");
            black_box(segment_needs(&chain, &q0, &qs, 0.95))
        })
    });
    // Two 12 s paths on one 10 ms grid, every tenth segment needing twice its time.
    let long: Vec<Waypoint> = (0..1200)
        .map(|i| Waypoint {
            time: Duration::from_millis(10 * i),
            pose: start,
        })
        .collect();
    let needs: Vec<SegmentNeed> = (0..1200)
        .map(|i| SegmentNeed {
            secs: if i % 10 == 0 { 0.02 } else { 0.005 },
            joint: 6,
            travel: 0.01,
        })
        .collect();
    let both = [long.as_slice(), long.as_slice()];
    let needs = [needs.clone(), needs];
    c.bench_function("retime_two_arms_1200_waypoints", |b| {
        b.iter(|| black_box(retime(black_box(&both), &needs, 10.0)))
    });
}

criterion_group!(benches, paths);
criterion_main!(benches);
