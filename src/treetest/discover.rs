//! Finding test files: the files named, and every `*.test.ron` in the folders named,
//! searched recursively, in a stable (sorted) order.

use std::path::{Path, PathBuf};

/// How test files are named.
pub const SUFFIX: &str = ".test.ron";

/// Deepest folder nesting searched: a link loop must not recurse for ever.
const MAX_DEPTH: usize = 32;

/// The test files under `paths`: a file as given (whatever its name), a folder's
/// `*.test.ron` at any depth. A path that does not exist is an error naming it.
pub fn discover(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for p in paths {
        let meta =
            std::fs::metadata(p).map_err(|e| format!("{}: cannot read it: {e}", p.display()))?;
        if meta.is_dir() {
            let mut found = Vec::new();
            walk(p, 0, &mut found).map_err(|e| format!("{}: {e}", p.display()))?;
            found.sort();
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    // A file named twice (directly and in its folder) runs once.
    let mut seen = std::collections::HashSet::new();
    out.retain(|p| seen.insert(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone())));
    Ok(out)
}

fn walk(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    if depth > MAX_DEPTH {
        return Ok(());
    }
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let path = entry.path();
        let kind = entry.file_type()?;
        if kind.is_dir() {
            walk(&path, depth + 1, out)?;
        } else if path
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.ends_with(SUFFIX))
        {
            out.push(path);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_are_searched_recursively_for_test_files_only() {
        let d = tempfile::tempdir().unwrap();
        let sub = d.path().join("a").join("b");
        std::fs::create_dir_all(&sub).unwrap();
        for f in ["x.test.ron", "a/y.test.ron", "a/b/z.test.ron", "a/tree.ron"] {
            std::fs::write(d.path().join(f), "").unwrap();
        }
        let found = discover(&[d.path().to_path_buf()]).unwrap();
        let names: Vec<_> = found
            .iter()
            .map(|p| p.strip_prefix(d.path()).unwrap().display().to_string())
            .collect();
        assert_eq!(names, ["a/b/z.test.ron", "a/y.test.ron", "x.test.ron"]);
        // Named directly it is read whatever its name; named twice it is read once.
        let tree = d.path().join("a/tree.ron");
        let found = discover(&[tree.clone(), tree.clone()]).unwrap();
        assert_eq!(found, [tree]);
        assert!(discover(&[d.path().join("nowhere")]).is_err());
    }
}
