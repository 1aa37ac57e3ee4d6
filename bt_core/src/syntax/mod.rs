//! Tree files: reading, validating and building trees from RON.

pub mod ast;
mod compile;
pub mod diagnostic;
pub mod files;
pub mod model;
pub(crate) mod palette;
pub mod parser;
pub mod source;
pub mod suggest;

use std::collections::{HashMap, HashSet};
use std::ops::Range;
use std::path::{Path, PathBuf};

use thiserror::Error;

pub use diagnostic::{Diagnostic, Severity};
pub use files::{FsProvider, MemoryProvider, SourceProvider};
pub use source::{FileId, Sources};

use crate::registry::Registry;
use crate::tree::Tree;
use compile::{Compiler, referenced_trees, unused_ports};
use model::TreeDecl;

/// Everything the loader found in a file and its includes.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// The files read.
    pub sources: Sources,
    /// Errors and warnings, sorted by file and position.
    pub diagnostics: Vec<Diagnostic>,
    /// Names of the trees defined, with their docs, in file order (root file first).
    pub trees: Vec<(String, String)>,
    /// The root file's `main`, if any.
    pub main: Option<String>,
    /// The world the root file names (`world: ".."`), if any (boxed: a load error carries
    /// the report, and most files name none).
    pub world: Option<Box<WorldFile>>,
}

/// The world a tree file is meant to run in: a scenario file, named relative to the tree
/// file and resolved against its directory.
#[derive(Clone, Debug)]
pub struct WorldFile {
    /// The scenario file (the tree file's directory joined with what the file says).
    pub path: PathBuf,
    /// The file that names it.
    pub file: FileId,
    /// Where it names it.
    pub span: Range<usize>,
}

impl Report {
    /// Whether any finding is an error.
    pub fn has_errors(&self) -> bool {
        self.errors().next().is_some()
    }
    /// The errors.
    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
    }
    /// The warnings.
    pub fn warnings(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Warning)
    }
    /// All findings rendered as plain text.
    pub fn render(&self) -> String {
        self.diagnostics
            .iter()
            .map(|d| d.render(&self.sources))
            .collect()
    }
}

/// A tree file that cannot be run, with every finding.
#[derive(Debug, Error)]
#[error("{} error(s) in {}", .report.errors().count(), .report.sources.iter().next().map(|(_, f)| f.path.display().to_string()).unwrap_or_default())]
pub struct LoadError {
    /// All findings, errors and warnings.
    pub report: Report,
}

/// A successfully built tree with the loader's warnings.
pub struct Loaded<W: ?Sized> {
    /// The tree, ready to tick.
    pub tree: Tree<W>,
    /// Findings (warnings only).
    pub report: Report,
}

/// Validate a tree file and all it includes against a registry: every tree is built and
/// every error of every file is reported at once.
pub fn validate<W: ?Sized>(
    registry: &Registry<W>,
    provider: &dyn SourceProvider,
    path: &Path,
) -> Report {
    run(registry, provider, path, None).1
}

/// Validate, then build tree `tree` (or the file's `main`).
pub fn load<W: ?Sized>(
    registry: &Registry<W>,
    provider: &dyn SourceProvider,
    path: &Path,
    tree: Option<&str>,
) -> Result<Loaded<W>, LoadError> {
    match run(registry, provider, path, Some(tree)) {
        (Some(tree), report) => Ok(Loaded { tree, report }),
        (None, report) => Err(LoadError { report }),
    }
}

/// Load a tree file from disk.
pub fn load_file<W: ?Sized>(
    registry: &Registry<W>,
    path: impl AsRef<Path>,
) -> Result<Loaded<W>, LoadError> {
    load(registry, &FsProvider, path.as_ref(), None)
}

/// Load a tree from text (includes are not available); `name` is used in messages, and
/// the paths the text names are relative to `name`'s directory.
pub fn load_str<W: ?Sized>(
    registry: &Registry<W>,
    name: &str,
    text: &str,
) -> Result<Loaded<W>, LoadError> {
    let p = MemoryProvider::new().add(name, text).with_paths_on_disk();
    load(registry, &p, Path::new(name), None)
}

/// Most findings reported for a file and its includes. Past this many the input is not a
/// tree file with mistakes but something else, and every further finding would only bury
/// the first ones (and take time and memory to print).
pub const MAX_FINDINGS: usize = 500;

/// Keep the first [`MAX_FINDINGS`] findings and say, where the rest begin, how many more
/// there were.
fn cap_findings(diags: &mut Vec<Diagnostic>) {
    if diags.len() <= MAX_FINDINGS {
        return;
    }
    let rest = diags.split_off(MAX_FINDINGS);
    let errors = rest
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .count();
    let first = &rest[0];
    let message = format!(
        "{} more findings from here on are not shown ({errors} errors, {} warnings)",
        rest.len(),
        rest.len() - errors
    );
    let d = if errors > 0 {
        Diagnostic::error("too-many-findings", first.file, first.span.clone(), message)
    } else {
        Diagnostic::warning("too-many-findings", first.file, first.span.clone(), message)
    };
    diags.push(d.with_help("fix the findings above first"));
}

