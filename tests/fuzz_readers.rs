//! Fuzzing the readers the service exposes (issue 19, deliverable 1): valid documents — a stick
//! model, an analysis request, a study and a Nastran deck with its mapping — corrupted at
//! random (bytes flipped, cut or inserted; JSON values replaced by extremes, control
//! characters, deep or long values; entries repeated; keys dropped), then read, validated and
//! planned exactly as `POST /v1/models`, `/v1/analyses`, `/v1/studies` and a Nastran upload do.
//! Every case must end in a value or in issues with a JSON path and a code — never a panic,
//! never a NaN in an accepted summary — within a bound per case.
//!
//! Cases per reader: `FLEXLOADS_FUZZ_CASES` (default 48, about 40 s for all four on 2 cores;
//! `FLEXLOADS_FUZZ_CASES=5000` for a long run). The per-case bound (20 s) is generous by
//! design, a hang detector and not a benchmark: the slowest accepted corruption (a study
//! planned at its limits) takes about a second.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::{Duration, Instant};

use flexloads::jobs::{
    SubmissionError, SubmissionLimits, analysis_runs, read_analysis, read_study, study_runs,
    validate_upload,
};
use flexloads::model::nastran::stick::{ImportOptions, import_stick_model};
use flexloads::model::nastran::{ReadOptions, read_bulk_str};
use flexloads::model::{StickModel, from_value, parse_json};
use flexloads::reference::gbj;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use serde_json::{Value, json};

/// A hang detector: no case of any reader may take longer.
const CASE_BOUND: Duration = Duration::from_secs(20);

fn cases() -> u32 {
    std::env::var("FLEXLOADS_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(48)
}

fn runner() -> TestRunner {
    TestRunner::new(Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    })
}

/// One corruption of a document.
#[derive(Debug, Clone)]
enum Corruption {
    /// Replace the value at the `n`-th node (pre-order) with a hostile one.
    Replace(usize, Value),
    /// Repeat the `n`-th array's first element `k` times.
    Repeat(usize, usize),
    /// Drop the `n`-th object's first key.
    DropKey(usize),
    /// Flip a bit of the text at a fraction of its length.
    FlipBit(f64, u8),
    /// Cut the text at a fraction of its length.
    Truncate(f64),
    /// Insert bytes at a fraction of its length.
    Insert(f64, Vec<u8>),
}

fn hostile_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(json!(5e-324)),
        Just(json!(-1e308)),
        Just(json!(1e308)),
        Just(json!(0)),
        Just(json!(-1)),
        Just(json!(u64::MAX)),
        Just(json!(i64::MIN)),
        Just(json!(null)),
        Just(json!(true)),
        Just(json!("")),
        Just(json!("a\u{0}b")),
        Just(json!("tab\there")),
        Just(json!("x".repeat(10_000))),
        Just(json!([])),
        Just(json!({})),
        Just(json!([[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]])),
        any::<f64>()
            .prop_filter("finite", |x| x.is_finite())
            .prop_map(|x| json!(x)),
        "[a-z_]{0,12}".prop_map(Value::String),
    ]
}

fn corruption() -> impl Strategy<Value = Corruption> {
    prop_oneof![
        4 => (any::<usize>(), hostile_value()).prop_map(|(n, v)| Corruption::Replace(n, v)),
        1 => (any::<usize>(), 1usize..200).prop_map(|(n, k)| Corruption::Repeat(n, k)),
        1 => any::<usize>().prop_map(Corruption::DropKey),
        1 => (0.0..1.0f64, 0u8..8).prop_map(|(f, b)| Corruption::FlipBit(f, b)),
        1 => (0.0..1.0f64).prop_map(Corruption::Truncate),
        1 => (0.0..1.0f64, proptest::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(f, b)| Corruption::Insert(f, b)),
    ]
}

/// The `n`-th node (pre-order, modulo the node count) of `v` matching `kind`.
fn nth_node<'a>(
    v: &'a mut Value,
    n: usize,
    kind: &dyn Fn(&Value) -> bool,
) -> Option<&'a mut Value> {
    fn count(v: &Value, kind: &dyn Fn(&Value) -> bool) -> usize {
        let own = usize::from(kind(v));
        own + match v {
            Value::Array(a) => a.iter().map(|x| count(x, kind)).sum(),
            Value::Object(o) => o.values().map(|x| count(x, kind)).sum(),
            _ => 0,
        }
    }
    fn find<'a>(
        v: &'a mut Value,
        n: &mut usize,
        kind: &dyn Fn(&Value) -> bool,
    ) -> Option<&'a mut Value> {
        if kind(v) {
            if *n == 0 {
                return Some(v);
            }
            *n -= 1;
        }
        match v {
            Value::Array(a) => a.iter_mut().find_map(|x| find(x, n, kind)),
            Value::Object(o) => o.values_mut().find_map(|x| find(x, n, kind)),
            _ => None,
        }
    }
    let total = count(v, kind);
    if total == 0 {
        return None;
    }
    let mut k = n % total;
    find(v, &mut k, kind)
}

