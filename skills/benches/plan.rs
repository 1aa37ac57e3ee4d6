//! Plan a 400 mm strip with 1 mm elements and δθ = 0.5° on a 100k-triangle mesh.

use criterion::{Criterion, criterion_group, criterion_main};
use hal::Vec3;
use hal::types::primitives::cylinder;
use skills::placement::{PlanParams, plan};

fn bench(c: &mut Criterion) {
    // A leg-sized cylinder (r = 0.1 m) of 100k triangles: 1000 around × 50 along.
    let r = 0.1;
    let skin = cylinder(r, 0.5, 1000, 50, false);
    assert!(skin.triangles().len() >= 100_000);
    let params = PlanParams {
        length: 0.4,
        ..PlanParams::default()
    };
    let at = Vec3::new(0.0, 0.0, r);
    let around = plan(&skin, at, Vec3::y(), &params).expect("plans");
    assert_eq!(around.positions.len(), 400);
    c.bench_function("plan_400mm_around_100k_triangles", |b| {
        b.iter(|| plan(&skin, at, Vec3::y(), &params).map(|p| p.iterations))
    });
    let diagonal = Vec3::new(1.0, 1.0, 0.0);
    c.bench_function("plan_400mm_diagonal_100k_triangles", |b| {
        b.iter(|| plan(&skin, at, diagonal, &params).map(|p| p.iterations))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
