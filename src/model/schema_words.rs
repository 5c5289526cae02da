//! What a JSON Schema of the crate's formats (as schemars generates them) expects at a JSON
//! path, in words — "a number > 0 [m/s]", "one of \"linear\", \"nonlinear\", \"both\"", "an
//! array of 3 items, each a number" — and what a document has there, so that an issue about a
//! document that does not fit its format says what the printed schema says.

use serde_json::Value;

/// One step of a JSON path: an object key or an array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Step {
    Key(String),
    Index(usize),
}

/// The subschema that applies at `steps` of the document `instance` (alternatives are chosen
/// by the document's content on the way down); `None` where the schema says nothing.
pub fn schema_at<'a>(root: &'a Value, instance: &Value, steps: &[Step]) -> Option<&'a Value> {
    let mut schema = resolve(root, root);
    let mut here = Some(instance);
    for step in steps {
        schema = branch(root, schema, here, Some(step));
        let next = match step {
            Step::Key(k) => schema
                .get("properties")
                .and_then(|p| p.get(k))
                .or_else(|| schema.get("additionalProperties").filter(|a| a.is_object()))
                // A map with integer keys (schemars: one pattern for the keys).
                .or_else(|| {
                    schema
                        .get("patternProperties")
                        .and_then(Value::as_object)
                        .and_then(|p| p.values().next())
                }),
            Step::Index(i) => schema
                .get("prefixItems")
                .and_then(|p| p.get(*i))
                .or_else(|| schema.get("items").filter(|a| a.is_object())),
        }?;
        schema = resolve(root, next);
        here = here.and_then(|v| match step {
            Step::Key(k) => v.get(k),
            Step::Index(i) => v.get(*i),
        });
    }
    Some(schema)
}

/// What the schema expects at `steps`, in words. A field that tells the alternatives of its
/// object apart (a `kind` with a constant in each) expects any of their constants.
pub fn expected_at(root: &Value, instance: &Value, steps: &[Step]) -> Option<String> {
    if let Some((Step::Key(k), parent)) = steps.split_last()
        && let Some(p) = schema_at(root, instance, parent)
        && let Some(list) = alternatives(p)
    {
        let consts: Option<Vec<&Value>> = list
            .iter()
            .map(|b| {
                resolve(root, b)
                    .get("properties")
                    .and_then(|props| props.get(k))
                    .and_then(|f| f.get("const"))
            })
            .collect();
        if let Some(c) = consts {
            let mut unique: Vec<&Value> = Vec::new();
            for v in c {
                if !unique.contains(&v) {
                    unique.push(v);
                }
            }
            return Some(one_of(&unique));
        }
    }
    schema_at(root, instance, steps).map(|s| describe_schema(root, s))
}

/// Follows `$ref`s within the root document (`#/$defs/…`).
fn resolve<'a>(root: &'a Value, mut schema: &'a Value) -> &'a Value {
    for _ in 0..32 {
        let Some(r) = schema.get("$ref").and_then(Value::as_str) else {
            break;
        };
        let Some(target) = r
            .strip_prefix('#')
            .and_then(|pointer| root.pointer(pointer))
        else {
            break;
        };
        schema = target;
    }
    schema
}

fn alternatives(schema: &Value) -> Option<&Vec<Value>> {
    schema
        .get("oneOf")
        .or_else(|| schema.get("anyOf"))
        .and_then(Value::as_array)
}

/// The alternative of a `oneOf`/`anyOf` that fits `instance` best (and can take `step`).
fn branch<'a>(
    root: &'a Value,
    mut schema: &'a Value,
    instance: Option<&Value>,
    step: Option<&Step>,
) -> &'a Value {
    for _ in 0..8 {
        let Some(list) = alternatives(schema) else {
            break;
        };
        let best = list
            .iter()
            .map(|b| resolve(root, b))
            .max_by_key(|b| fit(b, instance, step));
        match best {
            Some(b) => schema = b,
            None => break,
        }
    }
    schema
}

