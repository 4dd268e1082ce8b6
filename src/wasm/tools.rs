//! The tools module's bindings: what a plan is read from and written to. Each function takes
//! the carton as its spec (the planner's `carton.spec()`), validated again here; the package's
//! JavaScript calls them from the `Carton` methods and `importCarton` of its one API.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::{carton_of, error, from_js, optional, spec_error, text, to_js};
use crate::cell::CellSpec;
use crate::dieline::{self, Format, ImportError, ImportOptions};
use crate::export;
use crate::model::Carton;

fn import_error(e: &ImportError) -> JsValue {
    error(e.code.as_str(), &e.at, &e.message)
}

/// The carton from the planner's `specJson()` (or a spec object).
fn carton(spec: &JsValue) -> Result<Carton, JsValue> {
    carton_of(spec)
}

fn format(value: &JsValue) -> Result<Format, JsValue> {
    Format::parse(&text(value, "format", 16)?).map_err(|e| import_error(&e))
}

/// Reads a FOLD, CF2 or DXF text: `{ spec, warnings }`, the validated spec as JSON text (for
/// the planner's `Carton`, every number exact) and what the reader skipped or guessed. Errors
/// name the line, entity, panel or option at fault (`.path`).
#[wasm_bindgen(js_name = importSpec)]
pub fn import_spec(file: JsValue, format_name: JsValue, options: JsValue) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Imported<'a> {
        spec: String,
        warnings: &'a [String],
    }
    let file = text(&file, "text", dieline::MAX_FILE_BYTES)?;
    let format = format(&format_name)?;
    let options: ImportOptions = optional(&options, "options")?.unwrap_or_default();
    let imported = dieline::import(&file, format, &options).map_err(|e| import_error(&e))?;
    let spec = serde_json::to_string(&imported.carton.spec).unwrap_or_default();
    to_js(&Imported { spec, warnings: &imported.warnings })
}

/// The blank as a dieline file: `"fold"` (a FOLD crease pattern), `"cf2"` or `"dxf"`.
#[wasm_bindgen]
pub fn dieline(spec: JsValue, format_name: JsValue) -> Result<String, JsValue> {
    let format = format(&format_name)?;
    Ok(dieline::write(&carton(&spec)?, format))
}

/// `order` (crease ids, every folded crease once) as a multi-frame FOLD animation (JSON text):
/// the crease pattern, then one 3D frame per state S0 … Sk.
#[wasm_bindgen(js_name = foldFrames)]
pub fn fold_frames(spec: JsValue, order: JsValue) -> Result<String, JsValue> {
    let carton = carton(&spec)?;
    let order: Vec<String> = from_js(&order, "order")?;
    dieline::fold::frames(&carton, &order).map_err(|e| import_error(&e))
}

/// The GoFa program for `order` (crease ids) with `cell` (omitted: the carton's own cell, or
/// the paper's cell placed for this blank).
#[wasm_bindgen(js_name = gofaProgram)]
pub fn gofa_program(spec: JsValue, order: JsValue, cell: JsValue) -> Result<JsValue, JsValue> {
    to_js(&program(&spec, &order, &cell)?)
}

/// The same program as a RAPID module.
#[wasm_bindgen]
pub fn rapid(spec: JsValue, order: JsValue, cell: JsValue) -> Result<String, JsValue> {
    Ok(export::rapid(&program(&spec, &order, &cell)?))
}

fn program(spec: &JsValue, order: &JsValue, cell: &JsValue) -> Result<export::Program, JsValue> {
    let mut carton = carton(spec)?;
    let order: Vec<String> = from_js(order, "order")?;
    if let Some(cell) = optional::<CellSpec>(cell, "cell")? {
        carton = carton.with_cell(cell).map_err(|e| spec_error(&e))?;
    }
    export::gofa_program(&carton, &order, None, &[]).map_err(|e| error("bad-order", &e.path, &e.message))
}
