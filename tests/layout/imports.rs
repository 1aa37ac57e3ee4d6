//! No import circles: in every crate of the workspace, no source file imports a file that
//! imports it back, directly or through others.
//!
//! File A imports file B when A names B's module by a path: in a `use` item, or as a
//! qualified path in code (`crate::…`, `super::…`, `self::…`, or a child module's name).
//! A name a module re-exports (`pub use x::Y`) counts as an import of the module that
//! defines it, so a facade `mod.rs` that only declares and re-exports its children is no
//! part of a circle. Test modules (`#[cfg(test)] mod tests`) are left out: they may use
//! whatever they test.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module's path within its crate (`["run", "world"]`); the crate root is empty.
type ModPath = Vec<String>;

/// The crates of the workspace: every folder with a Cargo.toml and a `src/`.
fn crates(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        if dir.join("Cargo.toml").is_file() && dir.join("src").is_dir() {
            out.push(dir.join("src"));
        }
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            let name = e.file_name().to_string_lossy().into_owned();
            if p.is_dir() && !name.starts_with('.') && name != "target" && name != "src" {
                stack.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Every source file of a crate by its module path.
fn modules(src: &Path) -> BTreeMap<ModPath, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).expect("a source folder").flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            if p.extension().is_none_or(|x| x != "rs") {
                continue;
            }
            let rel = p.strip_prefix(src).expect("under src");
            let mut parts: Vec<String> = rel
                .with_extension("")
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if parts == ["lib"] || parts == ["main"] || parts.last().is_some_and(|l| l == "mod") {
                parts.pop();
            }
            let text = std::fs::read_to_string(&p).expect("a source file");
            out.entry(parts).or_insert(text);
        }
    }
    out
}

/// The text without comments, string literals and the test module (only the module: a
/// file may go on after `mod tests;`, and what follows it imports like the rest).
fn code_of(text: &str) -> String {
    without_test_module(&without_comments_and_strings(text))
}

/// `code` without its `#[cfg(test)] mod tests` item, whether a declaration (`;`) or a
/// block, matched by its braces (the code has no comments or strings left to hold one).
fn without_test_module(code: &str) -> String {
    const MARK: &str = "#[cfg(test)]\nmod tests";
    let Some(at) = code.find(MARK) else {
        return code.to_string();
    };
    let rest = &code[at + MARK.len()..];
    let end = match rest.find([';', '{']) {
        Some(i) if rest.as_bytes()[i] == b';' => i + 1,
        Some(i) => {
            let mut depth = 0usize;
            rest[i..]
                .char_indices()
                .find_map(|(j, c)| {
                    match c {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        _ => return None,
                    }
                    (depth == 0).then_some(i + j + 1)
                })
                .unwrap_or(rest.len())
        }
        None => rest.len(),
    };
    format!("{}{}", &code[..at], without_test_module(&rest[end..]))
}

/// The text without comments and string literals.
fn without_comments_and_strings(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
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
                while let Some(c) = chars.next() {
                    match c {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        _ => {}
                    }
                }
                out.push_str("\"\"");
            }
            // A char literal ('"', '\\'') is skipped; a lifetime ('a) is kept.
            '\'' => {
                let mut ahead = chars.clone();
                match (ahead.next(), ahead.next()) {
                    (Some('\\'), _) => {
                        chars.next();
                        chars.next();
                        for c in chars.by_ref() {
                            if c == '\'' {
                                break;
                            }
                        }
                    }
                    (Some(_), Some('\'')) => {
                        chars.next();
                        chars.next();
                    }
                    _ => out.push('\''),
                }
            }
            c => out.push(c),
        }
    }
    out
}

/// The paths of a `use` tree (`a::{b, c::{d as e}}` → `a::b`, `a::c::d`).
fn expand(tree: &str) -> Vec<String> {
    let tree: String = tree.split_whitespace().collect::<Vec<_>>().join(" ");
    let mut out = Vec::new();
    expand_into("", tree.trim(), &mut out);
    out
}

