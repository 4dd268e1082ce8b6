//! `cartonfold::json` names the value a mistake is in, for every kind of mistake at every value
//! of real documents: carton specs, a cell, plan options. The test knows where it put each
//! mistake, so it checks the reported path against that place.

use cartonfold::PlanOptionsSpec;
use cartonfold::{paper_cell, CellSpec};
use cartonfold::{preset, Carton, CartonSpec, PresetParams};
use cartonfold::{FromJson as Read, Json};
use serde_json::{json, Value};

/// Every JSON pointer to a value in `v`, the document first.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| pointers(x, format!("{at}/{k}"), out)),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| pointers(x, format!("{at}/{i}"), out)),
        _ => {}
    }
}

/// A JSON pointer (`/panels/2/outline`) as the project writes paths (`panels[2].outline`).
fn path_of(pointer: &str, doc: &Value) -> String {
    let mut out = String::new();
    let mut at = doc;
    for step in pointer.split('/').skip(1) {
        match at {
            Value::Array(items) => {
                out += &format!("[{step}]");
                at = &items[step.parse::<usize>().unwrap()];
            }
            _ => {
                if !out.is_empty() {
                    out.push('.');
                }
                out += step;
                at = &at[step];
            }
        }
    }
    out
}

/// `path` is `place` or a value inside it.
fn within(path: &str, place: &str) -> bool {
    path == place
        || place.is_empty()
        || path.strip_prefix(place).is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
}

/// One document with one mistake: its text, and the path the error must name (`None`: it may
/// be refused anywhere, or not at all).
struct Mistake {
    text: String,
    place: Option<String>,
    exact: bool,
}

/// Each mistake a user makes at a value: another type, null, a huge number, a stray key, a
/// missing key (objects), an escaped key, a truncated document.
fn mistakes(doc: &Value) -> Vec<Mistake> {
    let mut at = Vec::new();
    pointers(doc, String::new(), &mut at);
    let mut out = Vec::new();
    for p in &at {
        let place = path_of(p, doc);
        let replaced =
            [json!("x"), json!(null), json!(7), json!([1]), json!({ "q": 1 }), json!(true), json!(-1)];
        for r in replaced {
            let mut d = doc.clone();
            *d.pointer_mut(p).unwrap() = r;
            out.push(Mistake { text: d.to_string(), place: Some(place.clone()), exact: false });
            let text = serde_json::to_string_pretty(&d).unwrap();
            out.push(Mistake { text, place: Some(place.clone()), exact: false });
        }
        let mut d = doc.clone();
        if let Some(Value::Object(m)) = d.pointer_mut(p) {
            m.insert("colour".into(), json!("brown"));
            let colour = if place.is_empty() { "colour".to_owned() } else { format!("{place}.colour") };
            out.push(Mistake { text: d.to_string(), place: Some(colour), exact: true });
            let keys: Vec<String> = doc.pointer(p).unwrap().as_object().unwrap().keys().cloned().collect();
            for k in keys {
                let mut d = doc.clone();
                d.pointer_mut(p).unwrap().as_object_mut().unwrap().remove(&k);
                let missing = if place.is_empty() { k.clone() } else { format!("{place}.{k}") };
                out.push(Mistake { text: d.to_string(), place: Some(missing), exact: true });
            }
        }
    }
    let text = serde_json::to_string_pretty(doc).unwrap();
    for cut in (0..text.len()).step_by(97) {
        out.push(Mistake { text: text[..cut].to_owned(), place: None, exact: false });
        out.push(Mistake {
            text: format!("{}1e999{}", &text[..cut], &text[cut..]),
            place: None,
            exact: false,
        });
    }
    out
}

/// Every mistake's error names its place; returns how many were refused.
fn agree<T: Read + PartialEq + std::fmt::Debug>(doc: &Value) -> usize {
    let good: T = cartonfold::from_json(&doc.to_string()).unwrap();
    // A key written with an escape is the same key.
    let escaped = doc.to_string().replace("\"line\"", "\"li\\u006ee\"");
    assert_eq!(cartonfold::from_json::<T>(&escaped).unwrap(), good);
    let mut failures = 0;
    for Mistake { text, place, exact } in mistakes(doc) {
        let Err(e) = cartonfold::from_json::<T>(&text) else { continue };
        failures += 1;
        if let Some(place) = place {
            let named = if exact { e.path == place } else { within(&e.path, &place) };
            assert!(named, "{e} for a mistake at {place:?} in {text}");
        }
    }
    failures
}

#[test]
fn json_errors_name_the_value_the_mistake_is_in() {
    let tray = serde_json::to_value(preset("tray", &PresetParams::default()).unwrap()).unwrap();
    let mut with_cell =
        serde_json::to_value(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let carton = Carton::from_spec(cartonfold::from_json(&with_cell.to_string()).unwrap()).unwrap();
    let cell = serde_json::to_value(paper_cell(&carton)).unwrap();
    with_cell["cell"] = cell.clone();
    let options = json!({ "rank": ["aerial", "maxDim"], "top": 5, "check": "sampled", "toleranceAngle": 2, "budget": 1e9 });
    let failed = agree::<CartonSpec>(&tray)
        + agree::<CartonSpec>(&with_cell)
        + agree::<CellSpec>(&cell)
        + agree::<PlanOptionsSpec>(&options);
    assert!(failed > 2_000, "only {failed} documents were refused");
}

/// What both parsers share with `JSON.parse`: a repeated key keeps its first place and its last
/// value; integers beyond 2^53 are the nearest double; a number beyond the doubles is not
/// finite (JavaScript reads it as Infinity) and is named.
#[test]
fn the_tree_reads_like_json_parse() {
    let v = cartonfold::parse_json(r#"{"a": 1, "b": [true, null], "a": "x"}"#).unwrap();
    let expected = Json::Object(vec![
        ("a".into(), Json::String("x".into())),
        ("b".into(), Json::Array(vec![Json::Bool(true), Json::Null])),
    ]);
    assert_eq!(v, expected);
    assert_eq!(
        cartonfold::parse_json("18446744073709551615").unwrap(),
        Json::Number(18_446_744_073_709_551_615.0)
    );
    assert_eq!(cartonfold::parse_json("-0.0").unwrap(), Json::Number(-0.0));
    let e = cartonfold::parse_json(r#"{"panels": [{"outline": [[1e999, 0]]}]}"#).unwrap_err();
    assert_eq!((e.code, e.path.as_str()), (cartonfold::ErrorCode::NotFinite, "panels[0].outline[0][0]"));
    let e = cartonfold::from_json::<PlanOptionsSpec>(r#"{"top": 1.5}"#).unwrap_err();
    assert_eq!(e.path, "top");
    let e = cartonfold::from_json::<PlanOptionsSpec>(r#"{"top": -1}"#).unwrap_err();
    assert!(e.message.contains("non-negative"), "{e}");
}
