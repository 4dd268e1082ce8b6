//! What both modules' bindings share: errors as JS `Error`s, JS values read as JSON trees, results
//! as plain data.

use js_sys::{Array, Reflect};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::error::{Error, ErrorCode};
use crate::json::{At, Json, JsonError, Read};
use crate::model::{self, CartonSpec};

/// The planner's [`Error`] as a JS `Error` with `.code` and `.path`: the code is the core's,
/// never chosen here.
pub(crate) fn js_error(e: &Error) -> JsValue {
    let js = js_sys::Error::new(&e.to_string());
    let _ = Reflect::set(&js, &"code".into(), &e.code.as_str().into());
    let _ = Reflect::set(&js, &"path".into(), &e.path.as_str().into());
    js.into()
}

/// A JS `Error` of `code` at `path`.
pub(crate) fn error(code: ErrorCode, path: &str, message: &str) -> JsValue {
    js_error(&Error::new(code, path, message))
}

pub(crate) fn to_js<T: Serialize + ?Sized>(value: &T) -> Result<JsValue, JsValue> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| error(ErrorCode::Internal, "", &e.to_string()))
}

/// The marker the JSON replacer puts in place of a NaN or infinite number (JSON has neither).
const NON_FINITE: &str = "\u{0}cartonfold:non-finite:";

// The one JS helper: `JSON.stringify` inside a JS try/catch, so that nothing a getter, a Proxy
// trap, a `toJSON` or a stack overflow (20,000 nested arrays) throws ever unwinds through a Rust
// frame — it would leave a carton borrowed and, after enough of them, the instance dead. A
// replacer written in Rust would itself run inside the recursion, so it is JS too. Then
// `JSON.parse` makes the text a plain tree (no getters, no prototypes) that Rust walks; a text
// argument (`isText`) is only parsed. It returns `{ value }`, or `{ code, message }`.
#[wasm_bindgen(inline_js = r#"
export function cartonfoldReadJson(value, limit, isText) {
  let text = value;
  if (!isText) {
    try {
      text = JSON.stringify(value, (key, v) =>
        typeof v === 'number' && !Number.isFinite(v) ? '\u0000cartonfold:non-finite:' + v : v);
    } catch (e) {
      let why = 'a value it holds threw';
      try { if (e instanceof Error) why = String(e.message); } catch { /* a hostile error */ }
      return { code: 'bad-argument', message: 'cannot be read as JSON: ' + why };
    }
    if (typeof text !== 'string') {
      return { code: 'bad-argument', message: 'expected a JSON value (no functions, symbols or undefined)' };
    }
  }
  if (text.length > limit) return { code: 'too-many', message: 'more than ' + limit + ' characters of JSON' };
  try {
    return { value: JSON.parse(text) };
  } catch (e) {
    return { code: 'syntax', message: String(e.message) };
  }
}
"#)]
extern "C" {
    #[wasm_bindgen(js_name = cartonfoldReadJson)]
    fn read_json(value: &JsValue, limit: u32, is_text: bool) -> JsValue;
}

/// How deep a tree may nest (serde_json's limit for the CLI's files, so both refuse the same).
const MAX_DEPTH: usize = 128;

/// A JS argument (or, `is_text`, a JSON text) as a [`Json`] tree; `at` names the argument.
fn tree_of(value: &JsValue, is_text: bool, at: &At) -> Result<Json, JsValue> {
    let read = read_json(value, MAX_ARGUMENT_CHARS as u32, is_text);
    let field = |name: &str| Reflect::get(&read, &name.into()).unwrap_or(JsValue::UNDEFINED);
    if let Some(code) = field("code").as_string() {
        let code = match code.as_str() {
            "bad-argument" => ErrorCode::BadArgument,
            "too-many" => ErrorCode::TooMany,
            _ => ErrorCode::Syntax,
        };
        return Err(error(code, &at.path(), &field("message").as_string().unwrap_or_default()));
    }
    tree(&field("value"), at, 0).map_err(|e| js_error(&model::json_error(e)))
}

