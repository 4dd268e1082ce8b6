//! The chosen sequence as a program for the GoFa cell: `cartonfold/gofa-program@1` JSON (schema
//! in `schema/gofa-program.schema.json`) and the same program as a RAPID module.
//!
//! Per fold: approach (the grasp pose backed off along the tool axis), grasp (both cup rows,
//! vacuum, dwell), fold (the TCP's arc about the crease axis in ≤ 90° circular segments, each a
//! RAPID `MoveC` with its circle point and end pose), release, retreat, and — for folds that end
//! between 60° and 120°, where an L-support fits the corner — `place_support`: an L-support
//! picked from the dispenser with one cup and pressed into the inner corner at the crease's
//! midpoint, as in the paper's cell. The stabilizer cups hold the blank from the first fold to
//! the last. Positions are in the workbench frame (mm); quaternions are w, x, y, z (RAPID's
//! q1..q4) with w ≥ 0. Every pose carries its reach verdict.

mod build;
mod program;
mod rapid;

pub use build::{export_cell, gofa_program, ExportOptions, ExportOptionsSpec, MAX_SEGMENT};
pub use program::*;
pub use rapid::rapid;
