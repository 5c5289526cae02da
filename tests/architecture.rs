//! The layering of ARCHITECTURE.md, checked on the source (issue 20): each layer imports only
//! the layers below it, and no two files of `src/` import each other, directly or round a
//! circle, and no function of `src/` is over [`MAX_FUNCTION_LINES`] lines unless a one-line
//! reason stands in [`LONG_FUNCTIONS`]. Test code (`#[cfg(test)]` modules, `*_tests.rs`) is
//! exempt.
//!
//! The file graph: a file depends on every file a `use` or an inline path names, `super::`,
//! `self::` and `crate::` paths resolved to the longest existing module file and, for an item a
//! `mod.rs` re-exports (`pub use sub::{Item}`), to the file that defines it. A parent `mod.rs`
//! is a re-export hub and is not an edge of its own children.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const SRC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/src");

/// The crate's layers, bottom to top, with the layers each may import (DESIGN §1).
const LAYERS: &[(&str, &[&str])] = &[
    ("kinematics", &[]),
    ("model", &[]),
    ("reference", &["model"]),
    ("structure", &["model", "kinematics"]),
    ("aero", &["model", "kinematics"]),
    ("analysis", &["model", "kinematics", "structure", "aero"]),
    (
        "study",
        &["model", "kinematics", "structure", "aero", "analysis"],
    ),
    ("store", &[]),
    (
        "jobs",
        &["model", "kinematics", "analysis", "study", "store"],
    ),
    (
        "api",
        &["model", "kinematics", "analysis", "study", "store", "jobs"],
    ),
    // Serves files only; the browser calls `/v1`.
    ("dashboard", &["api"]),
    // The binary: every layer through `flexloads::`, its own files through `crate::`.
    ("cli", &["cli"]),
];

/// A module path, e.g. `["aero", "strips"]`; the crate root is empty.
type ModPath = Vec<String>;

struct SourceFile {
    /// Non-test code with comments removed.
    code: String,
    /// A `mod.rs` or the crate root: its module is a directory.
    is_dir: bool,
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src readable") {
        let p = entry.expect("entry").path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The code of a file without its test module and line comments.
fn production_code(text: &str) -> String {
    let text = match text.find("#[cfg(test)]") {
        Some(i) => &text[..i],
        None => text,
    };
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn module_path(file: &Path) -> ModPath {
    let rel = file.strip_prefix(SRC).expect("under src");
    let mut parts: ModPath = rel
        .with_extension("")
        .iter()
        .map(|s| s.to_string_lossy().into_owned())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

fn read_sources() -> BTreeMap<ModPath, SourceFile> {
    let mut files = Vec::new();
    rust_files(Path::new(SRC), &mut files);
    let mut out = BTreeMap::new();
    for f in files {
        let name = f.file_name().expect("name").to_string_lossy().into_owned();
        if name.ends_with("_tests.rs") || name == "main.rs" {
            continue;
        }
        let text = std::fs::read_to_string(&f).expect("readable");
        out.insert(
            module_path(&f),
            SourceFile {
                code: production_code(&text),
                is_dir: matches!(name.as_str(), "mod.rs" | "lib.rs"),
            },
        );
    }
    out
}

/// The `use` trees of a file, each expanded into plain paths (`a::{b, c::d}` → `a::b`, `a::c::d`),
/// with whether the `use` is `pub`.
fn use_paths(code: &str) -> Vec<(bool, String)> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = find_use(rest) {
        let start = &rest[i..];
        let public = rest[..i].trim_end().ends_with("pub") || rest[..i].trim_end().ends_with(')');
        let body_start = start.find("use ").expect("found") + 4;
        let Some(end) = start.find(';') else { break };
        let tree: String = start[body_start..end]
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect();
        for p in expand(&tree) {
            out.push((public, p));
        }
        rest = &start[end + 1..];
    }
    out
}

/// Position of the next `use ` that starts a statement.
fn find_use(code: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(k) = code[from..].find("use ") {
        let at = from + k;
        let before = code[..at].chars().last();
        if before.is_none_or(|c| c.is_whitespace() || c == ';' || c == '{' || c == '}') {
            return Some(at);
        }
        from = at + 4;
    }
    None
}

fn expand(tree: &str) -> Vec<String> {
    let Some(open) = tree.find('{') else {
        return vec![tree.to_string()];
    };
    let prefix = &tree[..open];
    let close = tree.rfind('}').expect("balanced braces");
    let mut parts = Vec::new();
    let (mut depth, mut current) = (0, String::new());
    for c in tree[open + 1..close].chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(std::mem::take(&mut current));
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    parts.push(current);
    parts
        .iter()
        .filter(|p| !p.is_empty())
        .flat_map(|p| expand(&format!("{prefix}{p}")))
        .collect()
}

/// Inline `crate::…`, `super::…` and `self::…` paths of a file's code.
fn inline_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    for key in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(k) = code[from..].find(key) {
            let at = from + k;
            let before = code[..at].chars().last();
            let starts = before.is_none_or(|c| !(c.is_alphanumeric() || c == '_' || c == ':'));
            let end = code[at..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(code.len(), |e| at + e);
            if starts {
                out.push(code[at..end].trim_end_matches(':').to_string());
            }
            from = end.max(at + key.len());
        }
    }
    out
}

struct Graph {
    files: BTreeMap<ModPath, SourceFile>,
    /// Per directory module: item name → the child module file defining it.
    reexports: BTreeMap<ModPath, BTreeMap<String, ModPath>>,
}

impl Graph {
    fn new() -> Self {
        let files = read_sources();
        let mut reexports = BTreeMap::new();
        for (module, f) in &files {
            if !f.is_dir {
                continue;
            }
            let mut items = BTreeMap::new();
            for (public, path) in use_paths(&f.code) {
                let segments: Vec<&str> = path.split("::").collect();
                if !public || matches!(segments[0], "crate" | "super" | "self") {
                    continue;
                }
                let mut child = module.clone();
                child.push(segments[0].to_string());
                if files.contains_key(&child) {
                    let last = segments[segments.len() - 1];
                    let name = last.rsplit(" as ").next().unwrap_or(last);
                    items.insert(name.to_string(), child);
                }
            }
            reexports.insert(module.clone(), items);
        }
        Graph { files, reexports }
    }

