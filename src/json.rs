//! JSON documents read into typed specs, with the path of the first offending value.

use std::collections::BTreeMap;

use crate::decimal::Num;
use crate::error::ErrorCode;

/// A document that is not the expected JSON: where, and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JsonError {
    /// [`ErrorCode::Syntax`] (not JSON, a wrong type, a missing or unknown field), or
    /// [`ErrorCode::NotFinite`] (a number no double holds, or NaN from JavaScript).
    pub code: ErrorCode,
    /// The offending value (`creases[0].final`); a missing field is named in the path itself.
    pub path: String,
    /// What is wrong, without a position suffix.
    pub message: String,
}

impl std::fmt::Display for JsonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.path.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for JsonError {}

/// A parsed JSON value.
#[derive(Clone, Debug, PartialEq)]
pub enum Json {
    /// `null`
    Null,
    /// `true` or `false`
    Bool(bool),
    /// A number (NaN or infinite only when JavaScript passed one).
    Number(f64),
    /// A string.
    String(String),
    /// An array.
    Array(Vec<Json>),
    /// An object's entries in document order, each key once.
    Object(Vec<(String, Json)>),
}

impl Json {
    /// The value as serde words it in a message: `string "x"`, `number 7`, `an array`.
    fn describe(&self) -> String {
        match self {
            Json::Null => "null".to_owned(),
            Json::Bool(b) => format!("boolean `{b}`"),
            Json::Number(x) => format!("number `{}`", Num(*x)),
            Json::String(s) => format!("string {s:?}"),
            Json::Array(_) => "an array".to_owned(),
            Json::Object(_) => "an object".to_owned(),
        }
    }
}

/// Where a value sits in its document: a chain of keys and indices, written out only when an
/// error names it.
#[derive(Clone, Copy)]
pub struct At<'a> {
    up: Option<&'a At<'a>>,
    step: Step<'a>,
}

#[derive(Clone, Copy)]
enum Step<'a> {
    Root,
    Key(&'a str),
    Index(usize),
}

impl<'a> At<'a> {
    /// The document itself.
    pub const ROOT: At<'static> = At { up: None, step: Step::Root };

    /// The value under `key` of this object.
    #[must_use]
    pub fn key(&'a self, key: &'a str) -> At<'a> {
        At { up: Some(self), step: Step::Key(key) }
    }

    /// The element `index` of this array.
    #[must_use]
    pub fn index(&'a self, index: usize) -> At<'a> {
        At { up: Some(self), step: Step::Index(index) }
    }

    /// `panels[2].outline`, or `""` for the document.
    #[must_use]
    pub fn path(&self) -> String {
        let mut steps = Vec::new();
        let mut at = Some(self);
        while let Some(a) = at {
            steps.push(a.step);
            at = a.up;
        }
        let mut out = String::new();
        for step in steps.iter().rev() {
            match step {
                Step::Root => {}
                Step::Key(k) if out.is_empty() => out.push_str(k),
                Step::Key(k) => {
                    out.push('.');
                    out.push_str(k);
                }
                Step::Index(i) => {
                    out.push('[');
                    out.push_str(&i.to_string());
                    out.push(']');
                }
            }
        }
        out
    }

    /// A syntax error at this value.
    #[must_use]
    pub fn error(&self, message: impl Into<String>) -> JsonError {
        JsonError { code: ErrorCode::Syntax, path: self.path(), message: message.into() }
    }

    /// `invalid type: string "x", expected a number`.
    #[must_use]
    pub fn invalid_type(&self, found: &Json, expected: &str) -> JsonError {
        self.error(format!("invalid type: {}, expected {expected}", found.describe()))
    }
}

/// A type read from a [`Json`] value.
pub trait Read: Sized {
    /// Reads `v`, the value at `at`.
    ///
    /// # Errors
    /// A [`JsonError`] naming the first value that does not fit.
    fn read(v: &Json, at: &At) -> Result<Self, JsonError>;
}

/// Parses `text` (serde_json) and reads `T` from it.
///
/// # Errors
/// A [`JsonError`] naming the value the text or the reader stopped in.
pub fn from_str<T: Read>(text: &str) -> Result<T, JsonError> {
    T::read(&parse(text)?, &At::ROOT)
}

