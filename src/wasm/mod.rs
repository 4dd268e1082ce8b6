//! The JavaScript API (wasm32 only): the one module that touches wasm-bindgen, js-sys and
//! serde-wasm-bindgen. Everything crosses as plain data: results go through the JSON-compatible
//! serializer (plain objects, `null`, no `Map`), so `JSON.stringify` is lossless and equals the
//! CLI's JSON. Errors are real `Error` objects carrying `.code` and `.path`.
//!
//! It is built as two WebAssembly modules so that a page that only plans does not load the
//! dieline readers (`scripts/build-wasm`): the **planner** (the default build: the `Carton`
//! class, plans, poses, collisions, presets) and the **tools** (the `tools` feature: dieline
//! import and export, FOLD frames, the GoFa program), whose functions take a
//! carton spec. The npm package's JavaScript joins them into one API (`js/`).

use js_sys::{Array, Reflect};
use serde::de::DeserializeOwned;
use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::model::{self, SpecError};

#[cfg(not(feature = "tools"))]
mod planner;
#[cfg(feature = "tools")]
mod tools;

/// The planner's version.
#[wasm_bindgen]
pub fn version() -> String {
    crate::VERSION.to_owned()
}

/// An `Error` with `.code` and `.path`.
pub(crate) fn error(code: &str, path: &str, message: &str) -> JsValue {
    let text = if path.is_empty() { message.to_owned() } else { format!("{path}: {message}") };
    let e = js_sys::Error::new(&text);
    let _ = Reflect::set(&e, &"code".into(), &code.into());
    let _ = Reflect::set(&e, &"path".into(), &path.into());
    e.into()
}

pub(crate) fn spec_error(e: &SpecError) -> JsValue {
    error(e.code.as_str(), &e.path, &e.message)
}

pub(crate) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| error("internal", "", &e.to_string()))
}

/// The marker the JSON replacer puts in place of a NaN or infinite number (JSON has neither).
const NON_FINITE: &str = "\u{0}cartonfold:non-finite:";

// The one JS helper: `JSON.stringify` inside a JS try/catch, so that nothing a getter, a Proxy
// trap, a `toJSON` or a stack overflow (20,000 nested arrays) throws ever unwinds through a Rust
// frame — it would leave a carton borrowed and, after enough of them, the instance dead. A
// replacer written in Rust would itself run inside the recursion, so it is JS too.
#[wasm_bindgen(inline_js = r#"
export function cartonfoldReadJson(value, limit) {
  let text;
  try {
    text = JSON.stringify(value, (key, v) =>
      typeof v === 'number' && !Number.isFinite(v) ? '\u0000cartonfold:non-finite:' + v : v);
  } catch (e) {
    let why = 'a value it holds threw';
    try { if (e instanceof Error) why = String(e.message); } catch { /* a hostile error */ }
    return ['bad-argument', 'cannot be read as JSON: ' + why];
  }
  if (typeof text !== 'string') {
    return ['bad-argument', 'expected a JSON value (no functions, symbols or undefined)'];
  }
  if (text.length > limit) return ['too-many', 'more than ' + limit + ' characters of JSON'];
  return text;
}
"#)]
extern "C" {
    #[wasm_bindgen(js_name = cartonfoldReadJson)]
    fn read_json(value: &JsValue, limit: u32) -> JsValue;
}

/// The JSON text of a JS argument (see `read_json`); NaN and infinities, which JSON cannot
/// carry, are marked by the replacer, then reported with their path.
pub(crate) fn json_text(value: &JsValue, prefix: &str) -> Result<String, JsValue> {
    let read = read_json(value, MAX_ARGUMENT_CHARS as u32);
    let Some(text) = read.as_string() else {
        let failed: Array = read.unchecked_into();
        let (code, message) = (failed.get(0).as_string(), failed.get(1).as_string());
        return Err(error(&code.unwrap_or_default(), prefix, &message.unwrap_or_default()));
    };
    if text.contains("\\u0000cartonfold:non-finite:") {
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) {
            if let Some((at, x)) = first_non_finite(&v, String::new()) {
                let path = join(prefix, &at);
                return Err(error("not-finite", &path, &format!("{x} is not a finite number")));
            }
        }
    }
    Ok(text)
}

/// `prefix` (the argument's name) joined to a path inside it.
pub(crate) fn join(prefix: &str, inner: &str) -> String {
    match (prefix.is_empty(), matches!(inner, "" | "." | "?")) {
        (_, true) => prefix.to_owned(),
        (true, false) => inner.to_owned(),
        (false, false) if inner.starts_with('[') => format!("{prefix}{inner}"),
        (false, false) => format!("{prefix}.{inner}"),
    }
}

/// The path and text of the first marked non-finite number in `v`.
pub(crate) fn first_non_finite(v: &serde_json::Value, at: String) -> Option<(String, String)> {
    match v {
        serde_json::Value::String(s) => s.strip_prefix(NON_FINITE).map(|x| (at, x.to_owned())),
        serde_json::Value::Array(items) => {
            items.iter().enumerate().find_map(|(i, item)| first_non_finite(item, format!("{at}[{i}]")))
        }
        serde_json::Value::Object(map) => map.iter().find_map(|(k, item)| {
            first_non_finite(item, if at.is_empty() { k.clone() } else { format!("{at}.{k}") })
        }),
        _ => None,
    }
}

/// Deserializes `value` with field paths; `prefix` names the argument (`options`, `params`).
///
/// serde-wasm-bindgen reads only the fields a struct declares, so unknown fields would pass
/// silently; the value goes through its JSON text instead ([`json_text`]), parsed by the same
/// code as the CLI's files, which sees every key and reports the same paths and messages.
pub(crate) fn from_js<T: DeserializeOwned>(value: &JsValue, prefix: &str) -> Result<T, JsValue> {
    let text = json_text(value, prefix)?;
    crate::json::from_str(&text).map_err(|e| {
        let path = join(prefix, &e.path);
        spec_error(&model::syntax_error(crate::json::JsonError { path, ..e }))
    })
}

/// An optional object argument: `None` for undefined or null.
pub(crate) fn optional<T: DeserializeOwned>(value: &JsValue, prefix: &str) -> Result<Option<T>, JsValue> {
    if value.is_undefined() || value.is_null() {
        Ok(None)
    } else {
        from_js(value, prefix).map(Some)
    }
}

/// A string argument, refused by type before its characters are copied (the generated glue
/// would read any other value as a string and run off the end of the module's memory).
pub(crate) fn text(value: &JsValue, name: &str, limit: usize) -> Result<String, JsValue> {
    if !value.is_string() {
        return Err(error("bad-argument", name, &format!("expected a string, got {}", type_name(value))));
    }
    let chars = value.unchecked_ref::<js_sys::JsString>().length() as usize;
    if chars > limit {
        return Err(error("too-many", name, &format!("{chars} characters; at most {limit} are read")));
    }
    Ok(value.as_string().unwrap_or_default())
}

/// `typeof value`, for messages (`typeof` never throws, even on a revoked Proxy).
pub(crate) fn type_name(value: &JsValue) -> String {
    if value.is_null() {
        "null".to_owned()
    } else {
        value.js_typeof().as_string().unwrap_or_default()
    }
}

/// The most characters of JSON an argument may have: a carton spec's bound, for every argument.
pub(crate) const MAX_ARGUMENT_CHARS: usize = model::MAX_JSON_BYTES;
