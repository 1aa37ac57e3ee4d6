//! Source files and byte offset → line:column mapping.

use std::ops::Range;
use std::path::{Path, PathBuf};

/// Index of a file in [`Sources`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub u32);

/// One source text with its line index.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// Path as given (or as resolved from an include).
    pub path: PathBuf,
    /// Full text.
    pub text: String,
    line_starts: Vec<usize>,
    /// (byte offset, characters before it) every [`CHECKPOINT`] bytes or so, for a text
    /// that is not all ASCII: a column is counted from the checkpoint before it, not from
    /// the start of its line, so locating every node of a megabyte-long line stays linear.
    checkpoints: Vec<(usize, usize)>,
}

/// Bytes between two character-count checkpoints.
const CHECKPOINT: usize = 4096;

impl SourceFile {
    /// Index a text.
    pub fn new(path: PathBuf, text: String) -> Self {
        let line_starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        let mut checkpoints = Vec::new();
        if !text.is_ascii() {
            let (mut at, mut chars) = (0, 0);
            while at < text.len() {
                checkpoints.push((at, chars));
                let mut next = (at + CHECKPOINT).min(text.len());
                while !text.is_char_boundary(next) {
                    next += 1;
                }
                chars += text[at..next].chars().count();
                at = next;
            }
        }
        SourceFile {
            path,
            text,
            line_starts,
            checkpoints,
        }
    }

    /// Characters before byte `offset` (a char boundary).
    fn chars_before(&self, offset: usize) -> usize {
        if self.checkpoints.is_empty() {
            return offset;
        }
        let i = self
            .checkpoints
            .partition_point(|&(b, _)| b <= offset)
            .saturating_sub(1);
        let (b, c) = self.checkpoints[i];
        c + self.text.get(b..offset).map_or(0, |s| s.chars().count())
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let line = self
            .line_starts
            .partition_point(|&s| s <= offset)
            .saturating_sub(1);
        let start = self.line_starts[line];
        let col = if self.text.is_char_boundary(offset) {
            self.chars_before(offset) - self.chars_before(start)
        } else {
            offset - start
        };
        (line + 1, col + 1)
    }

    /// Byte offset of 1-based `line` and `column` (in characters), as other readers
    /// locate their errors; past the end of a line, its end; past the last line, the end.
    pub fn offset(&self, line: usize, column: usize) -> usize {
        let Some(start) = self.line_start(line) else {
            return self.text.len();
        };
        let text = self.line_text(line);
        let within = text
            .char_indices()
            .nth(column.saturating_sub(1))
            .map_or(text.len(), |(i, _)| i);
        start + within
    }

    /// Number of lines (a text without newlines has one).
    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }

    /// Byte offset where a 1-based line starts (`None` past the last line).
    pub fn line_start(&self, line: usize) -> Option<usize> {
        self.line_starts.get(line.wrapping_sub(1)).copied()
    }

    /// Text of a 1-based line, without its newline.
    pub fn line_text(&self, line: usize) -> &str {
        let Some(&start) = self.line_starts.get(line.wrapping_sub(1)) else {
            return "";
        };
        let end = self
            .line_starts
            .get(line)
            .map(|e| e - 1)
            .unwrap_or(self.text.len());
        self.text
            .get(start..end.max(start))
            .unwrap_or("")
            .trim_end_matches('\r')
    }
}

/// Every file read while loading a tree file, includes included.
#[derive(Clone, Debug, Default)]
pub struct Sources {
    files: Vec<SourceFile>,
}

impl Sources {
    /// Add a file; returns its id.
    pub fn add(&mut self, path: PathBuf, text: String) -> FileId {
        self.files.push(SourceFile::new(path, text));
        FileId(self.files.len() as u32 - 1)
    }

    /// A file by id.
    pub fn get(&self, id: FileId) -> &SourceFile {
        &self.files[id.0 as usize]
    }

    /// The id of a file already added under this path.
    pub fn find(&self, path: &Path) -> Option<FileId> {
        self.files
            .iter()
            .position(|f| f.path == path)
            .map(|i| FileId(i as u32))
    }

    /// All files.
    pub fn iter(&self) -> impl Iterator<Item = (FileId, &SourceFile)> {
        self.files
            .iter()
            .enumerate()
            .map(|(i, f)| (FileId(i as u32), f))
    }

    /// `path:line:column` of a span start.
    pub fn location(&self, file: FileId, span: &Range<usize>) -> String {
        let f = self.get(file);
        let (l, c) = f.line_col(span.start);
        format!("{}:{l}:{c}", f.path.display())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_and_column_give_back_their_offset() {
        let f = SourceFile::new("a".into(), "ab\n→x\n".into());
        for offset in [0, 1, 3, 6] {
            let (l, c) = f.line_col(offset);
            assert_eq!(f.offset(l, c), offset);
        }
        assert_eq!(f.offset(2, 99), 7, "past the end of the line: its end");
        assert_eq!(f.offset(9, 1), 8, "past the last line: the end");
    }

    #[test]
    fn columns_count_characters_on_long_and_short_lines() {
        let f = SourceFile::new("a".into(), "ab\n→x".into());
        assert_eq!(f.line_col(0), (1, 1));
        assert_eq!(f.line_col(3), (2, 1));
        assert_eq!(f.line_col(6), (2, 2), "→ is one character of three bytes");
        assert_eq!(f.line_col(100), (2, 3), "past the end: just after it");
        assert_eq!(
            f.line_col(4),
            (2, 2),
            "inside a character: counted in bytes"
        );
        let long = "é".repeat(10_000) + "\n" + &"→".repeat(5_000) + "x";
        let f = SourceFile::new("b".into(), long.clone());
        assert_eq!(f.line_col(2 * 9_999), (1, 10_000));
        let x = long.len() - 1;
        assert_eq!(f.line_col(x), (2, 5_001));
        for offset in (0..long.len()).step_by(997) {
            if long.is_char_boundary(offset) {
                let start = long[..offset].rfind('\n').map_or(0, |i| i + 1);
                let col = long[start..offset].chars().count() + 1;
                assert_eq!(f.line_col(offset).1, col, "at {offset}");
            }
        }
    }
}