    /// The file a path in `module` names, or `None` for external crates and the root.
    fn resolve(&self, module: &ModPath, path: &str) -> Option<ModPath> {
        let segments: Vec<&str> = path.split("::").collect();
        let (mut base, rest): (ModPath, &[&str]) = match segments[0] {
            "crate" => (Vec::new(), &segments[1..]),
            "self" => (module.clone(), &segments[1..]),
            "super" => {
                let mut b = module.clone();
                let mut k = 0;
                while segments.get(k) == Some(&"super") {
                    b.pop();
                    k += 1;
                }
                (b, &segments[k..])
            }
            _ => return None,
        };
        let mut best = base.clone();
        let mut used = 0;
        for s in rest {
            base.push(s.to_string());
            if self.files.contains_key(&base) {
                best = base.clone();
                used += 1;
            } else {
                break;
            }
        }
        if let (Some(item), Some(items)) = (rest.get(used), self.reexports.get(&best))
            && let Some(child) = items.get(*item)
        {
            return Some(child.clone());
        }
        (!best.is_empty()).then_some(best)
    }

    fn edges(&self) -> BTreeMap<ModPath, BTreeSet<ModPath>> {
        let mut out = BTreeMap::new();
        for (module, f) in &self.files {
            let paths = use_paths(&f.code)
                .into_iter()
                .map(|(_, p)| p)
                .chain(inline_paths(&f.code));
            let deps: BTreeSet<ModPath> = paths
                .filter_map(|p| self.resolve(module, &p))
                .filter(|d| d != module)
                // A parent directory module re-exports its children; not an edge.
                .filter(|d| !(self.files[d].is_dir && module.starts_with(d)))
                .collect();
            out.insert(module.clone(), deps);
        }
        out
    }
}

/// Strongly connected components with more than one file (Tarjan).
fn circles(edges: &BTreeMap<ModPath, BTreeSet<ModPath>>) -> Vec<Vec<ModPath>> {
    struct Tarjan<'a> {
        edges: &'a BTreeMap<ModPath, BTreeSet<ModPath>>,
        index: BTreeMap<ModPath, usize>,
        low: BTreeMap<ModPath, usize>,
        stack: Vec<ModPath>,
        on_stack: BTreeSet<ModPath>,
        out: Vec<Vec<ModPath>>,
    }
    impl Tarjan<'_> {
        fn visit(&mut self, v: &ModPath) {
            let i = self.index.len();
            self.index.insert(v.clone(), i);
            self.low.insert(v.clone(), i);
            self.stack.push(v.clone());
            self.on_stack.insert(v.clone());
            for w in self.edges.get(v).into_iter().flatten() {
                if !self.edges.contains_key(w) {
                    continue;
                }
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let l = self.low[v].min(self.low[w]);
                    self.low.insert(v.clone(), l);
                } else if self.on_stack.contains(w) {
                    let l = self.low[v].min(self.index[w]);
                    self.low.insert(v.clone(), l);
                }
            }
            if self.low[v] == self.index[v] {
                let mut component = Vec::new();
                while let Some(w) = self.stack.pop() {
                    self.on_stack.remove(&w);
                    let done = &w == v;
                    component.push(w);
                    if done {
                        break;
                    }
                }
                if component.len() > 1 {
                    component.sort();
                    self.out.push(component);
                }
            }
        }
    }
    let mut t = Tarjan {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in edges.keys() {
        if !t.index.contains_key(v) {
            t.visit(v);
        }
    }
    t.out
}

