//! Meshes with known geometry: for tests, benchmarks and previews.

use super::mesh::SurfaceMesh;
use super::spatial::Vec3;

/// A cylinder of radius `r` along x over [−len/2, len/2], axis at the origin, `around`
/// segments, open ends. `inside`: normals point towards the axis (a concave trough).
pub fn cylinder(r: f64, len: f64, around: usize, along: usize, inside: bool) -> SurfaceMesh {
    let (around, along) = (around.max(3), along.max(1));
    let mut v = Vec::new();
    for i in 0..=along {
        let x = -len / 2.0 + len * i as f64 / along as f64;
        for k in 0..around {
            let a = std::f64::consts::TAU * k as f64 / around as f64;
            v.push(Vec3::new(x, r * a.cos(), r * a.sin()));
        }
    }
    let id = |i: usize, k: usize| (i * around + k % around) as u32;
    let mut t = Vec::new();
    for i in 0..along {
        for k in 0..around {
            let (a, b, c, d) = (id(i, k), id(i, k + 1), id(i + 1, k + 1), id(i + 1, k));
            if inside {
                t.push([a, c, b]);
                t.push([a, d, c]);
            } else {
                t.push([a, b, c]);
                t.push([a, c, d]);
            }
        }
    }
    SurfaceMesh::new(v, t).expect("a cylinder with ≥ 3 segments is valid")
}

/// The plane z = 0 over [−s, s]², `n` × `n` cells.
pub fn plane(s: f64, n: usize) -> SurfaceMesh {
    let n = n.max(1);
    let mut v = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            v.push(Vec3::new(
                -s + 2.0 * s * i as f64 / n as f64,
                -s + 2.0 * s * j as f64 / n as f64,
                0.0,
            ));
        }
    }
    let id = |i: usize, j: usize| (i * (n + 1) + j) as u32;
    let mut t = Vec::new();
    for i in 0..n {
        for j in 0..n {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    SurfaceMesh::new(v, t).expect("a plane with ≥ 1 cell is valid")
}
