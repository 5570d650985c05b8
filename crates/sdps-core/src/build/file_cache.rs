//! The data files a build reads (aerodynamic tables, soundings), kept parsed
//! between builds: a Monte Carlo builds its case once per sample, and parsing
//! the same unchanged file each time was most of the cost of the aerodynamics.
//!
//! Each build still reads the file (a few microseconds for the tables and
//! soundings a case flies); only the parse is skipped, and only when the text
//! is byte for byte the text that was parsed. Keying on the text rather than on
//! the file's size and modification time means a file rewritten within the
//! clock's resolution (a script that writes a table and flies it in a loop) is
//! never mistaken for the old one. A parse is a pure function of the path and
//! the text, so a kept copy is bit for bit what a fresh parse gives. Errors are
//! not kept: a broken file is parsed (and reported) each time.

use crate::error::SdpsResult;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Parsed files of one kind, by path, with the text each was parsed from.
pub struct FileCache<T> {
    kept: Mutex<Option<HashMap<PathBuf, (String, T)>>>,
}

/// At most this many files of a kind are kept: a case reads one or two, a
/// sweep over tables a few; past that the cache starts afresh.
const MAX_FILES: usize = 64;

impl<T: Clone> FileCache<T> {
    pub const fn new() -> Self {
        FileCache { kept: Mutex::new(None) }
    }

    /// The parsed file at `path`: `read` gives its text (or the error that
    /// names the file), `parse` the value, skipped when the text is the one
    /// parsed last for this path.
    pub fn get(
        &self,
        path: &Path,
        read: impl FnOnce(&Path) -> SdpsResult<String>,
        parse: impl FnOnce(&Path, &str) -> SdpsResult<T>,
    ) -> SdpsResult<T> {
        let text = read(path)?;
        if let Ok(kept) = self.kept.lock() {
            if let Some((_, value)) = kept.as_ref().and_then(|k| k.get(path)).filter(|(t, _)| *t == text) {
                return Ok(value.clone());
            }
        }
        let value = parse(path, &text)?;
        if let Ok(mut kept) = self.kept.lock() {
            let map = kept.get_or_insert_with(HashMap::new);
            if map.len() >= MAX_FILES {
                map.clear();
            }
            map.insert(path.to_path_buf(), (text, value.clone()));
        }
        Ok(value)
    }

    /// Forgets every kept file.
    pub fn clear(&self) {
        if let Ok(mut kept) = self.kept.lock() {
            *kept = None;
        }
    }
}

/// Reads a text file; the error names the file and says what it was (`what`).
pub fn read_text(path: &Path, what: &str) -> SdpsResult<String> {
    std::fs::read_to_string(path)
        .map_err(|e| crate::error::SdpsError::file(path, None, format!("cannot read {what}: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::SdpsError;
    use std::cell::Cell;

    fn parse_number(path: &Path, text: &str) -> SdpsResult<f64> {
        text.trim()
            .parse()
            .map_err(|_| SdpsError::file(path, Some(1), "not a number".to_string()))
    }

    #[test]
    fn an_unchanged_file_is_parsed_once_and_a_rewritten_one_again() {
        let dir = std::env::temp_dir().join(format!("sdps-file-cache-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("value.txt");
        std::fs::write(&path, "1.5").unwrap();
        let cache = FileCache::<f64>::new();
        let parses = Cell::new(0);
        let counted = |p: &Path, t: &str| {
            parses.set(parses.get() + 1);
            parse_number(p, t)
        };
        let read = |p: &Path| read_text(p, "the test file");
        assert_eq!(cache.get(&path, read, counted).unwrap(), 1.5);
        assert_eq!(cache.get(&path, read, counted).unwrap(), 1.5);
        assert_eq!(parses.get(), 1, "the second get is served from the cache");
        // Rewritten at once with text of the same length (the same size, very
        // likely the same modification time): parsed again.
        std::fs::write(&path, "2.5").unwrap();
        assert_eq!(cache.get(&path, read, counted).unwrap(), 2.5);
        assert_eq!(parses.get(), 2);
        // A broken file is an error each time, and is not kept.
        std::fs::write(&path, "x").unwrap();
        assert!(cache.get(&path, read, counted).is_err());
        std::fs::write(&path, "2.5").unwrap();
        assert_eq!(cache.get(&path, read, counted).unwrap(), 2.5);
        // A removed file is an error again, not the kept value.
        std::fs::remove_file(&path).unwrap();
        let err = cache.get(&path, read, counted).unwrap_err().to_string();
        assert!(err.contains("cannot read the test file"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
