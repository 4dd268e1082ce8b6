//! `cartonfold::json` names the same field as serde_path_to_error (which it replaced) for every
//! kind of mistake at every value of real documents: carton specs, a cell, plan options.

use cartonfold::cell::{paper_cell, CellSpec};
use cartonfold::search::PlanOptionsSpec;
use cartonfold::{preset, Carton, CartonSpec, PresetParams};
use serde::de::DeserializeOwned;
use serde_json::{json, Value};

/// serde_path_to_error's path, in the form the project reports (no "." for the document).
fn reference<T: DeserializeOwned>(text: &str) -> Option<String> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let e = serde_path_to_error::deserialize::<_, T>(de).err()?;
    // It writes "." for the document and "?" for a key not yet read (a document cut short
    // there); cartonfold names the object instead.
    let path = e.path().to_string();
    let path = path.trim_end_matches(".?");
    let path = if path == "." || path == "?" { String::new() } else { path.to_owned() };
    let message = e.into_inner().to_string();
    Some(match message.strip_prefix("missing field `").and_then(|m| m.split('`').next()) {
        Some(field) if path.is_empty() => field.to_owned(),
        Some(field) => format!("{path}.{field}"),
        None => path,
    })
}

/// Every JSON pointer to a value in `v`, the document first.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| pointers(x, format!("{at}/{k}"), out)),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| pointers(x, format!("{at}/{i}"), out)),
        _ => {}
    }
}

/// Each mistake a user makes at a value: another type, null, a huge number, a stray key, a
/// missing key (objects), a truncated document.
fn mistakes(doc: &Value) -> Vec<String> {
    let mut at = Vec::new();
    pointers(doc, String::new(), &mut at);
    let mut out = Vec::new();
    for p in &at {
        let replaced =
            [json!("x"), json!(null), json!(7), json!([1]), json!({ "q": 1 }), json!(true), json!(-1)];
        for r in replaced {
            let mut d = doc.clone();
            *d.pointer_mut(p).unwrap() = r;
            out.push(d.to_string());
            out.push(serde_json::to_string_pretty(&d).unwrap());
        }
        let mut d = doc.clone();
        if let Some(Value::Object(m)) = d.pointer_mut(p) {
            m.insert("colour".into(), json!("brown"));
            out.push(d.to_string());
            let keys: Vec<String> = doc.pointer(p).unwrap().as_object().unwrap().keys().cloned().collect();
            for k in keys {
                let mut d = doc.clone();
                d.pointer_mut(p).unwrap().as_object_mut().unwrap().remove(&k);
                out.push(d.to_string());
            }
        }
        let text = doc.to_string().replace("\"line\"", "\"li\\u006ee\"");
        out.push(text);
    }
    let text = serde_json::to_string_pretty(doc).unwrap();
    for cut in (0..text.len()).step_by(97) {
        out.push(text[..cut].to_owned());
        out.push(format!("{}1e999{}", &text[..cut], &text[cut..]));
    }
    out
}

fn agree<T: DeserializeOwned>(doc: &Value) -> usize {
    let mut failures = 0;
    for text in mistakes(doc) {
        let ours = cartonfold::json::from_str::<T>(&text).err().map(|e| e.path);
        let e = serde_json::from_str::<T>(&text).err().map(|e| (e.line(), e.column(), e.to_string()));
        assert_eq!(ours, reference::<T>(&text), "for {text:?} {e:?} {}", std::any::type_name::<T>());
        failures += usize::from(ours.is_some());
    }
    failures
}

#[test]
fn json_errors_name_the_same_field_as_serde_path_to_error() {
    let tray = serde_json::to_value(preset("tray", &PresetParams::default()).unwrap()).unwrap();
    let mut with_cell =
        serde_json::to_value(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let carton = Carton::from_spec(serde_json::from_value(with_cell.clone()).unwrap()).unwrap();
    let cell = serde_json::to_value(paper_cell(&carton)).unwrap();
    with_cell["cell"] = cell.clone();
    let options = json!({ "rank": ["aerial", "maxDim"], "top": 5, "check": "sampled", "toleranceAngle": 2, "budget": 1e9 });
    let failed = agree::<CartonSpec>(&tray)
        + agree::<CartonSpec>(&with_cell)
        + agree::<CellSpec>(&cell)
        + agree::<PlanOptionsSpec>(&options);
    assert!(failed > 2_000, "only {failed} documents were refused");
}
