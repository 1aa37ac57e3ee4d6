//! Loading tree tests: every test file under the paths given, read ([`super::read`]) and
//! resolved — its catalog, procedures, tree and scenario files found (relative to the test
//! file), each tree loaded once to check it and the steps the expectations name, each world
//! built with its faults — into a [`Plan`] of cases; or every finding, located.

use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use bt_core::syntax::suggest::did_you_mean;
use bt_core::syntax::{FileId, Sources};
use bt_core::{Diagnostic, Report};
use sim_hal::Scenario;
use thiserror::Error;

use super::discover::discover;
use super::read::{RawFile, RawTarget, RawTest, Reader, Spanned, read};
use super::spec::{Check, Steps, Target, TestFile, TreeTest};
use crate::catalog::Catalog;
use crate::run::step_map::StepMap;
use crate::run::{LoadedTree, load_tree, procedure_tree};

/// Largest test file read, bytes: a test file is a few pages of text.
pub const MAX_TEST_FILE_BYTES: u64 = 4 << 20;

/// Tree tests that cannot run: every finding, in the test files (and the trees they name).
#[derive(Debug, Error)]
#[error("{} error(s) in the tree tests", .report.errors().count())]
pub struct TestsError {
    /// The findings and the files they are in.
    pub report: Report,
}

/// What to run: the test files, read and resolved.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The files, in the order found.
    pub files: Vec<TestFile>,
}

/// One case: a test of a file, with one seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CaseSpec {
    /// Index of the file in [`Plan::files`].
    pub file: usize,
    /// Index of the test in its file.
    pub test: usize,
    /// The world's seed.
    pub seed: u64,
}

impl Plan {
    /// Every case, file by file, test by test, seed by seed.
    pub fn cases(&self) -> Vec<CaseSpec> {
        let mut out = Vec::new();
        for (f, file) in self.files.iter().enumerate() {
            for (t, test) in file.tests.iter().enumerate() {
                for seed in test.case_seeds() {
                    out.push(CaseSpec {
                        file: f,
                        test: t,
                        seed,
                    });
                }
            }
        }
        out
    }

    /// The test of a case.
    pub fn test(&self, c: &CaseSpec) -> &TreeTest {
        &self.files[c.file].tests[c.test]
    }
}

/// Everything learnt while loading, shared by all files.
struct Loader {
    sources: Sources,
    findings: Vec<Diagnostic>,
    default_catalog: PathBuf,
    catalogs: HashMap<PathBuf, Result<Catalog, String>>,
    /// The steps of each tree loaded, by its file and tree name (`None`: it did not load).
    steps: HashMap<(PathBuf, Option<String>), Option<Vec<String>>>,
}

/// Read and resolve the test files under `paths` (files, or folders searched for
/// `*.test.ron`); `catalog` is where `procedure:` ids are looked up when a file names no
/// catalog of its own.
pub fn load(paths: &[PathBuf], catalog: &Path) -> Result<Plan, TestsError> {
    let mut l = Loader {
        sources: Sources::default(),
        findings: Vec::new(),
        default_catalog: catalog.to_path_buf(),
        catalogs: HashMap::new(),
        steps: HashMap::new(),
    };
    let found = match discover(paths) {
        Ok(f) => f,
        Err(e) => return Err(l.fail_whole(paths.first(), e)),
    };
    if found.is_empty() {
        let names: Vec<_> = paths.iter().map(|p| p.display().to_string()).collect();
        return Err(l.fail_whole(
            paths.first(),
            format!(
                "no test files (`*{}`) in {}",
                super::discover::SUFFIX,
                names.join(", ")
            ),
        ));
    }
    let mut files = Vec::new();
    for path in found {
        let text = match hal::input_file::read_text(&path, "test file", MAX_TEST_FILE_BYTES) {
            Ok(t) => t,
            Err(e) => {
                let id = l.sources.add(path.clone(), String::new());
                l.findings.push(Diagnostic::error(
                    "io",
                    id,
                    0..0,
                    format!("{}:{}:{}: {}", path.display(), e.line, e.column, e.message),
                ));
                continue;
            }
        };
        let id = l.sources.add(path.clone(), text);
        let mut r = Reader {
            file: id,
            source: l.sources.get(id),
            findings: Vec::new(),
        };
        let raw = read(&mut r);
        let found = std::mem::take(&mut r.findings);
        l.findings.extend(found);
        files.push(l.resolve(id, &path, raw));
    }
    if l.findings.is_empty() {
        Ok(Plan { files })
    } else {
        l.findings.sort_by_key(|d| (d.file, d.span.start));
        // Tests sharing a broken catalog say so once.
        l.findings
            .dedup_by(|a, b| a.file == b.file && a.span == b.span && a.message == b.message);
        Err(TestsError {
            report: Report {
                sources: l.sources,
                diagnostics: l.findings,
                ..Report::default()
            },
        })
    }
}

