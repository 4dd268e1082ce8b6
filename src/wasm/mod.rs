//! The JavaScript API (wasm32 only): the one module that touches wasm-bindgen, js-sys and
//! serde-wasm-bindgen.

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

/// The heap: talc, in place of Rust's default dlmalloc for wasm32.
#[global_allocator]
static HEAP: talc::wasm::WasmDynamicTalc = talc::wasm::new_wasm_dynamic_allocator();