/// Walks a tree `JSON.parse` made: plain objects, arrays, strings, numbers, booleans and null.
fn tree(v: &JsValue, at: &At, depth: usize) -> Result<Json, JsonError> {
    if depth > MAX_DEPTH {
        return Err(at.error(format!("nested more than {MAX_DEPTH} deep")));
    }
    if v.is_null() {
        Ok(Json::Null)
    } else if let Some(b) = v.as_bool() {
        Ok(Json::Bool(b))
    } else if let Some(x) = v.as_f64() {
        Ok(Json::Number(x))
    } else if let Some(s) = v.as_string() {
        Ok(match s.strip_prefix(NON_FINITE) {
            Some("-Infinity") => Json::Number(f64::NEG_INFINITY),
            Some("Infinity") => Json::Number(f64::INFINITY),
            Some(_) => Json::Number(f64::NAN),
            None => Json::String(s),
        })
    } else if Array::is_array(v) {
        let items: &Array = v.unchecked_ref();
        let mut out = Vec::with_capacity(items.length() as usize);
        for i in 0..items.length() {
            out.push(tree(&items.get(i), &at.index(i as usize), depth + 1)?);
        }
        Ok(Json::Array(out))
    } else {
        let keys = js_sys::Object::keys(v.unchecked_ref::<js_sys::Object>());
        let mut entries = Vec::with_capacity(keys.length() as usize);
        for key in keys.iter() {
            let item = Reflect::get(v, &key).unwrap_or(JsValue::NULL);
            let key = key.as_string().unwrap_or_default();
            let value = tree(&item, &at.key(&key), depth + 1)?;
            entries.push((key, value));
        }
        Ok(Json::Object(entries))
    }
}

/// The place an argument named `prefix` (`options`, `params`; `""` for a spec) starts at.
fn root(prefix: &str) -> At<'_> {
    if prefix.is_empty() {
        At::ROOT
    } else {
        At::ROOT.key(prefix)
    }
}

/// Reads `value` with field paths; `prefix` names the argument (`options`, `params`).
///
/// serde-wasm-bindgen would read only the fields a type declares, so unknown fields would pass
/// silently; the value goes through `JSON.stringify` and `JSON.parse` instead ([`read_json`]),
/// and the same readers as the CLI's files (`crate::json`) see every key and report the same
/// paths and messages.
pub(crate) fn from_js<T: Read>(value: &JsValue, prefix: &str) -> Result<T, JsValue> {
    let at = root(prefix);
    let at = &at;
    let tree = tree_of(value, false, at)?;
    T::read(&tree, at).map_err(|e| js_error(&model::json_error(e)))
}

/// An optional object argument: `None` for undefined or null.
pub(crate) fn optional<T: Read>(value: &JsValue, prefix: &str) -> Result<Option<T>, JsValue> {
    if value.is_undefined() || value.is_null() {
        Ok(None)
    } else {
        from_js(value, prefix).map(Some)
    }
}

/// A carton from its spec object or its JSON text (the planner's `specJson()`, a file's text).
pub(crate) fn carton_of(spec: &JsValue) -> Result<model::Carton, JsValue> {
    let spec: CartonSpec = if spec.is_string() {
        let tree = tree_of(spec, true, &At::ROOT)?;
        CartonSpec::read(&tree, &At::ROOT).map_err(|e| js_error(&model::json_error(e)))?
    } else {
        from_js(spec, "")?
    };
    model::Carton::from_spec(spec).map_err(|e| js_error(&e))
}

/// A string argument, refused by type before its characters are copied (the generated glue
/// would read any other value as a string and run off the end of the module's memory).
pub(crate) fn text(value: &JsValue, name: &str, limit: usize) -> Result<String, JsValue> {
    if !value.is_string() {
        return Err(error(
            ErrorCode::BadArgument,
            name,
            &format!("expected a string, got {}", type_name(value)),
        ));
    }
    let chars = value.unchecked_ref::<js_sys::JsString>().length() as usize;
    if chars > limit {
        return Err(error(
            ErrorCode::TooMany,
            name,
            &format!("{chars} characters; at most {limit} are read"),
        ));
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