fn at(text: &[u8], fraction: f64) -> usize {
    ((text.len() as f64 * fraction) as usize).min(text.len())
}

/// The corrupted text of `seed`.
fn corrupt(seed: &Value, c: &Corruption) -> Vec<u8> {
    let mut v = seed.clone();
    match c {
        Corruption::Replace(n, new) => {
            if let Some(node) = nth_node(&mut v, *n, &|_| true) {
                *node = new.clone();
            }
        }
        Corruption::Repeat(n, k) => {
            let non_empty = |x: &Value| x.as_array().is_some_and(|a| !a.is_empty());
            if let Some(Value::Array(a)) = nth_node(&mut v, *n, &non_empty) {
                let first = a[0].clone();
                a.extend(std::iter::repeat_n(first, *k));
            }
        }
        Corruption::DropKey(n) => {
            let non_empty = |x: &Value| x.as_object().is_some_and(|o| !o.is_empty());
            if let Some(Value::Object(o)) = nth_node(&mut v, *n, &non_empty)
                && let Some(key) = o.keys().next().cloned()
            {
                o.remove(&key);
            }
        }
        _ => {}
    }
    let mut text = serde_json::to_vec(&v).expect("serialises");
    match c {
        Corruption::FlipBit(f, bit) => {
            let i = at(&text, *f).min(text.len().saturating_sub(1));
            if let Some(b) = text.get_mut(i) {
                *b ^= 1 << bit;
            }
        }
        Corruption::Truncate(f) => text.truncate(at(&text, *f)),
        Corruption::Insert(f, bytes) => {
            let i = at(&text, *f);
            text.splice(i..i, bytes.iter().copied());
        }
        _ => {}
    }
    text
}

/// Runs `f` on its own, failing on a panic or on taking longer than [`CASE_BOUND`].
fn bounded<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|_| panic!("{what}: panicked"));
    let took = start.elapsed();
    assert!(took < CASE_BOUND, "{what}: took {took:?}");
    out
}

/// A refusal must locate every issue and code it.
fn check_refusal(e: &SubmissionError) {
    let issues = e.issues();
    assert!(!issues.is_empty(), "{e}: no issues");
    for i in issues {
        assert!(i.path.starts_with('$'), "{i}: path");
        assert!(!i.code.is_empty(), "{i}: code");
        assert!(!i.path.contains('\u{0}'), "{i}: NUL in the path");
    }
}

fn limits() -> SubmissionLimits {
    SubmissionLimits::default()
}

fn all_finite(v: &Value) -> bool {
    match v {
        Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        Value::Array(a) => a.iter().all(all_finite),
        Value::Object(o) => o.values().all(all_finite),
        _ => true,
    }
}

fn model_upload(bytes: &[u8]) -> Result<(), SubmissionError> {
    let value = parse_json(bytes).map_err(SubmissionError::Document)?;
    let model: StickModel = from_value(&value).map_err(SubmissionError::Document)?;
    let (_, summary) = validate_upload(model, &limits())?;
    let summary = serde_json::to_value(&summary).expect("summary serialises");
    // serde_json writes a NaN as null: an accepted summary has numbers only.
    assert!(all_finite(&summary), "non-finite number in {summary}");
    Ok(())
}

#[test]
fn corrupted_stick_models_are_refused_with_paths_or_accepted_finite() {
    let seed = serde_json::to_value(gbj(1)).expect("GBJ");
    let (accepted, refused) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    runner()
        .run(&corruption(), |c| {
            let text = corrupt(&seed, &c);
            match bounded("model", || model_upload(&text)) {
                Ok(()) => accepted.set(accepted.get() + 1),
                Err(e) => {
                    check_refusal(&e);
                    refused.set(refused.get() + 1);
                }
            }
            Ok(())
        })
        .unwrap();
    let (accepted, refused) = (accepted.get(), refused.get());
    println!("stick models: {accepted} accepted, {refused} refused");
    assert!(
        refused > 0,
        "no corruption was refused: the fuzzer does not bite"
    );
}

