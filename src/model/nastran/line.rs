//! One physical line of bulk data split into fields: small field (8 columns), large field
//! (16 columns, `*`) and free field (commas). Source: MSC Nastran QRG, "Bulk Data Entry Formats".

/// Width of a small field and of the tab stops.
const SMALL: usize = 8;
/// Width of a large field.
const LARGE: usize = 16;
/// Columns read in fixed format; anything past column 80 is ignored.
const FIXED_COLUMNS: usize = 80;

/// One field as written: trimmed text and the 1-based column it starts at.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct RawField {
    pub text: String,
    pub column: usize,
}

/// A line split into field 1, the data fields (8 in small, 4 in large format) and field 10.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct SplitLine {
    /// Field 1: the card name or a continuation marker (blank for an unmarked continuation).
    pub head: RawField,
    /// Fields 2–9 (small) or the four 16-column fields (large), always all of them.
    pub data: Vec<RawField>,
    /// Field 10: the continuation marker, possibly blank.
    pub tail: RawField,
}

/// Expands tabs to the next multiple of 8 columns, as Nastran does.
pub(crate) fn expand_tabs(text: &str) -> Vec<char> {
    let mut out = Vec::with_capacity(text.len());
    for c in text.chars() {
        if c == '\t' {
            let pad = SMALL - out.len() % SMALL;
            out.extend(std::iter::repeat_n(' ', pad));
        } else {
            out.push(c);
        }
    }
    out
}

/// True if field 1 marks a large-field line (`GRID*`, `*`, `*NAME`).
fn is_large(head: &str) -> bool {
    head.starts_with('*') || head.ends_with('*')
}

/// Splits a line whose comment (from `$` on) has been removed.
pub(crate) fn split_line(text: &str) -> Result<SplitLine, String> {
    if text.contains(',') {
        split_free(text)
    } else {
        Ok(split_fixed(&expand_tabs(text)))
    }
}

fn split_fixed(chars: &[char]) -> SplitLine {
    let chars = &chars[..chars.len().min(FIXED_COLUMNS)];
    let slice = |start: usize, width: usize| -> RawField {
        let end = (start + width).min(chars.len());
        let text: String = chars.get(start..end).unwrap_or_default().iter().collect();
        RawField {
            text: text.trim().to_string(),
            column: start + 1,
        }
    };
    let head = slice(0, SMALL);
    let width = if is_large(&head.text) { LARGE } else { SMALL };
    let data = (0..64 / width)
        .map(|k| slice(SMALL + k * width, width))
        .collect();
    SplitLine {
        head,
        data,
        tail: slice(72, SMALL),
    }
}

fn split_free(text: &str) -> Result<SplitLine, String> {
    let expanded: String = expand_tabs(text).into_iter().collect();
    let mut tokens = Vec::new();
    let mut column = 1;
    for piece in expanded.split(',') {
        let lead = piece.chars().take_while(|c| c.is_whitespace()).count();
        tokens.push(RawField {
            text: piece.trim().to_string(),
            column: column + lead,
        });
        column += piece.chars().count() + 1;
    }
    let mut tokens = tokens.into_iter();
    let head = tokens.next().unwrap_or(RawField {
        text: String::new(),
        column: 1,
    });
    let count = if is_large(&head.text) { 4 } else { 8 };
    let mut data: Vec<RawField> = tokens.by_ref().take(count).collect();
    let tail = tokens.next();
    let extra = tokens.filter(|t| !t.text.is_empty()).count();
    if extra > 0 {
        return Err(format!(
            "free-field line has {} fields too many: a line holds field 1, {count} data fields \
             and a continuation marker; continue the card on the next line",
            extra
        ));
    }
    let next_column = data.last().map_or(head.column + 1, |f| f.column + 1);
    while data.len() < count {
        data.push(RawField {
            text: String::new(),
            column: next_column,
        });
    }
    let tail = tail.unwrap_or(RawField {
        text: String::new(),
        column: next_column,
    });
    Ok(SplitLine { head, data, tail })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(l: &SplitLine) -> Vec<&str> {
        l.data.iter().map(|f| f.text.as_str()).collect()
    }

    #[test]
    fn fixed_fields_are_read_by_column() {
        let l = split_line("CBAR     5408001 54080015409000154090002  0.0000").unwrap();
        assert_eq!(l.head.text, "CBAR");
        assert_eq!(
            texts(&l),
            [
                "5408001", "5408001", "54090001", "54090002", "0.0000", "", "", ""
            ]
        );
        assert_eq!(l.data[2].column, 25);
    }

    #[test]
    fn tabs_expand_to_eight_columns() {
        let l = split_line("GRID\t1\t\t1.0\t2.0").unwrap();
        assert_eq!(texts(&l)[..4], ["1", "", "1.0", "2.0"]);
    }

    #[test]
    fn free_field_too_many_fields_is_refused() {
        assert!(split_line("GRID,1,2,3,4,5,6,7,8,+,9").is_err());
        assert!(split_line("GRID,1,2,3,4,5,6,7,8,+,,").is_ok());
    }
}