fn expand_into(prefix: &str, tree: &str, out: &mut Vec<String>) {
    match tree.find('{') {
        None => {
            for part in split_top(tree) {
                let name = part.split(" as ").next().unwrap_or("").trim();
                out.push(format!("{prefix}{name}"));
            }
        }
        Some(i) => {
            let head = &tree[..i];
            let body = &tree[i + 1..tree.rfind('}').unwrap_or(tree.len())];
            for part in split_top(body) {
                expand_into(&format!("{prefix}{head}"), part.trim(), out);
            }
        }
    }
}

/// `s` split at its top-level commas.
fn split_top(s: &str) -> Vec<&str> {
    let (mut depth, mut start, mut out) = (0, 0, Vec::new());
    for (i, c) in s.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out.into_iter().filter(|p| !p.trim().is_empty()).collect()
}

/// Every `use` item of `code`: whether it is `pub`, and its tree.
fn uses(code: &str) -> Vec<(bool, String)> {
    use_items(code)
        .into_iter()
        .map(|(_, public, tree)| (public, tree))
        .collect()
}

/// `code` without its `use` items, whose paths [`uses`] reads.
fn without_uses(code: &str) -> String {
    let mut out = code.to_string();
    for (range, _, _) in use_items(code).into_iter().rev() {
        out.replace_range(range, "");
    }
    out
}

/// Every `use` item of `code`: where it is, whether it is `pub`, and its tree.
fn use_items(code: &str) -> Vec<(std::ops::Range<usize>, bool, String)> {
    let mut out = Vec::new();
    for (start, _) in code.match_indices("use ") {
        let line_start = code[..start].rfind('\n').map_or(0, |k| k + 1);
        let lead = code[line_start..start].trim();
        let is_item = lead.is_empty() || lead == "pub" || lead.starts_with("pub(");
        let word_start = start == 0 || !code.as_bytes()[start - 1].is_ascii_alphanumeric();
        if !is_item || !word_start {
            continue;
        }
        if let Some(end) = code[start..].find(';') {
            out.push((
                start..start + end + 1,
                !lead.is_empty(),
                code[start + 4..start + end].to_string(),
            ));
        }
    }
    out
}

/// The child modules a file declares (`mod x;`).
fn children(code: &str) -> Vec<String> {
    code.lines()
        .filter_map(|l| {
            let l = l.trim();
            let l = l.strip_prefix("pub ").unwrap_or(l);
            let l = if l.starts_with("pub(") {
                l.split_once(") ").map_or(l, |(_, r)| r)
            } else {
                l
            };
            let name = l.strip_prefix("mod ")?.strip_suffix(';')?;
            Some(name.trim().to_string())
        })
        .collect()
}

