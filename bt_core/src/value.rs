//! Blackboard values and port types.

use std::any::Any;
use std::fmt;
use std::sync::Arc;
use std::time::Duration;

use serde::Serialize;

use crate::duration::format_duration;

/// The type a port carries; checked against literals at load time and values at run time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum PortType {
    /// Any value; no check.
    Any,
    /// `true` / `false`.
    Bool,
    /// 64-bit signed integer.
    Int,
    /// 64-bit float; integer literals are accepted and widened.
    Float,
    /// Text.
    Str,
    /// A duration, written `"500ms"`, `"2s"`, `"1.5min"` in tree files.
    Duration,
    /// A list of numbers, written `[0.1, 0.2, 0.3]`.
    FloatList,
    /// A file path, written as a string; a tree file's literal is resolved against the
    /// file's directory when the tree is loaded (and must name a file). Carried as a
    /// [`Value::Str`].
    Path,
    /// A value of a type defined outside bt_core (e.g. a pose); never a literal.
    Custom(&'static str),
}

impl fmt::Display for PortType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PortType::Any => f.write_str("any"),
            PortType::Bool => f.write_str("bool"),
            PortType::Int => f.write_str("int"),
            PortType::Float => f.write_str("float"),
            PortType::Str => f.write_str("string"),
            PortType::Duration => f.write_str("duration"),
            PortType::FloatList => f.write_str("list of floats"),
            PortType::Path => f.write_str("path"),
            PortType::Custom(name) => f.write_str(name),
        }
    }
}

impl PortType {
    /// Whether a value of type `other` may be stored where `self` is expected.
    pub fn accepts(self, other: PortType) -> bool {
        // A path travels as a string: a path port takes any string written at run time.
        let path = matches!(
            (self, other),
            (PortType::Path, PortType::Str) | (PortType::Str, PortType::Path)
        );
        self == PortType::Any || other == PortType::Any || self == other || path
    }
}

/// A value on the blackboard or a literal port value.
///
/// Cloning never allocates: strings, lists and custom values are reference counted.
#[derive(Clone)]
pub enum Value {
    /// A boolean.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// A string.
    Str(Arc<str>),
    /// A duration.
    Duration(Duration),
    /// A list of floats.
    FloatList(Arc<[f64]>),
    /// A value of a type defined outside bt_core, tagged with its type name.
    Custom(&'static str, Arc<dyn Any + Send + Sync>),
}

impl Value {
    /// The port type of this value.
    pub fn port_type(&self) -> PortType {
        match self {
            Value::Bool(_) => PortType::Bool,
            Value::Int(_) => PortType::Int,
            Value::Float(_) => PortType::Float,
            Value::Str(_) => PortType::Str,
            Value::Duration(_) => PortType::Duration,
            Value::FloatList(_) => PortType::FloatList,
            Value::Custom(name, _) => PortType::Custom(name),
        }
    }

    /// Equality as a task designer means it: numbers compare by value, custom values by identity.
    pub fn loosely_equals(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::Bool(a), Value::Bool(b)) => a == b,
            (Value::Int(a), Value::Int(b)) => a == b,
            (Value::Float(a), Value::Float(b)) => a == b,
            (Value::Int(a), Value::Float(b)) | (Value::Float(b), Value::Int(a)) => {
                (*a as f64) == *b
            }
            (Value::Str(a), Value::Str(b)) => a == b,
            (Value::Duration(a), Value::Duration(b)) => a == b,
            (Value::FloatList(a), Value::FloatList(b)) => a == b,
            (Value::Custom(_, a), Value::Custom(_, b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }

    /// Convert to the given port type where a lossless conversion exists (int → float).
    pub fn coerce(self, ty: PortType) -> Result<Value, Value> {
        match (ty, self) {
            (PortType::Float, Value::Int(i)) => Ok(Value::Float(i as f64)),
            (ty, v) if ty.accepts(v.port_type()) => Ok(v),
            (_, v) => Err(v),
        }
    }
}

impl fmt::Debug for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Str(s) => write!(f, "{s:?}"),
            Value::Duration(d) => write!(f, "\"{}\"", format_duration(*d)),
            Value::FloatList(l) => f.debug_list().entries(l.iter()).finish(),
            Value::Custom(name, _) => write!(f, "<{name}>"),
        }
    }
}