impl Loader {
    fn fail_whole(mut self, path: Option<&PathBuf>, message: String) -> TestsError {
        let id = self
            .sources
            .add(path.cloned().unwrap_or_default(), String::new());
        self.findings
            .push(Diagnostic::error("io", id, 0..0, message));
        TestsError {
            report: Report {
                sources: self.sources,
                diagnostics: self.findings,
                ..Report::default()
            },
        }
    }

    fn error(&mut self, file: FileId, span: &Range<usize>, message: String, help: Option<String>) {
        self.findings
            .push(Diagnostic::error("test-file", file, span.clone(), message).with_help_opt(help));
    }

    /// A file's tests with their targets, worlds and trees; what cannot be resolved is a
    /// finding, and the test is left out.
    fn resolve(&mut self, id: FileId, path: &Path, raw: RawFile) -> TestFile {
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        let catalog = raw.catalog.as_ref().map(|c| Spanned {
            value: dir.join(&c.value),
            span: c.span.clone(),
        });
        let tests = raw
            .tests
            .into_iter()
            .filter_map(|t| self.resolve_test(id, &dir, catalog.as_ref(), t))
            .collect();
        TestFile {
            path: path.to_path_buf(),
            tests,
        }
    }

    fn catalog(&mut self, path: &Path) -> Result<Catalog, String> {
        self.catalogs
            .entry(path.to_path_buf())
            .or_insert_with(|| Catalog::load(path).map_err(|e| e.to_string()))
            .clone()
    }

    fn resolve_test(
        &mut self,
        id: FileId,
        dir: &Path,
        catalog: Option<&Spanned<PathBuf>>,
        t: RawTest,
    ) -> Option<TreeTest> {
        let before = self.findings.len();
        let mut scenario_file = t.scenario.as_ref().map(|s| Spanned {
            value: dir.join(&s.value),
            span: s.span.clone(),
        });
        // A tree test without `scenario:` runs in the world its tree file names, if any
        // (a tree that does not load is reported below, with its steps).
        if let (None, RawTarget::Tree(file, main)) = (&scenario_file, &t.target) {
            scenario_file = load_tree(&dir.join(&file.value), main.as_deref())
                .ok()
                .and_then(|l| l.world().map(Path::to_path_buf))
                .map(|value| Spanned {
                    value,
                    span: file.span.clone(),
                });
        }
        let (target, world) = match &t.target {
            RawTarget::Procedure(p) => {
                let file = catalog.map_or(self.default_catalog.clone(), |c| c.value.clone());
                let c = match self.catalog(&file) {
                    Ok(c) => c,
                    Err(e) => {
                        let span = catalog.map_or(p.span.clone(), |c| c.span.clone());
                        self.error(
                            id,
                            &span,
                            format!("the procedure catalog does not load: {e}"),
                            catalog.is_none().then(|| {
                                "name it with `catalog: \"..\"` (relative to the test file) at the top of the file, or `--catalog`".into()
                            }),
                        );
                        return None;
                    }
                };
                let Some(proc) = c.find(&p.value) else {
                    self.error(
                        id,
                        &p.span,
                        format!(
                            "no procedure `{}` in {}; its procedures: {}",
                            p.value,
                            file.display(),
                            c.ids().join(", ")
                        ),
                        did_you_mean(&p.value, c.ids().into_iter()),
                    );
                    return None;
                };
                let world = match &scenario_file {
                    Some(s) => self.scenario(id, s),
                    None => match proc.world(None) {
                        Ok(w) => Some(w),
                        Err(e) => {
                            self.error(id, &p.span, format!("its world does not load: {e}"), None);
                            None
                        }
                    },
                };
                (Target::Procedure(Box::new(proc.clone())), world)
            }
            RawTarget::Tree(file, main) => {
                let path = dir.join(&file.value);
                if !path.is_file() {
                    self.error(
                        id,
                        &file.span,
                        format!(
                            "no tree file {} (paths are relative to the test file)",
                            path.display()
                        ),
                        None,
                    );
                    return None;
                }
                let world = match &scenario_file {
                    Some(s) => self.scenario(id, s),
                    None => {
                        self.error(
                            id,
                            &t.span,
                            "a tree test names its world: `scenario: \"..\"` (relative to the test file), unless its tree file names one (`TreeFile(world: \"..\", ..)`)".into(),
                            None,
                        );
                        None
                    }
                };
                (
                    Target::Tree {
                        path,
                        main: main.clone(),
                    },
                    world,
                )
            }
        };
        let target_span = match &t.target {
            RawTarget::Procedure(p) => p.span.clone(),
            RawTarget::Tree(f, _) => f.span.clone(),
        };
        let steps = self.steps_of(id, &target_span, &target);
        let mut world = world?;
        world.faults.extend(t.faults.iter().copied());
        if let Some(m) = &t.move_dispenser_mm {
            match world.dispenser.as_mut() {
                Some(d) => d.at_mm = (d.at_mm.0 + m.value.0, d.at_mm.1 + m.value.1),
                None => self.error(
                    id,
                    &m.span,
                    "the test's world has no tape dispenser to move".into(),
                    None,
                ),
            }
        }
        if let Some(steps) = &steps {
            self.check_steps(id, &t, steps);
        }
        if self.findings.len() > before || steps.is_none() {
            return None;
        }
        let scenario = match (&scenario_file, &target) {
            (Some(s), _) => s.value.clone(),
            (None, Target::Procedure(p)) => p.scenario.clone(),
            (None, Target::Tree { .. }) => PathBuf::new(),
        };
        Some(TreeTest {
            name: t.name,
            at: t.at,
            target,
            world,
            scenario,
            faults: t.faults,
            seeds: t.seeds,
            time_limit: t.time_limit,
            expect: t.expect,
        })
    }

