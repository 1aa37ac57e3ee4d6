//! Every failure code a skill can return is declared in its manifest, and every code it
//! declares is one it can return.
//!
//! The codes are read from the crate's own sources: the literal of each `Failure::new`
//! (a code that is not a literal is refused, so that none escapes the check) and
//! `Failure::port`, in each function, closed over the functions it names — its file's own,
//! those it imports by name and those it names by module or type (`fail::hal`,
//! `MotionPlan::plan`). A skill's codes are those of every function in the file that
//! registers it. The engine's codes for ports (`port`, `blackboard`) are declared by its
//! ports and may go unused.
//!
//! The reading does not follow control flow: a failure a skill catches still counts as
//! one it returns, unless [`CAUGHT`] says otherwise (and why).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use bt_core::{BLACKBOARD_FAILURE, PORT_FAILURE, Registry};

use crate::Robot;

/// Codes a skill's helpers return that the skill catches, with why: they are not its own.
const CAUGHT: &[(&str, &[&str], &str)] = &[(
    "SafeAbort",
    &["safety", "unreachable", "stopped"],
    "a motion that fails while backing off makes it hold and fail with `aborted`",
)];

/// One function of the crate.
struct Function {
    /// The file it is in, relative to `src/`.
    file: String,
    name: String,
    body: String,
}

/// A source file: its module path's last part, and its code without comments or tests.
struct Source {
    file: String,
    module: String,
    code: String,
}

fn sources() -> Vec<Source> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    let mut stack = vec![src.clone()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).expect("a source folder").flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    files.sort();
    // Test-only modules return what their tests need.
    let test_only = ["fake.rs", "failures_declared.rs"];
    files
        .into_iter()
        .filter(|p| !test_only.iter().any(|t| p.ends_with(t)))
        .map(|p: PathBuf| {
            let rel = p.strip_prefix(&src).expect("under src");
            let file = rel.display().to_string();
            let stem = rel.with_extension("");
            let mut parts: Vec<String> = stem
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if parts.last().is_some_and(|l| l == "mod") {
                parts.pop();
            }
            let text = std::fs::read_to_string(&p).expect("a source file");
            Source {
                file,
                module: parts.last().cloned().unwrap_or_default(),
                code: without_comments_and_tests(&text),
            }
        })
        .collect()
}

/// The text without comments and without its test module; strings are kept.
fn without_comments_and_tests(text: &str) -> String {
    let cut = text.find("#[cfg(test)]\nmod tests").unwrap_or(text.len());
    let mut out = String::with_capacity(cut);
    let mut chars = text[..cut].chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '/' if chars.peek() == Some(&'/') => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        out.push('\n');
                        break;
                    }
                }
            }
            '"' => {
                out.push('"');
                while let Some(c) = chars.next() {
                    out.push(c);
                    match c {
                        '\\' => out.extend(chars.next()),
                        '"' => break,
                        _ => {}
                    }
                }
            }
            c => out.push(c),
        }
    }
    out
}

/// Where the block that opens at `open` (a `{`) closes, strings and char literals skipped.
fn block_end(code: &[u8], open: usize) -> usize {
    let mut depth = 0usize;
    let mut i = open;
    while i < code.len() {
        match code[i] {
            b'"' => {
                i += 1;
                while i < code.len() && code[i] != b'"' {
                    i += if code[i] == b'\\' { 2 } else { 1 };
                }
            }
            // '{' and '}' as char literals; a lifetime has no closing quote two on.
            b'\'' if code.get(i + 2) == Some(&b'\'') => i += 2,
            b'{' => depth += 1,
            b'}' => {
                depth -= 1;
                if depth == 0 {
                    return i + 1;
                }
            }
            _ => {}
        }
        i += 1;
    }
    code.len()
}

/// Every function with a body in `s`.
fn functions(s: &Source, out: &mut Vec<Function>) {
    let code = s.code.as_bytes();
    let mut at = 0;
    while let Some(found) = s.code[at..].find("fn ") {
        let start = at + found;
        at = start + 3;
        let before = start.checked_sub(1).map(|i| code[i]);
        if before.is_some_and(|b| b.is_ascii_alphanumeric() || b == b'_') {
            continue;
        }
        let name: String = s.code[at..]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        // The body opens at the first `{` outside the signature's brackets; a `;` first
        // means a declaration without one.
        let mut depth = 0i32;
        let mut open = None;
        for (i, &b) in code.iter().enumerate().skip(at) {
            match b {
                b'(' | b'[' | b'<' => depth += 1,
                b')' | b']' => depth -= 1,
                // `->` is no closing bracket.
                b'>' if code[i - 1] != b'-' => depth -= 1,
                b'{' if depth <= 0 => {
                    open = Some(i);
                    break;
                }
                b';' if depth <= 0 => break,
                _ => {}
            }
        }
        if let (Some(open), false) = (open, name.is_empty()) {
            let end = block_end(code, open);
            out.push(Function {
                file: s.file.clone(),
                name,
                body: s.code[open..end].to_string(),
            });
        }
    }
}

