//! The layering of ARCHITECTURE.md, checked on the source (issue 20): each layer imports only
//! the layers below it, and no two files of `src/` import each other, directly or round a
//! circle. Test code (`#[cfg(test)]` modules, `*_tests.rs`) is exempt.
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
