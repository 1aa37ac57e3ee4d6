//! Mesh builders shared by the sites: surfaces of revolution and height fields.

use hal::{SurfaceMesh, Vec3};

/// A surface of revolution about the line y = 0, z = `cz` (parallel to x), from
/// x = `start` over `length`, with radius `radius(s)` at fraction s ∈ [0, 1] along it,
/// closed with flat caps; `grid` = (points around, segments along).
pub fn revolve(
    start: f64,
    length: f64,
    cz: f64,
    grid: (usize, usize),
    radius: impl Fn(f64) -> f64,
) -> SurfaceMesh {
    let (around, along) = grid;
    let cy = 0.0;
    let profile: Vec<(f64, f64)> = (0..=along)
        .map(|i| {
            let s = i as f64 / along as f64;
            (start + length * s, radius(s))
        })
        .collect();
    let mut v = Vec::with_capacity(profile.len() * around + 2);
    for &(x, r) in &profile {
        for k in 0..around {
            let phi = std::f64::consts::TAU * k as f64 / around as f64;
            v.push(Vec3::new(x, cy + r * phi.cos(), cz + r * phi.sin()));
        }
    }
    let ring = |i: usize, k: usize| (i * around + k % around) as u32;
    let mut t = Vec::new();
    for i in 0..profile.len() - 1 {
        for k in 0..around {
            // Counter-clockwise seen from outside: normals point away from the axis.
            t.push([ring(i, k), ring(i, k + 1), ring(i + 1, k + 1)]);
            t.push([ring(i, k), ring(i + 1, k + 1), ring(i + 1, k)]);
        }
    }
    let start = v.len() as u32;
    v.push(Vec3::new(profile[0].0, cy, cz));
    let end = v.len() as u32;
    v.push(Vec3::new(profile[profile.len() - 1].0, cy, cz));
    let last = profile.len() - 1;
    for k in 0..around {
        t.push([start, ring(0, k + 1), ring(0, k)]);
        t.push([end, ring(last, k), ring(last, k + 1)]);
    }
    SurfaceMesh::new(v, t).expect("procedural surfaces of revolution are valid by construction")
}

/// A closed slab whose top is `top(u, v)` over the unit square mapped by `place(u, v)`
/// to (x, y); the bottom is flat at `bottom`. Grid `nu` × `nv`.
pub fn slab(
    nu: usize,
    nv: usize,
    place: impl Fn(f64, f64) -> (f64, f64),
    top: impl Fn(f64, f64) -> f64,
    bottom: f64,
) -> SurfaceMesh {
    let mut v = Vec::with_capacity(2 * (nu + 1) * (nv + 1));
    for layer in 0..2 {
        for i in 0..=nu {
            for j in 0..=nv {
                let (u, w) = (i as f64 / nu as f64, j as f64 / nv as f64);
                let (x, y) = place(u, w);
                let z = if layer == 0 { top(u, w) } else { bottom };
                v.push(Vec3::new(x, y, z));
            }
        }
    }
    let id =
        |layer: usize, i: usize, j: usize| (layer * (nu + 1) * (nv + 1) + i * (nv + 1) + j) as u32;
    let mut t = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (
                id(0, i, j),
                id(0, i + 1, j),
                id(0, i + 1, j + 1),
                id(0, i, j + 1),
            );
            t.push([a, b, c]);
            t.push([a, c, d]);
            let (a, b, c, d) = (
                id(1, i, j),
                id(1, i + 1, j),
                id(1, i + 1, j + 1),
                id(1, i, j + 1),
            );
            t.push([a, c, b]);
            t.push([a, d, c]);
        }
    }
    // Side walls joining the top and bottom rims.
    let mut rim = Vec::new();
    rim.extend((0..nu).map(|i| (i, 0)));
    rim.extend((0..nv).map(|j| (nu, j)));
    rim.extend((1..=nu).rev().map(|i| (i, nv)));
    rim.extend((1..=nv).rev().map(|j| (0, j)));
    for k in 0..rim.len() {
        let (i0, j0) = rim[k];
        let (i1, j1) = rim[(k + 1) % rim.len()];
        t.push([id(0, i0, j0), id(1, i0, j0), id(1, i1, j1)]);
        t.push([id(0, i0, j0), id(1, i1, j1), id(0, i1, j1)]);
    }
    SurfaceMesh::new(v, t).expect("procedural slabs are valid by construction")
}
