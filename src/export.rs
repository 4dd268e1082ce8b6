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

use std::fmt::Write as _;

use glam::{DMat3, DQuat, DVec3};
use serde::Serialize;

use crate::cell::ik as robot;
use crate::cell::reach::cups_off_panel;
use crate::cell::reach::{backed_off, fold_reach, grasp_local, reaches, tcp_at, Face};
use crate::cell::FixtureSpec;
use crate::cell::{paper_cell, Cell, CellSpec, Robot};
use crate::collision::check_mode;
use crate::collision::{CheckOptions, Checker};
use crate::cost::{is_aerial_in, FoldFacts, Metrics, Terms};
use crate::error::{Error, ErrorCode};
use crate::geometry::round;
use crate::json::{At, Fields, Json, JsonError, Read};
use crate::kinematics::{crease_axis, poses, Frame};
use crate::model::{Carton, CreaseId};
use crate::order::parse_order;
use crate::plan::{CheckUsed, Plan};

/// The program format tag.
pub const PROGRAM_FORMAT: &str = "cartonfold/gofa-program@1";
/// The widest circular segment of a fold (degrees): RAPID's `MoveC` needs well-conditioned arcs.
pub const MAX_SEGMENT: f64 = 90.0;

fn fail(code: ErrorCode, path: impl Into<String>, message: impl Into<String>) -> Error {
    Error::new(code, path, message)
}

/// How a program is made: the plan's own check and ranking, and whether an unsafe program may
/// come out as a marked draft.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ExportOptions {
    /// The collision check each fold is checked again with: the plan's ([`CheckUsed::options`]).
    pub check: CheckOptions,
    /// The sequence's rank in its plan, when known (provenance).
    pub rank: Option<usize>,
    /// The plan's criteria (provenance).
    pub rank_by: Vec<String>,
    /// Export a program that is not verified safe, each unsafe primitive marked, instead of
    /// refusing it.
    pub allow_unsafe: bool,
}

impl ExportOptions {
    /// The options that export the sequence ranked `rank` of `plan` as the plan checked it.
    #[must_use]
    pub fn of_plan(plan: &Plan, rank: usize) -> Self {
        ExportOptions {
            check: plan.check.options(),
            rank: Some(rank),
            rank_by: plan.rank_by.iter().map(|s| (*s).to_owned()).collect(),
            allow_unsafe: false,
        }
    }
}

/// The check a program is made with, as a plan reports it (`plan.check`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CheckSpec {
    /// `continuous` (default) or `sampled`.
    pub mode: Option<String>,
    /// The sampled check's step (degrees).
    pub tolerance_angle: Option<f64>,
    /// Penetration that still counts as touching (mm).
    pub contact_tolerance: Option<f64>,
}

impl Read for CheckSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["mode", "toleranceAngle", "contactTolerance"])?;
        Ok(CheckSpec {
            mode: o.opt("mode")?,
            tolerance_angle: o.opt("toleranceAngle")?,
            contact_tolerance: o.opt("contactTolerance")?,
        })
    }
}

/// Export options as passed from JavaScript (every field optional): `{ cell, check, rank,
/// rankBy, allowUnsafe }`, where `check` is a plan's `check` as the plan reports it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ExportOptionsSpec {
    /// A cell in place of the carton's.
    pub cell: Option<CellSpec>,
    /// The plan's check.
    pub check: Option<CheckSpec>,
    /// The sequence's rank in its plan.
    pub rank: Option<usize>,
    /// The plan's criteria.
    pub rank_by: Option<Vec<String>>,
    /// Export a marked draft instead of refusing an unsafe program.
    pub allow_unsafe: Option<bool>,
}

impl Read for ExportOptionsSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["cell", "check", "rank", "rankBy", "allowUnsafe"])?;
        Ok(ExportOptionsSpec {
            cell: o.opt("cell")?,
            check: o.opt("check")?,
            rank: o.opt("rank")?,
            rank_by: o.opt("rankBy")?,
            allow_unsafe: o.opt("allowUnsafe")?,
        })
    }
}

impl ExportOptionsSpec {
    /// The options, defaults filled in (the cell stays with the spec).
    ///
    /// # Errors
    /// Names the first option that cannot be used (`options.check.mode`, `options.rankBy`, ...).
    pub fn to_options(&self) -> Result<ExportOptions, Error> {
        let bad =
            |path: &str, message: String| fail(ErrorCode::BadOption, format!("options.{path}"), message);
        let mut o = ExportOptions {
            rank: self.rank,
            allow_unsafe: self.allow_unsafe.unwrap_or(false),
            ..ExportOptions::default()
        };
        if let Some(check) = &self.check {
            o.check.mode = check_mode(check.mode.as_deref(), check.tolerance_angle)
                .map_err(|e| e.under("options.check"))?;
            o.check.contact_tolerance = check.contact_tolerance.unwrap_or(o.check.contact_tolerance);
        }
        if let Some(names) = &self.rank_by {
            // Provenance names what the plan ranked by: the same names a plan accepts.
            crate::cost::parse_criteria(&names.join(",")).map_err(|m| bad("rankBy", m))?;
            o.rank_by.clone_from(names);
        }
        Ok(o)
    }
}

