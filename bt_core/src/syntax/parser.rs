//! A RON reader that keeps spans.
//!
//! The `ron` crate parses RON into serde types but keeps no positions, and the loader must
//! point at the exact node, port or value that is wrong. This reader covers the RON
//! grammar tree files use: structs and tuples (named or anonymous), lists, maps, strings
//! (escapes, raw strings), chars, integers (decimal, hex, octal, binary), floats, bools,
//! unit, bare identifiers, `//` and `/* */` comments and `#![enable(..)]` attributes.
//! Nesting is limited so hostile input cannot exhaust the stack.

use std::ops::Range;

use super::ast::{Ast, AstKind, Ident};

/// Deepest nesting of brackets accepted.
pub const MAX_DEPTH: usize = 200;

/// A syntax error: where and what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SyntaxError {
    /// Byte range of the offending text.
    pub span: Range<usize>,
    /// What was found and what was expected.
    pub message: String,
}

/// Parse a whole RON document holding one value.
pub fn parse(text: &str) -> Result<Ast, SyntaxError> {
    let mut p = Parser {
        s: text.as_bytes(),
        text,
        pos: 0,
        depth: 0,
    };
    p.skip_ws()?;
    p.skip_attributes()?;
    let v = p.value()?;
    p.skip_ws()?;
    if p.pos < p.s.len() {
        return Err(p.err_here(format!(
            "expected the end of the file after the value, found {}",
            p.found()
        )));
    }
    Ok(v)
}

/// The name a RON document's value starts with (`TreeFile` in `TreeFile(..)`, after any
/// comments and attributes), read without parsing the rest: what kind of file it is.
pub fn head_name(text: &str) -> Option<&str> {
    let mut p = Parser {
        s: text.as_bytes(),
        text,
        pos: 0,
        depth: 0,
    };
    p.skip_ws().ok()?;
    p.skip_attributes().ok()?;
    if !matches!(p.peek(), Some(c) if c.is_ascii_alphabetic() || c == b'_') {
        return None;
    }
    let start = p.pos;
    let end = p.ident().span.end;
    Some(&text[start..end])
}

/// Format characters that print as nothing: zero-width spaces and joiners, direction
/// marks and overrides, the byte-order mark.
fn is_invisible(c: char) -> bool {
    matches!(c, '\u{200b}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2060}'..='\u{2064}' | '\u{feff}')
}

