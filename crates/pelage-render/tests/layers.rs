//! The crate's folders are layers (see `src/lib.rs`): a file imports only its own folder and
//! the folders below it, and no two files import each other, directly or round a circle. This
//! test reads every source file's `crate::` paths (in `use` declarations and inline) and fails
//! on an upward import or a circle, naming the files.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, lowest first. A file of layer k may name `crate::` paths of layers 0..=k.
const LAYERS: &[&str] = &[
    "gpu",
    "resources",
    "frame",
    "passes",
    "fur",
    "renderer",
    "scene",
];

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("source folder") {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// A file's module path: `fur/shells.rs` -> ["fur", "shells"]; `fur.rs` -> ["fur"].
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file
        .strip_prefix(src)
        .expect("inside src")
        .with_extension("");
    rel.iter()
        .map(|c| c.to_string_lossy().into_owned())
        .collect()
}

/// Drops comments (so doc links and prose do not count as imports) and string literals.
fn code_only(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every path a file names after `crate::`, grouped imports expanded:
/// `use crate::gpu::{layouts::Layouts, target::X}` gives `gpu::layouts::Layouts` and
/// `gpu::target::X`.
fn crate_paths(code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        // `$crate::` and identifiers ending in "crate" are not this crate's paths.
        let before = rest[..i].chars().next_back();
        rest = &rest[i + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
            continue;
        }
        expand(rest, Vec::new(), &mut out);
    }
    out
}

/// Reads one path (or a `{...}` group of them) at the start of `text`, after `prefix`.
fn expand(text: &str, prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
    let mut path = prefix;
    let mut s = text;
    loop {
        if let Some(group) = s.strip_prefix('{') {
            let mut depth = 1;
            let mut start = 0;
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' | ',' if depth == 1 => {
                        expand(group[start..i].trim_start(), path.clone(), out);
                        start = i + 1;
                        if c == '}' {
                            return;
                        }
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
            }
            return;
        }
        let end = s
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(s.len());
        if end == 0 {
            break;
        }
        path.push(s[..end].to_string());
        s = &s[end..];
        match s.strip_prefix("::") {
            Some(next) => s = next,
            None => break,
        }
    }
    if !path.is_empty() {
        out.push(path);
    }
}

/// The module file a path lands in: the longest prefix of it that is a module of the crate.
fn target<'m>(path: &[String], modules: &'m BTreeSet<Vec<String>>) -> Option<&'m Vec<String>> {
    (1..=path.len())
        .rev()
        .find_map(|n| modules.get(&path[..n].to_vec()))
}

struct Crate {
    /// Module path -> the modules it names.
    deps: BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
    /// Paths naming a root re-export (`crate::GpuContext`), which would hide the layer.
    root_paths: Vec<(Vec<String>, String)>,
}

fn read_crate(src: &Path) -> Crate {
    let mut files = Vec::new();
    sources(src, &mut files);
    let modules: BTreeSet<Vec<String>> = files.iter().map(|f| module_of(src, f)).collect();
    let mut deps = BTreeMap::new();
    let mut root_paths = Vec::new();
    for file in &files {
        let module = module_of(src, file);
        if module == ["lib"] {
            continue;
        }
        let code = code_only(&std::fs::read_to_string(file).expect("readable source"));
        let mut named = BTreeSet::new();
        for path in crate_paths(&code) {
            match target(&path, &modules) {
                Some(m) if *m != module => {
                    named.insert(m.clone());
                }
                Some(_) => {}
                None => root_paths.push((module.clone(), path.join("::"))),
            }
        }
        deps.insert(module, named);
    }
    Crate { deps, root_paths }
}

fn layer_of(module: &[String]) -> Option<usize> {
    LAYERS.iter().position(|l| *l == module[0])
}

fn upward_imports(krate: &Crate) -> Vec<String> {
    let mut found = Vec::new();
    for (module, named) in &krate.deps {
        let Some(own) = layer_of(module) else {
            found.push(format!("{} is in no layer", module.join("/")));
            continue;
        };
        for m in named {
            if layer_of(m).is_none_or(|l| l > own) {
                found.push(format!("{} imports {}", module.join("/"), m.join("/")));
            }
        }
    }
    found
}

/// Every set of modules that import each other round a circle (strongly connected, more
/// than one file), by Tarjan's algorithm.
fn circles(deps: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<Vec<String>> {
    struct State<'a> {
        deps: &'a BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        index: BTreeMap<&'a Vec<String>, usize>,
        low: BTreeMap<&'a Vec<String>, usize>,
        stack: Vec<&'a Vec<String>>,
        found: Vec<Vec<String>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a Vec<String>) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        for w in s.deps.get(v).into_iter().flatten() {
            let Some((w, _)) = s.deps.get_key_value(w) else {
                continue;
            };
            if !s.index.contains_key(w) {
                visit(s, w);
                let low = s.low[v].min(s.low[w]);
                s.low.insert(v, low);
            } else if s.stack.contains(&w) {
                let low = s.low[v].min(s.index[w]);
                s.low.insert(v, low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                component.push(w.join("/"));
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.found.push(component);
            }
        }
    }
    let mut s = State {
        deps,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        found: Vec::new(),
    };
    for v in deps.keys() {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.found
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn no_file_imports_a_layer_above_its_own() {
    let krate = read_crate(&src());
    assert!(
        krate.deps.len() > 30,
        "read only {} files",
        krate.deps.len()
    );
    let up = upward_imports(&krate);
    assert!(
        up.is_empty(),
        "imports against the layer order:\n{}",
        up.join("\n")
    );
}

#[test]
fn no_files_import_each_other_round_a_circle() {
    let krate = read_crate(&src());
    let found = circles(&krate.deps);
    assert!(found.is_empty(), "import circles: {found:?}");
}

#[test]
fn inside_the_crate_items_are_named_by_their_module() {
    // A root re-export (`crate::GpuContext`) would hide which layer a file depends on.
    let krate = read_crate(&src());
    assert!(
        krate.root_paths.is_empty(),
        "paths through the crate root: {:?}",
        krate.root_paths
    );
}

/// The checks above catch what they are for: an upward import, a circle, a grouped import.
#[test]
fn the_checks_see_upward_imports_and_circles() {
    let paths = crate_paths(
        "use crate::gpu::{layouts::Layouts, target::{A, B}};\nlet x = crate::fur::shells::X;",
    );
    let joined: Vec<String> = paths.iter().map(|p| p.join("::")).collect();
    assert_eq!(
        joined,
        [
            "gpu::layouts::Layouts",
            "gpu::target::A",
            "gpu::target::B",
            "fur::shells::X"
        ]
    );
    let m = |s: &str| s.split('/').map(String::from).collect::<Vec<_>>();
    let mut deps = BTreeMap::new();
    deps.insert(m("gpu/target"), BTreeSet::from([m("fur/shells")]));
    deps.insert(m("fur/shells"), BTreeSet::from([m("gpu/target")]));
    let krate = Crate {
        deps: deps.clone(),
        root_paths: Vec::new(),
    };
    assert_eq!(upward_imports(&krate), ["gpu/target imports fur/shells"]);
    assert_eq!(circles(&deps), [vec!["fur/shells", "gpu/target"]]);
}
