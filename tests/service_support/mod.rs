//! Support for the service tests: the real `flexloads` binary started on a loopback port, a
//! fresh PostgreSQL database per test, an HTTP client that records every exchange, and the
//! check of every recorded response against `api/openapi.yaml`.
#![allow(dead_code)]

pub mod faults;
pub mod proxy;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use serde_json::Value;

pub const BIN: &str = env!("CARGO_BIN_EXE_flexloads");
pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// PostgreSQL server the tests create their databases on (CI starts the local one).
pub fn postgres_admin_url() -> String {
    std::env::var("FLEXLOADS_TEST_POSTGRES")
        .unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432/postgres".into())
}

fn unique(prefix: &str) -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    format!("{prefix}_{}_{}", std::process::id(), nanos % 1_000_000_000)
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("runtime")
}

/// A new, empty PostgreSQL database; its URL.
pub fn fresh_postgres() -> String {
    let admin = postgres_admin_url();
    let name = unique("flexloads_test");
    let rt = runtime();
    rt.block_on(async {
        sqlx::any::install_default_drivers();
        let pool = sqlx::AnyPool::connect(&admin).await.unwrap_or_else(|e| {
            panic!("PostgreSQL at {admin} is needed by this test (start it, or set FLEXLOADS_TEST_POSTGRES): {e}")
        });
        sqlx::query(&format!("CREATE DATABASE {name}"))
            .execute(&pool)
            .await
            .expect("create database");
        pool.close().await;
    });
    let base = admin
        .rsplit_once('/')
        .map_or(admin.as_str(), |(b, _)| b)
        .to_string();
    format!("{base}/{name}")
}

/// A SQLite database file in a fresh temporary directory.
pub fn fresh_sqlite() -> String {
    let dir = std::env::temp_dir().join(unique("flexloads_sqlite"));
    std::fs::create_dir_all(&dir).expect("temp dir");
    format!("sqlite://{}?mode=rwc", dir.join("flexloads.db").display())
}

/// Runs `sql` on `url` and returns the rows as JSON-ish strings (for inspecting the store).
pub fn query_i64(url: &str, sql: &str) -> Vec<Vec<i64>> {
    let rt = runtime();
    rt.block_on(async {
        use sqlx::Row;
        sqlx::any::install_default_drivers();
        let pool = sqlx::AnyPool::connect(url).await.expect("connect");
        let rows = sqlx::query(sql).fetch_all(&pool).await.expect("query");
        let out = rows
            .iter()
            .map(|r| {
                (0..r.len())
                    .map(|i| r.try_get::<i64, _>(i).expect("i64"))
                    .collect()
            })
            .collect();
        pool.close().await;
        out
    })
}

/// A child process killed when dropped.
pub struct Process {
    pub child: Child,
    /// Everything the process printed to stdout after its start line.
    pub first_line: String,
}

impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts `flexloads ARGS` and waits for a stdout line containing `ready`.
pub fn spawn(args: &[&str], envs: &[(&str, &str)], ready: &str) -> Process {
    let mut cmd = Command::new(BIN);
    cmd.args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .env("RUST_LOG", "warn");
    for (k, v) in envs {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().expect("start flexloads");
    let stdout = child.stdout.take().expect("stdout");
    let (tx, rx) = std::sync::mpsc::channel();
    let ready = ready.to_string();
    std::thread::spawn(move || {
        let mut lines = BufReader::new(stdout).lines();
        while let Some(Ok(line)) = lines.next() {
            if line.contains(&ready) {
                let _ = tx.send(line);
                break;
            }
        }
        // Keep draining so the child never blocks on a full pipe.
        for _ in lines {}
    });
    let first_line = rx
        .recv_timeout(Duration::from_secs(60))
        .unwrap_or_else(|_| panic!("flexloads {args:?} did not print {:?}", "ready line"));
    Process { child, first_line }
}

/// `flexloads serve` on an OS-chosen loopback port.
pub fn serve(database_url: &str, extra: &[&str]) -> (Process, String) {
    let mut args = vec![
        "serve",
        "--bind",
        "127.0.0.1:0",
        "--database-url",
        database_url,
    ];
    args.extend_from_slice(extra);
    let p = spawn(&args, &[], "listening on");
    let url = p
        .first_line
        .rsplit(' ')
        .next()
        .expect("listening line")
        .to_string();
    (p, url)
}

/// One request and its answer.
#[derive(Debug, Clone)]
pub struct Exchange {
    pub method: String,
    pub path: String,
    pub status: u16,
    pub content_type: String,
    pub body: String,
}

/// An HTTP client recording every exchange.
pub struct Api {
    pub base: String,
    pub key: Option<String>,
    agent: ureq::Agent,
    pub log: Mutex<Vec<Exchange>>,
}

impl Api {
    pub fn new(base: &str, key: Option<&str>) -> Api {
        let agent: ureq::Agent = ureq::Agent::config_builder()
            .http_status_as_error(false)
            .timeout_global(Some(Duration::from_secs(120)))
            .build()
            .into();
        Api {
            base: base.to_string(),
            key: key.map(str::to_string),
            agent,
            log: Mutex::new(Vec::new()),
        }
    }

    /// Sends a request; `body` is sent as-is with `content_type` when given.
    pub fn raw(&self, method: &str, path: &str, body: Option<(&str, &[u8])>) -> (u16, String) {
        let url = format!("{}{path}", self.base);
        let auth = self.key.as_ref().map(|k| format!("Bearer {k}"));
        let result = match (method, body) {
            ("GET", _) => {
                let mut r = self.agent.get(&url);
                if let Some(a) = &auth {
                    r = r.header("Authorization", a);
                }
                r.call()
            }
            (_, b) => {
                let mut r = self.agent.post(&url);
                if let Some(a) = &auth {
                    r = r.header("Authorization", a);
                }
                match b {
                    Some((ct, bytes)) => {
                        if !ct.is_empty() {
                            r = r.header("Content-Type", ct);
                        }
                        r.send(bytes)
                    }
                    None => r.send_empty(),
                }
            }
        };
        let mut resp = result.unwrap_or_else(|e| panic!("{method} {path}: {e}"));
        let status = resp.status().as_u16();
        let content_type = resp
            .headers()
            .get("content-type")
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_string();
        let text = resp
            .body_mut()
            .with_config()
            .limit(200 * 1024 * 1024)
            .read_to_string()
            .unwrap_or_else(|e| panic!("{method} {path}: reading the body: {e}"));
        self.log.lock().expect("log").push(Exchange {
            method: method.to_string(),
            path: path.split('?').next().unwrap_or(path).to_string(),
            status,
            content_type,
            body: text.clone(),
        });
        (status, text)
    }

    pub fn get(&self, path: &str) -> (u16, Value) {
        let (s, t) = self.raw("GET", path, None);
        (s, serde_json::from_str(&t).unwrap_or(Value::String(t)))
    }

    pub fn post(&self, path: &str, body: &Value) -> (u16, Value) {
        let bytes = serde_json::to_vec(body).expect("json");
        self.post_bytes(path, &bytes)
    }

    pub fn post_bytes(&self, path: &str, bytes: &[u8]) -> (u16, Value) {
        let (s, t) = self.raw("POST", path, Some(("application/json", bytes)));
        (s, serde_json::from_str(&t).unwrap_or(Value::String(t)))
    }

    /// GET that must answer 200.
    pub fn ok(&self, path: &str) -> Value {
        let (s, v) = self.get(path);
        assert_eq!(s, 200, "GET {path}: {v}");
        v
    }

    /// Polls a study until it is no longer running.
    pub fn wait_study(&self, id: &str, limit: Duration) -> Value {
        let start = Instant::now();
        loop {
            let v = self.ok(&format!("/v1/studies/{id}"));
            if v["status"] != "running" {
                return v;
            }
            assert!(start.elapsed() < limit, "study {id} still running: {v}");
            std::thread::sleep(Duration::from_millis(500));
        }
    }

    /// Every recorded response conforms to the OpenAPI contract.
    pub fn check_conformance(&self) -> usize {
        let log = self.log.lock().expect("log");
        let spec = Contract::load();
        for e in log.iter() {
            spec.check(e);
        }
        log.len()
    }
}

/// `api/openapi.yaml` as JSON, with the schema files it refers to.
pub struct Contract {
    doc: Value,
    /// `$id` and contents of every `api/*.schema.json` the contract refers to.
    files: Vec<(String, Value)>,
}

impl Contract {
    pub fn load() -> Contract {
        let text =
            std::fs::read_to_string(format!("{ROOT}/api/openapi.yaml")).expect("openapi.yaml");
        let mut doc: Value = serde_norway::from_str(&text).expect("openapi.yaml parses as YAML");
        let mut files = Vec::new();
        refer_to_files(&mut doc, &mut files);
        Contract { doc, files }
    }

    /// The path template of the contract that `path` instantiates (most literal segments win).
    pub fn template(&self, path: &str) -> Option<String> {
        let segs: Vec<&str> = path.split('/').collect();
        let mut best: Option<(usize, String)> = None;
        for t in self.doc["paths"].as_object()?.keys() {
            let ts: Vec<&str> = t.split('/').collect();
            if ts.len() != segs.len() {
                continue;
            }
            let mut literal = 0;
            let fits = ts.iter().zip(&segs).all(|(a, b)| {
                if a.starts_with('{') {
                    true
                } else {
                    literal += 1;
                    a == b
                }
            });
            if fits && best.as_ref().is_none_or(|(n, _)| literal > *n) {
                best = Some((literal, t.clone()));
            }
        }
        best.map(|b| b.1)
    }

    /// Panics unless the exchange's status is documented for its operation and its JSON body
    /// validates against the documented schema.
    pub fn check(&self, e: &Exchange) {
        let Some(template) = self.template(&e.path) else {
            // Unknown routes must answer the JSON error shape with 404.
            assert_eq!(
                e.status, 404,
                "{} {} is not in the contract",
                e.method, e.path
            );
            self.validate(
                &serde_json::json!({"$ref": "#/components/schemas/Error"}),
                e,
            );
            return;
        };
        let op = &self.doc["paths"][&template][e.method.to_lowercase()];
        if op.is_null() {
            assert_eq!(
                e.status, 405,
                "{} {template} is not in the contract",
                e.method
            );
            self.validate(
                &serde_json::json!({"$ref": "#/components/schemas/Error"}),
                e,
            );
            return;
        }
        let mut response = op["responses"][e.status.to_string()].clone();
        assert!(
            !response.is_null(),
            "{} {template} answered {} which the contract does not document: {}",
            e.method,
            e.status,
            &e.body[..e.body.len().min(300)]
        );
        if let Some(r) = response["$ref"].as_str() {
            let name = r.rsplit('/').next().unwrap_or_default();
            response = self.doc["components"]["responses"][name].clone();
        }
        let content = &response["content"];
        let media = content
            .as_object()
            .and_then(|m| {
                m.keys()
                    .find(|k| e.content_type.starts_with(k.as_str()))
                    .cloned()
            })
            .unwrap_or_else(|| {
                panic!(
                    "{} {template} {}: content type {:?} not documented",
                    e.method, e.status, e.content_type
                )
            });
        if media == "application/json" {
            self.validate(&content[media]["schema"], e);
        }
    }

    fn validate(&self, schema: &Value, e: &Exchange) {
        let root = serde_json::json!({
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "components": self.doc["components"],
            "allOf": [schema],
        });
        let mut options = jsonschema::options();
        for (id, schema) in &self.files {
            let resource = jsonschema::Resource::from_contents(schema.clone()).expect("resource");
            options = options.with_resource(id.clone(), resource);
        }
        let validator = options.build(&root).expect("schema compiles");
        let body: Value = serde_json::from_str(&e.body)
            .unwrap_or_else(|_| panic!("{} {} {}: body is not JSON", e.method, e.path, e.status));
        let errors: Vec<String> = validator
            .iter_errors(&body)
            .map(|err| format!("{} at {}", err, err.instance_path))
            .take(5)
            .collect();
        assert!(
            errors.is_empty(),
            "{} {} {} does not conform to the contract: {errors:?}\nbody: {}",
            e.method,
            e.path,
            e.status,
            &e.body[..e.body.len().min(500)]
        );
    }
}

/// Points every `$ref` to a file beside `api/openapi.yaml` (`analysis.schema.json`) at that
/// file's `$id`, and collects the files, so one validator checks the whole contract.
fn refer_to_files(v: &mut Value, files: &mut Vec<(String, Value)>) {
    match v {
        Value::Object(o) => {
            let file = o
                .get("$ref")
                .and_then(Value::as_str)
                .filter(|r| !r.starts_with('#'))
                .map(str::to_string);
            if let Some(file) = file {
                let text = std::fs::read_to_string(format!("{ROOT}/api/{file}"))
                    .unwrap_or_else(|e| panic!("api/{file}: {e}"));
                let schema: Value = serde_json::from_str(&text).expect("schema JSON");
                let id = schema["$id"]
                    .as_str()
                    .expect("the schema has an $id")
                    .to_string();
                o.insert("$ref".into(), Value::String(id.clone()));
                if !files.iter().any(|(i, _)| *i == id) {
                    files.push((id, schema));
                }
            } else {
                o.values_mut().for_each(|c| refer_to_files(c, files));
            }
        }
        Value::Array(a) => a.iter_mut().for_each(|c| refer_to_files(c, files)),
        _ => {}
    }
}

/// The GBJ example and the paper study as JSON.
pub fn example(name: &str) -> Value {
    let text = std::fs::read_to_string(format!("{ROOT}/examples/{name}")).expect("example");
    serde_json::from_str(&text).expect("example JSON")
}

/// Reads the first server-sent event of `path` (with its HTTP head).
pub fn first_event(base: &str, path: &str) -> String {
    use std::io::{Read, Write};
    let addr = base.trim_start_matches("http://");
    let mut s = std::net::TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(30)))
        .expect("timeout");
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: {addr}\r\nAccept: text/event-stream\r\n\r\n"
    )
    .expect("write");
    let mut got = Vec::new();
    let mut buf = [0u8; 4096];
    loop {
        let n = s.read(&mut buf).expect("read");
        if n == 0 {
            break;
        }
        got.extend_from_slice(&buf[..n]);
        let text = String::from_utf8_lossy(&got);
        if let Some(i) = text.find("event:")
            && text[i..].contains("\n\n")
        {
            break;
        }
    }
    String::from_utf8_lossy(&got).into_owned()
}

/// A new API key of `tenant` (created with it), from `flexloads keys create`, with an optional
/// queue quota.
pub fn create_key(database_url: &str, tenant: &str, quota: Option<i64>) -> String {
    let mut args = vec![
        "keys".to_string(),
        "--database-url".into(),
        database_url.into(),
        "create".into(),
        "--tenant".into(),
        tenant.into(),
    ];
    if let Some(q) = quota {
        args.push("--max-queued-runs".into());
        args.push(q.to_string());
    }
    let out = Command::new(BIN).args(&args).output().expect("keys create");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("key JSON");
    v["key"].as_str().expect("key").to_string()
}
