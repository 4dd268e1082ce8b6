//! The modules' imports form a layered graph: every `crate::`, `super::` and child-module path
//! in the library's code (comments and strings left out) is an edge from the file's module to
//! the module it names, and no chain of edges comes back to where it started — so no module
//! imports its caller. The command-line tool (`src/bin`) is a user of the crate, not a module.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Every module of the library: its path (`cell::reach`; `` for the crate root) → its source.
fn modules() -> BTreeMap<String, String> {
    fn walk(dir: &Path, out: &mut BTreeMap<String, String>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
        entries.sort();
        for path in entries {
            let rel = path.strip_prefix(format!("{ROOT}/src")).unwrap().to_string_lossy().into_owned();
            if rel.starts_with("bin") {
                continue;
            }
            if path.is_dir() {
                walk(&path, out);
            } else if rel.ends_with(".rs") {
                let module = rel.trim_end_matches(".rs").trim_end_matches("/mod").trim_end_matches("lib");
                out.insert(
                    module.trim_end_matches('/').replace('/', "::"),
                    std::fs::read_to_string(&path).unwrap(),
                );
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(&Path::new(ROOT).join("src"), &mut out);
    out
}

/// `text` without comments, string and character literals (their contents become spaces).
fn code_of(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            i += 2;
            while i < b.len() && !b[i..].starts_with(b"*/") {
                i += 1;
            }
            i += 2;
        } else if b[i..].starts_with(b"r#\"") {
            let end = text[i + 3..].find("\"#").map_or(b.len(), |e| i + 3 + e + 2);
            out.push(' ');
            i = end;
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(' ');
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // A character literal ('a', '\n'); a lifetime ('a) has no closing quote.
            i += 1;
            while i < b.len() && b[i] != b'\'' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(' ');
        } else {
            let len = text[i..].chars().next().map_or(1, char::len_utf8);
            out.push_str(&text[i..i + len]);
            i += len;
        }
    }
    out
}

/// The `::`-joined identifiers starting at each occurrence of `head::` in `code`, and those in a
/// braced group after it (`use super::{a, b::c}` → `a`, `b::c`).
fn paths_after(code: &str, head: &str) -> Vec<String> {
    let mut out = Vec::new();
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let mut rest = code;
    while let Some(at) = rest.find(head) {
        let before = rest[..at].chars().next_back();
        rest = &rest[at + head.len()..];
        if before.is_some_and(|c| ident(c) || c == ':') {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            let body = &group[..group.find('}').unwrap_or(group.len())];
            out.extend(body.split(',').map(|p| p.trim().replace(' ', "")).filter(|p| !p.is_empty()));
        } else {
            let end = rest.find(|c: char| !(ident(c) || c == ':')).unwrap_or(rest.len());
            out.push(rest[..end].trim_end_matches(':').to_owned());
        }
    }
    out
}

/// The module a path names: its longest prefix that is a module (the crate root when none is).
fn module_named(path: &str, modules: &BTreeMap<String, String>) -> String {
    let parts: Vec<&str> = path.split("::").collect();
    (0..=parts.len())
        .rev()
        .map(|n| parts[..n].join("::"))
        .find(|m| modules.contains_key(m))
        .unwrap_or_default()
}

/// Each module → the modules its code names.
fn edges(modules: &BTreeMap<String, String>) -> BTreeMap<String, BTreeSet<String>> {
    let mut out = BTreeMap::new();
    for (module, text) in modules {
        // A file's unit tests (`#[cfg(test)] mod tests`, last) use their own module's items.
        let text = text.find("#[cfg(test)]\nmod ").map_or(text.as_str(), |at| &text[..at]);
        let code = code_of(text);
        let parent = module.rsplit_once("::").map_or("", |(p, _)| p).to_owned();
        let join = |base: &str, p: &str| if base.is_empty() { p.to_owned() } else { format!("{base}::{p}") };
        let mut named = BTreeSet::new();
        for p in paths_after(&code, "crate::") {
            named.insert(module_named(&p, modules));
        }
        if !module.is_empty() {
            for p in paths_after(&code, "super::") {
                named.insert(module_named(&join(&parent, &p), modules));
            }
        }
        // A child module named by its own name (`mod reach;` then `reach::fold_reach`).
        for child in
            modules.keys().filter(|m| m.rsplit_once("::").map_or("", |(p, _)| p) == module && !m.is_empty())
        {
            let name = child.rsplit("::").next().unwrap_or_default();
            let declared = format!("mod {name};");
            let used = paths_after(&code.replace(&declared, ""), &format!("{name}::"));
            if !used.is_empty() {
                named.insert(child.clone());
            }
        }
        named.remove(module);
        out.insert(module.clone(), named);
    }
    out
}

/// A cycle through the graph, if any, as the modules on it.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(m.to_owned(), 1);
        stack.push(m.to_owned());
        for next in graph.get(m).into_iter().flatten() {
            match state.get(next.as_str()).copied().unwrap_or(0) {
                1 => {
                    let from = stack.iter().position(|s| s == next).unwrap_or(0);
                    let mut cycle = stack[from..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(next, graph, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(m.to_owned(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in graph.keys() {
        if state.get(m.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(m, graph, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn no_module_imports_its_caller() {
    let modules = modules();
    assert!(modules.len() > 20, "{:?}", modules.keys());
    let mut graph = edges(&modules);
    // The crate root declares the modules and re-exports their items: the surface, not a layer,
    // and no module reaches back to it.
    graph.remove("");
    let up: Vec<&String> = graph.iter().filter(|(_, to)| to.contains("")).map(|(m, _)| m).collect();
    assert!(up.is_empty(), "these modules use the crate root's own items: {up:?}");
    let listing: Vec<String> = graph
        .iter()
        .map(|(m, to)| format!("{m} -> {}", to.iter().cloned().collect::<Vec<_>>().join(" ")))
        .collect();
    println!("{}", listing.join("\n"));
    if let Some(cycle) = find_cycle(&graph) {
        panic!("import cycle: {}", cycle.join(" -> "));
    }
}

#[test]
fn the_cycle_finder_finds_a_cycle_and_the_parser_reads_paths() {
    let code = code_of("use crate::a::B; // crate::c\nlet s = \"crate::d\"; use super::{e, f::G};");
    assert_eq!(paths_after(&code, "crate::"), ["a::B"]);
    assert_eq!(paths_after(&code, "super::"), ["e", "f::G"]);
    let graph: BTreeMap<String, BTreeSet<String>> = [("a", "b"), ("b", "c"), ("c", "a")]
        .iter()
        .map(|(x, y)| (x.to_string(), BTreeSet::from([y.to_string()])))
        .collect();
    assert_eq!(find_cycle(&graph).unwrap(), ["a", "b", "c", "a"]);
}