/// How well an alternative fits: its type, its constant fields, the keys it knows.
fn fit(schema: &Value, instance: Option<&Value>, step: Option<&Step>) -> i64 {
    let mut score = 0;
    let types = type_names(schema);
    let kind = instance.map(json_type);
    if let Some(k) = kind
        && (types.contains(&k) || (k == "integer" && types.contains(&"number")))
    {
        score += 100;
    }
    let properties = schema.get("properties").and_then(Value::as_object);
    if let (Some(p), Some(Step::Key(k))) = (properties, step)
        && p.contains_key(k)
    {
        score += 50;
    }
    if matches!(step, Some(Step::Index(_))) && types.contains(&"array") {
        score += 50;
    }
    if let (Some(p), Some(Value::Object(o))) = (properties, instance) {
        for (key, value) in o {
            match p.get(key).and_then(|s| s.get("const")) {
                Some(c) if c == value => score += 1000,
                Some(_) => score -= 1000,
                None if p.contains_key(key) => score += 1,
                None => score -= 1,
            }
        }
    }
    score
}

fn type_names(schema: &Value) -> Vec<&str> {
    match schema.get("type") {
        Some(Value::String(s)) => vec![s.as_str()],
        Some(Value::Array(a)) => a.iter().filter_map(Value::as_str).collect(),
        _ => Vec::new(),
    }
}

fn json_type(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "boolean",
        Value::Number(n) if n.is_f64() => "number",
        Value::Number(_) => "integer",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    }
}

/// The first place where `instance` has an array and the schema only takes an object: serde
/// reads a struct from an array of its fields in order, which the format does not allow.
pub fn misplaced_array(root: &Value, instance: &Value) -> Option<Vec<Step>> {
    let mut steps = Vec::new();
    array_under(root, root, instance, &mut steps).then_some(steps)
}

fn array_under(root: &Value, schema: &Value, v: &Value, steps: &mut Vec<Step>) -> bool {
    let schema = branch(root, resolve(root, schema), Some(v), None);
    let child = |key: Step, sub: Option<&Value>, x: &Value, steps: &mut Vec<Step>| {
        let Some(sub) = sub else { return false };
        steps.push(key);
        let found = array_under(root, sub, x, steps);
        if !found {
            steps.pop();
        }
        found
    };
    match v {
        Value::Array(a) => {
            let object_only = match schema.get("type") {
                Some(t) => t == "object",
                None => schema.get("properties").is_some(),
            };
            if object_only {
                return true;
            }
            a.iter().enumerate().any(|(i, x)| {
                let sub = schema
                    .get("prefixItems")
                    .and_then(|p| p.get(i))
                    .or_else(|| schema.get("items").filter(|s| s.is_object()));
                child(Step::Index(i), sub, x, steps)
            })
        }
        Value::Object(o) => o.iter().any(|(k, x)| {
            let sub = schema
                .get("properties")
                .and_then(|p| p.get(k))
                .or_else(|| schema.get("additionalProperties").filter(|s| s.is_object()));
            child(Step::Key(k.clone()), sub, x, steps)
        }),
        _ => false,
    }
}

/// The fields an object schema allows (for the alternative `instance` fits).
pub fn field_names(root: &Value, schema: &Value, instance: Option<&Value>) -> Vec<String> {
    let schema = branch(root, resolve(root, schema), instance, None);
    schema
        .get("properties")
        .and_then(Value::as_object)
        .map(|p| p.keys().cloned().collect())
        .unwrap_or_default()
}

/// A number as a person writes it: 0, 1.5, 100000, 1e-9.
fn number(v: &Value) -> String {
    match v.as_f64() {
        Some(x) if x.fract() == 0.0 && x.abs() < 1e15 => format!("{}", x as i64),
        Some(x) => format!("{x}"),
        None => v.to_string(),
    }
}

fn bounds(schema: &Value) -> String {
    let get = |k: &str| schema.get(k).filter(|v| v.is_number());
    let low = get("exclusiveMinimum")
        .map(|v| ('(', v))
        .or_else(|| get("minimum").map(|v| ('[', v)));
    let high = get("exclusiveMaximum")
        .map(|v| (')', v))
        .or_else(|| get("maximum").map(|v| (']', v)));
    match (low, high) {
        (Some((l, a)), Some((h, b))) => format!(" in {l}{}, {}{h}", number(a), number(b)),
        (Some(('(', a)), None) => format!(" > {}", number(a)),
        (Some((_, a)), None) => format!(" ≥ {}", number(a)),
        (None, Some((')', b))) => format!(" < {}", number(b)),
        (None, Some((_, b))) => format!(" ≤ {}", number(b)),
        (None, None) => String::new(),
    }
}