/// Parses `text` into a tree.
///
/// # Errors
/// A [`JsonError`] naming the value serde_json stopped in: [`ErrorCode::Syntax`], or
/// [`ErrorCode::NotFinite`] for a number beyond the doubles (`1e999`, which `JSON.parse`
/// reads as Infinity).
pub fn parse(text: &str) -> Result<Json, JsonError> {
    serde_json::from_str(text).map_err(|e| {
        let full = e.to_string();
        let message = match full.rfind(" at line ") {
            Some(i) if e.line() > 0 => full[..i].to_owned(),
            _ => full,
        };
        let path = path_at(text, offset(text, e.line(), e.column()));
        let code =
            if message.starts_with("number out of range") { ErrorCode::NotFinite } else { ErrorCode::Syntax };
        JsonError { code, path, message }
    })
}

impl<'de> serde::Deserialize<'de> for Json {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Json, D::Error> {
        deserializer.deserialize_any(JsonVisitor)
    }
}

struct JsonVisitor;

impl<'de> serde::de::Visitor<'de> for JsonVisitor {
    type Value = Json;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_unit<E>(self) -> Result<Json, E> {
        Ok(Json::Null)
    }
    fn visit_bool<E>(self, v: bool) -> Result<Json, E> {
        Ok(Json::Bool(v))
    }
    // Integers become the nearest double, as `JSON.parse` reads them.
    #[allow(clippy::cast_precision_loss)]
    fn visit_i64<E>(self, v: i64) -> Result<Json, E> {
        Ok(Json::Number(v as f64))
    }
    #[allow(clippy::cast_precision_loss)]
    fn visit_u64<E>(self, v: u64) -> Result<Json, E> {
        Ok(Json::Number(v as f64))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Json, E> {
        Ok(Json::Number(v))
    }
    fn visit_str<E>(self, v: &str) -> Result<Json, E> {
        Ok(Json::String(v.to_owned()))
    }
    fn visit_string<E>(self, v: String) -> Result<Json, E> {
        Ok(Json::String(v))
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Json, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element()? {
            items.push(item);
        }
        Ok(Json::Array(items))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Json, A::Error> {
        let mut entries: Vec<(String, Json)> = Vec::new();
        while let Some((key, value)) = map.next_entry::<String, Json>()? {
            insert(&mut entries, key, value);
        }
        Ok(Json::Object(entries))
    }
}

/// Adds an object's entry: a repeated key keeps its place and takes the new value.
fn insert(entries: &mut Vec<(String, Json)>, key: String, value: Json) {
    match entries.iter_mut().find(|(k, _)| *k == key) {
        Some(entry) => entry.1 = value,
        None => entries.push((key, value)),
    }
}

/// An object's fields, checked against the names its type declares.
pub struct Fields<'a> {
    entries: &'a [(String, Json)],
    at: &'a At<'a>,
}

impl<'a> Fields<'a> {
    /// `v` as an object whose keys are all in `names` (the first other key is refused).
    ///
    /// # Errors
    /// `v` is not an object, or has a key `names` lacks.
    pub fn new(v: &'a Json, at: &'a At<'a>, names: &[&str]) -> Result<Fields<'a>, JsonError> {
        let Json::Object(entries) = v else {
            return Err(at.invalid_type(v, "an object"));
        };
        if let Some((key, _)) = entries.iter().find(|(k, _)| !names.contains(&k.as_str())) {
            let expected = names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ");
            let message = format!("unknown field `{key}`, expected one of {expected}");
            return Err(at.key(key).error(message));
        }
        Ok(Fields { entries, at })
    }

    fn get(&self, key: &str) -> Option<&'a Json> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    /// A field that must be there.
    ///
    /// # Errors
    /// It is missing, or does not read as `T`.
    #[inline(never)]
    pub fn req<T: Read>(&self, key: &str) -> Result<T, JsonError> {
        match self.get(key) {
            Some(v) => T::read(v, &self.at.key(key)),
            None => Err(self.at.key(key).error(format!("missing field `{key}`"))),
        }
    }

    /// A field that may be missing (or null): `None` then.
    ///
    /// # Errors
    /// It does not read as `T`.
    #[inline(never)]
    pub fn opt<T: Read>(&self, key: &str) -> Result<Option<T>, JsonError> {
        match self.get(key) {
            Some(Json::Null) | None => Ok(None),
            Some(v) => T::read(v, &self.at.key(key)).map(Some),
        }
    }

    /// A field that may be missing: `default` then (null is a wrong type, as for `req`).
    ///
    /// # Errors
    /// It does not read as `T`.
    #[inline(never)]
    pub fn or<T: Read>(&self, key: &str, default: T) -> Result<T, JsonError> {
        match self.get(key) {
            Some(v) => T::read(v, &self.at.key(key)),
            None => Ok(default),
        }
    }

    /// A field that may be missing: `T::default()` then.
    ///
    /// # Errors
    /// It does not read as `T`.
    #[inline(never)]
    pub fn or_default<T: Read + Default>(&self, key: &str) -> Result<T, JsonError> {
        self.or(key, T::default())
    }
}

impl Read for f64 {
    fn read(v: &Json, at: &At) -> Result<f64, JsonError> {
        match v {
            Json::Number(x) if x.is_finite() => Ok(*x),
            Json::Number(x) => Err(JsonError {
                code: ErrorCode::NotFinite,
                path: at.path(),
                message: format!("{} is not a finite number", Num(*x)),
            }),
            _ => Err(at.invalid_type(v, "a number")),
        }
    }
}

/// A whole number in `0..=max`.
fn whole(v: &Json, at: &At, max: f64) -> Result<f64, JsonError> {
    let x = f64::read(v, at).map_err(|e| {
        if matches!(v, Json::Number(_)) {
            e
        } else {
            at.invalid_type(v, "an integer")
        }
    })?;
    if x.fract() != 0.0 {
        Err(at.invalid_type(v, "an integer"))
    } else if x < 0.0 {
        Err(at.error(format!("invalid value: `{}`, expected a non-negative integer", Num(x))))
    } else if x > max {
        Err(at.error(format!("invalid value: `{}`, expected an integer at most {}", Num(x), Num(max))))
    } else {
        Ok(x)
    }
}

impl Read for u64 {
    // The largest double below 2^64 is the largest whole number both sides read the same.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    fn read(v: &Json, at: &At) -> Result<u64, JsonError> {
        whole(v, at, 18_446_744_073_709_549_568.0).map(|x| x as u64)
    }
}

impl Read for usize {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss, clippy::cast_precision_loss)]
    fn read(v: &Json, at: &At) -> Result<usize, JsonError> {
        let max = if usize::BITS == 32 { f64::from(u32::MAX) } else { 18_446_744_073_709_549_568.0 };
        whole(v, at, max).map(|x| x as usize)
    }
}