/// `want`: None = validate only; Some(None) = build main; Some(Some(t)) = build tree t.
fn run<W: ?Sized>(
    registry: &Registry<W>,
    provider: &dyn SourceProvider,
    path: &Path,
    want: Option<Option<&str>>,
) -> (Option<Tree<W>>, Report) {
    let leaf_names: Vec<&str> = registry.names().collect();
    let set = files::read_file_set(provider, path, &leaf_names);
    let mut diags = set.diags;
    let mut trees: HashMap<&str, &TreeDecl> = HashMap::new();
    let mut order = Vec::new();
    for (_, m) in &set.models {
        for t in &m.trees {
            if let Some(prev) = trees.get(t.name.as_str()) {
                let at = set.sources.location(prev.file, &prev.name_span);
                diags.push(Diagnostic::error(
                    "duplicate-tree",
                    t.file,
                    t.name_span.clone(),
                    format!("tree `{}` is already defined at {at}", t.name),
                ));
                continue;
            }
            trees.insert(&t.name, t);
            order.push(t);
        }
    }
    let main = set
        .models
        .first()
        .and_then(|(id, m)| m.main.as_ref().map(|mn| (*id, mn)));
    let world = set.models.first().and_then(|(id, m)| {
        let (name, span) = m.world.as_ref()?;
        let dir = set.sources.get(*id).path.parent().unwrap_or(Path::new(""));
        Some(Box::new(WorldFile {
            path: files::normalize(&dir.join(name)),
            file: *id,
            span: span.clone(),
        }))
    });
    // Only a check: a tree built from embedded text runs wherever its world may be.
    if let Some(w) = world.as_ref().filter(|_| want.is_none())
        && !provider.is_file(&w.path)
    {
        diags.push(
            Diagnostic::error(
                "missing-file",
                w.file,
                w.span.clone(),
                format!("world: no scenario file {}", w.path.display()),
            )
            .with_help("the world's path is relative to the tree file's directory"),
        );
    }
    for t in &order {
        diags.extend(unused_ports(t));
    }
    if let Some((file, (name, span))) = main
        && !trees.contains_key(name.as_str())
    {
        let help = suggest::did_you_mean(name, trees.keys().copied());
        diags.push(
            Diagnostic::error(
                "unknown-tree",
                file,
                span.clone(),
                format!("main tree `{name}` is not defined"),
            )
            .with_help_opt(help),
        );
    }
    let referenced = referenced_trees(order.iter().copied());
    let mut built = None;
    let target: Option<&str> = match want {
        Some(Some(t)) => Some(t),
        Some(None) => main.map(|(_, (n, _))| n.as_str()),
        None => None,
    };
    if let Some(Some(t)) = want
        && !trees.contains_key(t)
    {
        let file = set.models.first().map(|(id, _)| *id).unwrap_or(FileId(0));
        let help = suggest::did_you_mean(t, trees.keys().copied());
        diags.push(
            Diagnostic::error(
                "unknown-tree",
                file,
                0..0,
                format!("no tree named `{t}` in this file"),
            )
            .with_help_opt(help),
        );
    }
    if want.is_some() && target.is_none() && !set.models.is_empty() {
        let file = set.models[0].0;
        diags.push(
            Diagnostic::error("no-main", file, 0..0, "the file has no `main` tree to run")
                .with_help("add `main: \"tree_name\"` to the TreeFile"),
        );
    }
    // The tree to run is built first; every other tree is then built on its own so that
    // unused trees are checked too. A file whose trees explode in size stops early.
    let mut made = 0;
    let budget = std::cell::Cell::new(suggest::COMPARISONS_PER_LOAD);
    let keep_first = order.iter().position(|t| target == Some(t.name.as_str()));
    let rest = (0..order.len()).filter(|i| Some(*i) != keep_first);
    for i in keep_first.into_iter().chain(rest) {
        let t = order[i];
        if made > 2 * compile::MAX_NODES {
            let skipped: Vec<&str> = order[i..].iter().map(|t| t.name.as_str()).collect();
            diags.push(Diagnostic::error(
                "too-large",
                t.file,
                t.name_span.clone(),
                format!(
                    "validation stopped after {made} expanded nodes; not checked: {}",
                    skipped.join(", ")
                ),
            ));
            break;
        }
        let keep = Some(i) == keep_first;
        let warn = keep || !referenced.contains(t.name.as_str());
        let (tree, d, n) =
            Compiler::new(registry, &trees, &set.sources, provider, &budget).build(&t.name, warn);
        made += n;
        diags.extend(d);
        if keep {
            built = tree;
        }
    }
    let mut seen = HashSet::new();
    diags.retain(|d| seen.insert((d.file, d.span.clone(), d.message.clone())));
    diags.sort_by_key(|d| (d.file, d.span.start, d.severity));
    cap_findings(&mut diags);
    let report = Report {
        sources: set.sources,
        diagnostics: diags,
        trees: order
            .iter()
            .map(|t| (t.name.clone(), t.doc.clone()))
            .collect(),
        main: main.map(|(_, (n, _))| n.clone()),
        world,
    };
    let built = if report.has_errors() { None } else { built };
    (built, report)
}
