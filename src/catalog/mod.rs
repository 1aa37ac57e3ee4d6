//! The procedure catalog (`trees/procedures.ron`): what a clinician chooses from.
//!
//! Each entry names a wound site and type, the tree that runs the procedure and the
//! simulated world it is checked in, and the clinical parameters — strips, their size and
//! pattern, force limits, peel angle. `redress run <id>` loads the tree, writes the
//! parameters into its main blackboard (every key must be one the tree declares, so a
//! catalog cannot set something the tree does not read) and sizes the scenario's tape
//! roll and gauze pad to match. Paths are relative to the catalog file.
//!
//! ```ron
//! Catalog(procedures: [(
//!     id: "leg",
//!     title: "Venous leg ulcer, lower leg",
//!     wound: "Venous leg ulcer",
//!     site: LowerLeg,
//!     summary: "…",
//!     tree: "procedures/leg.ron",
//!     scenario: "scenarios/procedures/leg.ron",
//!     parameters: (pattern: Parallel, strips: 2, strip_length_mm: 120.0),
//! )])
//! ```

mod error;
mod find;
mod locate;
mod parameters;
mod procedure;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use error::CatalogError;
pub use find::{CATALOG_VAR, CatalogNotFound, DEFAULT_PATH, find, folder};
use locate::locate;
pub use parameters::{PAD_MARGIN_MM, Parameters, Pattern};
pub use procedure::{ApplyError, Procedure};

/// Largest catalog file read, bytes: a catalog is a page of text.
pub const MAX_CATALOG_BYTES: u64 = 4 << 20;

/// The catalog file, as written (`Catalog(procedures: [..])`).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Catalog")]
struct CatalogFile {
    procedures: Vec<Procedure>,
}

/// The catalog, loaded and checked.
#[derive(Clone, Debug)]
pub struct Catalog {
    /// The catalog file.
    pub path: PathBuf,
    /// Its procedures, in the file's order.
    pub procedures: Vec<Procedure>,
}

impl Catalog {
    /// Read and check the catalog `explicit` names, else the one [`find`] finds.
    pub fn open(explicit: Option<&Path>) -> Result<Catalog, crate::Error> {
        Ok(Catalog::load(&find(explicit)?)?)
    }

    /// Read and check a catalog file.
    pub fn load(path: &Path) -> Result<Catalog, CatalogError> {
        let name = path.display().to_string();
        let fail = |line, column, message: String| CatalogError {
            path: name.clone(),
            line,
            column,
            message,
        };
        let text = hal::input_file::read_text(path, "procedure catalog", MAX_CATALOG_BYTES)
            .map_err(|e| fail(e.line, e.column, e.message))?;
        let mut catalog = Catalog::parse(&name, &text)?;
        let dir = path.parent().unwrap_or(Path::new(""));
        for p in &mut catalog.procedures {
            p.tree = dir.join(&p.tree);
            p.scenario = dir.join(&p.scenario);
            // A catalog that lists a procedure nobody can run is caught when it is read,
            // not when a clinician picks that procedure.
            for (field, file) in [("tree", &p.tree), ("scenario", &p.scenario)] {
                if !file.is_file() {
                    let why = match std::fs::metadata(file) {
                        Ok(_) => "is not a regular file",
                        Err(_) => "does not exist",
                    };
                    let (line, column) = locate(&text, &p.id, field);
                    return Err(CatalogError {
                        path: name,
                        line,
                        column,
                        message: format!(
                            "procedure `{}`: its {field} file {} {why} (paths are relative to the catalog)",
                            p.id,
                            file.display()
                        ),
                    });
                }
            }
        }
        catalog.path = path.to_path_buf();
        Ok(catalog)
    }

