//! Reading a test file's text into what it says, every mistake kept as a located finding:
//! the spanned RON reader of tree files ([`bt_core::syntax::parser`]), then the test
//! file's structure ([`test`]), its expectations ([`expect`]) and its faults ([`fault`]),
//! through typed getters that name what was expected ([`values`]).

mod expect;
mod fault;
mod test;
mod values;

pub(crate) use test::{RawFile, RawTarget, RawTest, Spanned};
pub(crate) use values::Reader;

/// What the reader's file says; errors are in `r.findings`.
pub(crate) fn read(r: &mut Reader<'_>) -> RawFile {
    match bt_core::syntax::parser::parse(&r.source.text) {
        Ok(ast) => test::read_test_file(r, &ast),
        Err(e) => {
            r.error("test-syntax", &e.span, e.message);
            RawFile::default()
        }
    }
}
