//! Reading one JSON document of the crate's formats (stick model, analysis, study) for the CLI
//! and the API alike. The text must be a single JSON value — nothing after it, no key twice —
//! which is then deserialised into the format's type. A failure becomes one
//! [`ValidationIssue`] in the project's words: the JSON path, what the format expects there
//! (worded from the type's JSON Schema, so the schema and the error say the same) and what the
//! document has there; serde's and Rust's wording ("expected f64", "untagged enum") never
//! reaches the user.

use std::fmt;

use schemars::JsonSchema;
use serde::Deserialize;
use serde::de::{self, DeserializeOwned, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};

use super::error::ValidationIssue;
use super::schema_words::{
    Step, describe_value, expected_at, field_names, misplaced_array, path_text, schema_at,
};

/// Issue code of a text that is not one JSON document (a syntax error, text after the value).
pub const MALFORMED_JSON: &str = "malformed_json";

/// Codes a deserialiser of the crate may state itself with [`coded`]; anything else it says
/// is reported as `invalid_value`.
const CODES: &[&str] = &[
    "mixed_parameter_forms",
    "missing_parameter_form",
    "mixed_flight_forms",
    "missing_flight_form",
    "invalid_value",
];

/// A deserialisation error of the crate's own wording with its issue code:
/// `E::custom(coded("mixed_parameter_forms", "…"))`; `found` says what the document has.
pub fn coded(code: &'static str, found: impl fmt::Display) -> String {
    format!("[{code}] {found}")
}

/// Parses `bytes` as one document of type `T`.
pub fn read_document<T: DeserializeOwned + JsonSchema>(bytes: &[u8]) -> Result<T, ValidationIssue> {
    let value = parse_json(bytes)?;
    from_value::<T>(&value)
}

/// Deserialises an already parsed JSON value into `T`.
pub fn from_value<T: DeserializeOwned + JsonSchema>(value: &Value) -> Result<T, ValidationIssue> {
    let schema = serde_json::to_value(schemars::schema_for!(T)).unwrap_or_default();
    if let Some(steps) = misplaced_array(&schema, value) {
        return Err(translate("invalid type: sequence", steps, value, &schema));
    }
    serde_path_to_error::deserialize(value).map_err(|e| {
        let steps = steps(e.path());
        translate(&e.inner().to_string(), steps, value, &schema)
    })
}

/// The text as one JSON value: a syntax error, text after the value, a key given twice or a
/// control character in a string is an issue (`malformed_json`, `duplicate_field` or
/// `control_character` at its path).
pub fn parse_json(bytes: &[u8]) -> Result<Value, ValidationIssue> {
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let Strict(value) = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let steps = steps(e.path());
        let inner = e.inner();
        if inner.is_data() {
            // Only a repeated key: the strict visitor's own error.
            translate(&inner.to_string(), steps, &Value::Null, &Value::Null)
        } else {
            malformed(&steps, inner)
        }
    })?;
    de.end().map_err(|e| malformed(&[], &e))?;
    if let Some(issue) = super::control_chars::control_character_issue(&value) {
        return Err(issue);
    }
    Ok(value)
}

fn malformed(steps: &[Step], e: &serde_json::Error) -> ValidationIssue {
    let full = e.to_string();
    let position = format!(" at line {} column {}", e.line(), e.column());
    let message = full.strip_suffix(&position).unwrap_or(&full);
    let words = match message {
        "trailing characters" => "text after the end of the JSON document",
        "EOF while parsing a value" if e.line() == 1 && e.column() == 0 => "an empty document",
        m if m.starts_with("EOF while parsing") => "the end of the text inside an unfinished value",
        "expected value" => "a character that cannot start a JSON value",
        "expected ident" => "a misspelt true, false or null",
        "expected `:`" => "an object key without `:` after it",
        "expected `,` or `]`" => "an array element without `,` or `]` after it",
        "expected `,` or `}`" => "an object member without `,` or `}` after it",
        "expected `\"`" => "an object key that does not start with `\"`",
        "trailing comma" => "a comma before a closing bracket",
        "key must be a string" => "an object key that is not a string",
        "invalid number" => "a malformed number",
        "number out of range" => "a number beyond the double-precision range (±1.8e308)",
        "recursion limit exceeded" => "values nested more than 128 levels deep",
        "invalid escape" => "an invalid escape sequence in a string",
        "invalid unicode code point"
        | "lone leading surrogate in hex escape"
        | "unexpected end of hex escape" => "an invalid \\u escape or UTF-8 byte in a string",
        m if m.starts_with("control character") => "a control character inside a string",
        m => m,
    };
    ValidationIssue {
        path: path_text(steps),
        code: MALFORMED_JSON,
        expected: "a single JSON document (RFC 8259) and nothing after it".into(),
        found: format!("{words} at line {}, column {}", e.line(), e.column()),
    }
}

