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

mod bridge;
#[cfg(not(feature = "tools"))]
mod planner;
#[cfg(feature = "tools")]
mod tools;

use wasm_bindgen::prelude::*;

/// The planner's version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_owned()
}
