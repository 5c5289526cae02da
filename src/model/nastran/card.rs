//! One bulk-data entry with its continuations merged, and typed access to its fields.
//! Field positions follow pyNastran: 0 is the name, 1–8 fields 2–9 of the first line, 9–16
//! fields 2–9 of the first continuation (or of a pair of large-field lines), and so on.

use super::error::{FieldError, NastranError, SourceLine, printable};
use super::field::Field;

/// Where one field was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldSpan {
    /// 1-based line in the card's file.
    pub line: usize,
    /// 1-based column where the field starts (after tab expansion).
    pub column: usize,
    /// The text as written, trimmed.
    pub raw: String,
}

/// A bulk-data entry: its name, its fields (continuations merged) and where it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Card {
    /// Upper-case entry name without the large-field `*`, e.g. `GRID`.
    pub name: String,
    /// File and line of the entry's first line.
    pub origin: SourceLine,
    fields: Vec<Field>,
    spans: Vec<FieldSpan>,
}

static BLANK: Field = Field::Blank;

impl Card {
    /// A card named `name` written at `origin`, with no data fields yet.
    pub(crate) fn new(name: String, origin: SourceLine, column: usize) -> Self {
        let span = FieldSpan {
            line: origin.line,
            column,
            raw: name.clone(),
        };
        Card {
            fields: vec![Field::Text(name.clone())],
            name,
            origin,
            spans: vec![span],
        }
    }

    /// Appends one data field, as written at `line`, `column`.
    pub(crate) fn push(&mut self, raw: &str, line: usize, column: usize) {
        self.fields.push(Field::parse(raw));
        self.spans.push(FieldSpan {
            line,
            column,
            raw: raw.trim().to_string(),
        });
    }

    /// Drops trailing blank fields (they carry no meaning).
    pub(crate) fn trim(&mut self) {
        let keep = self
            .fields
            .iter()
            .rposition(|f| !f.is_blank())
            .map_or(1, |i| i + 1);
        self.fields.truncate(keep);
        self.spans.truncate(keep);
    }

    /// All fields, position 0 being the name; trailing blanks are not included.
    pub fn fields(&self) -> &[Field] {
        &self.fields
    }

    /// The field at `position`; blank past the last field.
    pub fn field(&self, position: usize) -> &Field {
        self.fields.get(position).unwrap_or(&BLANK)
    }

    /// Where the field at `position` was written; `None` past the last field.
    pub fn span(&self, position: usize) -> Option<&FieldSpan> {
        self.spans.get(position)
    }

    /// Name and first field, for messages: `CONM2 5411001`.
    pub fn label(&self) -> String {
        match self.spans.get(1) {
            Some(s) if !s.raw.is_empty() => format!("{} {}", self.name, printable(&s.raw)),
            _ => self.name.clone(),
        }
    }

    /// An error about the field at `position`: it should hold `expected`.
    pub fn field_error(&self, position: usize, expected: impl Into<String>) -> NastranError {
        let (line, column) = self
            .spans
            .get(position)
            .map_or((self.last_line(), 0), |s| (s.line, s.column));
        let found = match self.spans.get(position) {
            Some(s) if !s.raw.is_empty() => {
                format!("'{}' ({})", printable(&s.raw), self.field(position).kind())
            }
            _ => "blank".to_string(),
        };
        NastranError::Field(Box::new(FieldError {
            at: SourceLine::new(self.origin.file.clone(), line),
            column,
            card: self.label(),
            card_line: self.origin.line,
            position,
            expected: expected.into(),
            found,
        }))
    }

    /// An error about the card as a whole, at its first line.
    pub fn card_error(&self, message: impl Into<String>) -> NastranError {
        NastranError::Card {
            at: self.origin.clone(),
            card: self.label(),
            message: message.into(),
        }
    }

    fn last_line(&self) -> usize {
        self.spans.last().map_or(self.origin.line, |s| s.line)
    }

    /// An integer; blank is an error.
    pub fn int(&self, position: usize) -> Result<i64, NastranError> {
        match self.field(position) {
            Field::Int(i) => Ok(*i),
            _ => Err(self.field_error(position, "an integer")),
        }
    }

    /// An integer, or `default` if the field is blank.
    pub fn int_or(&self, position: usize, default: i64) -> Result<i64, NastranError> {
        Ok(self.int_or_blank(position)?.unwrap_or(default))
    }

    /// An integer, or `None` if the field is blank.
    pub fn int_or_blank(&self, position: usize) -> Result<Option<i64>, NastranError> {
        match self.field(position) {
            Field::Blank => Ok(None),
            Field::Int(i) => Ok(Some(*i)),
            _ => Err(self.field_error(position, "an integer or blank")),
        }
    }

    /// A real number (written with a decimal point); blank is an error.
    pub fn real(&self, position: usize) -> Result<f64, NastranError> {
        match self.field(position) {
            Field::Real(x) => Ok(*x),
            _ => Err(self.field_error(position, "a real number (with a decimal point)")),
        }
    }

    /// A real number, or `default` if the field is blank.
    pub fn real_or(&self, position: usize, default: f64) -> Result<f64, NastranError> {
        Ok(self.real_or_blank(position)?.unwrap_or(default))
    }

    /// A real number, or `None` if the field is blank.
    pub fn real_or_blank(&self, position: usize) -> Result<Option<f64>, NastranError> {
        match self.field(position) {
            Field::Blank => Ok(None),
            Field::Real(x) => Ok(Some(*x)),
            _ => Err(self.field_error(position, "a real number (with a decimal point) or blank")),
        }
    }

    /// A character string (upper-cased); blank or a number is an error.
    pub fn string(&self, position: usize) -> Result<&str, NastranError> {
        match self.field(position) {
            Field::Text(s) => Ok(s),
            _ => Err(self.field_error(position, "a character string")),
        }
    }

    /// A character string, or `None` if the field is blank.
    pub fn string_or_blank(&self, position: usize) -> Result<Option<&str>, NastranError> {
        match self.field(position) {
            Field::Blank => Ok(None),
            Field::Text(s) => Ok(Some(s)),
            _ => Err(self.field_error(position, "a character string or blank")),
        }
    }

    /// Nothing: the field must be blank (for fields the entry leaves unused).
    pub fn blank(&self, position: usize) -> Result<(), NastranError> {
        match self.field(position) {
            Field::Blank => Ok(()),
            _ => Err(self.field_error(position, "blank")),
        }
    }
}