    /// Parse and check catalog text; `name` is used in messages.
    pub fn parse(name: &str, text: &str) -> Result<Catalog, CatalogError> {
        if text.starts_with('\u{feff}') {
            return Err(CatalogError {
                path: name.to_string(),
                line: 1,
                column: 1,
                message: "the file starts with a byte-order mark (U+FEFF); save the catalog as UTF-8 without one".into(),
            });
        }
        let file: CatalogFile = ron::from_str(text).map_err(|e| CatalogError {
            path: name.to_string(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: format!(
                "{}; expected `Catalog(procedures: [(id: .., ..), ..])`",
                e.code
            ),
        })?;
        let at = |id: &str, field: &str, message: String| {
            let (line, column) = locate(text, id, field);
            CatalogError {
                path: name.to_string(),
                line,
                column,
                message,
            }
        };
        if file.procedures.is_empty() {
            return Err(at(
                "",
                "procedures",
                "the catalog lists no procedures".into(),
            ));
        }
        for (i, p) in file.procedures.iter().enumerate() {
            if p.id.is_empty()
                || !p
                    .id
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_".contains(c))
            {
                return Err(at(
                    &p.id,
                    "id",
                    format!(
                        "procedure id `{}`: use letters, digits, `-` and `_` (it is typed on the command line)",
                        p.id
                    ),
                ));
            }
            if file.procedures[..i].iter().any(|q| q.id == p.id) {
                return Err(at(
                    &p.id,
                    "id",
                    format!("procedure id `{}` is listed twice", p.id),
                ));
            }
            p.check_range().map_err(|message| {
                at(
                    &p.id,
                    "wound_range_mm",
                    format!("procedure `{}`: {message}", p.id),
                )
            })?;
            p.check(&p.parameters).map_err(|(field, message)| {
                at(&p.id, field, format!("procedure `{}`: {message}", p.id))
            })?;
        }
        let mut procedures = file.procedures;
        for p in &mut procedures {
            let (line, column) = locate(text, &p.id, "strips");
            p.strips_at = format!("{name}:{line}:{column}");
        }
        Ok(Catalog {
            path: PathBuf::from(name),
            procedures,
        })
    }

    /// The procedure with this id.
    pub fn find(&self, id: &str) -> Option<&Procedure> {
        self.procedures.iter().find(|p| p.id == id)
    }

    /// Every id, for messages.
    pub fn ids(&self) -> Vec<&str> {
        self.procedures.iter().map(|p| p.id.as_str()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bt_core::Value;
    use sim_hal::Site;

    const ONE: &str = r#"Catalog(procedures: [(
    id: "leg",
    title: "Venous leg ulcer, lower leg",
    wound: "Venous leg ulcer",
    site: LowerLeg,
    summary: "Two strips.",
    tree: "procedures/leg.ron",
    scenario: "scenarios/procedures/leg.ron",
    parameters: (pattern: Parallel, strips: 2, strip_length_mm: 120.0),
)])"#;

    #[test]
    fn a_procedure_parses_with_its_defaults() {
        let c = Catalog::parse("c.ron", ONE).unwrap();
        let p = c.find("leg").unwrap();
        assert_eq!(p.site, Site::LowerLeg);
        assert_eq!(p.parameters.peel_angle_deg, 150.0);
        assert_eq!(c.ids(), ["leg"]);
        let bb = p.parameters.blackboard();
        let pull = bb.iter().find(|(k, _)| *k == "pull_mm").unwrap();
        assert!(matches!(pull.1, Value::Float(v) if v == 168.0));
    }

    #[test]
    fn bad_values_are_located_at_their_field() {
        let text = ONE.replace("strips: 2", "strips: 0");
        let e = Catalog::parse("c.ron", &text).unwrap_err();
        assert_eq!((e.line, e.column), (9, 37), "{e}");
        assert!(e.message.contains("strips must be 1–8"), "{e}");
        let text = ONE.replace(
            "pattern: Parallel, strips: 2",
            "pattern: Surround, strips: 2",
        );
        let e = Catalog::parse("c.ron", &text).unwrap_err();
        assert!(e.message.contains("Surround pattern has 4"), "{e}");
        let text = ONE.replace("strip_length_mm: 120.0", "strip_length_mm: 1e9");
        let e = Catalog::parse("c.ron", &text).unwrap_err();
        assert!(e.message.contains("strip_length_mm must be 30–400"), "{e}");
        assert_eq!(e.line, 9, "{e}");
    }