#[test]
fn corrupted_analysis_requests_are_refused_with_paths_or_planned() {
    let seed: Value = serde_json::from_str(include_str!("../examples/gbj-paper-gust.json"))
        .expect("example request");
    let mut seed = seed;
    // The request inline, as a client without an uploaded model sends it.
    seed["model"] = serde_json::to_value(gbj(1)).expect("GBJ");
    runner()
        .run(&corruption(), |c| {
            let text = corrupt(&seed, &c);
            bounded("analysis", || match read_analysis(&text) {
                Ok(request) => {
                    if let Err(e) = analysis_runs(&request, "0123", &limits()) {
                        check_refusal(&e);
                    }
                }
                Err(e) => check_refusal(&e),
            });
            Ok(())
        })
        .unwrap();
}

#[test]
fn corrupted_studies_are_refused_with_paths_or_planned_within_the_limits() {
    let baseline = gbj(1);
    let seed = json!({
        "schema": "flexloads/study/1",
        "model": "m_baseline",
        "parameters": [
            { "parameter": "wing_stiffness", "baseline": 1.0, "lower": 0.8, "upper": 1.0,
              "step": 0.1, "scheme": "backward" },
            { "name": "tail_x", "unit": "m", "baseline": 0.0, "lower": -0.5, "upper": 0.5,
              "step": 0.5, "scheme": "central",
              "deltas": [ { "kind": "translate", "components": ["htp_right", "htp_left"], "offset": [{ "a": 0, "b": 1 }, 0, 0] } ] }
        ],
        "flight": { "density": 1.225, "airspeed": 140.0 },
        "gusts": [ { "u_ds": 24.05, "gradient": 15.24, "front_x": -10.0 } ],
        "options": { "step": 0.005, "duration": 1.0 }
    });
    read_study(&serde_json::to_vec(&seed).unwrap()).expect("the seed study is valid");
    runner()
        .run(&corruption(), |c| {
            let text = corrupt(&seed, &c);
            bounded("study", || match read_study(&text) {
                Ok(study) => match study_runs(&study, &baseline, &limits()) {
                    Ok(planned) => assert!(planned.runs.len() <= limits().max_study_runs),
                    Err(e) => check_refusal(&e),
                },
                Err(e) => check_refusal(&e),
            });
            Ok(())
        })
        .unwrap();
}

#[test]
fn corrupted_nastran_decks_are_refused_with_file_and_line_or_imported() {
    let exported = flexloads::model::nastran::export_stick_model(&gbj(1)).expect("export");
    let deck = exported.bulk;
    let mapping = exported.mapping;
    let lines = deck.lines().count();
    let strategy = prop_oneof![
        (0.0..1.0f64, 0u8..7).prop_map(|(f, b)| Corruption::FlipBit(f, b)),
        (0.0..1.0f64).prop_map(Corruption::Truncate),
        (
            0.0..1.0f64,
            proptest::collection::vec(
                prop_oneof![
                    Just(b' '),
                    Just(b'\n'),
                    Just(b'*'),
                    Just(b'+'),
                    Just(b','),
                    Just(b'-'),
                    Just(b'9'),
                    Just(b'.'),
                    Just(b'E'),
                    Just(0u8)
                ],
                1..24
            )
        )
            .prop_map(|(f, b)| Corruption::Insert(f, b)),
    ];
    runner()
        .run(&strategy, |c| {
            let mut text = deck.clone().into_bytes();
            match &c {
                Corruption::FlipBit(f, bit) => {
                    let i = at(&text, *f).min(text.len() - 1);
                    text[i] ^= 1 << bit;
                }
                Corruption::Truncate(f) => text.truncate(at(&text, *f)),
                Corruption::Insert(f, bytes) => {
                    let i = at(&text, *f);
                    text.splice(i..i, bytes.iter().copied());
                }
                _ => unreachable!(),
            }
            let text = String::from_utf8_lossy(&text).into_owned();
            bounded("nastran", || {
                match read_bulk_str(&text, "gbj.bdf", &ReadOptions::default()) {
                    Ok(d) => {
                        let options = ImportOptions {
                            name: None,
                            components: Some(mapping.clone()),
                        };
                        match import_stick_model(&d, &options) {
                            Ok(imported) => {
                                if let Err(e) = imported.model.validate() {
                                    assert!(!e.issues().is_empty());
                                }
                            }
                            Err(e) => assert!(!e.to_string().is_empty()),
                        }
                    }
                    Err(e) => {
                        let message = e.to_string();
                        assert!(
                            message.contains("gbj.bdf") || lines == 0,
                            "no file named: {message}"
                        );
                    }
                }
            });
            Ok(())
        })
        .unwrap();
}
