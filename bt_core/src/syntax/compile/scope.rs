//! The keys of one tree instance, and what is known about how each slot is used.

use std::collections::HashMap;
use std::ops::Range;

use crate::blackboard::SlotId;
use crate::ports::Accepts;
use crate::syntax::source::FileId;

/// A port that reads a slot and refuses some values: a literal that reaches the slot is
/// checked against it when the tree is loaded, not when the port first reads it.
#[derive(Clone, Copy)]
pub(super) struct Reader {
    pub port: &'static str,
    pub node: &'static str,
    pub accepts: Accepts,
}

/// What is known about how a blackboard slot is used.
pub(super) struct SlotUse {
    /// The key as the file writes it, and the tree whose scope it is in (`None`: the
    /// tree being built), for messages: never the blackboard's internal `tree#1/key`.
    pub key: String,
    pub tree: Option<String>,
    pub typed_at: Option<(FileId, Range<usize>, String)>,
    pub reads: Vec<(FileId, Range<usize>)>,
    pub readers: Vec<Reader>,
    pub written: bool,
}

impl SlotUse {
    pub fn new(key: &str, tree: Option<&str>) -> Self {
        SlotUse {
            key: key.to_string(),
            tree: tree.map(str::to_string),
            typed_at: None,
            reads: Vec::new(),
            readers: Vec::new(),
            written: false,
        }
    }

    /// "blackboard key `x`", or "blackboard key `x` of tree `t`" inside a subtree.
    pub fn describe(&self) -> String {
        match &self.tree {
            Some(t) => format!("blackboard key `{}` of tree `{t}`", self.key),
            None => format!("blackboard key `{}`", self.key),
        }
    }
}

/// The keys of one tree instance.
pub(super) struct Scope {
    pub keys: HashMap<String, SlotId>,
    /// Keys the SubTree that made this scope maps onto parent slots (or literal values).
    pub remapped: HashMap<String, SlotId>,
    pub prefix: String,
    /// The subtree this scope is an instance of (`None` for the tree being built).
    pub tree: Option<String>,
}

impl Scope {
    pub fn new(prefix: String, tree: Option<&str>) -> Self {
        Scope {
            keys: HashMap::new(),
            remapped: HashMap::new(),
            prefix,
            tree: tree.map(str::to_string),
        }
    }
}
