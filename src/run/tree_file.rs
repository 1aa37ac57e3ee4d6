//! Loading the tree a run ticks: a tree file with the leaves of [`crate::registry`], or a
//! catalog procedure's tree with its parameters written in, and the text of every file
//! read (a recording keeps them, so that it says exactly what ran).

use std::path::Path;

use bt_core::syntax::FsProvider;
use bt_core::{Report, Tree};

use crate::catalog::Procedure;
use crate::error::Error;
use crate::registry::registry;
use crate::run::Robot;

/// (path, text) of a tree file and every file it includes.
pub type TreeFiles = Vec<(String, String)>;

/// A tree ready to run, the files it came from and the loader's warnings.
pub struct LoadedTree {
    /// The tree.
    pub tree: Tree<Robot>,
    /// Every file read, the tree file first.
    pub files: TreeFiles,
    /// Warnings (a tree that loads has no errors).
    pub report: Report,
}

impl LoadedTree {
    /// The world the tree file names (`world: ".."`), resolved against the file.
    pub fn world(&self) -> Option<&Path> {
        self.report.world.as_ref().map(|w| w.path.as_path())
    }
}

/// Load tree `name` (or the file's main) of the tree file at `path`.
pub fn load_tree(path: &Path, name: Option<&str>) -> Result<LoadedTree, Error> {
    let loaded = bt_core::load(&registry(), &FsProvider, path, name)?;
    let files = loaded
        .report
        .sources
        .iter()
        .map(|(_, f)| (f.path.display().to_string(), f.text.clone()))
        .collect();
    Ok(LoadedTree {
        tree: loaded.tree,
        files,
        report: loaded.report,
    })
}

/// A procedure's tree with its parameters applied.
pub fn procedure_tree(p: &Procedure) -> Result<LoadedTree, Error> {
    let mut loaded = load_tree(&p.tree, None)?;
    p.apply_to_tree(&mut loaded.tree)?;
    Ok(loaded)
}