/// The unit of a field: the last `[…]` of its description without a comma (`[m/s]`).
fn unit(schema: &Value) -> Option<String> {
    let d = schema.get("description")?.as_str()?;
    let open = d.rfind('[')?;
    let close = open + d[open..].find(']')?;
    let inner = &d[open + 1..close];
    (!inner.contains(',') && !inner.is_empty() && inner.chars().count() <= 24)
        .then(|| format!("[{inner}]"))
}

fn one_of(values: &[&Value]) -> String {
    let words: Vec<String> = values.iter().map(|v| v.to_string()).collect();
    match words.as_slice() {
        [one] => one.clone(),
        _ => format!("one of {}", words.join(", ")),
    }
}

/// The constants an enum-like schema allows, if it is one.
fn constants<'a>(root: &'a Value, schema: &'a Value) -> Option<Vec<&'a Value>> {
    let schema = resolve(root, schema);
    if let Some(c) = schema.get("const") {
        return Some(vec![c]);
    }
    if let Some(e) = schema.get("enum").and_then(Value::as_array) {
        return Some(e.iter().collect());
    }
    let list = alternatives(schema)?;
    let mut out = Vec::new();
    for b in list {
        out.extend(constants(root, b)?);
    }
    Some(out)
}

/// What `schema` (a subschema of `root`) expects, in words.
pub fn describe_schema(root: &Value, schema: &Value) -> String {
    describe(root, schema, 0)
}

fn describe(root: &Value, schema: &Value, depth: usize) -> String {
    let schema = resolve(root, schema);
    if depth > 6 {
        return "a value".into();
    }
    if let Some(values) = constants(root, schema) {
        let (null, rest): (Vec<&Value>, Vec<&Value>) =
            values.into_iter().partition(|v| v.is_null());
        let mut words = one_of(&rest);
        if !null.is_empty() {
            words.push_str(" or null");
        }
        return words;
    }
    if let Some(list) = alternatives(schema) {
        let mut parts: Vec<String> = Vec::new();
        for b in list {
            let d = describe(root, b, depth + 1);
            if !parts.contains(&d) {
                parts.push(d);
            }
        }
        // "null" last, as in "a number or null".
        parts.sort_by_key(|p| p == "null");
        return parts.join(" or ");
    }
    let mut parts: Vec<String> = Vec::new();
    let types = type_names(schema);
    for t in &types {
        let words = match *t {
            "number" => format!("a number{}", bounds(schema)),
            "integer" => format!("a whole number{}", bounds(schema)),
            "string" => string_words(schema),
            "boolean" => "true or false".into(),
            "null" => continue,
            "array" => array_words(root, schema, depth),
            "object" => object_words(schema),
            other => format!("a {other}"),
        };
        parts.push(words);
    }
    if parts.is_empty() {
        return if types.contains(&"null") {
            "null".into()
        } else {
            "a value".into()
        };
    }
    let mut words = parts.join(" or ");
    if types.iter().any(|t| *t == "number" || *t == "integer")
        && let Some(u) = unit(schema)
    {
        words = format!("{words} {u}");
    }
    if types.contains(&"null") {
        words.push_str(" or null");
    }
    words
}

fn string_words(schema: &Value) -> String {
    let min = schema.get("minLength").and_then(Value::as_u64);
    let max = schema.get("maxLength").and_then(Value::as_u64);
    let mut words = match (min, max) {
        (Some(a), Some(b)) => format!("a string of {a} to {b} characters"),
        (Some(a), None) if a > 0 => format!("a string of at least {a} character(s)"),
        (_, Some(b)) => format!("a string of at most {b} characters"),
        _ => "a string".into(),
    };
    if let Some(p) = schema.get("pattern").and_then(Value::as_str) {
        words.push_str(&format!(" matching {p}"));
    }
    words
}

