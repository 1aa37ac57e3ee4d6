//! The catalog reader, the mesh loader, the recording reader (and `inspect`'s report of
//! what it read) and the tree loader with the robot's own nodes never panic or hang,
//! whatever bytes they are given.
//!
//! Each target runs a fixed number of cases by default (a few seconds in all); set
//! `FUZZ_CASES` to run more, e.g. `FUZZ_CASES=100000 cargo test --test fuzz_inputs --
//! --nocapture` (the recording and tree targets, whose inputs are larger, run a tenth of
//! it). Every target prints how many inputs it ran.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use bt_core::syntax::MemoryProvider;
use proptest::prelude::*;
use redress::catalog::Catalog;
use redress::record::read::read_bytes;
use sim_hal::anatomy::load_mesh;

use crate::fuzz_harness::{Edit, cases, edits, fuzz};

/// [`fuzz_harness::mutate`] of seeds held as owned bytes.
fn mutate(seeds: &[Vec<u8>], base: usize, edits: &[Edit], tokens: &[&[u8]]) -> Vec<u8> {
    let seeds: Vec<&[u8]> = seeds.iter().map(Vec::as_slice).collect();
    crate::fuzz_harness::mutate(&seeds, base, edits, tokens)
}

fn read(path: &str) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The files of a corpus directory.
fn corpus(dir: &str) -> Vec<Vec<u8>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    v.iter().map(|p| std::fs::read(p).expect("reads")).collect()
}

// ---- catalog ---------------------------------------------------------------------------

const RON_TOKENS: &[&[u8]] = &[
    b"(",
    b")",
    b"[",
    b"]",
    b"{",
    b"}",
    b",",
    b":",
    b"\"",
    b"NaN",
    b"inf",
    b"-1",
    b"0",
    b"1e308",
    b"4294967296",
    b"Some(",
    b"None",
    b"()",
    b"Single",
    b"Surround",
    b"LowerLeg",
    b"\"leg\"",
    b"//",
    b"/*",
    b"r#\"",
    b"'",
    "é".as_bytes(),
    "\u{feff}".as_bytes(),
    b"\0",
];

fn catalog_check(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    match Catalog::parse("c.ron", &text) {
        Ok(c) => {
            for p in &c.procedures {
                let _ = p.parameters.blackboard();
                assert!(p.strips_at.starts_with("c.ron:"), "{}", p.strips_at);
            }
            let _ = serde_json::to_string(&c.procedures);
        }
        Err(e) => {
            assert!(e.line >= 1 && e.column >= 1, "{e}");
            assert!(e.to_string().starts_with("c.ron:"), "{e}");
        }
    }
}

#[test]
fn catalogs_arbitrary_and_mutated_never_panic() {
    fuzz(
        "catalog, arbitrary text",
        cases(1000, 1),
        any::<String>(),
        |t| catalog_check(t.as_bytes()),
    );
    let mut seeds = vec![read("trees/procedures.ron")];
    assert!(
        Catalog::parse("c.ron", &String::from_utf8_lossy(&seeds[0])).is_ok(),
        "the seed parses"
    );
    seeds.extend(corpus("tests/bad_input/catalogs"));
    fuzz(
        "catalog, mutated catalogs",
        cases(2000, 1),
        (0..seeds.len(), edits(8)),
        |(base, e)| catalog_check(&mutate(&seeds, base, &e, RON_TOKENS)),
    );
}

// ---- meshes ----------------------------------------------------------------------------

/// A small valid OBJ, ASCII STL and binary STL, with the corpus' broken ones.
fn mesh_seeds() -> Vec<(Vec<u8>, &'static str)> {
    let obj = b"# a patch\nv 0.4 0.0 0.1\nv 0.5 0.0 0.1\nv 0.5 0.1 0.1\nv 0.4 0.1 0.1\nvt 0 0\nvn 0 0 1\no skin\nusemtl m\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -4 -2 -1\nl 1 2 3\n".to_vec();
    let ascii = b"solid s\nfacet normal 0 0 1\nouter loop\nvertex 0.4 0 0.1\nvertex 0.5 0 0.1\nvertex 0.4 0.1 0.1\nendloop\nendfacet\nendsolid s\n".to_vec();
    let mut bin = b"binary".to_vec();
    bin.resize(80, 0);
    bin.extend(2u32.to_le_bytes());
    for tri in [
        [
            0.0f32, 0.0, 1.0, 0.4, 0.0, 0.1, 0.5, 0.0, 0.1, 0.4, 0.1, 0.1,
        ],
        [0.0, 0.0, 1.0, 0.5, 0.0, 0.1, 0.5, 0.1, 0.1, 0.4, 0.1, 0.1],
    ] {
        for f in tri {
            bin.extend(f.to_le_bytes());
        }
        bin.extend([0, 0]);
    }
    let mut seeds = vec![(obj, "obj"), (ascii, "stl"), (bin, "stl")];
    for e in std::fs::read_dir("tests/bad_input/meshes").expect("meshes") {
        let p = e.expect("entry").path();
        let ext = match p.extension().and_then(|e| e.to_str()) {
            Some("obj") => "obj",
            Some("stl") => "stl",
            _ => continue,
        };
        seeds.push((std::fs::read(&p).expect("reads"), ext));
    }
    seeds
}

