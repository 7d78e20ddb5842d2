//! The architecture as a test (docs/architecture.md): the core's modules import one way
//! only, params -> modes -> model -> {integrate, trajectory} -> control -> sim, with
//! metrics a leaf; and no source file of either crate takes part in an import cycle.
//!
//! The imports are read as text from `src/`: every `use` declaration (braces expanded)
//! and every `crate::` / `super::` path in code outside comments and `#[cfg(test)]`
//! blocks (files of unit tests, `tests*.rs`, `*_tests.rs` and `tests/`, are left out).
//! A path is resolved to the deepest source file whose module it names. A
//! `mod.rs` / `lib.rs` that declares and re-exports its own submodules does not count
//! as depending on them (a folder's front door), but a submodule using an item defined
//! in its parent does.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Module path (e.g. `["control", "joint"]`) of each source file under `src`.
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                if !p.ends_with("tests") {
                    stack.push(p); // a `tests/` folder holds unit tests only
                }
                continue;
            }
            let stem = p.file_stem().unwrap_or_default().to_string_lossy();
            let test_only = stem.starts_with("tests") || stem.ends_with("_tests");
            if p.extension().is_none_or(|x| x != "rs") || test_only || p.ends_with("tests") {
                continue;
            }
            let rel = p.strip_prefix(src).unwrap();
            let mut m: Vec<String> = rel
                .iter()
                .map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string())
                .collect();
            if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                m.pop();
            }
            if rel == Path::new("main.rs") {
                m = vec!["<main>".into()];
            }
            out.insert(m, p);
        }
    }
    out
}

