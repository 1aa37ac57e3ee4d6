//! From file models to a runnable [`Tree`](crate::Tree): expansion of subtrees, scopes, port
//! binding, type inference of blackboard keys, and every semantic check.
//!
//! - `compiler.rs`: the compiler's state, the walk's bookkeeping (nodes, children, paths)
//!   and the finished tree;
//! - `node.rs`: controls, decorators and Switch; `leaf.rs`: leaves and their ports;
//!   `subtree.rs`: SubTrees and their scopes; `tree_ports.rs`: the ports trees declare;
//! - `keys.rs`: blackboard slots and their types; `scope.rs`: the keys of one tree
//!   instance; `literal.rs`: key references and literals as the file writes them;
//! - `referenced.rs`: which trees are used as SubTrees.

mod compiler;
mod keys;
mod leaf;
mod literal;
mod node;
mod referenced;
mod repeat;
mod scope;
mod subtree;
mod tree_ports;

pub(crate) use compiler::{Compiler, MAX_NODES};
pub(crate) use referenced::referenced_trees;
pub(crate) use tree_ports::unused_ports;
