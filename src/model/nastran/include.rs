//! `INCLUDE 'file'` statements: recognising them, reading the (possibly multi-line, quoted) file
//! name, and the sources that load included files. Source: MSC Nastran QRG, "INCLUDE".

use std::io;
use std::path::{Component, Path, PathBuf};

use super::error::{NastranError, SourceLine};

/// Where included files come from.
pub(crate) trait Source {
    /// The bytes of the file at `path` (already joined onto the including file's directory).
    fn load(&self, path: &Path) -> io::Result<Vec<u8>>;
    /// The identity of `path` for cycle detection.
    fn identity(&self, path: &Path) -> PathBuf;
}

/// Included files read from the file system; identity is the canonical path.
pub(crate) struct FileSystem;

impl Source for FileSystem {
    fn load(&self, path: &Path) -> io::Result<Vec<u8>> {
        std::fs::read(path)
    }

    fn identity(&self, path: &Path) -> PathBuf {
        std::fs::canonicalize(path).unwrap_or_else(|_| normalize(path))
    }
}

/// Included files served by a caller's closure, which gets the lexically normalised path;
/// identity is that path too.
pub(crate) struct Resolver<'a>(pub &'a dyn Fn(&Path) -> io::Result<Vec<u8>>);

impl Source for Resolver<'_> {
    fn load(&self, path: &Path) -> io::Result<Vec<u8>> {
        (self.0)(&normalize(path))
    }

    fn identity(&self, path: &Path) -> PathBuf {
        normalize(path)
    }
}

const KEYWORD: &str = "INCLUDE";

/// True if `text` (a line without its comment) is an `INCLUDE` statement: the keyword in any
/// case from column 1, then a blank, a quote or the end of the line.
pub(crate) fn is_include(text: &str) -> bool {
    let Some(word) = text.get(..KEYWORD.len()) else {
        return false;
    };
    word.eq_ignore_ascii_case(KEYWORD)
        && text[KEYWORD.len()..]
            .chars()
            .next()
            .is_none_or(|c| c.is_whitespace() || c == '\'')
}

/// Reads the file name of the `INCLUDE` on `lines[index]`. A quoted name may run over several
/// lines (each piece trimmed, then joined); an unquoted one is a single word. Returns the name and
/// the index of the line after the statement.
pub(crate) fn include_name(
    lines: &[&[u8]],
    index: usize,
    file: &Path,
) -> Result<(String, usize), NastranError> {
    let at = |i: usize| SourceLine::new(file, i + 1);
    let decode = |i: usize| -> Result<String, NastranError> {
        let bytes = lines.get(i).copied().unwrap_or_default();
        std::str::from_utf8(bytes)
            .map(str::to_string)
            .map_err(|e| NastranError::Encoding {
                at: at(i),
                column: e.valid_up_to() + 1,
                card: KEYWORD.into(),
            })
    };
    let first = decode(index)?;
    let rest = first.get(KEYWORD.len()..).unwrap_or_default().trim_start();
    let syntax = |i: usize, m: &str| NastranError::syntax(at(i), KEYWORD, m);
    let Some(quoted) = rest.strip_prefix('\'') else {
        let text = rest.split('$').next().unwrap_or_default();
        let mut words = text.split_whitespace();
        let Some(name) = words.next() else {
            return Err(syntax(index, "no file name after INCLUDE"));
        };
        if words.next().is_some() {
            return Err(syntax(
                index,
                "an unquoted file name is a single word; quote a name with blanks",
            ));
        }
        return Ok((name.to_string(), index + 1));
    };
    let mut name = String::new();
    let mut current = quoted.to_string();
    let mut i = index;
    loop {
        if let Some(end) = current.find('\'') {
            name.push_str(current[..end].trim());
            let after = current[end + 1..].trim_start();
            if !(after.is_empty() || after.starts_with('$')) {
                return Err(syntax(i, "text after the closing quote of the file name"));
            }
            break;
        }
        name.push_str(current.trim());
        i += 1;
        if i >= lines.len() {
            return Err(syntax(
                index,
                "the quoted file name is not closed (no second ' before the end of the file)",
            ));
        }
        current = decode(i)?;
    }
    if name.is_empty() {
        return Err(syntax(index, "empty file name"));
    }
    Ok((name, i + 1))
}

/// Lexical normalisation: drops `.` and repeated separators, folds `dir/..`; keeps leading `..`.
pub(crate) fn normalize(path: &Path) -> PathBuf {
    let mut out: Vec<Component<'_>> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            other => out.push(other),
        }
    }
    if out.is_empty() {
        return PathBuf::from(".");
    }
    out.iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keyword_in_any_case_from_column_one() {
        assert!(is_include("include '../fem/a.bdf'"));
        assert!(is_include("INCLUDE a.bdf"));
        assert!(is_include("Include'a.bdf'"));
        assert!(!is_include("INCLUDES a"));
        assert!(!is_include(" INCLUDE a"));
    }

    #[test]
    fn normalize_folds_parent_and_double_slash() {
        assert_eq!(
            normalize(Path::new("ex/fem/../fem/right-wing//a.csv")),
            PathBuf::from("ex/fem/right-wing/a.csv")
        );
        assert_eq!(normalize(Path::new("../a/./b")), PathBuf::from("../a/b"));
    }
}