#[test]
fn each_layer_imports_only_the_layers_below_it() {
    let graph = Graph::new();
    let mut violations = Vec::new();
    for (module, f) in &graph.files {
        let Some(top) = module.first() else { continue };
        let Some((_, allowed)) = LAYERS.iter().find(|(l, _)| l == top) else {
            violations.push(format!("src/{top}: a layer ARCHITECTURE.md does not place"));
            continue;
        };
        let paths = use_paths(&f.code)
            .into_iter()
            .map(|(_, p)| p)
            .chain(inline_paths(&f.code));
        for p in paths {
            let Some(target) = graph.resolve(module, &p) else {
                continue;
            };
            let layer = &target[0];
            if layer != top && !allowed.contains(&layer.as_str()) {
                violations.push(format!("{} imports {p}", module.join("/")));
            }
        }
    }
    assert!(violations.is_empty(), "{}", violations.join("\n"));
}

#[test]
fn no_two_files_import_each_other_round_a_circle() {
    let graph = Graph::new();
    let edges = graph.edges();
    // The check finds circles: every file has edges, and a known edge is there.
    assert!(edges.len() > 100, "{} files", edges.len());
    let strip_aero = edges
        .get(&vec!["aero".to_string(), "strip_aero".to_string()])
        .expect("aero/strip_aero.rs");
    assert!(strip_aero.contains(&vec!["aero".to_string(), "linear".to_string()]));
    let found: Vec<String> = circles(&edges)
        .iter()
        .map(|c| {
            c.iter()
                .map(|m| m.join("/"))
                .collect::<Vec<_>>()
                .join(" ↔ ")
        })
        .collect();
    assert!(found.is_empty(), "import circles:\n{}", found.join("\n"));
}

#[test]
fn the_circle_check_sees_a_circle() {
    let mut edges: BTreeMap<ModPath, BTreeSet<ModPath>> = BTreeMap::new();
    let m = |s: &str| vec![s.to_string()];
    edges.insert(m("a"), [m("b")].into());
    edges.insert(m("b"), [m("c")].into());
    edges.insert(m("c"), [m("a")].into());
    edges.insert(m("d"), [m("a")].into());
    assert_eq!(circles(&edges), vec![vec![m("a"), m("b"), m("c")]]);
}

/// The longest function body, counted from the line of `fn` to that of its closing brace.
const MAX_FUNCTION_LINES: usize = 100;

/// Still to be split along what they do (issue 20, point 3).
const SPLIT_ELSEWHERE: &str = "not split yet (open work of issue 20)";

/// Functions allowed over [`MAX_FUNCTION_LINES`]: (`file under src/::name`, reason).
const LONG_FUNCTIONS: &[(&str, &str)] = &[
    (
        "model/unit_loads/flexibility.rs::stiffness_from_flexibility",
        SPLIT_ELSEWHERE,
    ),
    ("model/nastran/monitoring.rs::stations", SPLIT_ELSEWHERE),
    ("model/nastran/export_aero.rs::write", SPLIT_ELSEWHERE),
    ("model/nastran/pbarl.rs::section_constants", SPLIT_ELSEWHERE),
    (
        "model/nastran/export.rs::export_stick_model",
        SPLIT_ELSEWHERE,
    ),
    ("model/nastran/aero_cards.rs::read_aero", SPLIT_ELSEWHERE),
    ("model/nastran/beam_cards.rs::from_pbeam", SPLIT_ELSEWHERE),
    ("study/wing_box.rs::apply_wing_stiffness", SPLIT_ELSEWHERE),
    ("study/results.rs::evaluate_quantity", SPLIT_ELSEWHERE),
    ("study/range.rs::checked_grid", SPLIT_ELSEWHERE),
    ("reference/vfa.rs::vfa", SPLIT_ELSEWHERE),
];

