//! Reading a test file's structure: `TreeTests(catalog: .., tests: [Test(..), ..])`, each
//! test's target, world and run limit as written, with the spans its files are named at
//! (resolving them is `load`'s job).

use std::ops::Range;
use std::time::Duration;

use bt_core::syntax::ast::Ast;
use sim_hal::Fault;

use super::expect::read_expect;
use super::fault::read_faults;
use super::values::Reader;
use crate::treetest::spec::{At, Expectation};

/// A value written at a span.
#[derive(Clone, Debug)]
pub(crate) struct Spanned<T> {
    /// The value.
    pub value: T,
    /// Where it is written.
    pub span: Range<usize>,
}

/// What a test runs, as written.
#[derive(Clone, Debug)]
pub(crate) enum RawTarget {
    /// `procedure: "leg"`.
    Procedure(Spanned<String>),
    /// `tree: "../lift_tape_end.ron"`, with `main: ".."`.
    Tree(Spanned<String>, Option<String>),
}

/// A test as written.
#[derive(Clone, Debug)]
pub(crate) struct RawTest {
    /// Its name.
    pub name: String,
    /// Where `Test(` is.
    pub at: At,
    /// Its span.
    pub span: Range<usize>,
    /// What runs.
    pub target: RawTarget,
    /// `scenario: ".."`.
    pub scenario: Option<Spanned<String>>,
    /// `seeds: [..]`.
    pub seeds: Vec<u64>,
    /// `faults: [..]`.
    pub faults: Vec<Fault>,
    /// `move_dispenser_mm: (x, y)`.
    pub move_dispenser_mm: Option<Spanned<(f64, f64)>>,
    /// `time_limit_s: ..`.
    pub time_limit: Duration,
    /// `expect: (..)`.
    pub expect: Vec<Expectation>,
}

/// A test file as written.
#[derive(Clone, Debug, Default)]
pub(crate) struct RawFile {
    /// `catalog: ".."`.
    pub catalog: Option<Spanned<String>>,
    /// Its tests.
    pub tests: Vec<RawTest>,
}

const FILE_FIELDS: &[&str] = &["catalog", "expect", "tests"];

const TEST_FIELDS: &[&str] = &[
    "name",
    "procedure",
    "tree",
    "main",
    "scenario",
    "seeds",
    "faults",
    "move_dispenser_mm",
    "time_limit_s",
    "expect",
];

/// A run is halted after this much robot time unless the test says otherwise, as
/// `redress run` does.
pub(crate) const DEFAULT_TIME_LIMIT_S: f64 = 900.0;

/// Most seeds one test may list: each is a whole run.
const MAX_SEEDS: usize = 1000;

/// The file written in `v`; tests with errors are left out (the errors are in `r`).
pub(crate) fn read_test_file(r: &mut Reader<'_>, v: &Ast) -> RawFile {
    let Some(fields) = r.fields(v, "TreeTests", "a test file", FILE_FIELDS) else {
        return RawFile::default();
    };
    let mut file = RawFile::default();
    if let Some((_, v)) = fields.get("catalog") {
        file.catalog = r.text(v, "catalog").map(|value| Spanned {
            value,
            span: v.span.clone(),
        });
    }
    // Expected of every test; a test's own field of the same name replaces it.
    let shared = fields.get("expect").map(|(_, v)| read_expect(r, v));
    let Some((key, list)) = fields.get("tests") else {
        r.error(
            "test-missing",
            &fields.span,
            "a test file lists its tests: `TreeTests(tests: [Test(name: .., ..), ..])`".into(),
        );
        return file;
    };
    let items = r.list(list, "tests").unwrap_or_default();
    if items.is_empty() && matches!(list.kind, bt_core::syntax::ast::AstKind::List(_)) {
        r.error("test-value", &key.span, "the file lists no tests".into());
    }
    for item in items {
        // A test with a mistake is kept (the file is refused anyway), so that what can
        // only be checked against its files is checked too.
        if let Some(t) = read_test(r, item, shared.as_deref()) {
            if let Some(twin) = file.tests.iter().find(|u| u.name == t.name) {
                let msg = format!(
                    "a test named `{}` is already written at {}",
                    t.name, twin.at
                );
                r.error("test-value", &t.span, msg);
            } else {
                file.tests.push(t);
            }
        }
    }
    file
}