/// A TCP pose with its reach verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Pose {
    /// Position in the workbench frame (mm).
    pub position: [f64; 3],
    /// Orientation quaternion w, x, y, z.
    pub orientation: [f64; 4],
    /// Whether the robot reaches it: the wrist centre inside the envelope and, for the
    /// CRB 15000-5/0.95 (whose arm is modelled), an inverse-kinematics solution within the limits.
    pub reachable: bool,
    /// That solution (J1..J6, degrees), continuing from the previous pose's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joints: Option<[f64; 6]>,
    /// The link ([`robot::ARM`]) that solution puts below the bench surface, and how deep
    /// (mm): said in the step's `unsafe` list.
    #[serde(skip)]
    pub link_below: Option<(&'static str, f64)>,
}

/// A rigid frame without a verdict (robot base, work object, tool).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Placement {
    /// Position (mm).
    pub position: [f64; 3],
    /// Orientation quaternion w, x, y, z.
    pub orientation: [f64; 4],
}

/// One circular segment of a fold.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Segment {
    /// The crease angle the segment ends at (degrees).
    pub to_angle: f64,
    /// The turn it makes (degrees, ≤ 90 in size).
    pub sweep: f64,
    /// The TCP at the segment's middle angle (RAPID's CirPoint).
    pub circle_point: Pose,
    /// The TCP at its end (RAPID's ToPoint).
    pub end: Pose,
}

/// The crease axis in the workbench frame at the fold's start.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct AxisOut {
    /// A point on the axis (mm).
    pub origin: [f64; 3],
    /// Unit direction; the fold turns positively about it.
    pub direction: [f64; 3],
}

/// A step of the program.
// A program has a few hundred steps: boxing the pose-heavy variants would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", rename_all_fields = "camelCase")]
pub enum Primitive {
    /// Joint move to the home position (degrees).
    Home {
        /// J1..J6.
        joints: [f64; 6],
    },
    /// Switch the stabilizer cups.
    Stabilizer {
        /// On or off.
        on: bool,
        /// The cups switched.
        cups: Vec<String>,
    },
    /// Move to the pose in front of the grasp.
    Approach {
        /// The crease about to be folded.
        crease: String,
        /// The pose.
        pose: Pose,
        /// What is not verified safe about this step (absent when nothing): a target out of
        /// reach or below the bench, the tool body hitting something. Only a draft has any.
        #[serde(rename = "unsafe", skip_serializing_if = "Vec::is_empty")]
        unsafe_because: Vec<String>,
    },
    /// Move onto the panel and switch the vacuum on.
    Grasp {
        /// The crease.
        crease: String,
        /// The moved panel.
        panel: String,
        /// `inside` or `outside`.
        face: Face,
        /// The grasp pose.
        pose: Pose,
        /// The cup rows switched on (0, 1).
        cup_rows: Vec<usize>,
        /// The cups ([row, index]) that hang off the grasped panel, and by how much (mm): said
        /// in the step's `unsafe` list.
        #[serde(skip)]
        cups_off: Vec<([usize; 2], f64)>,
        /// Dwell after switching (s).
        dwell: f64,
        /// What is not verified safe about this step (absent when nothing): a target out of
        /// reach or below the bench, the tool body hitting something. Only a draft has any.
        #[serde(rename = "unsafe", skip_serializing_if = "Vec::is_empty")]
        unsafe_because: Vec<String>,
    },
    /// Turn the panel about its crease.
    Fold {
        /// The crease.
        crease: String,
        /// The moved panel.
        panel: String,
        /// The crease axis.
        axis: AxisOut,
        /// The signed turn (degrees): final − initial.
        angle: f64,
        /// The crease's initial angle (degrees).
        from_angle: f64,
        /// The TCP's arc in ≤ 90° segments.
        segments: Vec<Segment>,
        /// Whether the tool body stays clear of panels, table and fixtures.
        tool_clear: bool,
        /// What the tool body hits, when it does.
        #[serde(skip_serializing_if = "Option::is_none")]
        tool_hit: Option<String>,
        /// What is not verified safe about this step (absent when nothing): a target out of
        /// reach or below the bench, the tool body hitting something. Only a draft has any.
        #[serde(rename = "unsafe", skip_serializing_if = "Vec::is_empty")]
        unsafe_because: Vec<String>,
    },
    /// Switch the vacuum off.
    Release {
        /// The crease.
        crease: String,
        /// Dwell after switching (s).
        dwell: f64,
    },
    /// Back off along the tool axis.
    Retreat {
        /// The crease.
        crease: String,
        /// The pose.
        pose: Pose,
        /// What is not verified safe about this step (absent when nothing): a target out of
        /// reach or below the bench, the tool body hitting something. Only a draft has any.
        #[serde(rename = "unsafe", skip_serializing_if = "Vec::is_empty")]
        unsafe_because: Vec<String>,
    },
    /// Pick an L-support from the dispenser and press it into the crease just folded.
    PlaceSupport {
        /// The crease.
        crease: String,
        /// Above the dispenser.
        pick_approach: Pose,
        /// At the dispenser.
        pick: Pose,
        /// In front of the corner.
        place_approach: Pose,
        /// In the corner.
        place: Pose,
        /// The cup used (row, index).
        cup: [usize; 2],
        /// What is not verified safe about this step (absent when nothing): a target out of
        /// reach or below the bench, the tool body hitting something. Only a draft has any.
        #[serde(rename = "unsafe", skip_serializing_if = "Vec::is_empty")]
        unsafe_because: Vec<String>,
    },
    /// Wait.
    Wait {
        /// Seconds.
        seconds: f64,
    },
}

