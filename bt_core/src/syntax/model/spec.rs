//! A tree file's structure as written: its trees and their nodes.

use std::ops::Range;
use std::time::Duration;

use crate::manifest::{NodeKind, PortDirection};
use crate::syntax::ast::{Ast, Ident};
use crate::syntax::source::FileId;
use crate::value::PortType;

/// A tree file: includes, optional main tree, its default world, named trees.
#[derive(Debug, Default)]
pub struct FileModel {
    /// Included paths, relative to this file.
    pub includes: Vec<(String, Range<usize>)>,
    /// The tree `run` starts.
    pub main: Option<(String, Range<usize>)>,
    /// The world the file is meant to run in (a scenario file, relative to this file).
    pub world: Option<(String, Range<usize>)>,
    /// Trees in file order.
    pub trees: Vec<TreeDecl>,
}

/// One named tree.
#[derive(Debug)]
pub struct TreeDecl {
    /// Its name.
    pub name: String,
    /// Span of the name.
    pub name_span: Range<usize>,
    /// File it is in.
    pub file: FileId,
    /// Documentation.
    pub doc: String,
    /// Initial blackboard values of its scope.
    pub blackboard: Vec<(String, Range<usize>, Ast)>,
    /// The ports callers bind, when the tree declares them (`ports: {..}`); a tree that
    /// declares none lets a SubTree remap any key it uses.
    pub ports: Option<Vec<TreePort>>,
    /// The root node (None if it was missing or invalid).
    pub root: Option<NodeSpec>,
}

impl TreeDecl {
    /// The declared port `name`, if the tree declares ports and that one.
    pub fn port(&self, name: &str) -> Option<&TreePort> {
        self.ports.as_ref()?.iter().find(|p| p.name == name)
    }
}

/// A port a tree declares: a key of its blackboard that callers set (in) or read back
/// (out), written `"name": In(doc: "..", default: 1.0, type: Float)`.
#[derive(Debug)]
pub struct TreePort {
    /// The key's name.
    pub name: String,
    /// Span of the name.
    pub span: Range<usize>,
    /// In, Out or InOut.
    pub direction: PortDirection,
    /// What it is, for callers.
    pub doc: String,
    /// Its value when a caller does not set it; an in-port without one is required.
    pub default: Option<Ast>,
    /// Its declared type and where it is declared, if declared.
    pub ty: Option<(PortType, Range<usize>)>,
}

impl TreePort {
    /// Whether every caller must set it.
    pub fn required(&self) -> bool {
        self.direction.reads() && self.default.is_none()
    }
}

/// A node as written.
#[derive(Debug)]
pub struct NodeSpec {
    /// Span of the whole node.
    pub span: Range<usize>,
    /// Name given with `Named`.
    pub name: Option<String>,
    /// What it is.
    pub kind: SpecKind,
}

/// Controls whose only parameter is their children.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControlKind {
    /// Sequence.
    Sequence,
    /// SequenceWithMemory.
    SequenceWithMemory,
    /// ReactiveSequence.
    ReactiveSequence,
    /// Fallback.
    Fallback,
    /// ReactiveFallback.
    ReactiveFallback,
    /// IfThenElse.
    IfThenElse,
    /// WhileDoElse.
    WhileDoElse,
}

/// Decorators with their parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DecoratorKind {
    /// Inverter.
    Inverter,
    /// ForceSuccess.
    ForceSuccess,
    /// ForceFailure.
    ForceFailure,
    /// Retry(n).
    Retry(u32),
    /// Timeout(d).
    Timeout(Duration),
    /// Delay(d).
    Delay(Duration),
    /// RunOnce.
    RunOnce,
    /// KeepRunningUntilFailure.
    KeepRunningUntilFailure,
}

/// The kinds of node a file can hold.
#[derive(Debug)]
pub enum SpecKind {
    /// Sequence, Fallback, … with children.
    Control(ControlKind, Vec<NodeSpec>),
    /// Parallel with optional thresholds (value, span).
    Parallel {
        success: Option<(u32, Range<usize>)>,
        failure: Option<(u32, Range<usize>)>,
        children: Vec<NodeSpec>,
    },
    /// Switch on a key.
    Switch {
        key: (String, Range<usize>),
        cases: Vec<(Ast, NodeSpec)>,
        default: Option<Box<NodeSpec>>,
    },
    /// A decorator and its child.
    Decorator(DecoratorKind, Box<NodeSpec>),
    /// Repeat: how many times (a number or a key, as written) and the key that counts
    /// the repetitions, if any.
    Repeat {
        times: Ast,
        index: Option<Ast>,
        child: Box<NodeSpec>,
    },
    /// An action or condition of a registered type.
    Leaf {
        kind: NodeKind,
        type_name: Ident,
        ports: Vec<(Ident, Ast)>,
    },
    /// A reference to another tree.
    SubTree {
        tree: Ident,
        remap: Vec<(Ident, Ast)>,
    },
    /// Something already reported as an error (an unknown node type, a wrong shape); kept
    /// with the nodes found inside it, so that they and its siblings are still checked.
    Invalid(Vec<NodeSpec>),
}

impl ControlKind {
    /// The name files write.
    pub fn name(self) -> &'static str {
        match self {
            ControlKind::Sequence => "Sequence",
            ControlKind::SequenceWithMemory => "SequenceWithMemory",
            ControlKind::ReactiveSequence => "ReactiveSequence",
            ControlKind::Fallback => "Fallback",
            ControlKind::ReactiveFallback => "ReactiveFallback",
            ControlKind::IfThenElse => "IfThenElse",
            ControlKind::WhileDoElse => "WhileDoElse",
        }
    }
}

impl DecoratorKind {
    /// The name files write.
    pub fn name(&self) -> &'static str {
        match self {
            DecoratorKind::Inverter => "Inverter",
            DecoratorKind::ForceSuccess => "ForceSuccess",
            DecoratorKind::ForceFailure => "ForceFailure",
            DecoratorKind::Retry(_) => "Retry",
            DecoratorKind::Timeout(_) => "Timeout",
            DecoratorKind::Delay(_) => "Delay",
            DecoratorKind::RunOnce => "RunOnce",
            DecoratorKind::KeepRunningUntilFailure => "KeepRunningUntilFailure",
        }
    }
}