fn steps(path: &serde_path_to_error::Path) -> Vec<Step> {
    use serde_path_to_error::Segment;
    path.iter()
        .filter_map(|s| match s {
            Segment::Seq { index } => Some(Step::Index(*index)),
            Segment::Map { key } => Some(Step::Key(key.clone())),
            Segment::Enum { .. } | Segment::Unknown => None,
        })
        .collect()
}

/// The text between the first pair of backticks.
fn ticked(s: &str) -> Option<&str> {
    let start = s.find('`')? + 1;
    let len = s[start..].find('`')?;
    Some(&s[start..start + len])
}

fn push_key(steps: &mut Vec<Step>, key: &str) {
    if !matches!(steps.last(), Some(Step::Key(k)) if k == key) {
        steps.push(Step::Key(key.to_string()));
    }
}

/// One serde error message at `steps` of `root` as an issue worded from `schema`.
fn translate(message: &str, mut steps: Vec<Step>, root: &Value, schema: &Value) -> ValidationIssue {
    let instance = |steps: &[Step]| -> Option<Value> { instance_at(root, steps).cloned() };
    let expected_here = |steps: &[Step]| -> Option<String> { expected_at(schema, root, steps) };
    let (code, expected, found): (&'static str, Option<String>, String) = if let Some(rest) =
        message.strip_prefix("missing field ")
    {
        push_key(&mut steps, ticked(rest).unwrap_or(rest));
        let e = expected_here(&steps);
        ("missing_field", e, "nothing: the field is required".into())
    } else if let Some(rest) = message.strip_prefix("unknown field ") {
        let name = ticked(rest).unwrap_or(rest).to_string();
        let parent: Vec<Step> = match steps.last() {
            Some(Step::Key(k)) if *k == name => steps[..steps.len() - 1].to_vec(),
            _ => steps.clone(),
        };
        push_key(&mut steps, &name);
        let fields = schema_at(schema, root, &parent)
            .map(|s| field_names(schema, s, instance_at(root, &parent)))
            .unwrap_or_default();
        let e = (!fields.is_empty()).then(|| format!("one of the fields {}", fields.join(", ")));
        (
            "unknown_field",
            e,
            format!("a field \"{name}\" that the format does not have"),
        )
    } else if let Some(rest) = message.strip_prefix("duplicate field ") {
        let name = ticked(rest).unwrap_or(rest).to_string();
        push_key(&mut steps, &name);
        (
            "duplicate_field",
            Some("each field at most once".into()),
            format!("\"{name}\" given twice"),
        )
    } else if let Some(rest) = message.strip_prefix("invalid length ") {
        // A length error the crate raises itself names its field first: "`components`: …".
        if let Some(expected) = rest.split_once(", expected ").map(|p| p.1)
            && expected.starts_with('`')
            && let Some(field) = ticked(expected)
        {
            push_key(&mut steps, field);
        }
        let e = expected_here(&steps);
        // A struct read from an array reports a length: for the user it is the wrong type.
        let array = schema_at(schema, root, &steps).is_some_and(takes_array);
        let code = if array { "wrong_length" } else { "wrong_type" };
        (code, e, describe_value(instance(&steps).as_ref()))
    } else if let Some(rest) = message.strip_prefix("unknown variant ") {
        // An internally tagged enum names its object: the tag is the field with the value.
        if let (Some(variant), Some(Value::Object(o))) = (ticked(rest), instance_at(root, &steps))
            && let Some((tag, _)) = o.iter().find(|(_, v)| v.as_str() == Some(variant))
        {
            let tag = tag.clone();
            push_key(&mut steps, &tag);
        }
        let e = expected_here(&steps);
        (
            "unknown_variant",
            e,
            describe_value(instance(&steps).as_ref()),
        )
    } else if message.starts_with("invalid type: ")
        || message.starts_with("data did not match any variant")
    {
        let e = expected_here(&steps);
        ("wrong_type", e, describe_value(instance(&steps).as_ref()))
    } else if message.starts_with("invalid value: ") {
        let e = expected_here(&steps);
        (
            "invalid_value",
            e,
            describe_value(instance(&steps).as_ref()),
        )
    } else if let Some((code, found)) = message
        .strip_prefix('[')
        .and_then(|m| m.split_once("] "))
        .and_then(|(c, f)| CODES.iter().find(|k| **k == c).map(|k| (*k, f)))
    {
        (code, expected_here(&steps), found.to_string())
    } else {
        ("invalid_value", expected_here(&steps), message.to_string())
    };
    ValidationIssue {
        path: path_text(&steps),
        code,
        expected: expected.unwrap_or_else(|| "a value of the documented format".into()),
        found,
    }
}

fn takes_array(schema: &Value) -> bool {
    match schema.get("type") {
        Some(Value::String(t)) => t == "array",
        Some(Value::Array(a)) => a.iter().any(|t| t == "array"),
        _ => schema.get("items").is_some() || schema.get("prefixItems").is_some(),
    }
}

fn instance_at<'a>(root: &'a Value, steps: &[Step]) -> Option<&'a Value> {
    steps.iter().try_fold(root, |v, s| match s {
        Step::Key(k) => v.get(k),
        Step::Index(i) => v.get(i),
    })
}

