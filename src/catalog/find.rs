//! Where the procedure catalog is when no `--catalog` is given: the catalog's trees,
//! scenarios and policies are files beside it, so the binary looks for the whole `trees/`
//! folder rather than embedding one file of it.

use std::path::{Path, PathBuf};

use thiserror::Error;

/// Where the catalog is below a folder that holds `trees/` (the repository's root, or
/// an installed share folder): see [`find`].
pub const DEFAULT_PATH: &str = "trees/procedures.ron";

/// The environment variable that names the catalog file to use.
pub const CATALOG_VAR: &str = "REDRESS_CATALOG";

/// No catalog file was found.
#[derive(Debug, Error)]
pub enum CatalogNotFound {
    /// The file named by `--catalog` or the variable does not exist.
    #[error("{} names the procedure catalog {}, which does not exist", from, path.display())]
    Missing {
        /// The file named.
        path: PathBuf,
        /// Who named it: `--catalog` or the variable.
        from: &'static str,
    },
    /// None was named and none is in the default places: every place looked in, in order.
    #[error(
        "no procedure catalog found; looked for {}; give one with --catalog FILE or set {CATALOG_VAR}",
        looked.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
    )]
    NotFound {
        /// The places looked in, in order.
        looked: Vec<PathBuf>,
    },
}

/// The catalog file to read: `explicit` (from `--catalog`) if given, else `$REDRESS_CATALOG`,
/// else `trees/procedures.ron` under the working directory, beside the binary, in
/// `../share/redress/` from the binary (an installed layout) and in the source tree the
/// binary was built from (`cargo install --path .`).
pub fn find(explicit: Option<&Path>) -> Result<PathBuf, CatalogNotFound> {
    // A named file that is missing is a mistake to report, not to look past; one that is
    // there but is no regular file (a folder, a device) is the loader's to describe.
    let named = |path: PathBuf, from| {
        if std::fs::symlink_metadata(&path).is_ok() {
            Ok(path)
        } else {
            Err(CatalogNotFound::Missing { path, from })
        }
    };
    if let Some(p) = explicit {
        return named(p.to_path_buf(), "--catalog");
    }
    if let Some(p) = std::env::var_os(CATALOG_VAR).filter(|v| !v.is_empty()) {
        return named(PathBuf::from(p), CATALOG_VAR);
    }
    let looked = candidates(std::env::current_exe().ok().as_deref());
    match looked.iter().find(|p| p.is_file()) {
        Some(p) => Ok(p.clone()),
        None => Err(CatalogNotFound::NotFound { looked }),
    }
}

/// The folder a catalog file is in, which holds the trees it names and their tests: where
/// `redress test` and `redress coverage --from-tests` look when given no paths, so that
/// they find the shipped tests wherever the catalog was found.
pub fn folder(catalog: &Path) -> PathBuf {
    match catalog.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The default places, in the order they are tried, for a binary at `exe`.
fn candidates(exe: Option<&Path>) -> Vec<PathBuf> {
    let mut out = vec![PathBuf::from(DEFAULT_PATH)];
    if let Some(dir) = exe.and_then(Path::parent) {
        out.push(dir.join(DEFAULT_PATH));
        out.push(dir.join("../share/redress").join(DEFAULT_PATH));
    }
    out.push(Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_PATH));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_explicit_catalog_wins_and_the_defaults_run_from_the_working_directory_outward() {
        let here = Path::new(env!("CARGO_MANIFEST_DIR")).join("trees/procedures.ron");
        assert_eq!(find(Some(&here)).unwrap(), here);
        let e = find(Some(Path::new("x/cat.ron"))).unwrap_err().to_string();
        assert_eq!(
            e,
            "--catalog names the procedure catalog x/cat.ron, which does not exist"
        );
        let c = candidates(Some(Path::new("/opt/redress/bin/redress")));
        assert_eq!(c[0], PathBuf::from("trees/procedures.ron"));
        assert_eq!(c[1], PathBuf::from("/opt/redress/bin/trees/procedures.ron"));
        assert_eq!(
            c[2],
            PathBuf::from("/opt/redress/bin/../share/redress/trees/procedures.ron")
        );
        assert!(c[3].ends_with("trees/procedures.ron") && c[3].is_absolute());
    }

    #[test]
    fn the_tests_are_looked_for_in_the_catalogs_folder() {
        assert_eq!(
            folder(Path::new("trees/procedures.ron")),
            PathBuf::from("trees")
        );
        assert_eq!(
            folder(Path::new("/opt/redress/share/trees/procedures.ron")),
            PathBuf::from("/opt/redress/share/trees")
        );
        assert_eq!(folder(Path::new("cat.ron")), PathBuf::from("."));
    }

    #[test]
    fn a_missing_catalog_says_every_place_it_looked() {
        let e = CatalogNotFound::NotFound {
            looked: candidates(Some(Path::new("/b/redress"))),
        };
        let text = e.to_string();
        assert!(
            text.contains("trees/procedures.ron, /b/trees/procedures.ron"),
            "{text}"
        );
        assert!(
            text.contains("--catalog FILE") && text.contains(CATALOG_VAR),
            "{text}"
        );
        assert!(!text.contains(":1:1"), "{text}");
    }
}
