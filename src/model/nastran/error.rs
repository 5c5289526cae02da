//! Errors of the Nastran reader: every one names the file, the 1-based line and the card.

use std::fmt;
use std::io;
use std::path::PathBuf;

/// A position in the input: the file as the reader named it and a 1-based line number.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SourceLine {
    /// The file, as given by the caller or as resolved from an `INCLUDE` (lexically normalised).
    pub file: PathBuf,
    /// 1-based line number in that file.
    pub line: usize,
}

impl SourceLine {
    /// A position in `file` at 1-based `line`.
    pub fn new(file: impl Into<PathBuf>, line: usize) -> Self {
        Self {
            file: file.into(),
            line,
        }
    }
}

impl fmt::Display for SourceLine {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.file.display(), self.line)
    }
}

/// A field of a card that does not hold what the card definition asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// The line the field sits on (a continuation line for fields past the first line).
    pub at: SourceLine,
    /// 1-based column where the field starts on that line (after tab expansion); 0 for a field
    /// past the end of the card.
    pub column: usize,
    /// Card name, e.g. `CONM2`.
    pub card: String,
    /// Line of the card's first line, in the same file.
    pub card_line: usize,
    /// Field position in the merged card (0 = name, 1–8 = fields 2–9 of the first line, 9–16 the
    /// first continuation, …), as in pyNastran.
    pub position: usize,
    /// What the card definition asks for, e.g. "a real number".
    pub expected: String,
    /// What is there, as written (trimmed), or `blank`.
    pub found: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.at)?;
        if self.column > 0 {
            write!(f, ":{}", self.column)?;
        }
        write!(
            f,
            ": {} (card at line {}), field {}: expected {}, found {}",
            self.card, self.card_line, self.position, self.expected, self.found
        )
    }
}

/// Why a Nastran deck could not be read or interpreted.
#[derive(Debug, thiserror::Error)]
pub enum NastranError {
    /// The top-level file could not be read.
    #[error("{}: cannot read the file: {source}", .file.display())]
    Read {
        /// The file asked for.
        file: PathBuf,
        /// The operating-system error.
        #[source]
        source: io::Error,
    },
    /// An `INCLUDE` names a file that cannot be read.
    #[error("{at}: INCLUDE '{}': cannot read {}: {source}", printable(.written), .resolved.display())]
    Include {
        /// The `INCLUDE` statement (including file and line).
        at: SourceLine,
        /// The path as written in the statement.
        written: String,
        /// The path resolved against the including file's directory.
        resolved: PathBuf,
        /// The error of the resolver or operating system.
        #[source]
        source: io::Error,
    },
    /// An `INCLUDE` that would read a file already being read.
    #[error("{at}: INCLUDE '{}' forms a cycle: {}", printable(.written), chain_display(.chain))]
    IncludeCycle {
        /// The `INCLUDE` statement that closes the cycle.
        at: SourceLine,
        /// The path as written.
        written: String,
        /// The files of the cycle, outermost first, ending with the file included again.
        chain: Vec<PathBuf>,
    },
    /// Input bytes that are not UTF-8 outside a comment.
    #[error("{at}:{column}: {card}: bytes that are not UTF-8 text (Nastran input is ASCII)")]
    Encoding {
        /// File and line.
        at: SourceLine,
        /// 1-based byte column of the first bad byte.
        column: usize,
        /// The card being read, or `-` between cards.
        card: String,
    },
    /// A line that cannot be split into fields, a misplaced continuation, a bad `INCLUDE`, …
    #[error("{at}: {card}: {message}")]
    Syntax {
        /// File and line.
        at: SourceLine,
        /// The card being read (`INCLUDE` for include statements, `-` when there is none).
        card: String,
        /// What is wrong, in words.
        message: String,
    },
    /// A field that does not hold what the card definition asks for.
    #[error("{0}")]
    Field(Box<FieldError>),
    /// A card that is well formed but inconsistent with the deck (duplicate or missing IDs, a
    /// degenerate coordinate system, …).
    #[error("{at}: {card}: {message}")]
    Card {
        /// File and first line of the card.
        at: SourceLine,
        /// Card name and ID, e.g. `CONM2 5411001`.
        card: String,
        /// What is wrong, in words.
        message: String,
    },
}

impl NastranError {
    /// The position the error refers to; `None` only for a top-level file that cannot be read.
    pub fn source_line(&self) -> Option<&SourceLine> {
        match self {
            NastranError::Read { .. } => None,
            NastranError::Include { at, .. }
            | NastranError::IncludeCycle { at, .. }
            | NastranError::Encoding { at, .. }
            | NastranError::Syntax { at, .. }
            | NastranError::Card { at, .. } => Some(at),
            NastranError::Field(e) => Some(&e.at),
        }
    }

    pub(crate) fn syntax(at: SourceLine, card: &str, message: impl Into<String>) -> Self {
        NastranError::Syntax {
            at,
            card: if card.is_empty() {
                "-".into()
            } else {
                card.into()
            },
            message: message.into(),
        }
    }
}

fn chain_display(chain: &[PathBuf]) -> String {
    chain
        .iter()
        .map(|p| printable(&p.display().to_string()))
        .collect::<Vec<_>>()
        .join(" -> ")
}

/// Something a typed card reader accepted but that the deck should not contain, e.g. a value in
/// a field the entry does not define (the DC-3 nacelle CONM2s carry a stray `0.00` there).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// File and line of the offending field.
    pub at: SourceLine,
    /// Card name and ID, e.g. `CONM2 5411001`.
    pub card: String,
    /// What is odd, in words.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.at, self.card, self.message)
    }
}

/// `text` with control characters escaped, so that a message stays on one readable line.
pub(crate) fn printable(text: &str) -> String {
    text.chars()
        .flat_map(|c| {
            let escaped: Vec<char> = if c.is_control() {
                c.escape_default().collect()
            } else {
                vec![c]
            };
            escaped
        })
        .collect()
}