struct Parser<'a> {
    s: &'a [u8],
    text: &'a str,
    pos: usize,
    depth: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.pos).copied()
    }

    fn err(&self, span: Range<usize>, message: impl Into<String>) -> SyntaxError {
        SyntaxError {
            span,
            message: message.into(),
        }
    }

    fn err_here(&self, message: impl Into<String>) -> SyntaxError {
        let end = (self.pos + self.char_len()).min(self.s.len());
        self.err(self.pos..end.max(self.pos), message)
    }

    fn char_len(&self) -> usize {
        self.text
            .get(self.pos..)
            .and_then(|r| r.chars().next())
            .map(char::len_utf8)
            .unwrap_or(0)
    }

    fn found(&self) -> String {
        match self.text.get(self.pos..).and_then(|r| r.chars().next()) {
            None => "the end of the file".into(),
            // Invisible and control characters by their code point, never raw.
            Some(c) if c.is_control() || (c.is_whitespace() && c != ' ') || is_invisible(c) => {
                format!("the character U+{:04X}", c as u32)
            }
            Some(c) => format!("`{c}`"),
        }
    }

    fn skip_ws(&mut self) -> Result<(), SyntaxError> {
        loop {
            match self.peek() {
                Some(b' ' | b'\t' | b'\n' | b'\r') => self.pos += 1,
                Some(b'/') if self.s.get(self.pos + 1) == Some(&b'/') => {
                    while let Some(c) = self.peek() {
                        if c == b'\n' {
                            break;
                        }
                        self.pos += 1;
                    }
                }
                Some(b'/') if self.s.get(self.pos + 1) == Some(&b'*') => {
                    let start = self.pos;
                    self.pos += 2;
                    let mut level = 1;
                    while level > 0 {
                        match (self.peek(), self.s.get(self.pos + 1)) {
                            (None, _) => {
                                return Err(
                                    self.err(start..start + 2, "unterminated block comment")
                                );
                            }
                            (Some(b'*'), Some(b'/')) => {
                                level -= 1;
                                self.pos += 2;
                            }
                            (Some(b'/'), Some(b'*')) => {
                                level += 1;
                                self.pos += 2;
                            }
                            _ => self.pos += 1,
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    /// `#![enable(...)]` lines select RON extensions; the loader's grammar needs none.
    fn skip_attributes(&mut self) -> Result<(), SyntaxError> {
        while self.peek() == Some(b'#') {
            let start = self.pos;
            while let Some(c) = self.peek() {
                self.pos += 1;
                if c == b']' {
                    break;
                }
            }
            if self.s.get(self.pos - 1) != Some(&b']') {
                return Err(self.err(
                    start..self.pos,
                    "unterminated attribute, expected `#![enable(..)]`",
                ));
            }
            self.skip_ws()?;
        }
        Ok(())
    }

    fn expect(&mut self, c: u8, what: &str) -> Result<(), SyntaxError> {
        self.skip_ws()?;
        if self.peek() == Some(c) {
            self.pos += 1;
            Ok(())
        } else {
            Err(self.err_here(format!("expected {what}, found {}", self.found())))
        }
    }

    fn value(&mut self) -> Result<Ast, SyntaxError> {
        self.skip_ws()?;
        let start = self.pos;
        match self.peek() {
            None => Err(self.err_here("expected a value, found the end of the file")),
            Some(b'[') => self.nested(|p| p.list(start)),
            Some(b'{') => self.nested(|p| p.map(start)),
            Some(b'(') => self.nested(|p| p.parens(start, None)),
            Some(b'"') => self.string(start),
            Some(b'\'') => self.char_lit(start),
            Some(b'r') if matches!(self.s.get(self.pos + 1), Some(b'"' | b'#')) => {
                self.raw_string(start)
            }
            Some(c) if c.is_ascii_digit() || c == b'-' || c == b'+' || c == b'.' => {
                self.number(start)
            }
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => {
                let id = self.ident();
                match id.name.as_str() {
                    "true" => {
                        return Ok(Ast {
                            kind: AstKind::Bool(true),
                            span: id.span,
                        });
                    }
                    "false" => {
                        return Ok(Ast {
                            kind: AstKind::Bool(false),
                            span: id.span,
                        });
                    }
                    _ => {}
                }
                self.skip_ws()?;
                if self.peek() == Some(b'(') {
                    self.nested(|p| p.parens(start, Some(id)))
                } else {
                    let span = id.span.clone();
                    Ok(Ast {
                        kind: AstKind::Name(id),
                        span,
                    })
                }
            }
            Some(_) => Err(self.err_here(format!("expected a value, found {}", self.found()))),
        }
    }

    fn nested(
        &mut self,
        f: impl FnOnce(&mut Self) -> Result<Ast, SyntaxError>,
    ) -> Result<Ast, SyntaxError> {
        if self.depth >= MAX_DEPTH {
            return Err(self.err_here(format!("nesting deeper than {MAX_DEPTH} levels")));
        }
        self.depth += 1;
        let r = f(self);
        self.depth -= 1;
        r
    }

    fn ident(&mut self) -> Ident {
        let start = self.pos;
        while matches!(self.peek(), Some(c) if c.is_ascii_alphanumeric() || c == b'_') {
            self.pos += 1;
        }
        Ident {
            name: self.text[start..self.pos].to_string(),
            span: start..self.pos,
        }
    }

    /// Items separated by commas, trailing comma allowed, until `close`.
    fn items<T>(
        &mut self,
        close: u8,
        what: &str,
        mut item: impl FnMut(&mut Self) -> Result<T, SyntaxError>,
    ) -> Result<Vec<T>, SyntaxError> {
        let mut out = Vec::new();
        loop {
            self.skip_ws()?;
            if self.peek() == Some(close) {
                self.pos += 1;
                return Ok(out);
            }
            out.push(item(self)?);
            self.skip_ws()?;
            match self.peek() {
                Some(b',') => self.pos += 1,
                Some(c) if c == close => {}
                _ => {
                    return Err(self.err_here(format!(
                        "expected `,` or `{}` after {what}, found {}",
                        close as char,
                        self.found()
                    )));
                }
            }
        }
    }

    fn list(&mut self, start: usize) -> Result<Ast, SyntaxError> {
        self.pos += 1;
        let items = self.items(b']', "a list item", |p| p.value())?;
        Ok(Ast {
            kind: AstKind::List(items),
            span: start..self.pos,
        })
    }

    fn map(&mut self, start: usize) -> Result<Ast, SyntaxError> {
        self.pos += 1;
        let entries = self.items(b'}', "a map entry", |p| {
            let k = p.value()?;
            p.expect(b':', "`:` after a map key")?;
            let v = p.value()?;
            Ok((k, v))
        })?;
        Ok(Ast {
            kind: AstKind::Map(entries),
            span: start..self.pos,
        })
    }

    /// After `Name` or at `(`: named fields if the first item is `ident :`, else a tuple.
    fn parens(&mut self, start: usize, name: Option<Ident>) -> Result<Ast, SyntaxError> {
        self.expect(b'(', "`(`")?;
        self.skip_ws()?;
        if self.peek() == Some(b')') {
            self.pos += 1;
            let kind = if name.is_none() {
                AstKind::Unit
            } else {
                AstKind::Tuple(name, Vec::new())
            };
            return Ok(Ast {
                kind,
                span: start..self.pos,
            });
        }
        if self.starts_field() {
            let fields = self.items(b')', "a field", |p| {
                p.skip_ws()?;
                if !matches!(p.peek(), Some(c) if c.is_ascii_alphabetic() || c == b'_') {
                    return Err(p.err_here(format!("expected a field name, found {}", p.found())));
                }
                let id = p.ident();
                p.expect(b':', "`:` after a field name")?;
                let v = p.value()?;
                Ok((id, v))
            })?;
            let mut seen = std::collections::HashSet::new();
            for (f, _) in &fields {
                if !seen.insert(f.name.as_str()) {
                    return Err(
                        self.err(f.span.clone(), format!("field `{}` is given twice", f.name))
                    );
                }
            }
            return Ok(Ast {
                kind: AstKind::Struct(name, fields),
                span: start..self.pos,
            });
        }
        let items = self.items(b')', "a tuple item", |p| p.value())?;
        Ok(Ast {
            kind: AstKind::Tuple(name, items),
            span: start..self.pos,
        })
    }

    fn starts_field(&self) -> bool {
        let mut i = self.pos;
        if !matches!(self.s.get(i), Some(c) if c.is_ascii_alphabetic() || *c == b'_') {
            return false;
        }
        while matches!(self.s.get(i), Some(c) if c.is_ascii_alphanumeric() || *c == b'_') {
            i += 1;
        }
        while matches!(self.s.get(i), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            i += 1;
        }
        self.s.get(i) == Some(&b':')
    }

    fn string(&mut self, start: usize) -> Result<Ast, SyntaxError> {
        self.pos += 1;
        let mut out = String::new();
        loop {
            let Some(c) = self.text.get(self.pos..).and_then(|r| r.chars().next()) else {
                return Err(self.err(start..start + 1, "unterminated string"));
            };
            self.pos += c.len_utf8();
            match c {
                '"' => {
                    return Ok(Ast {
                        kind: AstKind::Str(out),
                        span: start..self.pos,
                    });
                }
                '\\' => out.push(self.escape()?),
                c => out.push(c),
            }
        }
    }

    fn escape(&mut self) -> Result<char, SyntaxError> {
        let at = self.pos - 1;
        let Some(c) = self.peek() else {
            return Err(self.err(at..self.pos, "unterminated escape"));
        };
        self.pos += 1;
        Ok(match c {
            b'n' => '\n',
            b't' => '\t',
            b'r' => '\r',
            b'0' => '\0',
            b'\\' => '\\',
            b'"' => '"',
            b'\'' => '\'',
            b'u' => {
                self.expect(b'{', "`{` in a \\u{..} escape")?;
                let hs = self.pos;
                while matches!(self.peek(), Some(c) if c.is_ascii_hexdigit()) {
                    self.pos += 1;
                }
                let code = u32::from_str_radix(&self.text[hs..self.pos], 16)
                    .ok()
                    .and_then(char::from_u32);
                self.expect(b'}', "`}` closing a \\u{..} escape")?;
                code.ok_or_else(|| self.err(at..self.pos, "invalid unicode escape"))?
            }
            _ => {
                return Err(self.err(
                    at..self.pos,
                    "unknown escape; expected one of \\n \\t \\r \\0 \\\\ \\\" \\' \\u{..}",
                ));
            }
        })
    }

    fn raw_string(&mut self, start: usize) -> Result<Ast, SyntaxError> {
        self.pos += 1;
        let mut hashes = 0;
        while self.peek() == Some(b'#') {
            hashes += 1;
            self.pos += 1;
        }
        if self.peek() != Some(b'"') {
            return Err(self.err_here("expected `\"` to start a raw string"));
        }
        self.pos += 1;
        let body = self.pos;
        let close: String = std::iter::once('"')
            .chain(std::iter::repeat_n('#', hashes))
            .collect();
        match self.text[body..].find(&close) {
            Some(i) => {
                self.pos = body + i + close.len();
                Ok(Ast {
                    kind: AstKind::Str(self.text[body..body + i].to_string()),
                    span: start..self.pos,
                })
            }
            None => Err(self.err(start..body, "unterminated raw string")),
        }
    }

    fn char_lit(&mut self, start: usize) -> Result<Ast, SyntaxError> {
        self.pos += 1;
        let c = match self.text.get(self.pos..).and_then(|r| r.chars().next()) {
            Some('\\') => {
                self.pos += 1;
                self.escape()?
            }
            Some(c) => {
                self.pos += c.len_utf8();
                c
            }
            None => return Err(self.err(start..start + 1, "unterminated char")),
        };
        if self.peek() != Some(b'\'') {
            return Err(self.err(start..self.pos, "expected `'` closing a char"));
        }
        self.pos += 1;
        Ok(Ast {
            kind: AstKind::Str(c.to_string()),
            span: start..self.pos,
        })
    }

    fn number(&mut self, start: usize) -> Result<Ast, SyntaxError> {
        let negative = self.peek() == Some(b'-');
        if matches!(self.peek(), Some(b'-' | b'+')) {
            self.pos += 1;
        }
        let radix = match (self.peek(), self.s.get(self.pos + 1)) {
            (Some(b'0'), Some(b'x')) => 16,
            (Some(b'0'), Some(b'o')) => 8,
            (Some(b'0'), Some(b'b')) => 2,
            _ => 10,
        };
        if radix != 10 {
            self.pos += 2;
            let ds = self.pos;
            while matches!(self.peek(), Some(c) if c.is_ascii_hexdigit() || c == b'_') {
                self.pos += 1;
            }
            let digits = self.text[ds..self.pos].replace('_', "");
            let v = i64::from_str_radix(&digits, radix)
                .ok()
                .map(|v| if negative { -v } else { v })
                .ok_or_else(|| self.err(start..self.pos, "invalid or too large integer"))?;
            return Ok(Ast {
                kind: AstKind::Int(v),
                span: start..self.pos,
            });
        }
        let mut float = false;
        while let Some(c) = self.peek() {
            match c {
                b'0'..=b'9' | b'_' => {}
                b'.' => float = true,
                b'e' | b'E' => {
                    float = true;
                    if matches!(self.s.get(self.pos + 1), Some(b'-' | b'+')) {
                        self.pos += 1;
                    }
                }
                _ => break,
            }
            self.pos += 1;
        }
        let text = self.text[start..self.pos].replace('_', "");
        let span = start..self.pos;
        if float {
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Ast {
                    kind: AstKind::Float(v),
                    span,
                }),
                _ => Err(self.err(span, format!("invalid number `{text}`"))),
            }
        } else {
            match text.parse::<i64>() {
                Ok(v) => Ok(Ast {
                    kind: AstKind::Int(v),
                    span,
                }),
                Err(_) => Err(self.err(span, format!("invalid or too large integer `{text}`"))),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kind(s: &str) -> AstKind {
        parse(s).unwrap().kind
    }

    #[test]
    fn scalars() {
        assert_eq!(kind("42"), AstKind::Int(42));
        assert_eq!(kind("-3.5e2"), AstKind::Float(-350.0));
        assert_eq!(kind("0x1F"), AstKind::Int(31));
        assert_eq!(kind("1_000"), AstKind::Int(1000));
        assert_eq!(kind("true"), AstKind::Bool(true));
        assert_eq!(kind(r#""a\n\u{e9}""#), AstKind::Str("a\né".into()));
        assert_eq!(kind(r##"r#"x"y"#"##), AstKind::Str("x\"y".into()));
        assert_eq!(kind("'c'"), AstKind::Str("c".into()));
        assert_eq!(kind("()"), AstKind::Unit);
    }

    #[test]
    fn structures_and_spans() {
        let a = parse("/* c */ S(a: [1, 2,], b: {\"k\": T(1)}) // end").unwrap();
        assert_eq!(a.span, 8..37);
        let AstKind::Struct(Some(name), fields) = a.kind else {
            panic!("{:?}", a.kind)
        };
        assert_eq!(name.name, "S");
        assert_eq!(fields[0].0.name, "a");
        assert_eq!(fields[1].1.span, 25..36);
    }

    #[test]
    fn errors_point_at_the_problem() {
        let e = parse("[1, 2").unwrap_err();
        assert_eq!(e.span, 5..5);
        assert!(e.message.contains("end of the file"), "{}", e.message);
        let e = parse("S(a: 1 b: 2)").unwrap_err();
        assert_eq!(e.span, 7..8);
        assert!(parse("\"abc").is_err());
        assert!(parse("99999999999999999999").is_err());
        assert!(parse("1 2").is_err());
    }

    #[test]
    fn the_head_name_is_read_past_comments_and_attributes() {
        assert_eq!(
            head_name("// c\n/* d */ #![enable(x)]\n TreeFile(trees: {})"),
            Some("TreeFile")
        );
        assert_eq!(
            head_name("Scenario(site: Hip"),
            Some("Scenario"),
            "the rest is not parsed"
        );
        assert_eq!(head_name("(a: 1)"), None);
        assert_eq!(head_name("/* open"), None);
        assert_eq!(head_name(""), None);
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let s = "[".repeat(100_000);
        let e = parse(&s).unwrap_err();
        assert!(e.message.contains("nesting"), "{}", e.message);
    }
}
