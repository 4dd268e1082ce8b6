//! The TypeScript unions written beside the Rust (src/wasm/planner.rs) name exactly what the code
//! does: every error code the Rust and the package's JavaScript can throw, every preset name.

use std::collections::BTreeSet;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{ROOT}/{path}")).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The string literals of the TypeScript union `name` in planner.rs's declarations.
fn union(name: &str) -> BTreeSet<String> {
    let text = read("src/wasm/planner.rs");
    let start = text.find(&format!("export type {name} =")).unwrap_or_else(|| panic!("no union {name}"));
    let body = &text[start..start + text[start..].find(';').unwrap()];
    body.split('"').skip(1).step_by(2).map(str::to_owned).collect()
}

/// The quoted strings that follow `marker` in `text` (`error("bad-order"` → bad-order).
fn after(text: &str, marker: &str, quote: char) -> BTreeSet<String> {
    text.split(marker)
        .skip(1)
        .filter_map(|rest| rest.strip_prefix(quote)?.split(quote).next().map(str::to_owned))
        .collect()
}

#[test]
fn the_error_code_union_lists_every_code_thrown() {
    let declared = union("ErrorCode");
    let mut thrown = BTreeSet::new();
    // The one error enum's wire names: `Self::X => "code",` in its as_str.
    for path in ["src/error.rs"] {
        for line in read(path).lines() {
            if let Some((_, code)) = line.trim().strip_prefix("Self::").and_then(|l| l.split_once("=> \"")) {
                thrown.insert(code.trim_end_matches("\",").to_owned());
            }
        }
    }
    for path in ["src/wasm/mod.rs", "src/wasm/planner.rs", "src/wasm/tools.rs"] {
        thrown.extend(after(&read(path), "error(", '"'));
        thrown.extend(
            after(&read(path), "return ['", '\'').into_iter().map(|c| c.trim_end_matches(',').to_owned()),
        );
    }
    for path in ["js/api.js", "js/worker.js", "js/worker-thread.js"] {
        thrown.extend(after(&read(path), "CartonfoldError(", '\''));
    }
    thrown.insert("trap".to_owned()); // worker-thread.js names a WebAssembly trap
    thrown.retain(|c| !c.is_empty() && c.chars().all(|ch| ch.is_ascii_lowercase() || ch == '-'));
    assert!(thrown.len() > 20, "{thrown:?}");
    let missing: Vec<_> = thrown.difference(&declared).collect();
    assert!(missing.is_empty(), "thrown but not in ErrorCode: {missing:?}");
    let unused: Vec<_> = declared.difference(&thrown).collect();
    assert!(unused.is_empty(), "in ErrorCode but never thrown: {unused:?}");
}

#[test]
fn the_preset_name_union_is_every_preset() {
    let names: BTreeSet<String> =
        cartonfold::presets().iter().chain(&cartonfold::BENCH_CARTONS).map(|p| p.name.to_owned()).collect();
    assert_eq!(union("PresetName"), names);
}

#[test]
fn the_robot_variants_are_listed_alike_in_the_declarations_and_the_schema() {
    let names: BTreeSet<String> = cartonfold::VARIANTS.iter().map(|v| v.name.to_owned()).collect();
    assert_eq!(names.len(), 3);
    // The carton's cell, in the TypeScript declarations.
    let text = read("src/wasm/planner.rs");
    let at = text.find("robot?: { variant?: ").expect("CellSpec.robot.variant");
    let rest = &text[at + "robot?: { variant?: ".len()..];
    let union = &rest[..rest.find(';').unwrap()];
    let declared: BTreeSet<String> = union.split('"').skip(1).step_by(2).map(str::to_owned).collect();
    assert_eq!(declared, names, "CellSpec.robot.variant");
    // The program's header, in the JSON Schema.
    let schema: serde_json::Value = serde_json::from_str(&read("schema/gofa-program.schema.json")).unwrap();
    let listed: BTreeSet<String> = schema
        .pointer("/properties/header/properties/robot/properties/variant/enum")
        .and_then(serde_json::Value::as_array)
        .expect("header.robot.variant")
        .iter()
        .filter_map(|v| v.as_str().map(str::to_owned))
        .collect();
    assert_eq!(listed, names, "header.robot.variant");
}