/// Where the program came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Provenance {
    /// The carton's name.
    pub carton: String,
    /// Crease ids in folding order.
    pub sequence: Vec<String>,
    /// The sequence's rank in the plan it was picked from, when known.
    pub rank: Option<usize>,
    /// The plan's criteria, when known.
    pub rank_by: Vec<String>,
    /// The collision check every fold was checked with (the plan's, when exported from one).
    pub check: CheckUsed,
    /// The sequence's costs.
    pub metrics: Metrics,
    /// `cartonfold x.y.z`.
    pub planner: String,
    /// `carton` (the carton's own cell) or `paper default`.
    pub cell: String,
}

/// Program header.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Header {
    /// mm, deg, s.
    pub units: Units,
    /// `w,x,y,z`.
    pub quaternion_order: &'static str,
    /// The robot.
    pub robot: RobotOut,
    /// The work object: user frame (the workbench in the robot's base frame) and object frame
    /// (the blank datum in the workbench).
    pub work_object: WorkObjectOut,
    /// The tool.
    pub tool: ToolOut,
    /// The fixtures on the bench every fold was checked against (workbench frame, mm).
    pub fixtures: Vec<FixtureSpec>,
    /// I/O signal names.
    pub signals: Signals,
    /// Speeds.
    pub speeds: Speeds,
    /// Zones.
    pub zones: Zones,
    /// Provenance.
    pub provenance: Provenance,
    /// What the planner could not verify as safe ([`Program::unverified`], the lines the RAPID
    /// module's warning block lists); absent when every primitive checked out.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub unverified: Vec<String>,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Units {
    pub length: &'static str,
    pub angle: &'static str,
    pub time: &'static str,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct RobotOut {
    pub variant: String,
    /// Whether the variant's arm is modelled (joint solutions, links against the bench); `false`:
    /// its reach is the wrist-centre envelope only, and the program cannot be verified.
    pub arm_model: bool,
    pub base: Placement,
    pub home: [f64; 6],
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct WorkObjectOut {
    pub name: &'static str,
    pub user_frame: Placement,
    pub object_frame: Placement,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct ToolOut {
    pub name: &'static str,
    pub tcp: Placement,
    pub mass: f64,
    pub cup_rows: Vec<Vec<[f64; 2]>>,
    pub cup_diameter: f64,
    pub body_size: [f64; 3],
    pub body_standoff: f64,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Signals {
    pub vacuum: String,
    pub vacuum_ok: String,
    pub stabilizers: String,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Speed {
    pub tcp: f64,
    pub orientation: f64,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Speeds {
    pub travel: Speed,
    pub fold: Speed,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Zones {
    pub travel: String,
    pub fold: String,
}

/// `cartonfold/gofa-program@1`.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Program {
    /// [`PROGRAM_FORMAT`].
    pub format: &'static str,
    /// The header.
    pub header: Header,
    /// The steps, in order.
    pub primitives: Vec<Primitive>,
}

impl Program {
    /// What the planner could not verify as safe, one line per point, in program order: a
    /// fold whose tool body hits something, a target outside the envelope, a target below the
    /// bench surface (each primitive's `unsafe` list, with its crease). Empty when every primitive
    /// checked out.
    #[must_use]
    pub fn unverified(&self) -> Vec<String> {
        let mut out = Vec::new();
        if !self.header.robot.arm_model {
            out.push(format!(
                "the {} has no arm model here: only its wrist-centre envelope was checked, not its \
                 joint solutions nor its links",
                self.header.robot.variant
            ));
        }
        for p in &self.primitives {
            if let Some((crease, reasons)) = p.unsafe_because() {
                out.extend(reasons.iter().map(|r| format!("crease {crease}: {r}")));
            }
        }
        out.dedup();
        out
    }
}

impl Primitive {
    /// The crease and the unsafe points of a step that can have any.
    #[must_use]
    pub fn unsafe_because(&self) -> Option<(&str, &[String])> {
        match self {
            Primitive::Approach { crease, unsafe_because, .. }
            | Primitive::Grasp { crease, unsafe_because, .. }
            | Primitive::Fold { crease, unsafe_because, .. }
            | Primitive::Retreat { crease, unsafe_because, .. }
            | Primitive::PlaceSupport { crease, unsafe_because, .. } => Some((crease, unsafe_because)),
            Primitive::Home { .. }
            | Primitive::Stabilizer { .. }
            | Primitive::Release { .. }
            | Primitive::Wait { .. } => None,
        }
    }

    /// Fills the step's `unsafe` list from its poses and tool verdict.
    fn marked(mut self) -> Self {
        let mut reasons = Vec::new();
        let pose = |what: &str, p: &Pose, reasons: &mut Vec<String>| {
            if !p.reachable {
                reasons.push(format!("the {what} target is outside the robot's reach"));
            }
            if p.position[2] < 0.0 {
                let z = round(-p.position[2], 1);
                reasons.push(format!("the {what} target is {z} mm below the bench surface"));
            }
            if let Some((link, depth)) = p.link_below {
                let depth = round(depth, 1);
                reasons.push(format!(
                    "at the {what} target the arm's {link} is {depth} mm below the bench surface"
                ));
            }
        };
        match &self {
            Primitive::Approach { pose: q, .. } => pose("approach", q, &mut reasons),
            Primitive::Grasp { pose: q, cups_off, panel, .. } => {
                pose("grasp", q, &mut reasons);
                if !cups_off.is_empty() {
                    let most = round(cups_off.iter().map(|(_, off)| *off).fold(0.0, f64::max), 1);
                    let rows: Vec<String> = (0..2)
                        .filter_map(|r| {
                            let ks: Vec<String> = cups_off
                                .iter()
                                .filter(|([row, _], _)| *row == r)
                                .map(|([_, k], _)| (k + 1).to_string())
                                .collect();
                            (!ks.is_empty()).then(|| format!("row {} cup(s) {}", r + 1, ks.join(", ")))
                        })
                        .collect();
                    reasons.push(format!(
                        "{} suction cup(s) hang off panel {panel}, by up to {most} mm ({})",
                        cups_off.len(),
                        rows.join("; ")
                    ));
                }
            }
            Primitive::Retreat { pose: q, .. } => pose("retreat", q, &mut reasons),
            Primitive::Fold { segments, tool_hit, .. } => {
                if let Some(hit) = tool_hit {
                    // RAPID comments stay ASCII.
                    let hit = hit.replace('°', " deg");
                    reasons.push(format!("the tool body hits {hit} during the fold"));
                }
                for s in segments {
                    pose("fold arc", &s.circle_point, &mut reasons);
                    pose("fold arc", &s.end, &mut reasons);
                }
            }
            Primitive::PlaceSupport { pick_approach, pick, place_approach, place, .. } => {
                for q in [pick_approach, pick, place_approach, place] {
                    pose("L-support", q, &mut reasons);
                }
            }
            Primitive::Home { .. }
            | Primitive::Stabilizer { .. }
            | Primitive::Release { .. }
            | Primitive::Wait { .. } => {}
        }
        reasons.dedup();
        match &mut self {
            Primitive::Approach { unsafe_because, .. }
            | Primitive::Grasp { unsafe_because, .. }
            | Primitive::Fold { unsafe_because, .. }
            | Primitive::Retreat { unsafe_because, .. }
            | Primitive::PlaceSupport { unsafe_because, .. } => *unsafe_because = reasons,
            Primitive::Home { .. }
            | Primitive::Stabilizer { .. }
            | Primitive::Release { .. }
            | Primitive::Wait { .. } => {}
        }
        self
    }
}

fn quat(q: DQuat) -> [f64; 4] {
    let q = q.normalize();
    let q = if q.w < 0.0 { -q } else { q };
    [round(q.w, 6), round(q.x, 6), round(q.y, 6), round(q.z, 6)]
}

fn placement(f: &Frame) -> Placement {
    Placement { position: f.translation.to_array().map(|v| round(v, 3)), orientation: quat(f.rotation) }
}

/// Makes poses with their reach verdicts, solving the arm's joints along the program so each
/// solution starts from the one before (the path the robot actually takes).
struct Poser<'c> {
    cell: &'c Cell,
    robot: &'c Robot,
    seed: [f64; 6],
}

impl Poser<'_> {
    fn pose(&mut self, f: &Frame) -> Pose {
        let envelope = reaches(self.cell, self.robot, f);
        let modelled = self.robot.variant.name == crate::cell::VARIANTS[0].name;
        let joints = if modelled && envelope {
            let target = self.robot.base.inverse().then_local(f);
            let tcp = self.cell.tool.tcp_length;
            robot::solve(&target, tcp, &self.seed, &self.robot.home)
        } else {
            None
        };
        if let Some(q) = joints {
            self.seed = q;
        }
        // The arm's links against the bench (the carton and fixtures are not checked yet).
        let link_below = joints
            .map(|q| robot::lowest_link(&self.robot.base, &q))
            .filter(|(_, z)| *z < 0.0)
            .map(|(name, z)| (name, -z));
        Pose {
            position: f.translation.to_array().map(|v| round(v, 3)),
            orientation: quat(f.rotation),
            reachable: envelope && (joints.is_some() || !modelled),
            joints: joints.map(|q| q.map(|a| round(a, 3))),
            link_below,
        }
    }
}

/// A tool frame with its z axis along `axis` and x as close to `x_hint` as it allows.
fn facing(at: DVec3, axis: DVec3, x_hint: DVec3) -> Frame {
    let z = axis.normalize();
    let x = (x_hint - z * x_hint.dot(z)).try_normalize().unwrap_or_else(|| z.any_orthonormal_vector());
    Frame { rotation: DQuat::from_mat3(&DMat3::from_cols(x, z.cross(x), z)), translation: at }
}

/// The cell a program is made for, and what provenance calls it: the carton's own when it has
/// a robot; otherwise the paper's cell placed for this blank ([`paper_cell`]) fills in what the
/// carton's cell leaves out. The carton's fixtures, stabilizers, dispenser, tool, work object and
/// motion are kept; the paper's two profiles are added only to a carton without fixtures of its
/// own (they stand where the paper's blank lies, which may be where the carton's fixtures are).
pub fn export_cell(carton: &Carton) -> Option<(CellSpec, &'static str)> {
    let own = carton.spec.cell.as_ref();
    if own.is_some_and(|c| c.robot.is_some()) {
        return None;
    }
    let paper = paper_cell(carton);
    let Some(own) = own else { return Some((paper, "paper default")) };
    let cell = CellSpec {
        format: None,
        fixtures: if own.fixtures.is_empty() { paper.fixtures } else { own.fixtures.clone() },
        robot: paper.robot,
        tool: own.tool.clone().or(paper.tool),
        work_object: own.work_object.clone().or(paper.work_object),
        stabilizers: if own.stabilizers.is_empty() { paper.stabilizers } else { own.stabilizers.clone() },
        dispenser: own.dispenser.clone().or(paper.dispenser),
        motion: own.motion.clone().or(paper.motion),
    };
    Some((cell, "carton with the paper's robot"))
}

/// Builds the program for folding `order` (crease ids) with the carton's cell, or the paper's
/// cell placed for this blank when the carton has no robot (see [`export_cell`]). Each fold is
/// checked again with `options.check` (a plan's own check: [`ExportOptions::of_plan`]).
///
/// # Errors
/// Names an invalid order or check option, the fold that collides, or — unless
/// `options.allow_unsafe` — the first fold that is not verified safe ([`Program::unverified`]).
pub fn gofa_program(carton: &Carton, order: &[String], options: &ExportOptions) -> Result<Program, Error> {
    let with_paper;
    let (carton, cell_name) = match export_cell(carton) {
        None => (carton, "carton"),
        Some((cell, name)) => {
            with_paper = carton.with_cell(cell).map_err(|e| fail(ErrorCode::BadCell, e.path, e.message))?;
            (&with_paper, name)
        }
    };
    let sequence = parse_order(carton, order)?;
    let Some((cell, robot)) = carton.cell.as_ref().and_then(|c| c.robot.as_ref().map(|r| (c, r))) else {
        return Err(fail(ErrorCode::BadCell, "cell.robot", "the program needs a robot"));
    };
    let mut checker = Checker::new(carton, options.check).map_err(|e| e.under("options.check"))?;
    let m = &cell.motion;
    let mut poser = Poser { cell, robot, seed: robot.home };
    let mut primitives = vec![Primitive::Home { joints: robot.home }];
    let cups: Vec<String> = cell.stabilizers.iter().map(|s| s.id.clone()).collect();
    if !cups.is_empty() {
        primitives.push(Primitive::Stabilizer { on: true, cups: cups.clone() });
    }
    let mut total = Terms::default();
    let mut folded = 0u64;
    for (i, &c) in sequence.iter().enumerate() {
        let crease = &carton.creases[c.index()];
        if let Err(hit) = checker.check_fold(folded, c) {
            return Err(fail(
                ErrorCode::Collision,
                format!("order[{i}]"),
                format!(
                    "folding \"{}\" collides: {} hits {} at {:.3}°",
                    crease.id,
                    carton.panels[hit.moving.index()].id,
                    hit.other.name(carton),
                    hit.angle
                ),
            ));
        }
        let frames = poses(carton, &carton.angles(folded));
        let verdict = fold_reach(&mut checker, carton, cell, robot, folded, c);
        let terms = Terms::of_state(carton, &frames)
            .with_fold(FoldFacts { aerial: is_aerial_in(carton, &frames, c), out_of_reach: !verdict.ok() });
        total = total.plus(terms);
        let grasp = grasp_local(carton, c, verdict.face);
        let (a0, a1) = (crease.initial, crease.final_angle);
        let parent = frames[crease.parent.index()];
        let start = tcp_at(carton, &parent, c, &grasp, a0);
        let id = crease.id.clone();
        let panel = carton.panels[crease.child.index()].id.clone();
        primitives.push(Primitive::Approach {
            crease: id.clone(),
            pose: poser.pose(&backed_off(&start, m.approach)),
            unsafe_because: Vec::new(),
        });
        primitives.push(Primitive::Grasp {
            crease: id.clone(),
            panel: panel.clone(),
            face: verdict.face,
            pose: poser.pose(&start),
            cup_rows: vec![0, 1],
            cups_off: cups_off_panel(carton, cell, c, &grasp),
            dwell: m.dwell,
            unsafe_because: Vec::new(),
        });
        let axis = crease_axis(carton, c, if a0 != 0.0 { a0 } else { a1 });
        let pieces = ((a1 - a0).abs() / MAX_SEGMENT).ceil().max(1.0) as usize;
        let segments = (0..pieces)
            .map(|k| {
                let (s0, s1) = (
                    a0 + (a1 - a0) * k as f64 / pieces as f64,
                    a0 + (a1 - a0) * (k + 1) as f64 / pieces as f64,
                );
                Segment {
                    to_angle: round(s1, 6),
                    sweep: round(s1 - s0, 6),
                    circle_point: poser.pose(&tcp_at(carton, &parent, c, &grasp, 0.5 * (s0 + s1))),
                    end: poser.pose(&tcp_at(carton, &parent, c, &grasp, s1)),
                }
            })
            .collect();
        primitives.push(Primitive::Fold {
            crease: id.clone(),
            panel,
            axis: AxisOut {
                origin: parent.point(axis.point).to_array().map(|v| round(v, 3)),
                direction: parent.vector(axis.direction).to_array().map(|v| round(v, 6)),
            },
            angle: round(a1 - a0, 6),
            from_angle: a0,
            segments,
            tool_clear: verdict.tool_hit.is_none(),
            tool_hit: verdict.tool_hit.map(|(b, a)| format!("{} at {:.3}°", b.name(carton), a)),
            unsafe_because: Vec::new(),
        });
        primitives.push(Primitive::Release { crease: id.clone(), dwell: m.dwell });
        let end = tcp_at(carton, &parent, c, &grasp, a1);
        primitives.push(Primitive::Retreat {
            crease: id.clone(),
            pose: poser.pose(&backed_off(&end, m.approach)),
            unsafe_because: Vec::new(),
        });
        folded |= c.bit();
        if let Some(dispenser) = cell.dispenser {
            if (60.0..=120.0).contains(&a1.abs()) {
                primitives.push(support(carton, cell, &mut poser, folded, c, dispenser));
                primitives.push(Primitive::Wait { seconds: 0.5 });
            }
        }
    }
    if !cups.is_empty() {
        primitives.push(Primitive::Stabilizer { on: false, cups });
    }
    primitives.push(Primitive::Home { joints: robot.home });
    let header = Header {
        units: Units { length: "mm", angle: "deg", time: "s" },
        quaternion_order: "w,x,y,z",
        robot: RobotOut {
            variant: robot.variant.name.to_owned(),
            arm_model: robot.variant.name == crate::cell::VARIANTS[0].name,
            base: placement(&robot.base),
            home: robot.home,
        },
        work_object: WorkObjectOut {
            name: "wobjBench",
            user_frame: placement(&robot.base.inverse()),
            object_frame: placement(&Frame {
                rotation: DQuat::IDENTITY,
                translation: cell.datum.extend(0.0),
            }),
        },
        tool: ToolOut {
            name: "tSuction",
            tcp: placement(&Frame {
                rotation: DQuat::IDENTITY,
                translation: DVec3::new(0.0, 0.0, cell.tool.tcp_length),
            }),
            mass: cell.tool.mass,
            cup_rows: cell.tool.cup_rows.to_vec(),
            cup_diameter: cell.tool.cup_diameter,
            body_size: cell.tool.body_size,
            body_standoff: cell.tool.body_standoff,
        },
        fixtures: carton
            .fixtures
            .iter()
            .map(|f| FixtureSpec { id: f.id.clone(), min: f.min.to_array(), max: f.max.to_array() })
            .collect(),
        signals: Signals {
            vacuum: m.vacuum_signal.clone(),
            vacuum_ok: m.vacuum_ok_signal.clone(),
            stabilizers: m.stabilizer_signal.clone(),
        },
        speeds: Speeds {
            travel: Speed { tcp: m.travel_speed, orientation: m.orientation_speed },
            fold: Speed { tcp: m.fold_speed, orientation: m.orientation_speed },
        },
        zones: Zones { travel: m.travel_zone.clone(), fold: m.fold_zone.clone() },
        provenance: Provenance {
            carton: carton.name.clone(),
            sequence: order.to_vec(),
            rank: options.rank,
            rank_by: options.rank_by.clone(),
            check: CheckUsed::of(&options.check),
            metrics: Metrics::of(total, true),
            planner: format!("cartonfold {}", env!("CARGO_PKG_VERSION")),
            cell: cell_name.to_owned(),
        },
        unverified: Vec::new(),
    };
    let primitives: Vec<Primitive> = primitives.into_iter().map(Primitive::marked).collect();
    let mut program = Program { format: PROGRAM_FORMAT, header, primitives };
    program.header.unverified = program.unverified();
    if !options.allow_unsafe {
        if !program.header.robot.arm_model {
            return Err(fail(
                ErrorCode::Unsafe,
                "cell.robot.variant",
                format!(
                    "the {} has no arm model here, so its program cannot be verified; a draft \
                     (allowUnsafe, or --draft) exports it marked",
                    program.header.robot.variant
                ),
            ));
        }
        let first =
            program.primitives.iter().filter_map(Primitive::unsafe_because).find(|(_, r)| !r.is_empty());
        if let Some((crease, reasons)) = first {
            let at = order.iter().position(|id| id == crease).unwrap_or(0);
            let all = program.header.unverified.len();
            return Err(fail(
                ErrorCode::Unsafe,
                format!("order[{at}]"),
                format!(
                    "folding \"{crease}\" is not verified safe: {}; {all} unsafe point(s) in the \
                     program; a draft (allowUnsafe, or --draft) exports it with each one marked",
                    reasons.join("; ")
                ),
            ));
        }
    }
    Ok(program)
}

/// An L-support into the inner corner of crease `c` (folded in `folded`).
fn support(
    carton: &Carton,
    cell: &Cell,
    poser: &mut Poser<'_>,
    folded: u64,
    c: CreaseId,
    dispenser: DVec3,
) -> Primitive {
    let crease = &carton.creases[c.index()];
    let frames = poses(carton, &carton.angles(folded));
    let (parent, child) = (frames[crease.parent.index()], frames[crease.child.index()]);
    let mid = ((crease.start + crease.end) * 0.5).extend(carton.thickness);
    let corner = parent.point(mid);
    // Into the corner: against both inner faces' normals (the bisector).
    let into = -(parent.vector(DVec3::Z) + child.vector(DVec3::Z)).normalize_or(parent.vector(DVec3::Z));
    let along = parent.vector((crease.end - crease.start).normalize().extend(0.0));
    let place = facing(corner - into * 10.0, into, along);
    let pick = facing(dispenser, -DVec3::Z, DVec3::X);
    let approach = cell.motion.approach;
    Primitive::PlaceSupport {
        crease: crease.id.clone(),
        pick_approach: poser.pose(&backed_off(&pick, approach)),
        pick: poser.pose(&pick),
        place_approach: poser.pose(&backed_off(&place, approach)),
        place: poser.pose(&place),
        cup: [0, 0],
        unsafe_because: Vec::new(),
    }
}

fn num(v: f64) -> String {
    let s = format!("{:.3}", round(v, 3));
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

fn q(o: &[f64; 4]) -> String {
    o.iter().map(|v| format!("{v:.6}")).collect::<Vec<_>>().join(",")
}

fn xyz(p: &[f64; 3]) -> String {
    p.iter().map(|v| num(*v)).collect::<Vec<_>>().join(",")
}

/// The program as a RAPID module: `MODULE CartonFold` with `PROC main()`.
#[must_use]
pub fn rapid(program: &Program) -> String {
    let h = &program.header;
    let datum = h.work_object.object_frame.position;
    let mut targets: Vec<(String, String)> = Vec::new();
    let mut body = String::new();
    let target = |p: &Pose, targets: &mut Vec<(String, String)>| -> String {
        let name = format!("p{}", targets.len() + 1);
        let rel = [p.position[0] - datum[0], p.position[1] - datum[1], p.position[2] - datum[2]];
        let conf = p.joints.map_or([0; 4], |j| robot::confdata(&j)).map(|c| c.to_string()).join(",");
        let value = format!("[[{}],[{}],[{conf}],[9E9,9E9,9E9,9E9,9E9,9E9]]", xyz(&rel), q(&p.orientation));
        let verdict = if p.reachable { "" } else { " ! outside the wrist-centre envelope" };
        targets.push((name.clone(), format!("{value};{verdict}")));
        name
    };
    let wobj = "tSuction \\WObj:=wobjBench";
    let s = &h.signals;
    let (tz, fz) = (&h.zones.travel, &h.zones.fold);
    for p in &program.primitives {
        match p {
            Primitive::Home { .. } => {
                let _ = writeln!(body, "    MoveAbsJ jHome, vTravel, fine, tSuction;");
            }
            Primitive::Stabilizer { on, cups } => {
                let _ = writeln!(body, "    ! stabilizer cups {}", cups.join(", "));
                let _ = writeln!(body, "    SetDO {}, {};", s.stabilizers, u8::from(*on));
            }
            Primitive::Approach { crease, pose, .. } => {
                let t = target(pose, &mut targets);
                let _ = writeln!(body, "    ! crease {crease}");
                let _ = writeln!(body, "    MoveJ {t}, vTravel, {tz}, {wobj};");
            }
            Primitive::Grasp { pose, dwell, panel, face, .. } => {
                let t = target(pose, &mut targets);
                let _ = writeln!(
                    body,
                    "    ! grasp panel {panel} on its {} face",
                    if *face == Face::Inside { "inside" } else { "outside" }
                );
                let _ = writeln!(body, "    MoveL {t}, vFold, fine, {wobj};");
                let _ = writeln!(body, "    SetDO {}, 1;", s.vacuum);
                let _ = writeln!(body, "    WaitDI {}, 1 \\MaxTime:=2;", s.vacuum_ok);
                let _ = writeln!(body, "    WaitTime {};", num(*dwell));
            }
            Primitive::Fold { segments, angle, .. } => {
                let _ = writeln!(body, "    ! fold {} deg in {} arc(s)", num(*angle), segments.len());
                let _ = writeln!(body, "    CirPathMode \\PathFrame;");
                for seg in segments {
                    let (c, e) = (target(&seg.circle_point, &mut targets), target(&seg.end, &mut targets));
                    let _ = writeln!(body, "    MoveC {c}, {e}, vFold, {fz}, {wobj};");
                }
            }
            Primitive::Release { dwell, .. } => {
                let _ = writeln!(body, "    SetDO {}, 0;", s.vacuum);
                let _ = writeln!(body, "    WaitTime {};", num(*dwell));
            }
            Primitive::Retreat { pose, .. } => {
                let t = target(pose, &mut targets);
                let _ = writeln!(body, "    MoveL {t}, vTravel, {tz}, {wobj};");
            }
            Primitive::PlaceSupport { crease, pick_approach, pick, place_approach, place, .. } => {
                let (a, b, c, d) = (
                    target(pick_approach, &mut targets),
                    target(pick, &mut targets),
                    target(place_approach, &mut targets),
                    target(place, &mut targets),
                );
                let _ = writeln!(body, "    ! L-support into crease {crease}");
                let _ = writeln!(body, "    MoveJ {a}, vTravel, {tz}, {wobj};");
                let _ = writeln!(body, "    MoveL {b}, vFold, fine, {wobj};");
                let _ = writeln!(body, "    SetDO {}, 1;", s.vacuum);
                let _ = writeln!(body, "    WaitTime 0.3;");
                let _ = writeln!(body, "    MoveL {a}, vTravel, {tz}, {wobj};");
                let _ = writeln!(body, "    MoveJ {c}, vTravel, {tz}, {wobj};");
                let _ = writeln!(body, "    MoveL {d}, vFold, fine, {wobj};");
                let _ = writeln!(body, "    SetDO {}, 0;", s.vacuum);
                let _ = writeln!(body, "    WaitTime 0.3;");
                let _ = writeln!(body, "    MoveL {c}, vTravel, {tz}, {wobj};");
            }
            Primitive::Wait { seconds } => {
                let _ = writeln!(body, "    WaitTime {};", num(*seconds));
            }
        }
    }
    let p = &h.provenance;
    let uf = &h.work_object.user_frame;
    let of = &h.work_object.object_frame;
    let mut out = String::new();
    let _ = writeln!(out, "MODULE CartonFold");
    // Never silently unsafe: what the planner could not verify heads the module.
    let unverified = &h.unverified;
    if !unverified.is_empty() {
        let _ = writeln!(
            out,
            "  ! WARNING: NOT VERIFIED SAFE. Check these {} points before running:",
            unverified.len()
        );
        for line in unverified {
            let _ = writeln!(out, "  !   {line}");
        }
    }
    let _ = writeln!(
        out,
        "  ! {} - carton \"{}\", sequence {}",
        p.planner,
        p.carton.replace('"', "'"),
        p.sequence.join(" ")
    );
    let _ = writeln!(
        out,
        "  ! {} ({}); lengths mm, angles deg; targets relative to wobjBench",
        PROGRAM_FORMAT, h.robot.variant
    );
    let _ = writeln!(
        out,
        "  PERS tooldata tSuction := [TRUE,[[{}],[{}]],[{},[0,0,{}],[1,0,0,0],0,0,0]];",
        xyz(&h.tool.tcp.position),
        q(&h.tool.tcp.orientation),
        num(h.tool.mass),
        num(h.tool.tcp.position[2] * 0.5)
    );
    let _ = writeln!(
        out,
        "  TASK PERS wobjdata wobjBench := [FALSE,TRUE,\"\",[[{}],[{}]],[[{}],[{}]]];",
        xyz(&uf.position),
        q(&uf.orientation),
        xyz(&of.position),
        q(&of.orientation)
    );
    let j = h.robot.home.map(num).join(",");
    let _ = writeln!(out, "  CONST jointtarget jHome := [[{j}],[9E9,9E9,9E9,9E9,9E9,9E9]];");
    let v = |sp: &Speed| format!("[{},{},5000,1000]", num(sp.tcp), num(sp.orientation));
    let _ = writeln!(out, "  CONST speeddata vTravel := {};", v(&h.speeds.travel));
    let _ = writeln!(out, "  CONST speeddata vFold := {};", v(&h.speeds.fold));
    for (name, value) in &targets {
        let _ = writeln!(out, "  CONST robtarget {name} := {value}");
    }
    let _ = writeln!(out);
    let _ = writeln!(out, "  PROC main()");
    let _ = writeln!(out, "    ConfJ \\Off;");
    let _ = writeln!(out, "    ConfL \\Off;");
    out += &body;
    let _ = writeln!(out, "  ENDPROC");
    let _ = writeln!(out, "ENDMODULE");
    ascii(&out)
}

/// The module as ASCII, which every RAPID controller reads: degrees spelled out, dashes and
/// ellipses plain, any other character outside ASCII (in a carton's, panel's or crease's name:
/// comments only, the module's own names being ASCII) as `?`.
fn ascii(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            _ if ch.is_ascii() => out.push(ch),
            '°' => out.push_str(" deg"),
            '—' | '–' | '−' => out.push('-'),
            '…' => out.push_str("..."),
            _ => out.push('?'),
        }
    }
    out
}
