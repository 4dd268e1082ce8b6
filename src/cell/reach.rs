//! Where the tool grasps each fold's panel, the TCP's arc about the crease, and whether the cell's
//! robot can follow it.

use glam::{DMat3, DQuat, DVec2, DVec3};
use serde::Serialize;

use super::arm::FLANGE_TO_WRIST;
use super::spec::{Cell, Robot};
use crate::collision::{Body, Checker};
use crate::cost::Reach;
use crate::kinematics::{crease_frame, poses, Frame};
use crate::model::{Carton, CreaseId};

/// The largest angle between two reach samples on an arc (degrees).
pub const ARC_STEP: f64 = 2.0;
/// How far the grasp point stays from the panel's far edge (mm).
pub const EDGE_MARGIN: f64 = 40.0;

/// The face the tool grasps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub enum Face {
    /// The inside face (z = t in the panel's frame; up on the flat blank).
    Inside,
    /// The outside face (z = 0; down on the flat blank).
    Outside,
}

/// The TCP frame at the grasp, in the crease child's local frame.
#[must_use]
pub fn grasp_local(carton: &Carton, c: CreaseId, face: Face) -> Frame {
    grasp_at(carton, c, face, 0.5, EDGE_MARGIN, 0.0)
}

/// The TCP frame of a grasp on `face` at fraction `along` of the crease (0 its start, 1 its
/// end), `edge` mm short of the panel's far edge (and at least halfway across it), the tool
/// turned `roll` degrees about its axis from x along the crease.
#[must_use]
pub fn grasp_at(carton: &Carton, c: CreaseId, face: Face, along: f64, edge: f64, roll: f64) -> Frame {
    let crease = &carton.creases[c.index()];
    let outline = &carton.panels[crease.child.index()].outline;
    let dir = (crease.end - crease.start).normalize();
    let into = DVec2::new(-dir.y, dir.x);
    let reach = outline.iter().map(|v| (*v - crease.start).dot(into)).fold(0.0, f64::max);
    let depth = (reach - edge).max(0.5 * reach);
    let on_crease =
        if along == 0.5 { (crease.start + crease.end) * 0.5 } else { crease.start.lerp(crease.end, along) };
    let mut point = on_crease + into * depth;
    if !crate::geometry::inside(point, outline) {
        point = crate::geometry::interior_point(outline);
    }
    let (z, axis) = match face {
        Face::Inside => (carton.thickness, -DVec3::Z),
        Face::Outside => (0.0, DVec3::Z),
    };
    let x = dir.extend(0.0);
    let rotation = DQuat::from_mat3(&DMat3::from_cols(x, axis.cross(x), axis));
    // (No turn leaves the rotation exactly as it was.)
    let rotation =
        if roll == 0.0 { rotation } else { rotation * crate::geometry::turn(DVec3::Z, roll.to_radians()) };
    Frame { rotation, translation: point.extend(z) }
}

/// The TCP frame when crease `c` is at `angle` (degrees), its parent panel posed at `parent`
/// (which no angle of `c` moves, so one pose of the state serves the whole arc).
#[must_use]
pub fn tcp_at(carton: &Carton, parent: &Frame, c: CreaseId, grasp: &Frame, angle: f64) -> Frame {
    parent.then_local(&crease_frame(carton, c, angle)).then_local(grasp)
}

/// `frame` moved `distance` back along its own z axis (away from the work).
#[must_use]
pub fn backed_off(frame: &Frame, distance: f64) -> Frame {
    Frame { rotation: frame.rotation, translation: frame.point(DVec3::new(0.0, 0.0, -distance)) }
}

/// Whether the robot's wrist centre reaches a TCP frame.
#[must_use]
pub fn reaches(cell: &Cell, robot: &Robot, tcp: &Frame) -> bool {
    let wrist =
        cell.tool.straight(tcp).point(DVec3::new(0.0, 0.0, -(cell.tool.tcp_length + FLANGE_TO_WRIST)));
    robot.variant.reaches(robot.base.inverse().point(wrist))
}

/// The crease angles (degrees) at which a fold's arc is sampled: both ends and at most
/// `ARC_STEP` apart.
#[must_use]
pub fn arc_angles(a0: f64, a1: f64) -> Vec<f64> {
    let pieces = ((a1 - a0).abs() / ARC_STEP).ceil().max(1.0) as usize;
    (0..=pieces).map(|k| a0 + (a1 - a0) * k as f64 / pieces as f64).collect()
}

