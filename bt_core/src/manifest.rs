//! What a node type declares about itself: kind, ports, documentation.

use serde::Serialize;

use crate::ports::{Range, Renamed, either};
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
    /// Unit of the port's numbers ("mm", "N", "m/s"), if they have one.
    pub unit: Option<&'static str>,
    /// The numbers an int, float or duration port accepts (a duration's in seconds).
    pub range: Option<Range>,
    /// The strings a string port accepts; empty when any string will do.
    pub choices: &'static [&'static str],
    /// Its former name and unit, if it was renamed: a tree using that name is told how
    /// to convert.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub renamed: Option<Renamed>,
}

impl PortSpec {
    /// An optional port.
    pub fn new(
        name: &'static str,
        direction: PortDirection,
        ty: PortType,
        doc: &'static str,
    ) -> Self {
        PortSpec {
            name,
            direction,
            ty,
            default: None,
            required: false,
            doc,
            unit: None,
            range: None,
            choices: &[],
            renamed: None,
        }
    }
    /// An optional input port.
    pub fn input(name: &'static str, ty: PortType, doc: &'static str) -> Self {
        PortSpec::new(name, PortDirection::In, ty, doc)
    }
    /// An output port (written to a blackboard key).
    pub fn output(name: &'static str, ty: PortType, doc: &'static str) -> Self {
        PortSpec::new(name, PortDirection::Out, ty, doc)
    }
    /// An in/out port.
    pub fn inout(name: &'static str, ty: PortType, doc: &'static str) -> Self {
        PortSpec::new(name, PortDirection::InOut, ty, doc)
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
    /// Give the port's numbers a unit.
    pub fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }
    /// Accept only the numbers in `range`.
    pub fn range(mut self, range: impl Into<Range>) -> Self {
        self.range = Some(range.into());
        self
    }
    /// Accept only these strings.
    pub fn choices(mut self, choices: &'static [&'static str]) -> Self {
        self.choices = choices;
        self
    }
    /// Record that the port was called `name`, its numbers in `unit`, which times `factor`
    /// are in the port's unit now: a tree that still uses `name` fails to load with the
    /// new name and the conversion.
    pub fn renamed_from(mut self, name: &'static str, unit: &'static str, factor: f64) -> Self {
        self.renamed = Some(Renamed { name, unit, factor });
        self
    }
    /// What the port accepts beyond its type, in words: its range in its unit
    /// (`in [1, 1000] mm`), its choices (`"hand" or "gripper"`), or its unit alone.
    pub fn accepts(&self) -> Option<String> {
        match (&self.range, self.choices, self.unit) {
            (Some(r), _, unit) => Some(r.describe(self.ty, unit)),
            (None, [], unit) => unit.map(str::to_string),
            (None, choices, _) => Some(either(choices)),
        }
    }
}

/// A failure code a leaf can return, with what it means: the leaf's declaration of
/// what [`crate::Failure::code`] may hold when it fails.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct FailureSpec {
    /// The code (`no_tape`, `safety`).
    pub code: &'static str,
    /// What it means, in one line.
    pub doc: &'static str,
}

impl FailureSpec {
    /// A code and its meaning.
    pub const fn new(code: &'static str, doc: &'static str) -> Self {
        FailureSpec { code, doc }
    }
}

