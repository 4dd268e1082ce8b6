//! The chosen sequence as a program for the GoFa cell: `cartonfold/gofa-program@1` JSON and a RAPID
//! module.

mod build;
mod program;
mod rapid;

pub use build::{export_cell, gofa_program, ExportOptions, ExportOptionsSpec};
pub use program::*;
pub use rapid::rapid;
