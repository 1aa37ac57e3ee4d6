//! What a node type declares about itself: kind, ports, documentation.

use serde::Serialize;

use crate::value::{PortType, Value};

/// Direction of data through a port.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum PortDirection {
    /// Read by the node.
    In,
    /// Written by the node.
    Out,
    /// Read and written by the node.
    InOut,
}

impl PortDirection {
    /// Whether the node reads this port.
    pub fn reads(self) -> bool {
        matches!(self, PortDirection::In | PortDirection::InOut)
    }
    /// Whether the node writes this port.
    pub fn writes(self) -> bool {
        matches!(self, PortDirection::Out | PortDirection::InOut)
    }
}

/// One port of a node type.
#[derive(Clone, Debug, Serialize)]
pub struct PortSpec {
    /// Name used in tree files.
    pub name: &'static str,
    /// In, out or in/out.
    pub direction: PortDirection,
    /// Type of the carried value.
    #[serde(rename = "type")]
    pub ty: PortType,
    /// Value used when the tree file does not set the port.
    pub default: Option<Value>,
    /// Whether the tree file must set the port (ignored when there is a default).
    pub required: bool,
    /// One-line description.
    pub doc: &'static str,
}

impl PortSpec {
    /// An optional input port.
    pub fn input(name: &'static str, ty: PortType, doc: &'static str) -> Self {
        PortSpec {
            name,
            direction: PortDirection::In,
            ty,
            default: None,
            required: false,
            doc,
        }
    }
    /// An output port (written to a blackboard key).
    pub fn output(name: &'static str, ty: PortType, doc: &'static str) -> Self {
        PortSpec {
            name,
            direction: PortDirection::Out,
            ty,
            default: None,
            required: false,
            doc,
        }
    }
    /// An in/out port.
    pub fn inout(name: &'static str, ty: PortType, doc: &'static str) -> Self {
        PortSpec {
            name,
            direction: PortDirection::InOut,
            ty,
            default: None,
            required: false,
            doc,
        }
    }
    /// Mark the port as required.
    pub fn required(mut self) -> Self {
        self.required = true;
        self
    }
    /// Give the port a default value (which makes it optional).
    pub fn default(mut self, v: impl Into<Value>) -> Self {
        self.default = Some(v.into());
        self.required = false;
        self
    }
}

/// Role of a node type in a tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum NodeKind {
    /// Leaf that does something; may be stateful.
    Action,
    /// Leaf that checks something; synchronous, no side effects expected.
    Condition,
    /// Has several children and decides which run.
    Control,
    /// Has one child and changes its result or timing.
    Decorator,
    /// Runs another tree of the file with its own blackboard scope.
    SubTree,
}

/// The declaration of a node type: everything the loader validates against.
#[derive(Clone, Debug, Serialize)]
pub struct NodeManifest {
    /// Type name used in tree files.
    pub name: &'static str,
    /// Action, condition, control, decorator or subtree.
    pub kind: NodeKind,
    /// One-paragraph description.
    pub doc: &'static str,
    /// May return Running (runs over several ticks and can be halted).
    #[serde(rename = "async")]
    pub is_async: bool,
    /// Declared ports (leaves only; controls and decorators take parameters in their syntax).
    pub ports: Vec<PortSpec>,
    /// For built-in controls and decorators: how to write it in a tree file.
    pub syntax: Option<&'static str>,
}

impl NodeManifest {
    /// A synchronous action manifest.
    pub fn action(name: &'static str, doc: &'static str) -> Self {
        NodeManifest {
            name,
            kind: NodeKind::Action,
            doc,
            is_async: false,
            ports: Vec::new(),
            syntax: None,
        }
    }
    /// A condition manifest.
    pub fn condition(name: &'static str, doc: &'static str) -> Self {
        NodeManifest {
            name,
            kind: NodeKind::Condition,
            doc,
            is_async: false,
            ports: Vec::new(),
            syntax: None,
        }
    }
    /// Mark as asynchronous (stateful: start / running / halt).
    pub fn asynchronous(mut self) -> Self {
        self.is_async = true;
        self
    }
    /// Add a port.
    pub fn port(mut self, p: PortSpec) -> Self {
        self.ports.push(p);
        self
    }
    /// Look up a port by name.
    pub fn find_port(&self, name: &str) -> Option<&PortSpec> {
        self.ports.iter().find(|p| p.name == name)
    }
}
