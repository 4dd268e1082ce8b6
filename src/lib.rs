//! cartonfold plans how a robot folds a flat carton blank into a box.
//!
//! The pipeline follows *Automating Box Folding: Sequence Extraction and Ranking Methodologies*
//! (Preziosa et al.): [`model`] (panels, creases, the tree) → [`kinematics`] (poses for any
//! joint angle vector) → [`collision`] (the fold check CC(S, u), continuous by default) →
//! [`search`] (every valid fold order, counted exactly, the best listed) → [`metrics`] and
//! [`rank`] (the paper's costs, lexicographic ranking). Cartons come from JSON, the parametric
//! [`presets`](mod@presets), or a dieline: [`dieline`] reads FOLD, CF2 and DXF files into the carton model and
//! writes blanks and fold sequences back.
//!
//! Units at every interface: millimetres and degrees; positive angles are valley folds.
//!
//! ```
//! use cartonfold::{plan, preset, Carton, PlanOptions, PresetParams};
//! let carton = Carton::from_spec(preset("tray", &PresetParams::default()).unwrap()).unwrap();
//! let plan = plan(&carton, &PlanOptions::default()).unwrap();
//! assert!(plan.sequences.len() > 10);
//! ```
#![warn(missing_docs)]

pub mod cell;
pub mod collision;
pub mod cost;
pub mod count;
pub mod decimal;
pub mod dieline;
pub mod error;
pub mod export;
mod geometry;
pub mod groups;
pub mod json;
pub mod kinematics;
pub mod model;
pub mod motion;
pub mod order;
pub mod plan;
pub mod presets;
pub mod reach;
pub mod relevance;
pub mod robot;
pub mod search;
pub mod subtrees;
#[cfg(target_arch = "wasm32")]
mod wasm;
pub mod work;

pub use collision::{Body, CheckMode, CheckOptions, Checker, FoldCollision};
pub use cost::Criterion;
pub use error::{Error, ErrorCode};
pub use model::{Carton, CartonSpec, CreaseId, PanelId};
pub use order::parse_order;
pub use plan::{
    BlockedFold, CheckUsed, FinalOverlap, Plan, PlanOptions, PlanOptionsSpec, RankSpec, RankedSequence,
    SearchMode, Stats, MAX_BUDGET, MAX_LISTED, MAX_STATES, PLAN_FORMAT,
};
pub use presets::{preset, presets, PresetParams};
pub use search::{tree_work, TreeWork};
pub use work::{Progress, DEFAULT_BUDGET, TICK, UNITS_PER_SECOND};

/// Plans `carton`: every valid sequence counted, the best listed.
///
/// # Errors
/// Returns an [`Error`] for unusable options.
pub fn plan(carton: &Carton, options: &PlanOptions) -> Result<Plan, Error> {
    plan_with_progress(carton, options, &mut |_| true)
}

/// Like [`plan`], calling `progress` regularly; when it returns `false` the search stops and the
/// plan comes back with `cancelled: true`.
///
/// # Errors
/// Returns an [`Error`] for unusable options.
pub fn plan_with_progress(
    carton: &Carton,
    options: &PlanOptions,
    progress: &mut dyn FnMut(work::Progress) -> bool,
) -> Result<Plan, Error> {
    search::plan(carton, options, &reach::CellReach { carton }, progress)
}

/// The planner's version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