impl Read for bool {
    fn read(v: &Json, at: &At) -> Result<bool, JsonError> {
        match v {
            Json::Bool(b) => Ok(*b),
            _ => Err(at.invalid_type(v, "a boolean")),
        }
    }
}

impl Read for String {
    fn read(v: &Json, at: &At) -> Result<String, JsonError> {
        match v {
            Json::String(s) => Ok(s.clone()),
            _ => Err(at.invalid_type(v, "a string")),
        }
    }
}

impl Read for Json {
    fn read(v: &Json, _: &At) -> Result<Json, JsonError> {
        Ok(v.clone())
    }
}

impl<T: Read> Read for Option<T> {
    fn read(v: &Json, at: &At) -> Result<Option<T>, JsonError> {
        match v {
            Json::Null => Ok(None),
            _ => T::read(v, at).map(Some),
        }
    }
}

impl<T: Read> Read for Vec<T> {
    fn read(v: &Json, at: &At) -> Result<Vec<T>, JsonError> {
        let Json::Array(items) = v else {
            return Err(at.invalid_type(v, "an array"));
        };
        items.iter().enumerate().map(|(i, item)| T::read(item, &at.index(i))).collect()
    }
}

impl<T: Read, const N: usize> Read for [T; N] {
    fn read(v: &Json, at: &At) -> Result<[T; N], JsonError> {
        match v {
            Json::Array(items) if items.len() != N => {
                Err(at.error(format!("invalid length {}, expected an array of length {N}", items.len())))
            }
            _ => {
                let items = Vec::<T>::read(v, at)?;
                items.try_into().map_err(|_| at.error("invalid length"))
            }
        }
    }
}

impl<T: Read> Read for BTreeMap<String, T> {
    fn read(v: &Json, at: &At) -> Result<BTreeMap<String, T>, JsonError> {
        let Json::Object(entries) = v else {
            return Err(at.invalid_type(v, "an object"));
        };
        entries.iter().map(|(k, item)| Ok((k.clone(), T::read(item, &at.key(k))?))).collect()
    }
}

