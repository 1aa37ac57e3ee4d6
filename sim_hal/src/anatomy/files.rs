//! Skin meshes from OBJ or STL files (metres), validated like procedural ones.

use std::path::Path;

use hal::{SurfaceMesh, Vec3};

use crate::error::SimError;

/// Load a mesh by file extension (`.obj`, `.stl`); every problem names the file.
pub fn load_mesh(path: &Path) -> Result<SurfaceMesh, SimError> {
    let bad = |msg: String| SimError::Mesh {
        path: path.display().to_string(),
        message: msg,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let (vertices, triangles) = match ext.as_deref() {
        Some("obj") => {
            let opts = tobj::LoadOptions {
                triangulate: true,
                single_index: true,
                ..Default::default()
            };
            let (models, _) = tobj::load_obj(path, &opts).map_err(|e| bad(e.to_string()))?;
            let mut v = Vec::new();
            let mut t = Vec::new();
            for m in models {
                let base = v.len() as u32;
                let p = &m.mesh.positions;
                v.extend(
                    p.chunks_exact(3)
                        .map(|c| Vec3::new(c[0] as f64, c[1] as f64, c[2] as f64)),
                );
                t.extend(
                    m.mesh
                        .indices
                        .chunks_exact(3)
                        .map(|c| [base + c[0], base + c[1], base + c[2]]),
                );
            }
            (v, t)
        }
        Some("stl") => {
            let mut f = std::fs::File::open(path).map_err(|e| bad(e.to_string()))?;
            let m = stl_io::read_stl(&mut f).map_err(|e| bad(e.to_string()))?;
            let v = m
                .vertices
                .iter()
                .map(|p| Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
                .collect();
            let t = m
                .faces
                .iter()
                .map(|f| {
                    [
                        f.vertices[0] as u32,
                        f.vertices[1] as u32,
                        f.vertices[2] as u32,
                    ]
                })
                .collect();
            (v, t)
        }
        _ => {
            return Err(bad(
                "unknown mesh format; expected a .obj or .stl file".into()
            ));
        }
    };
    SurfaceMesh::new(vertices, triangles).map_err(|e| bad(e.to_string()))
}