/// `port`: what the engine gives any leaf whose input cannot be used.
pub const PORT_FAILURE: FailureSpec = FailureSpec::new(
    "port",
    "an input cannot be used: unset, or its value refused by the port's declaration (the text names the port)",
);
/// `blackboard`: what the engine gives any leaf whose port's key cannot be read or written.
pub const BLACKBOARD_FAILURE: FailureSpec = FailureSpec::new(
    "blackboard",
    "a port's key holds nothing yet, or a value of another type than the port's",
);
/// `failure`: what the engine gives a leaf that returns Failure without a reason.
pub const PLAIN_FAILURE: FailureSpec = FailureSpec::new(
    "failure",
    "returned Failure without a reason (a condition that does not hold)",
);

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
    /// Every failure code the leaf can return, its own first, then the engine's for its
    /// ports ([`PORT_FAILURE`], [`BLACKBOARD_FAILURE`]), which adding ports declares.
    pub failures: Vec<FailureSpec>,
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
            failures: Vec::new(),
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
            failures: Vec::new(),
        }
    }
    /// Mark as asynchronous (stateful: start / running / halt).
    pub fn asynchronous(mut self) -> Self {
        self.is_async = true;
        self
    }
    /// Add a port, and the failures of using it: a port read can fail with `port` or
    /// `blackboard`, a port written with `blackboard`.
    pub fn port(mut self, p: PortSpec) -> Self {
        if p.direction.reads() {
            self.implied(PORT_FAILURE);
        }
        self.implied(BLACKBOARD_FAILURE);
        self.ports.push(p);
        self
    }
    /// Add ports, in order (a [`crate::leaf_ports!`] declaration's `specs()`).
    pub fn ports(self, ports: impl IntoIterator<Item = PortSpec>) -> Self {
        ports.into_iter().fold(self, Self::port)
    }
    /// Declare a failure code the leaf returns and what it means. Declaring a code again
    /// (`port`, with what it means for this leaf) replaces its meaning in place.
    pub fn failure(mut self, code: &'static str, doc: &'static str) -> Self {
        let spec = FailureSpec::new(code, doc);
        match self.failures.iter_mut().find(|f| f.code == code) {
            Some(f) => *f = spec,
            None => {
                // The engine's codes stay last: a leaf's own come first.
                let at = self
                    .failures
                    .iter()
                    .position(|f| [PORT_FAILURE.code, BLACKBOARD_FAILURE.code].contains(&f.code))
                    .unwrap_or(self.failures.len());
                self.failures.insert(at, spec);
            }
        }
        self
    }
    /// Declare failure codes, in order (codes several leaves share).
    pub fn failures(self, specs: impl IntoIterator<Item = FailureSpec>) -> Self {
        specs
            .into_iter()
            .fold(self, |m, f| m.failure(f.code, f.doc))
    }
    /// Look up a declared failure code.
    pub fn find_failure(&self, code: &str) -> Option<&FailureSpec> {
        self.failures.iter().find(|f| f.code == code)
    }

    /// Add one of the engine's codes unless the leaf declared it: last, `port` before
    /// `blackboard`.
    fn implied(&mut self, spec: FailureSpec) {
        if self.find_failure(spec.code).is_some() {
            return;
        }
        let at = match spec.code {
            c if c == PORT_FAILURE.code => self
                .failures
                .iter()
                .position(|f| f.code == BLACKBOARD_FAILURE.code),
            _ => None,
        };
        self.failures
            .insert(at.unwrap_or(self.failures.len()), spec);
    }
    /// Look up a port by name.
    pub fn find_port(&self, name: &str) -> Option<&PortSpec> {
        self.ports.iter().find(|p| p.name == name)
    }
    /// The port that used to be called `name`, if one was renamed from it.
    pub fn renamed_port(&self, name: &str) -> Option<&PortSpec> {
        self.ports
            .iter()
            .find(|p| p.renamed.is_some_and(|r| r.name == name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn codes(m: &NodeManifest) -> Vec<&str> {
        m.failures.iter().map(|f| f.code).collect()
    }

    #[test]
    fn ports_declare_the_engines_codes_after_the_leafs_own() {
        let m = NodeManifest::action("A", "")
            .port(PortSpec::input("x", PortType::Float, ""))
            .failure("no_tape", "no tape in view")
            .failure("port", "x is not a distance");
        assert_eq!(codes(&m), ["no_tape", "port", "blackboard"]);
        assert_eq!(
            m.find_failure("port").map(|f| f.doc),
            Some("x is not a distance")
        );
        let out = NodeManifest::action("B", "").port(PortSpec::output("y", PortType::Float, ""));
        assert_eq!(
            codes(&out),
            ["blackboard"],
            "a written port is never `port`"
        );
        assert!(codes(&NodeManifest::action("C", "")).is_empty());
    }
}