/// How one fold fares with the robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoldReach {
    /// The face grasped.
    pub face: Face,
    /// The body the tool hits along the fold, and the crease angle.
    pub tool_hit: Option<(Body, f64)>,
    /// The first crease angle whose TCP the robot cannot reach (approach: the initial angle;
    /// retreat: the final one).
    pub unreachable: Option<f64>,
}

impl FoldReach {
    /// Whether the robot can execute the fold.
    #[must_use]
    pub fn ok(&self) -> bool {
        self.tool_hit.is_none() && self.unreachable.is_none()
    }
}

/// The tool body's centre frame in the child's local frame, for the grasp `grasp`.
#[must_use]
pub fn tool_body(cell: &Cell, grasp: &Frame) -> Frame {
    let drop = cell.tool.body_standoff + cell.tool.body_size[2] * 0.5;
    grasp.then_local(&Frame { rotation: DQuat::IDENTITY, translation: DVec3::new(0.0, 0.0, -drop) })
}

/// Judges folding `c` from the state `folded` with the cell's robot: the inside face first,
/// then the outside; the first face that works, else the one that fails least (a clear tool
/// before a reachable arc).
#[must_use]
pub fn fold_reach(
    checker: &mut Checker<'_>,
    carton: &Carton,
    cell: &Cell,
    robot: &Robot,
    folded: u64,
    c: CreaseId,
) -> FoldReach {
    let crease = &carton.creases[c.index()];
    let parent = poses(carton, &carton.angles(folded))[crease.parent.index()];
    let mut fallback: Option<FoldReach> = None;
    for face in [Face::Inside, Face::Outside] {
        let grasp = grasp_local(carton, c, face);
        let tool_hit = checker.check_tool(folded, c, crease.child, tool_body(cell, &grasp)).err();
        let approach = cell.motion.approach;
        let unreachable = arc_angles(crease.initial, crease.final_angle).into_iter().find(|&a| {
            let tcp = tcp_at(carton, &parent, c, &grasp, a);
            let ends = a == crease.initial || a == crease.final_angle;
            !reaches(cell, robot, &tcp) || (ends && !reaches(cell, robot, &backed_off(&tcp, approach)))
        });
        let verdict = FoldReach { face, tool_hit, unreachable };
        if verdict.ok() {
            return verdict;
        }
        let better = match &fallback {
            None => true,
            Some(f) => f.tool_hit.is_some() && verdict.tool_hit.is_none(),
        };
        if better {
            fallback = Some(verdict);
        }
    }
    fallback.unwrap_or(FoldReach { face: Face::Inside, tool_hit: None, unreachable: None })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_support_stands_off_a_corner_so_both_faces_clear() {
        // A 90° corner: a point r across at depth d clears each face by (d - r) / √2.
        let d = support_standoff(90.0, 26.0, 30.0, 15.0, 4.0);
        assert!((d - (26.0 + 4.0 * 2f64.sqrt())).abs() < 1e-9, "{d}");
        // The body, 30 mm across 15 mm behind the cups, needs less here; nearly flat needs none.
        assert!(support_standoff(90.0, 0.0, 30.0, 15.0, 4.0) < d);
        assert_eq!(support_standoff(2.0, 0.0, 0.0, 15.0, 0.0), 0.0);
    }

    #[test]
    fn arcs_are_sampled_at_most_two_degrees_apart() {
        let a = arc_angles(0.0, 90.0);
        assert_eq!(a.len(), 46);
        assert_eq!((a[0], a[45]), (0.0, 90.0));
        assert_eq!(arc_angles(10.0, 10.5).len(), 2);
        assert_eq!(arc_angles(0.0, -180.0).len(), 91);
    }
}

/// The reach of a carton's own cell: every fold executable when the cell has no robot.
#[derive(Clone, Copy, Debug)]
pub struct CellReach<'a> {
    /// The carton, whose cell is asked.
    pub carton: &'a Carton,
}

impl Reach for CellReach<'_> {
    fn executable(&self, checker: &mut Checker<'_>, folded: u64, c: CreaseId) -> bool {
        let carton = self.carton;
        let Some((cell, robot)) =
            carton.cell.as_ref().and_then(|cell| cell.robot.as_ref().map(|r| (cell, r)))
        else {
            return true;
        };
        fold_reach(checker, carton, cell, robot, folded, c).ok()
    }
}