/// The code with comments, string and character literals blanked (newlines kept), so that
/// braces count and lines keep their numbers.
fn blank_literals(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let keep_lines = |out: &mut String, s: &[char]| {
        out.extend(s.iter().map(|&ch| if ch == '\n' { '\n' } else { ' ' }));
    };
    let mut i = 0;
    while i < c.len() {
        let word_before = i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_');
        let end = if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            (i..c.len()).find(|&j| c[j] == '\n').unwrap_or(c.len())
        } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            (i + 2..c.len())
                .find(|&j| c[j] == '*' && c.get(j + 1) == Some(&'/'))
                .map_or(c.len(), |j| j + 2)
        } else if c[i] == 'r' && !word_before && matches!(c.get(i + 1), Some('"' | '#')) {
            let hashes = c[i + 1..].iter().take_while(|&&ch| ch == '#').count();
            if c.get(i + 1 + hashes) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            let close = |j: usize| c[j] == '"' && c[j + 1..].iter().take(hashes).all(|&h| h == '#');
            (i + 2 + hashes..c.len())
                .find(|&j| j + hashes < c.len() && close(j))
                .map_or(c.len(), |j| j + 1 + hashes)
        } else if c[i] == '"' {
            let mut j = i + 1;
            while j < c.len() && c[j] != '"' {
                j += if c[j] == '\\' { 2 } else { 1 };
            }
            j + 1
        } else if c[i] == '\'' && c.get(i + 1) == Some(&'\\') {
            (i + 2..c.len())
                .find(|&j| c[j] == '\'')
                .map_or(c.len(), |j| j + 1)
        } else if c[i] == '\'' && c.get(i + 2) == Some(&'\'') {
            i + 3
        } else {
            out.push(c[i]);
            i += 1;
            continue;
        };
        let end = end.min(c.len());
        keep_lines(&mut out, &c[i..end]);
        i = end;
    }
    out
}

/// (name, first line, lines) of every function with a body in `code`.
fn function_lengths(code: &str) -> Vec<(String, usize, usize)> {
    let b = code.as_bytes();
    let line_of = |at: usize| code[..at].matches('\n').count() + 1;
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = code[from..].find("fn ") {
        let at = from + k;
        from = at + 3;
        if at > 0 && (b[at - 1].is_ascii_alphanumeric() || b[at - 1] == b'_') {
            continue;
        }
        let rest = code[from..].trim_start();
        let name: String = rest
            .chars()
            .take_while(|ch| ch.is_alphanumeric() || *ch == '_')
            .collect();
        if name.is_empty() {
            continue;
        }
        let Some(open) = code[from..].find(['{', ';']).map(|o| from + o) else {
            break;
        };
        if b[open] == b';' {
            continue;
        }
        let mut depth = 0usize;
        let mut close = open;
        for (j, &ch) in b.iter().enumerate().skip(open) {
            match ch {
                b'{' => depth += 1,
                b'}' => depth -= 1,
                _ => {}
            }
            if depth == 0 {
                close = j;
                break;
            }
        }
        out.push((name, line_of(at), line_of(close) - line_of(at) + 1));
    }
    out
}

#[test]
fn no_function_is_over_a_hundred_lines_without_a_reason() {
    let mut files = Vec::new();
    rust_files(Path::new(SRC), &mut files);
    let mut long = Vec::new();
    let mut seen = BTreeSet::new();
    for file in &files {
        let rel = file.strip_prefix(SRC).expect("under src").to_string_lossy();
        let rel = rel.replace('\\', "/");
        if rel.ends_with("_tests.rs") {
            continue;
        }
        let text = std::fs::read_to_string(file).expect("source readable");
        let code = blank_literals(&text);
        let code = match code.find("#[cfg(test)]") {
            Some(i) => &code[..i],
            None => &code[..],
        };
        for (name, line, lines) in function_lengths(code) {
            if lines <= MAX_FUNCTION_LINES {
                continue;
            }
            let key = format!("{rel}::{name}");
            if LONG_FUNCTIONS.iter().any(|(k, _)| *k == key) {
                seen.insert(key);
            } else {
                long.push(format!("src/{rel}:{line} {name}: {lines} lines"));
            }
        }
    }
    assert!(
        long.is_empty(),
        "functions over {MAX_FUNCTION_LINES} lines (split them along their physics, or give a \
         one-line reason in LONG_FUNCTIONS):\n{}",
        long.join("\n")
    );
    let stale: Vec<String> = LONG_FUNCTIONS
        .iter()
        .filter(|(k, _)| !seen.contains(*k))
        .map(|(k, _)| format!("src/{k}"))
        .collect();
    assert!(
        stale.is_empty(),
        "LONG_FUNCTIONS names functions no longer over {MAX_FUNCTION_LINES} lines (remove them):\n{}",
        stale.join("\n")
    );
}

#[test]
fn the_length_check_counts_a_function_to_its_closing_brace() {
    let code = blank_literals(
        "fn a() {\n    let s = \"}\";\n    let c = '{';\n    // }\n    if x { y }\n}\nfn b();\n\
         fn c<T>(t: T) -> T where T: Copy {\n    t\n}\n",
    );
    assert_eq!(
        function_lengths(&code),
        vec![("a".to_string(), 1, 6), ("c".to_string(), 8, 3)]
    );
}