/// The file's code without comments and without `#[cfg(test)]` items.
fn code(text: &str) -> String {
    let mut out = String::new();
    let mut skip_depth: Option<i32> = None;
    let mut depth = 0_i32;
    let mut pending_test = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("//") {
            continue;
        }
        let line = line.split(" //").next().unwrap_or("");
        if t.starts_with("#[cfg(test)]") {
            pending_test = true;
            continue;
        }
        let opens = line.matches('{').count() as i32;
        let closes = line.matches('}').count() as i32;
        if pending_test && skip_depth.is_none() {
            if t.starts_with("#[") {
                continue; // another attribute of the same item
            }
            if t.ends_with(';') {
                pending_test = false; // `#[cfg(test)] mod x;`
                continue;
            }
            skip_depth = Some(depth);
            pending_test = false;
        }
        depth += opens - closes;
        match skip_depth {
            Some(d) if depth <= d && (opens > 0 || closes > 0) => skip_depth = None,
            Some(_) => {}
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}

/// Expands `a::{b, c::{d, e}}` into `a::b`, `a::c::d`, `a::c::e`.
fn expand(tree: &str) -> Vec<String> {
    let tree: String = tree.chars().filter(|c| !c.is_whitespace()).collect();
    let Some(open) = tree.find('{') else {
        return vec![tree];
    };
    let (prefix, rest) = (&tree[..open], &tree[open + 1..tree.len() - 1]);
    let (mut parts, mut level, mut start) = (Vec::new(), 0, 0);
    for (i, c) in rest.char_indices() {
        match c {
            '{' => level += 1,
            '}' => level -= 1,
            ',' if level == 0 => {
                parts.push(&rest[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&rest[start..]);
    parts
        .into_iter()
        .filter(|p| !p.is_empty())
        .flat_map(|p| expand(p).into_iter().map(move |s| format!("{prefix}{s}")))
        .collect()
}

/// Every path the code names: `use` trees expanded, and `crate::` / `super::` paths.
fn paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("use ") {
        let before = rest[..i].chars().last();
        let after = &rest[i + 4..];
        let Some(end) = after.find(';') else { break };
        if before.is_none_or(|c| !c.is_alphanumeric() && c != '_') {
            out.extend(expand(&after[..end]));
        }
        rest = &after[end..];
    }
    for start in ["crate::", "super::"] {
        for (i, _) in code.match_indices(start) {
            let prev = code[..i].chars().last();
            if prev.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            let p: String = code[i..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            out.push(p);
        }
    }
    out
}

/// The module a path starting in module `from` refers to: the deepest known module.
fn resolve(
    from: &[String],
    path: &str,
    known: &BTreeMap<Vec<String>, PathBuf>,
) -> Option<Vec<String>> {
    let segs: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
    let mut base: Vec<String> = match segs.first()? {
        &"crate" => Vec::new(),
        &"super" | &"self" => from.to_vec(),
        _ => return None, // an external crate or a local name
    };
    let mut i = if segs[0] == "crate" { 1 } else { 0 };
    while i < segs.len() && (segs[i] == "super" || segs[i] == "self") {
        if segs[i] == "super" {
            base.pop()?;
        }
        i += 1;
    }
    let mut best = base.clone();
    for s in &segs[i..] {
        base.push((*s).to_string());
        if known.contains_key(&base) {
            best = base.clone();
        } else {
            break;
        }
    }
    Some(best)
}

/// File-level import graph of one crate's `src` (module path -> modules it imports).
fn graph(src: &Path) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let known = modules(src);
    let mut g = BTreeMap::new();
    for (m, file) in &known {
        let text = std::fs::read_to_string(file).unwrap();
        let is_front = file
            .file_name()
            .is_some_and(|n| n == "mod.rs" || n == "lib.rs");
        let mut deps = BTreeSet::new();
        for p in paths(&code(&text)) {
            let Some(t) = resolve(m, &p, &known) else {
                continue;
            };
            if &t == m || (is_front && t.starts_with(m)) {
                continue;
            }
            deps.insert(t);
        }
        g.insert(m.clone(), deps);
    }
    g
}

/// One import cycle of `g`, if there is one.
fn find_cycle(g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Option<Vec<Vec<String>>> {
    fn visit(
        n: &Vec<String>,
        g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
    ) -> Option<Vec<Vec<String>>> {
        state.insert(n.clone(), 1);
        stack.push(n.clone());
        for d in g.get(n).into_iter().flatten() {
            match state.get(d).copied().unwrap_or(0) {
                1 => {
                    let at = stack.iter().position(|s| s == d).unwrap();
                    return Some(stack[at..].to_vec());
                }
                0 => {
                    if let Some(c) = visit(d, g, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in g.keys() {
        if state.get(n).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(n, g, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn crate_src(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(name)
        .join("src")
}

/// The layer of each top-level core module; a module may import only lower layers.
/// `metrics` (pure functions over sampled series) and `names` may import nothing.
const LAYERS: [(&str, u8); 12] = [
    ("params", 0),
    ("codegen", 0),
    ("modes", 1),
    ("model", 2),
    ("integrate", 3),
    ("trajectory", 3),
    ("control", 4),
    ("sim", 5),
    ("linear", 6),
    ("benchmark", 6),
    ("metrics", 0),
    ("names", 0),
];

#[test]
fn core_modules_import_one_way() {
    let g = graph(&crate_src("flexarm-core"));
    let layer = |m: &str| LAYERS.iter().find(|(n, _)| *n == m).map(|(_, l)| *l);
    let mut wrong = Vec::new();
    let mut seen = BTreeSet::new();
    for (from, deps) in &g {
        let Some(fm) = from.first() else { continue };
        seen.insert(fm.clone());
        let fl = layer(fm).unwrap_or_else(|| panic!("module {fm} has no layer"));
        for to in deps {
            let Some(tm) = to.first() else { continue };
            if tm == fm {
                continue;
            }
            let tl = layer(tm).unwrap_or_else(|| panic!("module {tm} has no layer"));
            if fm == "metrics" || tl >= fl {
                wrong.push(format!("{} -> {}", from.join("::"), to.join("::")));
            }
        }
    }
    assert!(wrong.is_empty(), "imports against the layers: {wrong:#?}");
    // The graph was really read: every layer is there and model imports params.
    assert_eq!(seen.len(), LAYERS.len(), "{seen:?}");
    assert!(g[&vec!["model".to_string(), "arm".to_string()]]
        .iter()
        .any(|d| d.first().is_some_and(|m| m == "params")));
}

#[test]
fn no_import_cycles_in_either_crate() {
    for name in ["flexarm-core", "flexarm"] {
        let g = graph(&crate_src(name));
        assert!(g.len() > 20, "{name}: only {} files read", g.len());
        assert!(g.values().map(BTreeSet::len).sum::<usize>() > 40);
        if let Some(c) = find_cycle(&g) {
            let c: Vec<String> = c.iter().map(|m| m.join("::")).collect();
            panic!("{name}: import cycle {}", c.join(" -> "));
        }
    }
}

#[test]
fn the_cycle_finder_finds_a_ring_and_expands_braces() {
    let v = |s: &str| vec![s.to_string()];
    let mut g = BTreeMap::new();
    g.insert(v("a"), BTreeSet::from([v("b")]));
    g.insert(v("b"), BTreeSet::from([v("c")]));
    g.insert(v("c"), BTreeSet::new());
    assert!(find_cycle(&g).is_none());
    g.get_mut(&v("c")).unwrap().insert(v("a"));
    assert_eq!(find_cycle(&g).unwrap().len(), 3);
    assert_eq!(
        expand("super::{a, b::{c, d}}"),
        ["super::a", "super::b::c", "super::b::d"]
    );
    let code = code("use x::y;\n#[cfg(test)]\nmod tests {\n    use crate::z;\n}\nfn f() {}\n");
    assert!(
        !code.contains("crate::z") && code.contains("fn f"),
        "{code}"
    );
}