/// The cups of the grasp `grasp` (in the crease child's frame) whose disc is not wholly on the
/// child panel, with how far it reaches past the outline (mm): the cup centre's distance outside
/// the outline plus the radius, or the radius less its distance inside.
pub(crate) fn cups_off_panel(
    carton: &Carton,
    cell: &Cell,
    c: CreaseId,
    grasp: &Frame,
) -> Vec<([usize; 2], f64)> {
    let outline = &carton.panels[carton.creases[c.index()].child.index()].outline;
    let radius = cell.tool.cup_diameter * 0.5;
    let mut out = Vec::new();
    for (row, cups) in cell.tool.cup_rows.iter().enumerate() {
        for (k, [x, y]) in cups.iter().enumerate() {
            let at = grasp.point(DVec3::new(*x, *y, 0.0)).truncate();
            let edge = (0..outline.len())
                .map(|i| {
                    let (a, b) = (outline[i], outline[(i + 1) % outline.len()]);
                    let t = ((at - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                    (at - (a + (b - a) * t)).length()
                })
                .fold(f64::INFINITY, f64::min);
            let off = if crate::geometry::inside(at, outline) { radius - edge } else { radius + edge };
            if off > 1e-6 {
                out.push(([row, k], off));
            }
        }
    }
    out
}

/// Whether the cell presses an L-support into crease `c` once it is folded: a cell with a
/// dispenser does, for a fold that ends 60–120° from flat (a wall the support holds up).
#[must_use]
pub fn takes_support(carton: &Carton, cell: &Cell, c: CreaseId) -> bool {
    cell.dispenser.is_some() && (60.0..=120.0).contains(&carton.creases[c.index()].final_angle.abs())
}

/// How far the L-support's cup stands off the inner corner it is pressed into, along the
/// corner's bisector, for a tool whose cups reach `cup_half` mm across the corner at the cup
/// face and whose body reaches `body_half` mm across `body_back` mm behind it: far enough that
/// both clear the two inner faces by `clear` mm (the support's legs bridge the rest). `fold` is
/// the crease's turn from flat (degrees); the faces meet at 180° less it.
#[must_use]
pub fn support_standoff(fold: f64, cup_half: f64, body_half: f64, body_back: f64, clear: f64) -> f64 {
    let half = (fold.abs() * 0.5).to_radians();
    let (s, c) = (libm::sin(half), libm::cos(half));
    // A point `r` across at depth `d` along the bisector is d c − r s from either face.
    let need = |r: f64, back: f64| (r * s + clear) / c - back;
    need(cup_half, 0.0).max(need(body_half, body_back)).max(0.0)
}

/// The L-support's pick frame (the tool pointing down at the dispenser, x along the bench's) and
/// the frames it may be placed into the inner corner of crease `c` with (the carton folded as
/// `folded`, `c` included), in the order tried: the tool's x along the crease, then across it.
/// Each points along the corner's bisector and stands off the corner by [`support_standoff`]
/// with `clear` mm to spare.
#[must_use]
pub fn support_frames(
    carton: &Carton,
    cell: &Cell,
    folded: u64,
    c: CreaseId,
    dispenser: DVec3,
    clear: f64,
) -> (Frame, [Frame; 2]) {
    let crease = &carton.creases[c.index()];
    let frames = poses(carton, &carton.angles(folded));
    let (parent, child) = (frames[crease.parent.index()], frames[crease.child.index()]);
    let mid = ((crease.start + crease.end) * 0.5).extend(carton.thickness);
    let corner = parent.point(mid);
    // Into the corner: against both inner faces' normals (the bisector).
    let into = -(parent.vector(DVec3::Z) + child.vector(DVec3::Z)).normalize_or(parent.vector(DVec3::Z));
    let along = parent.vector((crease.end - crease.start).normalize().extend(0.0));
    let tool = &cell.tool;
    let cup_r = tool.cup_diameter * 0.5;
    // The cups' and the body's reach from the tool axis along its x and its y.
    let cups =
        |axis: usize| tool.cup_rows.iter().flatten().map(|p| p[axis].abs() + cup_r).fold(0.0, f64::max);
    let turn = crease.final_angle - crease.initial;
    let place = |x: DVec3, across: usize| {
        let d = support_standoff(turn, cups(across), tool.body_size[across] * 0.5, tool.body_standoff, clear);
        facing(corner - into * d, into, x)
    };
    let pick = facing(dispenser, -DVec3::Z, DVec3::X);
    (pick, [place(along, 1), place(into.cross(along), 0)])
}

/// A tool frame at `at` with its z axis along `axis` and x as close to `x_hint` as it allows.
#[must_use]
pub fn facing(at: DVec3, axis: DVec3, x_hint: DVec3) -> Frame {
    let z = axis.normalize();
    let x = (x_hint - z * x_hint.dot(z)).try_normalize().unwrap_or_else(|| z.any_orthonormal_vector());
    Frame { rotation: DQuat::from_mat3(&DMat3::from_cols(x, z.cross(x), z)), translation: at }
}
