//! The tools module's bindings: dieline import and export, FOLD frames, the GoFa program.

use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::bridge::{carton_of, from_js, js_error, optional, text, to_js};
use crate::dieline::{self, Format, ImportOptions};
use crate::export::{self, ExportOptionsSpec};
use crate::model::Carton;

/// The carton from the planner's `specJson()` (or a spec object).
fn carton(spec: &JsValue) -> Result<Carton, JsValue> {
    carton_of(spec)
}

fn format(value: &JsValue) -> Result<Format, JsValue> {
    Format::parse(&text(value, "format", 16)?).map_err(|e| js_error(&e))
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
    let imported = dieline::import(&file, format, &options).map_err(|e| js_error(&e))?;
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
    dieline::fold::frames(&carton, &order).map_err(|e| js_error(&e))
}

/// The GoFa program for `order` (crease ids), made as `options` say (`{ cell, check, rank,
/// rankBy, allowUnsafe }`, every field optional; `check`, `rank` and `rankBy` as the plan reports
/// them). Without `cell`, the carton's own cell, completed by the paper's placed for this blank
/// where it has no robot. A program that is not verified safe is refused (code `unsafe`, naming
/// the fold) unless `allowUnsafe` asks for a marked draft.
#[wasm_bindgen(js_name = gofaProgram)]
pub fn gofa_program(spec: JsValue, order: JsValue, options: JsValue) -> Result<JsValue, JsValue> {
    to_js(&program(&spec, &order, &options)?)
}

/// The same program as a RAPID module (a draft's starts with its warning block).
#[wasm_bindgen]
pub fn rapid(spec: JsValue, order: JsValue, options: JsValue) -> Result<String, JsValue> {
    Ok(export::rapid(&program(&spec, &order, &options)?))
}

/// For each order of `orders`, whether its program (made as `options` say, as a draft) is
/// executable as far as the export can verify: `{ executable, unsafe }` with the header's
/// `unverified` lines, or `{ executable: false, error: { code, path, message } }` for an order
/// that cannot be exported at all. For a plan's table: one call checks many rows.
#[wasm_bindgen(js_name = exportVerdicts)]
pub fn export_verdicts(spec: JsValue, orders: JsValue, options: JsValue) -> Result<JsValue, JsValue> {
    #[derive(Serialize)]
    struct Refusal {
        code: &'static str,
        path: String,
        message: String,
    }
    #[derive(Serialize)]
    struct Verdict {
        executable: bool,
        #[serde(rename = "unsafe")]
        unsafe_because: Vec<String>,
        #[serde(skip_serializing_if = "Option::is_none")]
        error: Option<Refusal>,
    }
    let carton = carton(&spec)?;
    let orders: Vec<Vec<String>> = from_js(&orders, "orders")?;
    let (carton, options) = exporting(carton, &options)?;
    let options = export::ExportOptions { allow_unsafe: true, ..options };
    let verdicts: Vec<Verdict> = orders
        .iter()
        .map(|order| match export::gofa_program(&carton, order, &options) {
            Ok(p) => Verdict {
                executable: p.header.unverified.is_empty(),
                unsafe_because: p.header.unverified,
                error: None,
            },
            Err(e) => Verdict {
                executable: false,
                unsafe_because: Vec::new(),
                error: Some(Refusal { code: e.code.as_str(), path: e.path, message: e.message }),
            },
        })
        .collect();
    to_js(&verdicts)
}

/// `carton` with the options' cell in place of its own, when given, and the export options.
fn exporting(mut carton: Carton, options: &JsValue) -> Result<(Carton, export::ExportOptions), JsValue> {
    let spec: ExportOptionsSpec = optional(options, "options")?.unwrap_or_default();
    if let Some(cell) = spec.cell.clone() {
        carton = carton.with_cell(cell).map_err(|e| js_error(&e))?;
    }
    Ok((carton, spec.to_options().map_err(|e| js_error(&e))?))
}

fn program(spec: &JsValue, order: &JsValue, options: &JsValue) -> Result<export::Program, JsValue> {
    let carton = carton(spec)?;
    let order: Vec<String> = from_js(order, "order")?;
    let (carton, options) = exporting(carton, options)?;
    export::gofa_program(&carton, &order, &options).map_err(|e| js_error(&e))
}
