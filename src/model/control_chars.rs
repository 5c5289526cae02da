//! Control characters in a document's strings. No name, id, unit or path of the formats has
//! one, PostgreSQL text cannot store U+0000 at all, and a control character echoed in an error
//! or a CSV header corrupts what the user reads; only free text (`description`) and uploaded
//! file text (`files`) keep the layout characters tab, line feed and carriage return.

use serde_json::Value;

use super::error::ValidationIssue;
use super::schema_words::{Step, path_text};

/// Issue code of a string holding a control character.
pub const CONTROL_CHARACTER: &str = "control_character";

/// Keys whose string values (or, for `files`, whose members' values) are free text.
const FREE_TEXT: &[&str] = &["description"];
const FILE_TEXT: &[&str] = &["files"];

/// The first string (value or key) of `value` with a control character not allowed there.
pub fn control_character_issue(value: &Value) -> Option<ValidationIssue> {
    let mut steps = Vec::new();
    walk(value, &mut steps, false)
}

fn walk(value: &Value, steps: &mut Vec<Step>, free_text: bool) -> Option<ValidationIssue> {
    match value {
        Value::String(s) => bad_char(s, free_text).map(|c| issue(steps, c, "string")),
        Value::Array(items) => items.iter().enumerate().find_map(|(i, v)| {
            steps.push(Step::Index(i));
            let found = walk(v, steps, false);
            steps.pop();
            found
        }),
        Value::Object(map) => {
            let files =
                matches!(steps.last(), Some(Step::Key(k)) if FILE_TEXT.contains(&k.as_str()));
            map.iter().find_map(|(k, v)| {
                steps.push(Step::Key(k.clone()));
                let found = match bad_char(k, false) {
                    Some(c) => Some(issue(steps, c, "key")),
                    None => walk(v, steps, files || FREE_TEXT.contains(&k.as_str())),
                };
                steps.pop();
                found
            })
        }
        _ => None,
    }
}

fn bad_char(s: &str, free_text: bool) -> Option<char> {
    s.chars().find(|&c| {
        let layout = matches!(c, '\t' | '\n' | '\r');
        c.is_control() && !(free_text && layout)
    })
}

fn issue(steps: &[Step], c: char, what: &str) -> ValidationIssue {
    ValidationIssue {
        path: path_text(steps),
        code: CONTROL_CHARACTER,
        expected: "text without control characters (U+0000–U+001F, U+007F–U+009F; tab and line \
                   breaks only in descriptions and file text)"
            .into(),
        found: format!("a {what} with the control character U+{:04X}", c as u32),
    }
}
