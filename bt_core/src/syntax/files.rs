//! Reading a tree file and everything it includes.

use std::collections::HashMap;
use std::io;
use std::ops::Range;
use std::path::{Component, Path, PathBuf};

use super::diagnostic::Diagnostic;
use super::model::{FileModel, ModelReader};
use super::parser::parse;
use super::source::{FileId, Sources};

/// Where tree files come from: the file system, or memory in tests and tools.
pub trait SourceProvider {
    /// The bytes of a file.
    fn read(&self, path: &Path) -> io::Result<Vec<u8>>;
    /// Whether a file a tree names (a path port's file, its world) is there, as a file.
    fn is_file(&self, path: &Path) -> bool;
}

/// Reads files from disk.
pub struct FsProvider;

/// Largest tree file read, bytes: far above any real procedure, small enough that a
/// mistaken include (a device, a log) fails fast instead of filling memory.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

impl SourceProvider for FsProvider {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        let meta = std::fs::metadata(path)?;
        if !meta.is_file() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "not a regular file",
            ));
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "{} bytes, more than the {MAX_FILE_BYTES}-byte limit for tree files",
                    meta.len()
                ),
            ));
        }
        std::fs::read(path)
    }

    fn is_file(&self, path: &Path) -> bool {
        path.is_file()
    }
}

/// Serves files from a map; paths are normalised the way includes are.
#[derive(Default)]
pub struct MemoryProvider {
    files: HashMap<PathBuf, Vec<u8>>,
    /// Whether the files paths name are looked for on disk too (a tree given as text).
    disk_paths: bool,
}

impl MemoryProvider {
    /// An empty set of files.
    pub fn new() -> Self {
        Self::default()
    }
    /// Add a file.
    pub fn add(mut self, path: impl AsRef<Path>, bytes: impl Into<Vec<u8>>) -> Self {
        self.files.insert(normalize(path.as_ref()), bytes.into());
        self
    }
    /// Look for the files a tree's paths name (models, worlds) on disk as well: for a
    /// tree given as text, whose includes are in memory but whose models are files.
    pub fn with_paths_on_disk(mut self) -> Self {
        self.disk_paths = true;
        self
    }
}

impl SourceProvider for MemoryProvider {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        self.files
            .get(&normalize(path))
            .cloned()
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file"))
    }

    fn is_file(&self, path: &Path) -> bool {
        self.files.contains_key(&normalize(path)) || (self.disk_paths && path.is_file())
    }
}

/// `a/./b/../c` → `a/c`, without touching the file system.
pub fn normalize(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// A file and its includes, parsed.
pub struct FileSet {
    /// Every file read.
    pub sources: Sources,
    /// Models of the files that parsed, with their ids; the first is the root file.
    pub models: Vec<(FileId, FileModel)>,
    /// Problems found so far.
    pub diags: Vec<Diagnostic>,
}

/// Read `root` and, transitively, its includes. Never fails: problems become diagnostics.
pub fn read_file_set(provider: &dyn SourceProvider, root: &Path, leaf_names: &[&str]) -> FileSet {
    let mut set = FileSet {
        sources: Sources::default(),
        models: Vec::new(),
        diags: Vec::new(),
    };
    let mut stack = Vec::new();
    read_one(
        provider,
        &normalize(root),
        None,
        &mut stack,
        &mut set,
        leaf_names,
    );
    set
}

fn read_one(
    provider: &dyn SourceProvider,
    path: &Path,
    from: Option<(FileId, Range<usize>)>,
    stack: &mut Vec<PathBuf>,
    set: &mut FileSet,
    leaf_names: &[&str],
) {
    if let Some(i) = stack.iter().position(|p| p == path) {
        if let Some((file, span)) = from {
            let chain: Vec<String> = stack[i..]
                .iter()
                .chain(std::iter::once(&path.to_path_buf()))
                .map(|p| p.display().to_string())
                .collect();
            set.diags.push(Diagnostic::error(
                "include-cycle",
                file,
                span,
                format!("include cycle: {}", chain.join(" → ")),
            ));
        }
        return;
    }
    if set.sources.find(path).is_some() {
        return;
    }
    let bytes = match provider.read(path) {
        Ok(b) => b,
        Err(e) => {
            match from {
                Some((file, span)) => set.diags.push(Diagnostic::error(
                    "include",
                    file,
                    span,
                    format!("cannot read included file {}: {e}", path.display()),
                )),
                None => {
                    let id = set.sources.add(path.to_path_buf(), String::new());
                    set.diags.push(Diagnostic::error(
                        "io",
                        id,
                        0..0,
                        format!("cannot read {}: {e}", path.display()),
                    ));
                }
            }
            return;
        }
    };
    let (text, bad_utf8) = match String::from_utf8(bytes) {
        Ok(t) => (t, None),
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            (String::from_utf8_lossy(e.as_bytes()).into_owned(), Some(at))
        }
    };
    let id = set.sources.add(path.to_path_buf(), text);
    if let Some(at) = bad_utf8 {
        set.diags.push(Diagnostic::error(
            "encoding",
            id,
            at..at,
            "the file is not valid UTF-8 here; tree files must be UTF-8 text",
        ));
        return;
    }
    let text = &set.sources.get(id).text;
    if text.starts_with('\u{feff}') {
        set.diags.push(
            Diagnostic::error(
                "encoding",
                id,
                0..3,
                "the file starts with a byte-order mark (U+FEFF); tree files are UTF-8 without one",
            )
            .with_help("save the file as UTF-8 without BOM"),
        );
        return;
    }
    if text.trim().is_empty() {
        set.diags.push(Diagnostic::error(
            "syntax",
            id,
            0..0,
            "the file is empty; expected `TreeFile(main: \"..\", trees: {..})`",
        ));
        return;
    }
    let ast = match parse(text) {
        Ok(a) => a,
        Err(e) => {
            set.diags
                .push(Diagnostic::error("syntax", id, e.span, e.message));
            return;
        }
    };
    let model = ModelReader {
        file: id,
        diags: &mut set.diags,
        leaf_names,
    }
    .file(&ast);
    let includes = model.includes.clone();
    set.models.push((id, model));
    stack.push(path.to_path_buf());
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    for (inc, span) in includes {
        read_one(
            provider,
            &normalize(&dir.join(&inc)),
            Some((id, span)),
            stack,
            set,
            leaf_names,
        );
    }
    stack.pop();
}
