//! Cost of the Panda differential IK: one QP step (one clarabel solve) and a full solve.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hal::kinematics::{Chain, IkConfig, IkSolver, ik_step, solve};
use nalgebra::{Translation3, UnitQuaternion};

fn ik(c: &mut Criterion) {
    let chain = Chain::panda().expect("the embedded URDF loads");
    let cfg = IkConfig::default();
    let q0 = hal::kinematics::ready_pose();
    // 10 cm sideways and down, tilted 10°: a typical approach move, many steps away.
    let start = chain.fk(&q0);
    let target = hal::Pose::from_parts(
        Translation3::from(start.translation.vector + hal::Vec3::new(0.05, 0.08, -0.05)),
        UnitQuaternion::from_euler_angles(0.1, -0.1, 0.05) * start.rotation,
    );
    let sol = solve(&chain, &q0, &target, &cfg).expect("reachable");
    assert!(sol.iterations > 1, "{} iterations", sol.iterations);

    c.bench_function("ik_step_fresh_solver", |b| {
        b.iter(|| black_box(ik_step(&chain, black_box(&q0), &target, 0.01, &cfg)))
    });
    let mut solver = IkSolver::new(&chain, cfg).expect("valid config");
    c.bench_function("ik_step_reused_solver", |b| {
        b.iter(|| black_box(solver.step(black_box(&q0), &target, 0.01)))
    });
    c.bench_function(&format!("ik_solve_{}_steps", sol.iterations), |b| {
        b.iter(|| black_box(solve(&chain, black_box(&q0), &target, &cfg)))
    });
    // 25 cm and about 30° away: a longer move, bounded by the velocity limits per step.
    let far = hal::Pose::from_parts(
        Translation3::from(start.translation.vector + hal::Vec3::new(0.15, -0.15, -0.15)),
        UnitQuaternion::from_euler_angles(0.3, 0.3, -0.3) * start.rotation,
    );
    let far_sol = solve(&chain, &q0, &far, &cfg).expect("reachable");
    c.bench_function(&format!("ik_solve_far_{}_steps", far_sol.iterations), |b| {
        b.iter(|| black_box(solve(&chain, black_box(&q0), &far, &cfg)))
    });
    c.bench_function("fk_jacobian", |b| {
        b.iter(|| black_box(chain.fk_jacobian(black_box(&q0))))
    });
}

criterion_group!(benches, ik);
criterion_main!(benches);
