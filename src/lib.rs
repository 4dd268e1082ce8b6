//! cartonfold plans how a robot folds a flat carton blank into a box.
//!
//! A carton (from JSON, a preset or a dieline) is checked fold by fold for collisions, every
//! valid fold order is counted and the best are ranked by the paper's costs; the chosen order is
//! exported as a program for an ABB GoFa. The modules and the data flow between them are in
//! `ARCHITECTURE.md`; everything a user needs is re-exported here.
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

mod bodies;
mod cell;
mod collision;
mod cost;
mod count;
mod decimal;
mod dieline;
mod error;
mod export;
mod geometry;
mod groups;
mod json;
mod kinematics;
mod model;
mod motion;
mod order;
mod plan;
mod presets;
mod relevance;
mod search;
mod sort;
#[cfg(not(target_arch = "wasm32"))]
pub mod study;
mod subtrees;
#[cfg(target_arch = "wasm32")]
mod wasm;
mod work;

pub use bodies::{Body, FoldCollision};
pub use cell::arm::{Hull, ARM, FLANGE_TO_WRIST, LIMITS as JOINT_LIMITS};
pub use cell::ik::{
    confdata, dexterity as arm_dexterity, forward as arm_forward, inverse as arm_inverse,
    link_frames as arm_link_frames, lowest_link,
};
pub use cell::reach::{
    arc_angles, fold_reach, grasp_at, grasp_local, tcp_at, tool_body, CellReach, Face as GraspFace,
    FoldReach, EDGE_MARGIN,
};
pub use cell::{
    paper_cell, Cell, CellSpec, DispenserSpec, FixtureSpec, MotionSpec, Robot, RobotSpec, StabilizerSpec,
    ToolSpec, Variant, WorkObjectSpec, CELL_FORMAT, VARIANTS, ZONES,
};
pub use collision::{
    CheckMode, CheckOptions, Checker, View, DEFAULT_CONTACT_TOLERANCE, DEFAULT_TOLERANCE_ANGLE,
    MIN_CONTACT_TOLERANCE,
};
pub use cost::{
    is_aerial_in, parse_criteria, Criterion, FoldFacts, Info as CriterionInfo, Metrics, Reach, Terms,
};
pub use count::Count;
pub use dieline::cf2::write as write_cf2;
pub use dieline::dxf::{layer_role, write as write_dxf};
pub use dieline::fold::{frames as fold_frames, write as write_fold};
pub use dieline::{
    import as import_dieline, write as write_dieline, Format, ImportOptions, Imported, Role, MAX_NEAR_PAIRS,
};
pub use error::{Error, ErrorCode};
pub use export::{
    export_cell, gofa_program, rapid, ExportOptions, ExportOptionsSpec, Header, Primitive, Program,
    PROGRAM_FORMAT,
};
pub use geometry::Frame;
pub use groups::groups;
pub use json::{from_str as from_json, parse as parse_json, Json, JsonError, Read as FromJson};
pub use kinematics::{centres, connectivity, dimensions, poses};
pub use model::{
    Carton, CartonSpec, Crease, CreaseId, CreaseSpec, Fixture, Panel, PanelId, PanelSpec, CARTON_FORMAT,
    MAX_CREASES,
};
pub use motion::{
    grasps, placements, sequence_motion, suggest, Ends, FoldCache, FoldMotion, Grasp, Leg, MotionReach,
    NotExecutable, Placement as BasePlacement, Scene, SequenceMotion, Stage, SupportMotion, Transfer,
    CLEARANCE as MOTION_CLEARANCE, LIFTS, MAX_JUMP, MIN_DEXTERITY, REFINE_DEPTH,
};
pub use order::parse_order;
pub use plan::{
    BlockedFold, CheckUsed, FinalOverlap, Plan, PlanOptions, PlanOptionsSpec, RankSpec, RankedSequence,
    SearchMode, Stats, MAX_BUDGET, MAX_LISTED, MAX_STATES, PLAN_FORMAT,
};
pub use presets::{preset, presets, PresetInfo, PresetParams, BENCH_CARTONS};
pub use relevance::Relevance;
pub use search::{tree_work, TreeWork};
pub use subtrees::{relax, Relaxation};
pub use work::{Progress, DEFAULT_BUDGET, TICK, UNITS_PER_SECOND};

/// The planner's version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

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
    progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<Plan, Error> {
    // Ranking by `executable` runs the arm's motion check: the native build and the tools module
    // have it; the planner's module leaves it out (the search says so) to stay small.
    #[cfg(any(not(target_arch = "wasm32"), feature = "tools"))]
    if options.rank.contains(&Criterion::Executable) {
        return search::plan(carton, options, &MotionReach::new(carton), progress);
    }
    search::plan(carton, options, &CellReach { carton }, progress)
}

/// Like [`plan_with_progress`], asking `reach` whether a fold can be executed (and, ranked by
/// `executable`, whether it runs as a motion: [`MotionReach`] keeps each verdict for a caller to
/// read).
///
/// # Errors
/// Returns an [`Error`] for unusable options, or `rank` naming `executable` for a reach without
/// the motion check.
pub fn plan_with_reach<R: Reach>(
    carton: &Carton,
    options: &PlanOptions,
    reach: &R,
    progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<Plan, Error> {
    search::plan(carton, options, reach, progress)
}

/// What the unit tests share.
#[cfg(test)]
mod testing {
    /// A xorshift generator from `seed` (not 0): the same numbers on every run and target.
    pub(crate) fn xorshift(mut seed: u64) -> impl FnMut() -> u64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        }
    }
}