/// The codes a function's body returns itself; panics on a code that is not a literal.
fn own_codes(f: &Function) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (i, _) in f.body.match_indices("Failure::new(") {
        let rest = f.body[i + "Failure::new(".len()..].trim_start();
        let code = rest
            .strip_prefix('"')
            .and_then(|r| r.split('"').next())
            .unwrap_or_else(|| {
                panic!(
                    "{} `{}`: a `Failure::new` whose code is not a string literal: the \
                     declared codes cannot be checked against it",
                    f.file, f.name
                )
            });
        out.insert(code.to_string());
    }
    if f.body.contains("Failure::port(") {
        out.insert(PORT_FAILURE.code.to_string());
    }
    assert!(
        !f.body.contains("Failure {"),
        "{} `{}`: build failures with `Failure::new`",
        f.file,
        f.name
    );
    out
}

/// The names a body refers to: (qualifier before `::`, or `.` for a method; name).
fn references(body: &str) -> Vec<(String, String)> {
    let b = body.as_bytes();
    let ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        // Words in strings name nothing.
        if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            continue;
        }
        if !ident(b[i]) || (i > 0 && ident(b[i - 1])) {
            i += 1;
            continue;
        }
        let start = i;
        while i < b.len() && ident(b[i]) {
            i += 1;
        }
        let name = &body[start..i];
        let qualifier = if start >= 1 && b[start - 1] == b'.' {
            ".".to_string()
        } else if start >= 2 && &body[start - 2..start] == "::" {
            let q_end = start - 2;
            let q_start = body[..q_end]
                .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .map_or(0, |p| p + 1);
            body[q_start..q_end].to_string()
        } else {
            String::new()
        };
        out.push((qualifier, name.to_string()));
    }
    out
}

/// The crate's functions by name, and each file's `use` lines.
struct Index<'a> {
    by_name: BTreeMap<&'a str, Vec<usize>>,
    uses: BTreeMap<&'a str, Vec<&'a str>>,
}

impl<'a> Index<'a> {
    fn new(sources: &'a [Source], all: &'a [Function]) -> Self {
        let mut by_name: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
        for (i, f) in all.iter().enumerate() {
            by_name.entry(f.name.as_str()).or_default().push(i);
        }
        let uses = sources
            .iter()
            .map(|s| {
                let lines = s
                    .code
                    .split(';')
                    .map(str::trim_start)
                    .filter(|l| l.starts_with("use ") || l.starts_with("pub(crate) use "))
                    .collect();
                (s.file.as_str(), lines)
            })
            .collect();
        Index { by_name, uses }
    }

    /// The functions `reference` (made in file `from`) may name, by index.
    fn resolve(
        &self,
        (qualifier, name): &(String, String),
        from: &Source,
        sources: &[Source],
        all: &[Function],
    ) -> Vec<usize> {
        let Some(candidates) = self.by_name.get(name.as_str()) else {
            return Vec::new();
        };
        let in_files = |keep: &dyn Fn(&Source) -> bool| -> Vec<usize> {
            candidates
                .iter()
                .copied()
                .filter(|&i| sources.iter().any(|s| s.file == all[i].file && keep(s)))
                .collect()
        };
        let own = in_files(&|s| s.file == from.file);
        match qualifier.as_str() {
            "." | "Self" | "self" => own,
            "" if !own.is_empty() => own,
            // Imported by name: `use crate::motion::straight::{progress, straight}`.
            "" => {
                let uses = &self.uses[from.file.as_str()];
                in_files(&|s| {
                    uses.iter().any(|l| {
                        l.contains(&format!("{}::", s.module)) && l.contains(name.as_str())
                    })
                })
            }
            q if q.chars().next().is_some_and(char::is_uppercase) => in_files(&|s| {
                ["struct ", "enum ", "impl "]
                    .iter()
                    .any(|k| s.code.contains(&format!("{k}{q}")))
            }),
            q => in_files(&|s| s.module == q),
        }
    }
}