/// A JSON value parsed with every object key given once.
struct Strict(Value);

impl<'de> Deserialize<'de> for Strict {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(StrictVisitor).map(Strict)
    }
}

struct StrictVisitor;

impl<'de> Visitor<'de> for StrictVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(Strict(v)) = seq.next_element()? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let Strict(v) = map.next_value()?;
            if out.contains_key(&key) {
                return Err(de::Error::custom(format_args!("duplicate field `{key}`")));
            }
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(dead_code)]
    #[derive(Debug, Deserialize, JsonSchema)]
    #[serde(deny_unknown_fields)]
    struct Point {
        /// Position [m].
        #[schemars(inner(range(min = -10.0, max = 10.0)))]
        xyz: [f64; 3],
        /// Mass [kg].
        #[schemars(extend("exclusiveMinimum" = 0))]
        mass: f64,
        #[serde(default)]
        side: Option<Side>,
    }

    #[allow(dead_code)]
    #[derive(Debug, Deserialize, JsonSchema)]
    #[serde(rename_all = "snake_case")]
    enum Side {
        Left,
        Right,
    }

    fn issue(text: &str) -> ValidationIssue {
        read_document::<Point>(text.as_bytes()).expect_err("an invalid document")
    }

    #[test]
    fn issues_are_worded_from_the_schema_not_from_serde() {
        let i = issue(r#"{"xyz": [0, 0], "mass": 1}"#);
        assert_eq!((i.path.as_str(), i.code), ("$.xyz", "wrong_length"));
        assert_eq!(
            i.expected,
            "an array of 3 items, each a number in [-10, 10] [m]"
        );
        assert_eq!(i.found, "an array of 2 items");
        let i = issue(r#"{"xyz": [0, 0, 0, 0], "mass": 1}"#);
        assert_eq!((i.path.as_str(), i.code), ("$.xyz", "wrong_length"));
        let i = issue(r#"{"xyz": [0, "a", 0], "mass": 1}"#);
        assert_eq!((i.path.as_str(), i.code), ("$.xyz[1]", "wrong_type"));
        assert_eq!(i.found, "\"a\" (a string)");
        let i = issue(r#"{"xyz": [0, 0, 0]}"#);
        assert_eq!((i.path.as_str(), i.code), ("$.mass", "missing_field"));
        assert_eq!(i.expected, "a number > 0 [kg]");
        // serde would read the struct from an array of its fields; the format does not.
        let i = issue(r#"[[0, 0, 0], 1]"#);
        assert_eq!((i.path.as_str(), i.code), ("$", "wrong_type"));
        let i = issue(r#"{"xyz": [0, 0, 0], "mass": 1, "colour": 2}"#);
        assert_eq!((i.path.as_str(), i.code), ("$.colour", "unknown_field"));
        assert_eq!(i.expected, "one of the fields mass, side, xyz");
        let i = issue(r#"{"xyz": [0, 0, 0], "mass": 1, "side": "up"}"#);
        assert_eq!((i.path.as_str(), i.code), ("$.side", "unknown_variant"));
        assert_eq!(i.expected, "one of \"left\", \"right\" or null");
        let i = issue(r#"{"xyz": [0, 0, 0], "mass": 1, "mass": 2}"#);
        assert_eq!((i.path.as_str(), i.code), ("$.mass", "duplicate_field"));
        for words in [&i.expected, &i.found] {
            assert!(
                !words.contains("f64") && !words.contains("struct"),
                "{words}"
            );
        }
    }

    #[test]
    fn text_that_is_not_one_json_document_is_malformed() {
        for (text, found) in [
            (
                r#"{"mass": 1} x"#,
                "text after the end of the JSON document at line 1, column 13",
            ),
            (
                r#"{"mass": 1}{}"#,
                "text after the end of the JSON document at line 1, column 12",
            ),
            ("", "an empty document at line 1, column 0"),
            (
                "{\"mass\": 1,",
                "the end of the text inside an unfinished value at line 1, column 11",
            ),
        ] {
            let i = issue(text);
            assert_eq!(
                (i.code, i.found.as_str()),
                (MALFORMED_JSON, found),
                "{text}"
            );
        }
        // A missing comma after the second element: in the array, found where it stopped.
        let i = issue(r#"{"xyz": [1, 2 3]}"#);
        assert_eq!((i.path.as_str(), i.code), ("$.xyz", MALFORMED_JSON));
        assert!(i.found.ends_with("line 1, column 15"), "{}", i.found);
    }
}