    fn scenario(&mut self, id: FileId, s: &Spanned<PathBuf>) -> Option<Scenario> {
        if !s.value.is_file() {
            self.error(
                id,
                &s.span,
                format!(
                    "no scenario file {} (paths are relative to the test file)",
                    s.value.display()
                ),
                None,
            );
            return None;
        }
        match Scenario::load(&s.value) {
            Ok(w) => Some(w),
            Err(e) => {
                self.error(
                    id,
                    &s.span,
                    format!("the scenario does not load: {e}"),
                    None,
                );
                None
            }
        }
    }

    /// The steps of the target's tree, loading it once; a tree that does not load is a
    /// finding at `span`, its own findings after it.
    fn steps_of(
        &mut self,
        id: FileId,
        span: &Range<usize>,
        target: &Target,
    ) -> Option<Vec<String>> {
        let key = match target {
            Target::Procedure(p) => (p.tree.clone(), Some(format!("procedure {}", p.id))),
            Target::Tree { path, main } => (path.clone(), main.clone()),
        };
        if let Some(known) = self.steps.get(&key).cloned() {
            if known.is_none() {
                self.error(id, span, "its tree does not load (see above)".into(), None);
            }
            return known;
        }
        let loaded = match target {
            Target::Procedure(p) => procedure_tree(p),
            Target::Tree { path, main } => load_tree(path, main.as_deref()),
        };
        let steps = match loaded {
            Ok(LoadedTree { tree, .. }) => Some(
                StepMap::of(&tree)
                    .steps()
                    .iter()
                    .map(|s| s.0.clone())
                    .collect(),
            ),
            Err(crate::Error::Load(e)) => {
                self.error(
                    id,
                    span,
                    format!(
                        "its tree does not load: {} error(s), below",
                        e.report.errors().count()
                    ),
                    None,
                );
                self.merge(e.report);
                None
            }
            Err(e) => {
                self.error(id, span, format!("its tree cannot run: {e}"), None);
                None
            }
        };
        self.steps.insert(key, steps.clone());
        steps
    }

    /// Add another report's files and errors.
    fn merge(&mut self, report: Report) {
        let mut ids = HashMap::new();
        for (old, f) in report.sources.iter() {
            ids.insert(old, self.sources.add(f.path.clone(), f.text.clone()));
        }
        for mut d in report.diagnostics {
            if d.severity == bt_core::Severity::Error {
                d.file = ids[&d.file];
                self.findings.push(d);
            }
        }
    }

    /// Every step the expectations name is one of the tree's.
    fn check_steps(&mut self, id: FileId, t: &RawTest, steps: &[String]) {
        for e in &t.expect {
            let named = match &e.check {
                Check::StepsRun(n) | Check::StepsNotRun(n) => n,
                Check::StepsSucceeded(Steps::Named(n)) => n,
                _ => continue,
            };
            for n in named.iter().filter(|n| !steps.contains(n)) {
                self.error(
                    id,
                    &e.span,
                    format!(
                        "the tree has no step `{n}`; its steps: {}",
                        steps.join(", ")
                    ),
                    did_you_mean(n, steps.iter().map(String::as_str)),
                );
            }
        }
    }
}