impl Serialize for Value {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Value::Bool(b) => s.serialize_bool(*b),
            Value::Int(i) => s.serialize_i64(*i),
            Value::Float(x) => s.serialize_f64(*x),
            Value::Str(v) => s.serialize_str(v),
            Value::Duration(d) => s.serialize_str(&format_duration(*d)),
            Value::FloatList(l) => l.serialize(s),
            Value::Custom(name, _) => s.serialize_str(&format!("<{name}>")),
        }
    }
}

impl From<bool> for Value {
    fn from(v: bool) -> Self {
        Value::Bool(v)
    }
}
impl From<i64> for Value {
    fn from(v: i64) -> Self {
        Value::Int(v)
    }
}
impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Float(v)
    }
}
impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::Str(v.into())
    }
}
impl From<Duration> for Value {
    fn from(v: Duration) -> Self {
        Value::Duration(v)
    }
}

/// A Rust type that can travel through ports.
pub trait PortValue: Sized {
    /// The port type this Rust type maps to.
    const TYPE: PortType;
    /// Extract from a value of the right type; `None` on a type mismatch.
    fn from_value(v: &Value) -> Option<Self>;
    /// Wrap into a value.
    fn into_value(self) -> Value;
}

macro_rules! port_value {
    ($t:ty, $pt:ident, $v:ident => $from:expr, $x:ident => $into:expr) => {
        impl PortValue for $t {
            const TYPE: PortType = PortType::$pt;
            fn from_value(v: &Value) -> Option<Self> {
                match v {
                    Value::$pt($v) => Some($from),
                    _ => None,
                }
            }
            fn into_value(self) -> Value {
                let $x = self;
                Value::$pt($into)
            }
        }
    };
}

port_value!(bool, Bool, b => *b, x => x);
port_value!(i64, Int, i => *i, x => x);
port_value!(f64, Float, x => *x, x => x);
port_value!(Duration, Duration, d => *d, x => x);
port_value!(Arc<str>, Str, s => s.clone(), x => x);
port_value!(String, Str, s => s.to_string(), x => x.into());
port_value!(Arc<[f64]>, FloatList, l => l.clone(), x => x);
port_value!(Vec<f64>, FloatList, l => l.to_vec(), x => x.into());

impl PortValue for std::path::PathBuf {
    const TYPE: PortType = PortType::Path;
    fn from_value(v: &Value) -> Option<Self> {
        match v {
            Value::Str(s) => Some(std::path::PathBuf::from(&**s)),
            _ => None,
        }
    }
    fn into_value(self) -> Value {
        Value::Str(self.to_string_lossy().into())
    }
}

impl PortValue for Value {
    const TYPE: PortType = PortType::Any;
    fn from_value(v: &Value) -> Option<Self> {
        Some(v.clone())
    }
    fn into_value(self) -> Value {
        self
    }
}

/// Implement [`PortValue`] for a type defined outside bt_core, stored as [`Value::Custom`].
///
/// The type must be `Clone + Send + Sync + 'static`; reads clone it out of its `Arc`.
#[macro_export]
macro_rules! custom_port_value {
    ($t:ty, $name:literal) => {
        impl $crate::PortValue for $t {
            const TYPE: $crate::PortType = $crate::PortType::Custom($name);
            fn from_value(v: &$crate::Value) -> Option<Self> {
                match v {
                    $crate::Value::Custom(_, any) => any.downcast_ref::<$t>().cloned(),
                    _ => None,
                }
            }
            fn into_value(self) -> $crate::Value {
                $crate::Value::Custom($name, ::std::sync::Arc::new(self))
            }
        }
    };
}
