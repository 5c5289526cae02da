//! The binary's output edge cases (issue 19 I): a reader that closes the pipe early
//! (`flexloads generate gbj | head`) and a plotted station the model does not have.

use std::io::Read;
use std::process::{Command, Stdio};

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexloads"))
        .args(["generate", "gbj"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs flexloads");
    let mut first = [0u8; 64];
    child
        .stdout
        .take()
        .expect("stdout")
        .read_exact(&mut first)
        .expect("the first bytes");
    // The reader is dropped here: every further write meets a closed pipe.
    let out = child.wait_with_output().expect("exits");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    assert!(out.status.success(), "{:?}", out.status);
    assert!(String::from_utf8_lossy(&first).contains("flexloads/stick-model/1"));
}

#[test]
fn an_unknown_plot_station_is_refused_naming_the_model_stations() {
    let dir = std::env::temp_dir().join(format!("flexloads-station-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut request: serde_json::Value =
        serde_json::from_str(include_str!("../examples/gbj-paper-gust.json")).expect("JSON");
    request["model"] = serde_json::json!(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/gbj.json"));
    let file = dir.join("request.json");
    std::fs::write(&file, request.to_string()).expect("write");
    let svg = dir.join("chart.svg");
    let out = Command::new(env!("CARGO_BIN_EXE_flexloads"))
        .args([
            "run",
            &file.to_string_lossy(),
            "--plot",
            &svg.to_string_lossy(),
            "--station",
            "nope",
        ])
        .output()
        .expect("runs flexloads");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("\"nope\""), "{stderr}");
    assert!(stderr.contains("wing_root_right"), "{stderr}");
    assert!(!svg.exists(), "an empty chart was written");
    assert!(out.stdout.is_empty(), "the analysis ran");
    let _ = std::fs::remove_dir_all(&dir);
}
