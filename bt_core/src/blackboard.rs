//! The typed blackboard: a flat array of slots resolved when the tree is built.
//!
//! Keys never reach the tick path: the loader maps every `"{key}"` of every scope to a
//! slot index, so a port read is an index and a type match. SubTree scopes are isolated
//! by construction: a subtree's key is its own slot unless the SubTree remaps it onto a
//! parent slot.

use std::collections::HashMap;

use thiserror::Error;

use crate::value::{PortType, PortValue, Value};

/// Index of a blackboard slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SlotId(pub(crate) u32);

/// What is known about a slot.
#[derive(Clone, Debug)]
pub struct SlotInfo {
    /// Key with its scope, e.g. `strips` in the main tree or `apply_strip#2/pattern`.
    pub name: String,
    /// Type inferred at load time from the ports that use the key (`Any` if unconstrained).
    pub ty: PortType,
}

/// A blackboard access that went wrong.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BlackboardError {
    /// The key is not declared in the main tree's scope.
    #[error("no blackboard key '{0}' in the main tree")]
    UnknownKey(String),
    /// The key was read before anything wrote it.
    #[error("key '{key}' is empty (read before anything wrote it)")]
    Empty {
        /// Scoped key name.
        key: String,
    },
    /// The value has a different type than expected.
    #[error("key '{key}' holds a {found} but a {expected} was expected")]
    WrongType {
        /// Scoped key name.
        key: String,
        /// Type the reader or the slot expects.
        expected: PortType,
        /// Type that is there.
        found: PortType,
    },
}

/// Slots with their values and types.
#[derive(Clone, Debug, Default)]
pub struct Blackboard {
    values: Vec<Option<Value>>,
    info: Vec<SlotInfo>,
    root_keys: HashMap<String, SlotId>,
}

impl Blackboard {
    pub(crate) fn add_slot(&mut self, name: String, ty: PortType) -> SlotId {
        let id = SlotId(self.values.len() as u32);
        self.values.push(None);
        self.info.push(SlotInfo { name, ty });
        id
    }

    pub(crate) fn set_type(&mut self, slot: SlotId, ty: PortType) {
        self.info[slot.0 as usize].ty = ty;
    }

    pub(crate) fn set_root_key(&mut self, key: String, slot: SlotId) {
        self.root_keys.insert(key, slot);
    }

    pub(crate) fn set_initial(&mut self, slot: SlotId, v: Value) {
        self.values[slot.0 as usize] = Some(v);
    }

    /// Information about every slot, in slot order.
    pub fn slots(&self) -> &[SlotInfo] {
        &self.info
    }

    /// Every slot with its value (none while empty), in slot order.
    pub fn entries(&self) -> impl Iterator<Item = (&SlotInfo, Option<&Value>)> {
        self.info.iter().zip(self.values.iter().map(Option::as_ref))
    }

    /// Scoped name of a slot.
    pub fn slot_name(&self, slot: SlotId) -> &str {
        &self.info[slot.0 as usize].name
    }

    /// Current value of a slot, if any.
    pub fn slot_value(&self, slot: SlotId) -> Option<&Value> {
        self.values[slot.0 as usize].as_ref()
    }

    /// Read a slot as `T`.
    #[inline]
    pub fn read<T: PortValue>(&self, slot: SlotId) -> Result<T, BlackboardError> {
        match &self.values[slot.0 as usize] {
            Some(v) => {
                T::from_value(v).ok_or_else(|| self.wrong_type(slot, T::TYPE, v.port_type()))
            }
            None => Err(BlackboardError::Empty {
                key: self.info[slot.0 as usize].name.clone(),
            }),
        }
    }

    /// Write a value into a slot, checking it against the slot's type.
    #[inline]
    pub fn write(&mut self, slot: SlotId, v: Value) -> Result<(), BlackboardError> {
        let i = slot.0 as usize;
        let ty = self.info[i].ty;
        match v.coerce(ty) {
            Ok(v) => {
                self.values[i] = Some(v);
                Ok(())
            }
            Err(v) => Err(self.wrong_type(slot, ty, v.port_type())),
        }
    }

    fn wrong_type(&self, slot: SlotId, expected: PortType, found: PortType) -> BlackboardError {
        BlackboardError::WrongType {
            key: self.info[slot.0 as usize].name.clone(),
            expected,
            found,
        }
    }

    /// The slot of a key of the main tree's scope.
    pub fn key(&self, key: &str) -> Result<SlotId, BlackboardError> {
        self.root_keys
            .get(key)
            .copied()
            .ok_or_else(|| BlackboardError::UnknownKey(key.to_string()))
    }

    /// Read a key of the main tree's scope.
    pub fn get<T: PortValue>(&self, key: &str) -> Result<T, BlackboardError> {
        self.read(self.key(key)?)
    }

    /// Write a key of the main tree's scope (e.g. parameters set by a runner before ticking).
    pub fn set(&mut self, key: &str, v: impl Into<Value>) -> Result<(), BlackboardError> {
        let slot = self.key(key)?;
        self.write(slot, v.into())
    }

    /// Keys of the main tree's scope, sorted.
    pub fn root_keys(&self) -> Vec<&str> {
        let mut keys: Vec<&str> = self.root_keys.keys().map(String::as_str).collect();
        keys.sort_unstable();
        keys
    }
}
