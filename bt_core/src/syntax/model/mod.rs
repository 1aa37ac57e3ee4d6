//! The structure of a tree file, read from its RON value with every mistake collected.
//!
//! `spec.rs` holds what a file says (trees and nodes as written); `reader.rs` reads the
//! file and its trees, `node.rs` the nodes written as tuples (`Sequence([..])`,
//! `Action("Type", {..})`), `fields.rs` those written with named fields (Parallel,
//! Switch), `ports.rs` the ports a tree declares.

mod fields;
mod node;
mod ports;
mod reader;
mod repeat;
mod spec;

pub use reader::ModelReader;
pub use spec::{ControlKind, DecoratorKind, FileModel, NodeSpec, SpecKind, TreeDecl, TreePort};
