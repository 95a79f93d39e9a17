//! No module cycles in `src/`: arrows point one way (leaves -> models -> tracking ->
//! indexes -> studies). The test reads the sources: module `X` is `src/X.rs` or
//! `src/X/`, and `X` uses `Y` when a line of `X` outside comments names `crate::Y`.
//! Inside a folder the same holds for its files (`super::Y`, `crate::X::Y`), apart from
//! `mod.rs` (the parent that declares and re-exports them) and test files.
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Graph = BTreeMap<String, BTreeSet<String>>;

/// Code of a Rust source without `//` comments (doc comments included).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The identifiers that follow `prefix` in `text`.
fn names_after<'a>(text: &'a str, prefix: &str) -> Vec<&'a str> {
    text.match_indices(prefix)
        .map(|(i, _)| {
            let rest = &text[i + prefix.len()..];
            let end = rest
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            &rest[..end]
        })
        .filter(|s| !s.is_empty())
        .collect()
}

fn is_test_file(p: &Path) -> bool {
    p.file_name().is_some_and(|n| n == "tests.rs")
}

/// Every `.rs` file below `dir`, recursively.
fn rust_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = vec![];
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(rust_files(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out.sort();
    out
}

/// A cycle of `g` as a path `a -> ... -> a`, if there is one.
fn find_cycle(g: &Graph) -> Option<Vec<String>> {
    fn visit(
        g: &Graph,
        n: &str,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        path.push(n.to_string());
        for m in g.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let k = path.iter().position(|x| x == m).unwrap();
                    let mut c = path[k..].to_vec();
                    c.push(m.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(g, m, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in g.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(g, n, &mut state, &mut vec![]) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn no_module_cycles() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut top: Graph = BTreeMap::new();
    let mut folders: BTreeMap<String, Graph> = BTreeMap::new();
    for p in rust_files(&src) {
        let rel = p.strip_prefix(&src).unwrap();
        let parts: Vec<String> = rel
            .iter()
            .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
            .collect();
        if parts[0] == "lib" || is_test_file(&p) {
            continue;
        }
        let text = code(&std::fs::read_to_string(&p).unwrap());
        let module = parts[0].clone();
        let deps = top.entry(module.clone()).or_default();
        for y in names_after(&text, "crate::") {
            if y != module {
                deps.insert(y.to_string());
            }
        }
        if parts.len() == 2 && parts[1] != "mod" {
            let file = parts[1].clone();
            let inner = folders.entry(module.clone()).or_default();
            let mut uses: BTreeSet<String> = names_after(&text, "super::")
                .into_iter()
                .map(str::to_string)
                .collect();
            uses.extend(
                names_after(&text, &format!("crate::{module}::"))
                    .into_iter()
                    .map(str::to_string),
            );
            let files: BTreeSet<String> = rust_files(&src.join(&module))
                .iter()
                .map(|f| f.file_stem().unwrap().to_string_lossy().to_string())
                .collect();
            uses.retain(|u| *u != file && files.contains(u) && u != "mod");
            inner.entry(file).or_default().extend(uses);
        }
    }
    assert!(
        top.contains_key("modes") && top.contains_key("indexes"),
        "{top:?}"
    );
    assert!(
        top["indexes"].contains("modes"),
        "the scan sees the imports"
    );
    if let Some(c) = find_cycle(&top) {
        panic!("module cycle in src/: {}", c.join(" -> "));
    }
    for (folder, g) in &folders {
        if let Some(c) = find_cycle(g) {
            panic!("module cycle in src/{folder}/: {}", c.join(" -> "));
        }
    }
    // The search finds a cycle when there is one.
    let mut g: Graph = BTreeMap::new();
    g.entry("a".into()).or_default().insert("b".into());
    g.entry("b".into()).or_default().insert("c".into());
    assert!(find_cycle(&g).is_none());
    g.entry("c".into()).or_default().insert("a".into());
    assert_eq!(find_cycle(&g).unwrap(), ["a", "b", "c", "a"]);
}