fn spanned(r: &mut Reader<'_>, v: &Ast, field: &str) -> Option<Spanned<String>> {
    r.text(v, field).map(|value| Spanned {
        value,
        span: v.span.clone(),
    })
}

fn read_test(r: &mut Reader<'_>, v: &Ast, shared: Option<&[Expectation]>) -> Option<RawTest> {
    let fields = r.fields(v, "Test", "a test", TEST_FIELDS)?;
    let at = r.at(&v.span);
    let name = match fields.get("name") {
        Some((_, v)) => r.text(v, "name"),
        None => {
            r.error(
                "test-missing",
                &v.span,
                "a test needs a `name: \"..\"`".into(),
            );
            None
        }
    };
    let procedure = fields
        .get("procedure")
        .map(|(_, v)| spanned(r, v, "procedure"));
    let tree = fields.get("tree").map(|(_, v)| spanned(r, v, "tree"));
    let main = fields.get("main").and_then(|(_, v)| r.text(v, "main"));
    let target = match (procedure, tree) {
        (Some(p), None) => {
            if let Some((k, _)) = fields.get("main") {
                let span = k.span.clone();
                r.error(
                    "test-field",
                    &span,
                    "`main` picks the tree of a `tree:` file; a procedure runs its own".into(),
                );
            }
            p.map(RawTarget::Procedure)
        }
        (None, Some(t)) => t.map(|t| RawTarget::Tree(t, main)),
        (Some(_), Some(_)) => {
            let span = fields.get("tree").map(|(k, _)| k.span.clone());
            r.error(
                "test-field",
                &span.unwrap_or(v.span.clone()),
                "a test runs a `procedure` or a `tree`, not both".into(),
            );
            None
        }
        (None, None) => {
            r.error(
                "test-missing",
                &v.span,
                "a test names what it runs: `procedure: \"leg\"` (a catalog id) or `tree: \"file.ron\"`".into(),
            );
            None
        }
    };
    let scenario = fields
        .get("scenario")
        .and_then(|(_, v)| spanned(r, v, "scenario"));
    let mut seeds = Vec::new();
    if let Some((_, list)) = fields.get("seeds") {
        let items = r.list(list, "seeds").unwrap_or_default();
        if items.is_empty() && matches!(list.kind, bt_core::syntax::ast::AstKind::List(_)) {
            r.error(
                "test-value",
                &list.span,
                "`seeds` lists at least one seed (leave it out for the scenario's own)".into(),
            );
        }
        if items.len() > MAX_SEEDS {
            r.error(
                "test-value",
                &list.span,
                format!("`seeds` lists {} seeds, more than {MAX_SEEDS}", items.len()),
            );
        }
        for item in items {
            if let Some(s) = r.count(item, "seeds") {
                if seeds.contains(&s) {
                    r.error(
                        "test-value",
                        &item.span,
                        format!("seed {s} is listed twice"),
                    );
                }
                seeds.push(s);
            }
        }
    }
    let faults = fields
        .get("faults")
        .and_then(|(_, v)| read_faults(r, v))
        .unwrap_or_default();
    let move_dispenser_mm = fields.get("move_dispenser_mm").and_then(|(_, v)| {
        let (x, y) = r.pair(v, "move_dispenser_mm")?;
        if x.is_finite() && y.is_finite() && x.abs() <= 100.0 && y.abs() <= 100.0 {
            Some(Spanned {
                value: (x, y),
                span: v.span.clone(),
            })
        } else {
            r.error(
                "test-value",
                &v.span,
                format!(
                    "`move_dispenser_mm` moves it by −100–100 mm along x and y, found ({x}, {y})"
                ),
            );
            None
        }
    });
    let limit = match fields.get("time_limit_s") {
        Some((_, v)) => r.number_in(v, "time_limit_s", 0.01, 86_400.0),
        None => Some(DEFAULT_TIME_LIMIT_S),
    };
    let before = r.findings.len();
    let expect = match (fields.get("expect"), shared) {
        (Some((_, v)), shared) => {
            let own = read_expect(r, v);
            let mut all: Vec<Expectation> = shared
                .unwrap_or_default()
                .iter()
                .filter(|e| own.iter().all(|o| o.check.field() != e.check.field()))
                .cloned()
                .collect();
            all.extend(own);
            all
        }
        (None, Some(shared)) => shared.to_vec(),
        (None, None) => {
            r.error(
                "test-missing",
                &v.span,
                "a test says what it expects: `expect: (outcome: Success, ..)` (or the file, for every test)".into(),
            );
            Vec::new()
        }
    };
    if expect.is_empty() && r.findings.len() == before {
        r.error(
            "test-missing",
            &v.span,
            "the test expects nothing, so it could not fail: say what must hold, e.g. `expect: (outcome: Success)`".into(),
        );
    }
    Some(RawTest {
        name: name?,
        at,
        span: v.span.clone(),
        target: target?,
        scenario,
        seeds,
        faults,
        move_dispenser_mm,
        time_limit: Duration::from_secs_f64(limit?),
        expect,
    })
}

