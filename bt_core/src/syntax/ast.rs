//! A RON value with the byte span of every part, as the loader needs for its messages.

use std::ops::Range;

/// A parsed RON value and where it is.
#[derive(Clone, Debug, PartialEq)]
pub struct Ast {
    /// The value.
    pub kind: AstKind,
    /// Byte range in the source.
    pub span: Range<usize>,
}

/// A name with its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Byte range in the source.
    pub span: Range<usize>,
}

/// The shapes of RON values.
#[derive(Clone, Debug, PartialEq)]
pub enum AstKind {
    /// `true` / `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// A string (escapes resolved) or a char.
    Str(String),
    /// `()`.
    Unit,
    /// A bare identifier: a unit struct or enum variant such as `None`.
    Name(Ident),
    /// `[a, b]`.
    List(Vec<Ast>),
    /// `{k: v}`.
    Map(Vec<(Ast, Ast)>),
    /// `Name(a, b)` or `(a, b)`.
    Tuple(Option<Ident>, Vec<Ast>),
    /// `Name(field: a)` or `(field: a)`.
    Struct(Option<Ident>, Vec<(Ident, Ast)>),
}

impl AstKind {
    /// What a person would call this value in an error message.
    pub fn describe(&self) -> String {
        match self {
            AstKind::Bool(_) => "a bool".into(),
            AstKind::Int(_) => "an integer".into(),
            AstKind::Float(_) => "a float".into(),
            AstKind::Str(_) => "a string".into(),
            AstKind::Unit => "()".into(),
            AstKind::Name(n) => format!("`{}`", n.name),
            AstKind::List(_) => "a list".into(),
            AstKind::Map(_) => "a map".into(),
            AstKind::Tuple(Some(n), _) | AstKind::Struct(Some(n), _) => format!("`{}(..)`", n.name),
            AstKind::Tuple(None, _) | AstKind::Struct(None, _) => "a tuple".into(),
        }
    }
}