    #[test]
    fn limits_above_the_operators_ceiling_are_refused_at_the_limit() {
        let text = ONE.replace(
            "strip_length_mm: 120.0)",
            "strip_length_mm: 120.0,\n        force_ceiling_n: 30.0)",
        );
        let e = Catalog::parse("c.ron", &text).unwrap_err();
        assert!(
            e.message.contains(
                "placement_force_limit_n is 40 N, above the ceiling force_ceiling_n: 30 N"
            ),
            "{e}"
        );
        let text = text.replace("force_ceiling_n: 30.0", "force_ceiling_n: 500.0");
        let e = Catalog::parse("c.ron", &text).unwrap_err();
        assert!(e.message.contains("force_ceiling_n must be 1–220 N"), "{e}");
        assert_eq!(e.line, 10, "{e}");
        let text = text.replace(
            "force_ceiling_n: 500.0",
            "force_ceiling_n: 50.0, placement_force_limit_n: 50.0",
        );
        let c = Catalog::parse("c.ron", &text).unwrap();
        let p = &c.find("leg").unwrap().parameters;
        assert_eq!(p.force_ceiling_n, Some(50.0));
        let fragile = p.fragile_skin();
        assert_eq!(fragile.force_ceiling_n, Some(20.0));
        assert_eq!(fragile.placement_force_limit_n, 20.0);
        assert_eq!(
            fragile.scratch_force_limit_n, 8.0,
            "already under the ceiling"
        );
        assert!(fragile.check().is_ok());
    }

    #[test]
    fn a_catalog_naming_missing_files_is_refused_where_it_names_them() {
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join("procedures.ron");
        std::fs::write(&path, ONE).unwrap();
        let e = Catalog::load(&path).unwrap_err();
        assert_eq!((e.line, e.column), (7, 5), "{e}");
        assert!(e.message.contains("its tree file"), "{e}");
        assert!(
            e.message.contains("procedures/leg.ron does not exist"),
            "{e}"
        );
        std::fs::create_dir_all(d.path().join("procedures/leg.ron")).unwrap();
        let e = Catalog::load(&path).unwrap_err();
        assert!(e.message.contains("is not a regular file"), "{e}");
        std::fs::remove_dir(d.path().join("procedures/leg.ron")).unwrap();
        std::fs::write(d.path().join("procedures/leg.ron"), "").unwrap();
        let e = Catalog::load(&path).unwrap_err();
        assert_eq!((e.line, e.column), (8, 5), "{e}");
        assert!(e.message.contains("its scenario file"), "{e}");
    }

    #[test]
    fn a_procedure_knows_where_its_strips_are_set() {
        let c = Catalog::parse("c.ron", ONE).unwrap();
        assert_eq!(c.procedures[0].strips_at, "c.ron:9:37");
    }

    #[test]
    fn syntax_errors_unknown_fields_and_duplicates_are_reported() {
        let e = Catalog::parse("c.ron", "Catalog(procedures: [(id: 3)])").unwrap_err();
        assert_eq!(e.line, 1);
        let e = Catalog::parse("c.ron", &ONE.replace("summary:", "sumary:")).unwrap_err();
        assert!(e.message.contains("sumary"), "{e}");
        let two = ONE.replace("])", ", ") + &ONE["Catalog(procedures: [".len()..];
        let e = Catalog::parse("c.ron", &two).unwrap_err();
        assert!(e.message.contains("listed twice"), "{e}");
        let e = Catalog::parse("c.ron", "Catalog(procedures: [])").unwrap_err();
        assert!(e.message.contains("no procedures"), "{e}");
        let e = Catalog::parse("c.ron", &ONE.replace("\"leg\"", "\"leg ulcer\"")).unwrap_err();
        assert!(e.message.contains("letters, digits"), "{e}");
    }
}
