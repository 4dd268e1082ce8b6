//! JSON documents read into typed specs, with the path of the first offending value.
//!
//! serde_json reports where it stopped (line and column) but not in which field. A wrapping
//! deserializer that tracks the path costs a copy of every visitor (80 KB of the WebAssembly
//! module); instead, on the rare failure, [`path_at`] re-reads the text up to that position and
//! names the value it was in: `panels[2].outline[0]`, `cell.robot`, or `""` for the document.

use serde::de::DeserializeOwned;

/// A document that is not the expected JSON: where, and what serde said.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JsonError {
    /// The offending value (`creases[0].final`); a missing field is named in the path itself.
    pub path: String,
    /// serde's message without its "at line … column …" suffix.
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

/// Parses `text` into `T`.
///
/// # Errors
/// A [`JsonError`] naming the value serde stopped in.
pub fn from_str<T: DeserializeOwned>(text: &str) -> Result<T, JsonError> {
    serde_json::from_str(text).map_err(|e| {
        let full = e.to_string();
        let message = match full.rfind(" at line ") {
            Some(i) if e.line() > 0 => full[..i].to_owned(),
            _ => full,
        };
        let data = e.classify() == serde_json::error::Category::Data;
        let path = path_at(text, offset(text, e.line(), e.column()), data);
        let missing = message.strip_prefix("missing field `").and_then(|m| m.split('`').next());
        let path = match missing {
            Some(field) => join_key(&path.object, field),
            None => path.value,
        };
        JsonError { path, message }
    })
}

/// The byte offset of serde_json's (1-based line, column): the bytes read when it stopped.
fn offset(text: &str, line: usize, column: usize) -> usize {
    if line == 0 {
        return text.len();
    }
    let start: usize = text.split_inclusive('\n').take(line - 1).map(str::len).sum();
    (start + column).min(text.len())
}

/// Where an offset lies: the value being read, and the innermost object around it.
struct At {
    value: String,
    object: String,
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

/// Names the value that the first `end` bytes of `text` stop in. `data`: serde refused a value
/// it had read (a type or range error), so the value just completed is the one at fault; a
/// syntax error after a complete value is its container's.
fn path_at(text: &str, end: usize, data: bool) -> At {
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
    if in_scalar && serde_json::from_str::<serde_json::Value>(&text[scalar_start..end]).is_ok() {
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
    let mut object = String::new();
    let depth = stack.len();
    for (n, frame) in stack.iter().enumerate() {
        if frame.object {
            object.clone_from(&value);
        }
        let named = match frame.slot {
            Slot::Empty => false,
            Slot::Reading => true,
            // An unknown key, or a value serde read whole and refused.
            Slot::Key | Slot::Done => data && n + 1 == depth,
        };
        if named && frame.object {
            value = join_key(&value, &frame.key);
        } else if named {
            value = format!("{value}[{}]", frame.index);
        }
    }
    // serde_json reports a missing field after the object's `}`: that object is the value.
    if text[..end].trim_end().ends_with('}') {
        object.clone_from(&value);
    }
    At { value, object }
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
