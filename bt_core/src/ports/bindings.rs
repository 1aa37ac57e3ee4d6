//! The ports of one node as a tree file bound them, and the errors of binding them.

use std::marker::PhantomData;

use thiserror::Error;

use super::accepts::Accepts;
use super::declared::accepts_of;
use super::handle::{Input, Output, Source};
use crate::blackboard::SlotId;
use crate::manifest::{NodeManifest, PortDirection, PortSpec};
use crate::value::{PortType, PortValue, Value};

/// How one port of one node was bound by the tree file.
#[derive(Clone, Debug)]
pub(crate) enum Binding {
    Literal(Value),
    Slot(SlotId),
    Unset,
}

/// A node could not be built from its ports: it asked for a port in a way its manifest
/// does not allow, or refused a literal's value. Naming the port lets the loader point
/// at that port's value in the file instead of at the whole node.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[error("{0}")]
pub struct BuildError(pub String, pub Option<String>);

impl BuildError {
    /// An error about the node as a whole.
    pub fn node(message: impl Into<String>) -> Self {
        BuildError(message.into(), None)
    }

    /// An error about the value of one port.
    pub fn port(port: &str, message: impl Into<String>) -> Self {
        BuildError(message.into(), Some(port.to_string()))
    }

    /// Port `port` refuses its literal, `why`.
    fn refused(port: &str, why: impl std::fmt::Display) -> Self {
        BuildError::port(port, format!("port '{port}': {why}"))
    }
}

/// The ports of one node as the tree file bound them; handed to the node's factory.
pub struct PortBindings<'a> {
    pub(crate) manifest: &'a NodeManifest,
    pub(crate) bindings: &'a [(&'static str, Binding)],
}

impl PortBindings<'_> {
    fn binding(
        &self,
        name: &str,
        want: PortType,
        dirs: &[PortDirection],
    ) -> Result<(&PortSpec, &Binding), BuildError> {
        let spec = self.manifest.find_port(name).ok_or_else(|| {
            BuildError::node(format!(
                "node type {} asks for port '{name}' that its manifest does not declare",
                self.manifest.name
            ))
        })?;
        if !dirs.contains(&spec.direction) {
            return Err(BuildError::node(format!(
                "node type {} uses port '{name}' as {dirs:?} but its manifest declares {:?}",
                self.manifest.name, spec.direction
            )));
        }
        if spec.ty != want && spec.ty != PortType::Any {
            return Err(BuildError::node(format!(
                "node type {} reads port '{name}' as {want} but its manifest declares {}",
                self.manifest.name, spec.ty
            )));
        }
        let b = self
            .bindings
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, b)| b)
            .unwrap_or(&Binding::Unset);
        Ok((spec, b))
    }

    /// An input port handle; a literal outside the port's range or choices is refused.
    pub fn input<T: PortValue>(&self, name: &str) -> Result<Input<T>, BuildError> {
        let (spec, b) = self.binding(name, T::TYPE, &[PortDirection::In, PortDirection::InOut])?;
        let accepts = accepts_of(spec);
        let source = match b {
            Binding::Literal(v) => Source::Literal(literal_as::<T>(spec.name, &accepts, v)?),
            Binding::Slot(s) => Source::Slot(*s),
            Binding::Unset => Source::Unset,
        };
        Ok(Input {
            name: spec.name,
            source,
            accepts: accepts.restricts().then(|| Box::new(accepts)),
        })
    }

    /// An input port handle whose literal must also pass `check` (a point's three numbers,
    /// a direction that is not zero).
    pub fn input_checked<T: PortValue, U>(
        &self,
        name: &str,
        check: impl Fn(&T) -> Result<U, String>,
    ) -> Result<Input<T>, BuildError> {
        let input = self.input::<T>(name)?;
        if let Source::Literal(v) = &input.source {
            check(v).map_err(|why| BuildError::refused(input.name, why))?;
        }
        Ok(input)
    }

    /// An output port handle.
    pub fn output<T: PortValue>(&self, name: &str) -> Result<Output<T>, BuildError> {
        let (spec, b) = self.binding(name, T::TYPE, &[PortDirection::Out, PortDirection::InOut])?;
        let slot = match b {
            Binding::Slot(s) => Some(*s),
            _ => None,
        };
        Ok(Output {
            name: spec.name,
            slot,
            _t: PhantomData,
        })
    }

    /// The literal value of an input port, for configuration fixed at build time.
    ///
    /// Fails when the port is connected to a blackboard key instead.
    pub fn literal<T: PortValue>(&self, name: &str) -> Result<Option<T>, BuildError> {
        let (spec, b) = self.binding(name, T::TYPE, &[PortDirection::In])?;
        match b {
            Binding::Literal(v) => literal_as::<T>(spec.name, &accepts_of(spec), v).map(Some),
            Binding::Slot(_) => Err(BuildError::node(format!(
                "port '{}' must be a literal value, not a blackboard key",
                spec.name
            ))),
            Binding::Unset => Ok(None),
        }
    }
}

/// A literal as the port's type, once the port's range and choices accept it.
fn literal_as<T: PortValue>(name: &str, accepts: &Accepts, v: &Value) -> Result<T, BuildError> {
    let value = v
        .clone()
        .coerce(T::TYPE)
        .ok()
        .and_then(|c| T::from_value(&c).map(|t| (c, t)));
    let Some((coerced, t)) = value else {
        return Err(BuildError::node(format!(
            "port '{name}' needs a {} but the literal is a {}",
            T::TYPE,
            v.port_type()
        )));
    };
    match accepts.refusal(name, &coerced) {
        Some(why) => Err(BuildError::refused(name, why)),
        None => Ok(t),
    }
}