#[cfg(test)]
mod tests {
    use bt_core::syntax::Sources;

    use super::*;
    use crate::treetest::spec::Check;

    fn read_text(text: &str) -> (RawFile, Vec<String>) {
        let mut sources = Sources::default();
        let id = sources.add("t.test.ron".into(), text.into());
        let mut r = Reader {
            file: id,
            source: sources.get(id),
            findings: Vec::new(),
        };
        let file = super::super::read(&mut r);
        let found = r.findings.iter().map(|d| d.render(&sources)).collect();
        (file, found)
    }

    #[test]
    fn a_tests_own_field_replaces_the_files_and_the_rest_is_kept() {
        let (file, found) = read_text(
            r#"TreeTests(
    expect: (outcome: Success, breaches_max: 0),
    tests: [
        Test(name: "a", procedure: "leg", seeds: [1, 2]),
        Test(name: "b", procedure: "leg", expect: (outcome: Failure, time_max_s: 5)),
    ],
)"#,
        );
        assert!(found.is_empty(), "{found:?}");
        let [a, b] = &file.tests[..] else {
            panic!("two tests")
        };
        assert_eq!(a.seeds, [1, 2]);
        let checks = |t: &RawTest| t.expect.iter().map(|e| e.check.clone()).collect::<Vec<_>>();
        use crate::treetest::spec::Outcome;
        assert_eq!(
            checks(a),
            [Check::Outcome(Outcome::Success), Check::BreachesMax(0)]
        );
        assert_eq!(
            checks(b),
            [
                Check::BreachesMax(0),
                Check::Outcome(Outcome::Failure),
                Check::TimeMaxS(5.0)
            ]
        );
        // Each expectation is placed where it is written.
        assert_eq!((b.expect[1].at.line, b.expect[1].at.column), (5, 52));
        assert_eq!(b.time_limit, Duration::from_secs(900));
    }

    #[test]
    fn what_a_test_lacks_or_repeats_is_located() {
        let (_, found) = read_text(
            r#"TreeTests(tests: [
    Test(name: "a", expect: (outcome: Success)),
    Test(name: "b", procedure: "leg", tree: "x.ron", expect: (outcome: Success)),
    Test(name: "c", procedure: "leg", seeds: [1, 1], expect: (outcome: Success)),
    Test(name: "c", procedure: "leg", expect: (outcome: Success)),
    Test(name: "d", procedure: "leg"),
])"#,
        );
        let all = found.join("\n");
        for (at, says) in [
            ("t.test.ron:2:5", "a test names what it runs"),
            ("t.test.ron:3:39", "a `procedure` or a `tree`, not both"),
            ("t.test.ron:4:50", "seed 1 is listed twice"),
            (
                "t.test.ron:5:5",
                "a test named `c` is already written at t.test.ron:4:5",
            ),
            ("t.test.ron:6:5", "a test says what it expects"),
        ] {
            assert!(
                found.iter().any(|f| f.starts_with(at) && f.contains(says)),
                "{at}: {says} in\n{all}"
            );
        }
        assert_eq!(found.len(), 5, "{all}");
    }
}