/// Paths written in code as `crate::a::b`, `super::a`, `self::a` or `child::a`.
fn qualified(code: &str, kids: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    let heads: Vec<&str> = ["crate", "super", "self"]
        .into_iter()
        .chain(kids.iter().map(String::as_str))
        .collect();
    for head in heads {
        for (i, _) in code.match_indices(&format!("{head}::")) {
            let before = if i == 0 { b' ' } else { bytes[i - 1] };
            // `$crate::` in macros means the crate's root, as `crate::` does.
            if before.is_ascii_alphanumeric() || before == b'_' || (before == b':' && i >= 2) {
                continue;
            }
            let rest: String = code[i..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            let path = rest.trim_end_matches(':');
            let path = if ["crate", "super", "self"].contains(&head) {
                path.to_string()
            } else {
                format!("self::{path}")
            };
            out.push(path);
        }
    }
    out
}

/// The module a path names from module `at`, and the first name after it.
fn resolve(
    mods: &BTreeMap<ModPath, String>,
    at: &ModPath,
    path: &str,
) -> Option<(ModPath, Option<String>)> {
    let mut parts: Vec<&str> = path.split("::").filter(|p| !p.is_empty()).collect();
    let mut base: ModPath = match parts.first() {
        Some(&"crate") => {
            parts.remove(0);
            Vec::new()
        }
        Some(&"super") | Some(&"self") => {
            let mut b = at.clone();
            while let Some(&p) = parts.first() {
                match p {
                    "super" => {
                        b.pop();
                    }
                    "self" => {}
                    _ => break,
                }
                parts.remove(0);
            }
            b
        }
        _ => return None,
    };
    let mut rest = 0;
    for (i, p) in parts.iter().enumerate() {
        let mut next = base.clone();
        next.push((*p).to_string());
        if mods.contains_key(&next) {
            base = next;
            rest = i + 1;
        } else {
            break;
        }
    }
    mods.contains_key(&base)
        .then(|| (base, parts.get(rest).map(|s| (*s).to_string())))
}

/// Import edges between the modules of one crate.
fn graph(mods: &BTreeMap<ModPath, String>) -> BTreeMap<ModPath, BTreeSet<ModPath>> {
    let codes: BTreeMap<&ModPath, String> = mods.iter().map(|(k, t)| (k, code_of(t))).collect();
    // Where each re-exported name is defined: (module, name) → defining module.
    let mut reexports: BTreeMap<(ModPath, String), ModPath> = BTreeMap::new();
    for (m, code) in &codes {
        let kids = children(code);
        for (public, tree) in uses(code) {
            if !public {
                continue;
            }
            for p in expand(&tree) {
                let rooted = if kids.iter().any(|k| p.starts_with(&format!("{k}::"))) {
                    format!("self::{p}")
                } else {
                    p.clone()
                };
                if let Some((target, _)) = resolve(mods, m, &rooted) {
                    let name = p.rsplit("::").next().unwrap_or("").to_string();
                    reexports.insert(((*m).clone(), name), target);
                }
            }
        }
    }
    let mut edges: BTreeMap<ModPath, BTreeSet<ModPath>> = BTreeMap::new();
    for (m, code) in &codes {
        let kids = children(code);
        let mut paths: Vec<String> = Vec::new();
        for (_, tree) in uses(code) {
            for p in expand(&tree) {
                if kids
                    .iter()
                    .any(|k| p.starts_with(&format!("{k}::")) || p == *k)
                {
                    paths.push(format!("self::{p}"));
                } else {
                    paths.push(p);
                }
            }
        }
        paths.extend(qualified(&without_uses(code), &kids));
        for p in paths {
            let Some((mut target, mut name)) = resolve(mods, m, &p) else {
                continue;
            };
            // A re-exported name keeps its name through every facade it passes.
            if let Some(n) = name.take() {
                for _ in 0..16 {
                    match reexports.get(&(target.clone(), n.clone())) {
                        Some(t) if *t != target => target = t.clone(),
                        _ => break,
                    }
                }
            }
            if target != **m {
                edges.entry((*m).clone()).or_default().insert(target);
            }
        }
    }
    edges
}

/// The strongly connected components of more than one module (Tarjan).
fn circles(edges: &BTreeMap<ModPath, BTreeSet<ModPath>>) -> Vec<Vec<ModPath>> {
    struct State<'a> {
        edges: &'a BTreeMap<ModPath, BTreeSet<ModPath>>,
        index: BTreeMap<ModPath, usize>,
        low: BTreeMap<ModPath, usize>,
        stack: Vec<ModPath>,
        on: BTreeSet<ModPath>,
        out: Vec<Vec<ModPath>>,
    }
    fn visit(s: &mut State<'_>, v: &ModPath) {
        let i = s.index.len();
        s.index.insert(v.clone(), i);
        s.low.insert(v.clone(), i);
        s.stack.push(v.clone());
        s.on.insert(v.clone());
        for w in s.edges.get(v).into_iter().flatten() {
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(lw);
            } else if s.on.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on.remove(&w);
                let done = w == *v;
                comp.push(w);
                if done {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                s.out.push(comp);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    let nodes: Vec<ModPath> = edges.keys().cloned().collect();
    for v in &nodes {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.out
}

fn name(m: &ModPath) -> String {
    if m.is_empty() {
        "<crate root>".into()
    } else {
        m.join("::")
    }
}

#[test]
fn no_source_file_imports_a_file_that_imports_it_back() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut found = Vec::new();
    let crates = crates(root);
    assert!(crates.len() >= 5, "the workspace's crates: {crates:?}");
    for src in crates {
        let mods = modules(&src);
        let edges = graph(&mods);
        for comp in circles(&edges) {
            let within: Vec<String> = comp
                .iter()
                .flat_map(|a| {
                    edges[a]
                        .iter()
                        .filter(|b| comp.contains(b))
                        .map(move |b| format!("{} → {}", name(a), name(b)))
                })
                .collect();
            found.push(format!(
                "{}: {}",
                src.strip_prefix(root).unwrap_or(&src).display(),
                within.join(", ")
            ));
        }
    }
    assert!(found.is_empty(), "import circles:\n{}", found.join("\n"));
}

#[test]
fn the_checker_finds_a_circle_through_a_parent_and_not_through_a_facade() {
    let mods: BTreeMap<ModPath, String> = [
        (vec![], "mod a;\nmod b;\npub use a::A;\n".to_string()),
        (
            vec!["a".into()],
            "use crate::b::helper;\npub struct A;\n".to_string(),
        ),
        (vec!["b".into()], "pub fn helper() {}\n".to_string()),
    ]
    .into_iter()
    .collect();
    assert!(circles(&graph(&mods)).is_empty(), "a facade is no circle");
    let mut looped = mods.clone();
    looped.insert(
        vec!["b".into()],
        "use crate::A;\npub fn helper() {}\n".to_string(),
    );
    let found = circles(&graph(&looped));
    assert_eq!(found, [vec![vec!["a".to_string()], vec!["b".to_string()]]]);
    let mut parent = mods;
    parent.insert(
        vec![],
        "mod a;\nmod b;\npub struct Shared;\nfn go() { a::run(); }\n".to_string(),
    );
    parent.insert(
        vec!["a".into()],
        "use crate::Shared;\npub fn run() {}\n".to_string(),
    );
    assert_eq!(circles(&graph(&parent)).len(), 1, "the root and its child");
}

#[test]
fn what_follows_a_test_module_declaration_is_read_and_the_module_is_not() {
    let code = code_of("mod a;\n#[cfg(test)]\nmod tests;\npub use a::A;\nconst C: &str = \"}\";\n");
    assert!(code.contains("pub use a::A;"), "{code}");
    assert!(!code.contains("mod tests"), "{code}");
    let code = code_of(
        "use x::Y;\n#[cfg(test)]\nmod tests {\n    fn f() { if true { use crate::Z; } }\n}\npub use b::B;\n",
    );
    assert!(
        code.contains("use x::Y;") && code.contains("pub use b::B;"),
        "{code}"
    );
    assert!(!code.contains("crate::Z"), "{code}");
    // The LeRobot folder's shape: a child reads a constant its facade declares after
    // `mod tests;`, and the facade re-exports from that child.
    let mods: BTreeMap<ModPath, String> = [
        (
            vec![],
            "mod a;\n#[cfg(test)]\nmod tests;\npub use a::f;\npub const V: u8 = 1;\n".to_string(),
        ),
        (
            vec!["a".into()],
            "use crate::V;\npub fn f() {}\n".to_string(),
        ),
    ]
    .into_iter()
    .collect();
    assert_eq!(circles(&graph(&mods)).len(), 1, "the facade and its child");
}