/// The byte offset of serde_json's (1-based line, column): the bytes read when it stopped.
fn offset(text: &str, line: usize, column: usize) -> usize {
    if line == 0 {
        return text.len();
    }
    let start: usize = text.split_inclusive('\n').take(line - 1).map(str::len).sum();
    (start + column).min(text.len())
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Slot {
    /// Before an object's key, or an array's next element.
    Empty,
    /// After an object's key, before its `:`.
    Key,
    /// Inside the value under `key` or at `index`.
    Reading,
    /// Just after that value, before the `,` or the end.
    Done,
}

struct Frame {
    object: bool,
    key: String,
    index: usize,
    slot: Slot,
}

/// Names the value that the first `end` bytes of `text` stop in (a syntax error after a complete
/// value is its container's).
fn path_at(text: &str, end: usize) -> String {
    let bytes = &text.as_bytes()[..end];
    let mut stack: Vec<Frame> = Vec::new();
    let mut in_scalar = false;
    let mut scalar_start = 0;
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        i += 1;
        if in_scalar && !is_scalar_byte(b) {
            in_scalar = false;
            set_slot(&mut stack, Slot::Done);
        }
        match b {
            b' ' | b'\t' | b'\n' | b'\r' => {}
            b':' => {
                if let Some(top) = stack.last_mut().filter(|top| top.slot == Slot::Key) {
                    top.slot = Slot::Reading;
                }
            }
            b'{' | b'[' => {
                set_slot(&mut stack, Slot::Reading);
                stack.push(Frame { object: b == b'{', key: String::new(), index: 0, slot: Slot::Empty });
            }
            b'}' | b']' => {
                stack.pop();
                set_slot(&mut stack, Slot::Done);
            }
            b',' => {
                if let Some(top) = stack.last_mut() {
                    top.index += usize::from(!top.object);
                    top.slot = Slot::Empty;
                }
            }
            b'"' => {
                let start = i;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                if i >= bytes.len() {
                    break; // a string cut short names nothing yet
                }
                let raw = &text[start..i];
                i += 1;
                match stack.last_mut() {
                    Some(top) if top.object && top.slot == Slot::Empty => {
                        top.key = unescape(raw);
                        top.slot = Slot::Key;
                    }
                    _ => set_slot(&mut stack, Slot::Done),
                }
            }
            _ if in_scalar => {}
            _ => {
                in_scalar = true;
                scalar_start = i - 1;
                set_slot(&mut stack, Slot::Reading);
            }
        }
    }
    // A number the text ends on was read whole; a literal cut short (`tru`) was not.
    if in_scalar && serde_json::from_str::<Json>(&text[scalar_start..end]).is_ok() {
        set_slot(&mut stack, Slot::Done);
    }
    // A value refused by its first byte (an object where a number goes) is reported before it.
    let next = text.as_bytes()[end..].iter().find(|b| !b.is_ascii_whitespace());
    if next.is_some_and(|b| !matches!(b, b',' | b':' | b']' | b'}')) {
        if let Some(top) = stack.last_mut().filter(|top| !top.object && top.slot == Slot::Empty) {
            top.slot = Slot::Reading;
        }
    }
    let mut value = String::new();
    for frame in &stack {
        if frame.slot == Slot::Reading && frame.object {
            value = join_key(&value, &frame.key);
        } else if frame.slot == Slot::Reading {
            value = format!("{value}[{}]", frame.index);
        }
    }
    value
}

/// The innermost container's current value moves to `slot` (an object's only once keyed; a
/// second value without a comma is a syntax error of the container, not a new element).
fn set_slot(stack: &mut [Frame], slot: Slot) {
    if let Some(top) = stack.last_mut() {
        let keyless = top.object && top.slot == Slot::Empty;
        let second = slot == Slot::Reading && top.slot == Slot::Done;
        if !(keyless || second) {
            top.slot = slot;
        }
    }
}

fn is_scalar_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'-' | b'+' | b'.')
}

fn join_key(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

/// A key's text; escapes decoded where serde_json would accept them, kept as written otherwise.
fn unescape(raw: &str) -> String {
    if raw.contains('\\') {
        serde_json::from_str(&format!("\"{raw}\"")).unwrap_or_else(|_| raw.to_owned())
    } else {
        raw.to_owned()
    }
}