/// The leaf type names a file registers: `NodeManifest::action(NAME, ..)` with `NAME`
/// a literal or a `const` of the file.
fn registered(s: &Source) -> Vec<String> {
    let mut out = Vec::new();
    for head in ["NodeManifest::action(", "NodeManifest::condition("] {
        for (i, _) in s.code.match_indices(head) {
            let arg: String = s.code[i + head.len()..]
                .trim_start()
                .chars()
                .take_while(|c| *c != ',')
                .collect();
            let name = match arg.strip_prefix('"') {
                Some(lit) => lit.trim_end_matches('"').to_string(),
                None => {
                    let decl = format!("const {arg}: &str = \"");
                    let at = s.code.find(&decl).unwrap_or_else(|| {
                        panic!("{}: no `{decl}..\"` for a manifest's name", s.file)
                    });
                    let rest = &s.code[at + decl.len()..];
                    rest[..rest.find('"').unwrap_or(0)].to_string()
                }
            };
            out.push(name);
        }
    }
    out
}

#[test]
fn every_skill_declares_exactly_the_failure_codes_it_can_return() {
    let sources = sources();
    let mut all = Vec::new();
    for s in &sources {
        functions(s, &mut all);
    }
    let by_file: BTreeMap<&str, &Source> = sources.iter().map(|s| (s.file.as_str(), s)).collect();
    let index = Index::new(&sources, &all);
    let calls: Vec<Vec<usize>> = all
        .iter()
        .map(|f| {
            let from = by_file[f.file.as_str()];
            let mut to: Vec<usize> = references(&f.body)
                .iter()
                .flat_map(|r| index.resolve(r, from, &sources, &all))
                .collect();
            to.sort_unstable();
            to.dedup();
            to
        })
        .collect();
    // Each function's codes, closed over what it calls.
    let mut codes: Vec<BTreeSet<String>> = all.iter().map(own_codes).collect();
    loop {
        let mut changed = false;
        for i in 0..all.len() {
            let more: BTreeSet<String> = calls[i]
                .iter()
                .filter(|&&j| j != i)
                .flat_map(|&j| codes[j].iter().cloned())
                .collect();
            let before = codes[i].len();
            codes[i].extend(more);
            changed |= codes[i].len() != before;
        }
        if !changed {
            break;
        }
    }

    let mut registry = Registry::<Robot>::new();
    crate::register(&mut registry).expect("the skills register");
    let engine = [PORT_FAILURE.code, BLACKBOARD_FAILURE.code];
    let mut checked = BTreeSet::new();
    let mut wrong = Vec::new();
    for s in &sources {
        let returned: BTreeSet<&str> = all
            .iter()
            .zip(&codes)
            .filter(|(f, _)| f.file == s.file)
            .flat_map(|(_, c)| c.iter().map(String::as_str))
            .collect();
        for name in registered(s) {
            let m = &registry
                .get(&name)
                .unwrap_or_else(|| panic!("{}: `{name}` is not registered", s.file))
                .manifest;
            let caught: BTreeSet<&str> = CAUGHT
                .iter()
                .filter(|(n, ..)| *n == name)
                .flat_map(|(_, codes, _)| codes.iter().copied())
                .collect();
            let stale: Vec<_> = caught.difference(&returned).collect();
            assert!(
                stale.is_empty(),
                "{name}: CAUGHT lists {stale:?}, which nothing in it returns any more"
            );
            let returned: BTreeSet<&str> = returned.difference(&caught).copied().collect();
            let declared: BTreeSet<&str> = m.failures.iter().map(|f| f.code).collect();
            let missing: Vec<_> = returned.difference(&declared).collect();
            let unused: Vec<_> = declared
                .difference(&returned)
                .filter(|c| !engine.contains(c))
                .collect();
            if !missing.is_empty() || !unused.is_empty() {
                wrong.push(format!(
                    "{name} ({}): returns but does not declare {missing:?}; declares but \
                     cannot return {unused:?}",
                    s.file
                ));
            }
            checked.insert(name);
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    let names: BTreeSet<String> = registry.names().map(str::to_string).collect();
    assert_eq!(checked, names, "every registered skill is checked");
    for name in &names {
        let m = &registry.get(name).expect("registered").manifest;
        for f in &m.failures {
            assert!(!f.doc.is_empty(), "{name}: `{}` has no meaning", f.code);
        }
    }
}