const MESH_TOKENS: &[&[u8]] = &[
    b"v ",
    b"f ",
    b"vt ",
    b"vn ",
    b"l ",
    b"o ",
    b"g ",
    b"usemtl ",
    b"mtllib /dev/zero\n",
    b"/",
    b"//",
    b" 0",
    b" -1",
    b" 1",
    b" 9999999999999999999",
    b" -9223372036854775808",
    b" nan",
    b" inf",
    b" 1e39",
    b" 1e-45",
    b"\n",
    b"\r\n",
    b"#",
    b"solid ",
    b"facet normal ",
    b"outer loop",
    b"vertex ",
    b"endloop",
    b"endfacet",
    b"endsolid",
    b"\0",
    b"\xff",
];

/// Load `bytes` as a mesh file with extension `ext`; an error names the file.
fn mesh_check(dir: &Path, bytes: &[u8], ext: &str) {
    let path = dir.join(format!("m.{ext}"));
    std::fs::write(&path, bytes).expect("writes");
    match load_mesh(&path) {
        Ok(m) => {
            assert!(!m.triangles().is_empty());
            let p = m.vertices()[0];
            let _ = m.closest(&p);
        }
        Err(e) => assert!(e.to_string().contains("m."), "{e}"),
    }
}

#[test]
fn meshes_arbitrary_and_mutated_never_panic() {
    // Thousands of small files: in memory where the machine has a tmpfs.
    let dir = tempfile::tempdir_in("/dev/shm")
        .or_else(|_| tempfile::tempdir())
        .expect("temp dir");
    fuzz(
        "mesh loader, arbitrary bytes as .obj and .stl",
        cases(1000, 1),
        (
            proptest::collection::vec(any::<u8>(), 0..600),
            any::<bool>(),
        ),
        |(b, obj)| mesh_check(dir.path(), &b, if obj { "obj" } else { "stl" }),
    );
    let seeds = mesh_seeds();
    for (i, (b, ext)) in seeds.iter().take(3).enumerate() {
        let p = dir.path().join(format!("seed{i}.{ext}"));
        std::fs::write(&p, b).expect("writes");
        load_mesh(&p).unwrap_or_else(|e| panic!("seed {i} loads: {e}"));
    }
    let bytes: Vec<Vec<u8>> = seeds.iter().map(|(b, _)| b.clone()).collect();
    fuzz(
        "mesh loader, mutated meshes",
        cases(2000, 1),
        (0..seeds.len(), edits(8)),
        |(base, e)| {
            mesh_check(
                dir.path(),
                &mutate(&bytes, base, &e, MESH_TOKENS),
                seeds[base].1,
            )
        },
    );
}

// ---- recordings ------------------------------------------------------------------------

/// A real recording, short: `redress run trees/touch_leg.ron --max-time 1500ms`.
fn recording() -> &'static [u8] {
    static REC: OnceLock<Vec<u8>> = OnceLock::new();
    REC.get_or_init(|| {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("run.mcap");
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_redress"))
            .args([
                "run",
                "trees/touch_leg.ron",
                "-q",
                "--max-time",
                "1500ms",
                "--record",
            ])
            .arg(&path)
            .output()
            .expect("redress runs");
        assert!(
            path.is_file(),
            "a recording: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::read(&path).expect("reads")
    })
}

fn recording_check(bytes: &[u8]) {
    match read_bytes("r.mcap", bytes) {
        Ok(rec) => {
            let r = redress::record::inspection::report("r.mcap", &rec);
            let _ = serde_json::to_string(&r);
        }
        Err(e) => assert!(e.to_string().contains("r.mcap"), "{e}"),
    }
}

