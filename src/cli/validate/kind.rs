//! What kind of file a path holds, by its top-level value, and the check for each kind.
//! A new kind of file is one more entry in [`KINDS`].

use std::io::Read;
use std::path::Path;

use bt_core::Registry;
use bt_core::syntax::parser::head_name;

use super::checked::Checked;
use crate::run::Robot;

/// How one kind of file is checked.
type Check = fn(&Path, &Registry<Robot>) -> Checked;

/// Each kind of file: the name its top-level value starts with, and its check. A file that
/// starts with none of them is checked as a tree file, whose messages say what one is.
const KINDS: &[(&str, Check)] = &[
    ("TreeFile", super::tree::check),
    ("Scenario", super::scenario::check),
    ("Catalog", super::catalog::check),
    ("TreeTests", super::tree_tests::check),
];

/// Bytes read to find a file's kind: comments before the top-level value are short.
const HEAD_BYTES: u64 = 64 << 10;

/// Check the file at `path` as what it is.
pub(super) fn check(path: &Path, registry: &Registry<Robot>) -> Checked {
    let check = head(path)
        .and_then(|h| {
            let name = head_name(&h)?;
            KINDS.iter().find(|(k, _)| *k == name).map(|(_, c)| *c)
        })
        .unwrap_or(super::tree::check);
    check(path, registry)
}

/// The start of the file as text (an unreadable file is the tree loader's to report).
fn head(path: &Path) -> Option<String> {
    if !path.is_file() {
        return None;
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .ok()?
        .take(HEAD_BYTES)
        .read_to_end(&mut bytes)
        .ok()?;
    Some(String::from_utf8_lossy(&bytes).into_owned())
}
