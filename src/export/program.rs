//! The program model: the `cartonfold/gofa-program@1` document a builder makes and a writer turns
//! into RAPID.

use serde::Serialize;

use crate::cell::reach::Face;
use crate::cell::FixtureSpec;
use crate::cost::Metrics;
use crate::geometry::round;
use crate::plan::CheckUsed;

/// The program format tag.
pub const PROGRAM_FORMAT: &str = "cartonfold/gofa-program@1";

/// A TCP pose with its reach verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct Placement {
    /// Position (mm).
    pub position: [f64; 3],
    /// Orientation quaternion w, x, y, z.
    pub orientation: [f64; 4],
}

/// One circular segment of a fold.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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
        /// The joint positions the move from the dispenser to the corner passes (raised, or
        /// home), when it does not go straight.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        place_via: Vec<[f64; 6]>,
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
    /// A joint move through a position on the way to the crease's next target: up off the work,
    /// across raised, or home (the move the motion check found clear).
    Via {
        /// The crease the move leads to (or leaves, on the way home at the end).
        crease: String,
        /// J1..J6 (degrees).
        joints: [f64; 6],
    },
}

/// Where the program came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
pub struct Units {
    pub length: &'static str,
    pub angle: &'static str,
    pub time: &'static str,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct WorkObjectOut {
    pub name: &'static str,
    pub user_frame: Placement,
    pub object_frame: Placement,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct Signals {
    pub vacuum: String,
    pub vacuum_ok: String,
    pub stabilizers: String,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct Speed {
    pub tcp: f64,
    pub orientation: f64,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct Speeds {
    pub travel: Speed,
    pub fold: Speed,
}

#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct Zones {
    pub travel: String,
    pub fold: String,
}

/// `cartonfold/gofa-program@1`.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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
    /// What the planner could not verify as safe, one line per point, in program order: first
    /// that the variant has no arm model, when it has none; then a fold that does not run as a
    /// motion (and why), whose tool body hits something, a target outside the envelope or below
    /// the bench surface (each primitive's `unsafe` list, with its crease).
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
            | Primitive::Wait { .. }
            | Primitive::Via { .. } => None,
        }
    }

    /// Fills the step's `unsafe` list from its poses and tool verdict.
    pub(crate) fn marked(mut self) -> Self {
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
            | Primitive::Wait { .. }
            | Primitive::Via { .. } => {}
        }
        reasons.dedup();
        match &mut self {
            Primitive::Approach { unsafe_because, .. }
            | Primitive::Grasp { unsafe_because, .. }
            | Primitive::Fold { unsafe_because, .. }
            | Primitive::Retreat { unsafe_because, .. }
            | Primitive::PlaceSupport { unsafe_because, .. } => {
                // After what the builder said (a fold that does not run as a motion).
                unsafe_because.extend(reasons);
                unsafe_because.dedup();
            }
            Primitive::Home { .. }
            | Primitive::Stabilizer { .. }
            | Primitive::Release { .. }
            | Primitive::Wait { .. }
            | Primitive::Via { .. } => {}
        }
        self
    }
}