#[test]
fn recordings_arbitrary_and_mutated_never_panic() {
    fuzz(
        "recording reader, arbitrary bytes",
        cases(1000, 1),
        proptest::collection::vec(any::<u8>(), 0..600),
        |b| recording_check(&b),
    );
    fuzz(
        "recording reader, MCAP magic and arbitrary bytes",
        cases(1000, 1),
        proptest::collection::vec(any::<u8>(), 0..600),
        |b| recording_check(&[mcap::MAGIC, &b].concat()),
    );
    let real = recording();
    assert!(read_bytes("r.mcap", real).is_ok(), "the seed reads");
    // Edits anywhere, and edits in the first 16 kB (header, metadata, schemas, channels):
    // a byte flipped in a chunk is caught by its CRC at once.
    let head = real[..real.len().min(16 << 10)].to_vec();
    let seeds = vec![real.to_vec(), head];
    fuzz(
        "recording reader, mutated recordings",
        cases(200, 10),
        (0..2usize, edits(6)),
        |(base, e)| recording_check(&mutate(&seeds, base, &e, &[])),
    );
    // A recording written without chunk CRCs checks nothing but its structure: the edits
    // then reach the record parsers and the report's JSON.
    let unchecked = zero_chunk_crcs(real);
    let seeds = vec![unchecked];
    fuzz(
        "recording reader, mutated recordings without chunk CRCs",
        cases(200, 10),
        (Just(0usize), edits(6)),
        |(base, e)| recording_check(&mutate(&seeds, base, &e, &[])),
    );
}

/// The recording with every chunk's CRC set to 0 ("not computed") and the data and summary
/// section CRCs likewise, so that damaged contents are parsed rather than refused.
fn zero_chunk_crcs(rec: &[u8]) -> Vec<u8> {
    let mut b = rec.to_vec();
    let mut at = mcap::MAGIC.len();
    while at + 9 <= b.len() {
        let op = b[at];
        let len = u64::from_le_bytes(b[at + 1..at + 9].try_into().expect("8 bytes")) as usize;
        let body = at + 9;
        if body + len > b.len() {
            break;
        }
        match op {
            // Chunk: start, end, uncompressed size (3 × u64), then its CRC.
            0x06 => b[body + 24..body + 28].fill(0),
            // Data end: the data section's CRC.
            0x0F => b[body..body + 4].fill(0),
            // Footer: summary start, summary offset start, summary CRC.
            0x02 => b[body + 16..body + 20].fill(0),
            _ => {}
        }
        at = body + len;
    }
    b
}

// ---- tree files with the robot's nodes --------------------------------------------------

/// Every tree file of the repository, by its path: includes resolve among them.
fn tree_files() -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for dir in ["trees", "trees/procedures", "trees/examples"] {
        for e in std::fs::read_dir(dir).expect("trees") {
            let p = e.expect("entry").path();
            // The catalog and the tree tests (`*.test.ron`) beside the trees are no trees.
            let test = p.to_str().is_some_and(|n| n.ends_with(".test.ron"));
            if p.extension().is_some_and(|x| x == "ron") && !p.ends_with("procedures.ron") && !test
            {
                out.push((p.display().to_string(), std::fs::read(&p).expect("reads")));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn mutated_repository_trees_never_panic_the_loader_with_the_robots_nodes() {
    let files = tree_files();
    let bytes: Vec<Vec<u8>> = files.iter().map(|(_, b)| b.clone()).collect();
    let registry = redress::registry();
    let all = || {
        // The trees' models and worlds are read from the repository.
        let disk = MemoryProvider::new().with_paths_on_disk();
        files
            .iter()
            .fold(disk, |p, (path, text)| p.add(path, text.clone()))
    };
    for (path, _) in &files {
        let r = bt_core::validate(&registry, &all(), Path::new(path));
        assert!(!r.has_errors(), "the seed {path} is valid: {}", r.render());
    }
    fuzz(
        "tree loader with the robot's nodes, mutated repository trees",
        cases(200, 10),
        (0..files.len(), edits(4)),
        |(base, e)| {
            let path = &files[base].0;
            let p = all().add(path, mutate(&bytes, base, &e, RON_TOKENS));
            let report = bt_core::validate(&registry, &p, Path::new(path));
            let _ = redress::cli::diagnostics::Renderer::new(false).render_report(&report);
            let _ = redress::cli::diagnostics::JsonDiagnostic::all(&report);
        },
    );
}
