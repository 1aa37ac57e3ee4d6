//! Values as the file writes them: blackboard key references and literals.

use crate::duration::parse_duration;
use crate::syntax::ast::{Ast, AstKind};
use crate::value::{PortType, Value};

/// `"{key}"` → `Some(Ok(key))`; a malformed reference → `Some(Err(..))`; anything else → `None`.
pub(super) fn key_ref(ast: &Ast) -> Option<Result<&str, String>> {
    let AstKind::Str(s) = &ast.kind else {
        return None;
    };
    let inner = s.strip_prefix('{')?.strip_suffix('}')?;
    let valid = inner
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && inner
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-'));
    Some(if valid {
        Ok(inner)
    } else {
        Err(format!(
            "`{s}` is not a valid blackboard key: use letters, digits, `_`, `.` or `-`, starting with a letter"
        ))
    })
}

/// "a duration such as \"500ms\"", "a float", … for messages.
fn expectation(ty: PortType) -> String {
    match ty {
        PortType::Duration => "a duration such as \"500ms\"".into(),
        PortType::Int => "an integer".into(),
        PortType::Any => "a value".into(),
        PortType::FloatList => "a list of numbers such as [0.1, 0.2]".into(),
        PortType::Path => "a file path such as \"policies/model.safetensors\"".into(),
        t => format!("a {t}"),
    }
}

/// A literal in the file as a value of the expected type.
pub(super) fn literal(ast: &Ast, ty: PortType) -> Result<Value, String> {
    if let PortType::Custom(name) = ty {
        return Err(format!(
            "a {name} cannot be written as a literal; connect the port to a blackboard key such as \"{{key}}\""
        ));
    }
    let v = match (&ast.kind, ty) {
        (AstKind::Str(s), PortType::Duration) => Value::Duration(parse_duration(s)?),
        (AstKind::Str(s), _) => Value::Str(s.as_str().into()),
        (AstKind::Int(i), _) => Value::Int(*i),
        (AstKind::Float(f), _) => Value::Float(*f),
        (AstKind::Bool(b), _) => Value::Bool(*b),
        (AstKind::List(items), _) => {
            let nums: Option<Vec<f64>> = items
                .iter()
                .map(|a| match a.kind {
                    AstKind::Int(i) => Some(i as f64),
                    AstKind::Float(f) => Some(f),
                    _ => None,
                })
                .collect();
            Value::FloatList(nums.ok_or("a list literal must hold numbers only")?.into())
        }
        (k, _) => {
            return Err(format!(
                "expected {}, found {}",
                expectation(ty),
                k.describe()
            ));
        }
    };
    let found = v.port_type();
    v.coerce(ty)
        .map_err(|v| format!("expected {}, found {v} ({found})", expectation(ty)))
}

/// How a port value was written, for graphs and reports.
pub(super) fn source_text(ast: &Ast) -> String {
    match &ast.kind {
        AstKind::Str(s) => s.clone(),
        AstKind::Int(i) => i.to_string(),
        AstKind::Float(f) => format!("{f:?}"),
        AstKind::Bool(b) => b.to_string(),
        AstKind::List(items) => format!(
            "[{}]",
            items.iter().map(source_text).collect::<Vec<_>>().join(", ")
        ),
        k => k.describe(),
    }
}