fn array_words(root: &Value, schema: &Value, depth: usize) -> String {
    let min = schema.get("minItems").and_then(Value::as_u64);
    let max = schema.get("maxItems").and_then(Value::as_u64);
    let count = match (min, max) {
        (Some(a), Some(b)) if a == b => format!("{a} items"),
        (Some(a), Some(b)) => format!("{a} to {b} items"),
        (Some(a), None) if a > 0 => format!("at least {a} item(s)"),
        (_, Some(b)) => format!("at most {b} items"),
        _ => "items".into(),
    };
    let mut words = match schema.get("items").filter(|i| i.is_object()) {
        Some(items) => format!(
            "an array of {count}, each {}",
            describe(root, items, depth + 1)
        ),
        None => format!("an array of {count}"),
    };
    if let Some(u) = unit(schema) {
        words = format!("{words} {u}");
    }
    words
}

fn object_words(schema: &Value) -> String {
    let Some(p) = schema.get("properties").and_then(Value::as_object) else {
        return "an object".into();
    };
    let required: Vec<&str> = schema
        .get("required")
        .and_then(Value::as_array)
        .map(|r| r.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let names: Vec<&str> = p.keys().map(String::as_str).collect();
    let mut words = format!("an object with the fields {}", names.join(", "));
    if !required.is_empty() {
        words.push_str(&format!(" ({} required)", required.join(", ")));
    }
    words
}

/// What a document has at a place: `"forward" (a string)`, `-1`, `an array of 2 items`.
pub fn describe_value(v: Option<&Value>) -> String {
    match v {
        None => "nothing".into(),
        Some(Value::Null) => "null".into(),
        Some(Value::Bool(b)) => format!("{b} (true or false)"),
        Some(Value::Number(n)) => format!("{n} (a number)"),
        Some(Value::String(s)) => {
            let short: String = s.chars().take(60).collect();
            let more = if short.len() < s.len() { "…" } else { "" };
            format!("{} (a string)", Value::String(format!("{short}{more}")))
        }
        Some(Value::Array(a)) => match a.len() {
            1 => "an array of 1 item".into(),
            n => format!("an array of {n} items"),
        },
        Some(Value::Object(o)) if o.is_empty() => "an empty object".into(),
        Some(Value::Object(_)) => "an object".into(),
    }
}

/// `$.components[1].elements[0]`.
pub fn path_text(steps: &[Step]) -> String {
    let mut out = String::from("$");
    for s in steps {
        match s {
            Step::Key(k) => {
                out.push('.');
                out.push_str(k);
            }
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn schemas_are_worded_with_bounds_units_and_alternatives() {
        let root = json!({
            "$defs": { "Kind": { "type": "string", "enum": ["a", "b"] } },
            "type": "object",
            "properties": {
                "v": { "type": "number", "exclusiveMinimum": 0, "description": "Speed [m/s]." },
                "r": { "type": "number", "minimum": 0.0, "maximum": 1.0 },
                "k": { "$ref": "#/$defs/Kind" },
                "o": { "anyOf": [{ "$ref": "#/$defs/Kind" }, { "type": "null" }] },
                "m": { "anyOf": [{ "type": "string" }, { "type": "object", "properties": { "x": { "type": "integer", "minimum": 1 } } }] }
            }
        });
        let at = |doc: Value, path: &[Step]| {
            describe_schema(&root, schema_at(&root, &doc, path).expect("schema"))
        };
        let key = |k: &str| Step::Key(k.into());
        assert_eq!(at(json!({}), &[key("v")]), "a number > 0 [m/s]");
        assert_eq!(at(json!({}), &[key("r")]), "a number in [0, 1]");
        assert_eq!(at(json!({}), &[key("k")]), "one of \"a\", \"b\"");
        assert_eq!(at(json!({}), &[key("o")]), "one of \"a\", \"b\" or null");
        assert_eq!(
            at(json!({}), &[key("m")]),
            "a string or an object with the fields x"
        );
        assert_eq!(
            at(json!({"m": {"x": 0}}), &[key("m"), key("x")]),
            "a whole number ≥ 1"
        );
        assert_eq!(describe_value(Some(&json!("x"))), "\"x\" (a string)");
        assert_eq!(describe_value(Some(&json!([1, 2]))), "an array of 2 items");
    }
}
