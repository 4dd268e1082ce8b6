//! Whether the robot can run a fold as a motion: one joint branch tracked along the whole
//! primitive, the whole arm clear.

use std::cell::RefCell;
use std::collections::HashMap;

use glam::DVec3;
use parry3d::math::Vector;
use parry3d::query::details::distance_support_map_support_map;
use parry3d::shape::SupportMap;

use crate::cell::arm::ARM;
use crate::cell::ik as robot;
use crate::cell::reach::CellReach;
use crate::cell::reach::{backed_off, grasp_at, support_frames, takes_support, tcp_at, tool_body, Face};
use crate::cell::{Cell, Robot};
use crate::collision::{to_pose, Aabb, Checker};
use crate::cost::Reach;
use crate::geometry::round;
use crate::kinematics::{crease_axis, poses, Frame};
use crate::model::{Carton, CreaseId};

/// The widest circular segment of a fold (degrees): RAPID's `MoveC` needs well-conditioned arcs.
pub const MAX_SEGMENT: f64 = 90.0;
/// The largest crease angle between two stations of an arc (degrees).
pub const ARC_STEP: f64 = 1.0;
/// The largest TCP travel between two stations (mm).
pub const LINE_STEP: f64 = 2.0;
/// The largest step of any joint between two samples of a joint move (degrees).
pub const JOINT_STEP: f64 = 1.0;
/// The largest step of any joint between two samples of a Cartesian leg (degrees): its
/// stations, and the frames halfway between two of them that [`REFINE_DEPTH`] adds.
pub const MAX_JUMP: f64 = 5.0;
/// How many times a step whose joints move more than `MAX_JUMP` is halved to show that one branch
/// carries it (so a joint may move up to 4 × `MAX_JUMP` per station, smoothly).
pub const REFINE_DEPTH: u32 = 2;
/// The least dexterity on a Cartesian leg (mm/rad): under it a 2 mm step asks more than 0.1 rad
/// (5.7°) of some joint combination. Measured on this arm: a bent wrist (J5 = 90°) 198, J5 = 5°
/// 49.5, J5 = 0 (the offset wrist's singularity, which a continuous path may cross: the
/// [`MAX_JUMP`] limit still holds, and the program will need RAPID's `SingArea \Wrist` for it) 32.8,
/// an elbow near straight 9.8. So the margin keeps the arm off the elbow and shoulder
/// singularities.
pub const MIN_DEXTERITY: f64 = 20.0;
/// The clearance every body keeps beyond the sampling bound (mm).
pub const CLEARANCE: f64 = 2.0;
/// The farthest any point of the arm and tool gets from a joint axis (mm): the arm's reach,
/// 950 mm, plus the tool.
pub const SPAN: f64 = 1300.0;
/// The tool body's name in messages.
const TOOL: &str = "tool body";
/// The radius of the adapter between the flange and the tool body (mm).
const ADAPTER_RADIUS: f64 = 25.0;
/// Where a two-stage fold changes grasp, as shares of the turn.
pub const SWITCHES: [f64; 3] = [0.85, 0.7, 0.5];
/// How many first stages that pass a two-stage fold tries, per switch.
const SWITCH_FIRSTS: usize = 2;
/// The inverse-kinematics steps a seed of the approach pose gets.
const SEED_ITERATIONS: usize = 60;
/// The grasp points tried, as fractions of the crease.
pub const GRASP_POINTS: [f64; 3] = [0.5, 0.3, 0.7];
/// The grasp points' distances from the panel's far edge tried (mm): the planner's, then one
/// nearer the edge (higher on a standing wall), which keeps the default tool's cup rows (±18 mm,
/// 16 mm cups) on the board.
pub const EDGES: [f64; 2] = [crate::cell::reach::EDGE_MARGIN, 28.0];
/// The tool turns about its axis tried (degrees).
pub const ROLLS: [f64; 4] = [0.0, 180.0, 90.0, 270.0];

/// A point cloud as a parry support map: its convex hull.
struct Cloud(Vec<Vector>);

impl SupportMap for Cloud {
    fn local_support_point(&self, dir: Vector) -> Vector {
        let mut best = self.0[0];
        let mut best_dot = best.dot(dir);
        for v in &self.0[1..] {
            let d = v.dot(dir);
            if d > best_dot {
                best_dot = d;
                best = *v;
            }
        }
        best
    }
}

/// An obstacle: a convex solid of a panel (in the panel's frame) or a fixture (in the bench's).
struct Obstacle {
    /// The panel whose pose places it; `None` for a fixture.
    panel: Option<usize>,
    /// The user's id of its panel or fixture.
    name: String,
    corners: Vec<DVec3>,
    cloud: Cloud,
}

/// A robot body: a link of [`ARM`] or the tool body, in its frame.
struct Part {
    name: &'static str,
    points: Vec<DVec3>,
    cloud: Cloud,
    rounding: f64,
    /// Tested against the bench.
    on_bench: bool,
}

/// A figure per part of the arm and tool (mm): [`ARM`]'s links in order, then the tool.
type Bounds = [f64; 8];

/// The clearance each part needs where its sampled poses are up to `step` apart (mm): the
/// [`CLEARANCE`] plus half the step, the farthest a point between two samples is from both.
fn need(step: &Bounds) -> Bounds {
    std::array::from_fn(|k| CLEARANCE + 0.5 * step[k])
}

/// The larger step of each part, on either side of a sample.
fn larger(a: &Bounds, b: &Bounds) -> Bounds {
    std::array::from_fn(|k| a[k].max(b[k]))
}

/// Each obstacle's frame and box in one state of the carton.
type Placed = Vec<(Frame, Aabb)>;

/// One station of a Cartesian leg: the TCP in the bench frame and the carton's state there.
#[derive(Clone, Debug)]
struct Station {
    tcp: Frame,
    /// Index into the path's states.
    state: usize,
    /// The crease angle there (degrees).
    angle: f64,
    /// How the station is named in a failure.
    at: String,
}

/// A primitive to track: a joint move to the first station, then Cartesian legs through the rest.
#[derive(Clone, Debug, Default)]
struct Path {
    stations: Vec<Station>,
    /// The obstacles placed in each state the stations name; the joint move is made in state 0.
    states: Vec<Placed>,
    /// The panels the tool holds on the Cartesian legs (bits by panel index): the tool body is
    /// not tested against them there (it stands off the grasped face by design, and the fold's
    /// continuous tool check covers the arc).
    held: u128,
}

/// How a grasp is made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grasp {
    /// The face grasped.
    pub face: Face,
    /// The grasp point as a fraction of the crease from its start.
    pub along: f64,
    /// How far the grasp point stays from the panel's far edge (mm).
    pub edge: f64,
    /// The tool's turn about its axis (degrees).
    pub roll: f64,
}

/// One grasp's share of a fold: the crease turned from `from` to `to` with one grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    /// The grasp.
    pub grasp: Grasp,
    /// The crease angle the stage starts at (degrees).
    pub from: f64,
    /// The crease angle it ends at (degrees).
    pub to: f64,
    /// How the arm gets to its approach (the second of two stages; the first's move is the
    /// caller's to check, from wherever the arm is: [`Scene::joint_move_from`]).
    pub transfer: Transfer,
    /// The stations the exporter writes as targets: the approach, the grasp, each arc segment's
    /// middle and end (segments of at most `MAX_SEGMENT`) and the retreat.
    pub marks: Vec<usize>,
    /// The joints (degrees) at every station, in order: the approach, the approach line, the
    /// arc, the retreat line.
    pub path: Vec<[f64; 6]>,
    /// The TCP (bench frame) at every station.
    pub tcps: Vec<Frame>,
    /// The crease angle (degrees) at every station.
    pub angles: Vec<f64>,
    /// The least clearance met beyond the sampling bound (mm), among bodies within 50 mm.
    pub clearance: f64,
    /// The least dexterity met on the Cartesian legs (mm/rad).
    pub dexterity: f64,
}

/// How the arm moves between two joint positions, each leg a straight joint move checked clear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transfer {
    /// Straight there.
    Direct,
    /// Up from where it is (the TCP raised, its turn kept), across, and down: the two raised
    /// positions' joints.
    Lifted([[f64; 6]; 2]),
    /// Through home.
    ViaHome,
}

/// How high a lifted transfer raises the TCP (mm), tried in order.
pub const LIFTS: [f64; 3] = [100.0, 200.0, 300.0];

/// A fold the robot can run: one stage, or two when one grasp cannot turn the panel all the way
/// (the tool lets go and grasps the other face); then, where the cell takes one
/// ([`takes_support`]), the L-support pressed into the crease.
#[derive(Clone, Debug, PartialEq)]
pub struct FoldMotion {
    /// The stages, in order.
    pub stages: Vec<Stage>,
    /// The L-support's pick and place.
    pub support: Option<SupportMotion>,
}

impl FoldMotion {
    /// The joints the arm ends the fold at.
    #[must_use]
    pub fn end(&self) -> Option<[f64; 6]> {
        match &self.support {
            Some(s) => s.place.path.last().copied(),
            None => self.stages.last().and_then(|s| s.path.last().copied()),
        }
    }
}

/// A straight-line primitive the arm runs with one branch: a joint move to its first station
/// (`transfer`), then lines through the rest.
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    /// How the arm gets to the first station from where it was.
    pub transfer: Transfer,
    /// The joints (degrees) at every station.
    pub path: Vec<[f64; 6]>,
    /// The TCP (bench frame) at every station.
    pub tcps: Vec<Frame>,
    /// The stations the exporter writes as targets: in front of the work, at it.
    pub marks: [usize; 2],
    /// The least clearance met beyond the sampling bound (mm), among bodies within 50 mm.
    pub clearance: f64,
}

/// The L-support's two legs: down to the dispenser and back up, then into the folded corner
/// and back out.
#[derive(Clone, Debug, PartialEq)]
pub struct SupportMotion {
    /// At the dispenser.
    pub pick: Leg,
    /// Into the corner.
    pub place: Leg,
}

/// Why a fold cannot be run: the attempt that went farthest, said in words.
#[derive(Clone, Debug, PartialEq)]
pub struct NotExecutable {
    /// E.g. "with the inside face at 50 % of the crease, tool at 0°: at 47° of the arc link_5
    /// comes 12.3 mm below the bench surface".
    pub reason: String,
}

/// A passed track: the joints at every station, how the arm gets to the first, the least
/// clearance and the least dexterity.
type Tracked = (Vec<[f64; 6]>, Transfer, f64, f64);

/// A failed track: how far it got, and why it stopped.
struct Stop {
    reached: usize,
    why: String,
}

/// The robot, its tool and the carton's obstacles, for one carton and cell.
pub struct Scene<'a> {
    carton: &'a Carton,
    cell: &'a Cell,
    robot: &'a Robot,
    obstacles: Vec<Obstacle>,
    /// The arm's links, then the tool (in tool0).
    parts: Vec<Part>,
}

fn cloud(points: &[DVec3]) -> Cloud {
    Cloud(points.iter().map(|p| p.as_vec3()).collect())
}

impl<'a> Scene<'a> {
    /// The scene of `carton`'s cell with `robot`.
    #[must_use]
    pub fn new(carton: &'a Carton, cell: &'a Cell, robot: &'a Robot) -> Self {
        let t = carton.thickness;
        let mut obstacles = Vec::new();
        for (p, panel) in carton.panels.iter().enumerate() {
            for piece in &panel.pieces {
                let corners: Vec<DVec3> =
                    piece.iter().map(|v| v.extend(0.0)).chain(piece.iter().map(|v| v.extend(t))).collect();
                obstacles.push(Obstacle {
                    panel: Some(p),
                    name: panel.id.clone(),
                    cloud: cloud(&corners),
                    corners,
                });
            }
        }
        for f in &carton.fixtures {
            let corners: Vec<DVec3> = (0..8)
                .map(|k| {
                    let pick = |bit: u32, lo: f64, hi: f64| if k & bit == 0 { lo } else { hi };
                    DVec3::new(
                        pick(1, f.min.x, f.max.x),
                        pick(2, f.min.y, f.max.y),
                        pick(4, f.min.z, f.max.z),
                    )
                })
                .collect();
            obstacles.push(Obstacle { panel: None, name: f.id.clone(), cloud: cloud(&corners), corners });
        }
        let mut parts: Vec<Part> = ARM
            .iter()
            .enumerate()
            .map(|(k, h)| {
                let points: Vec<DVec3> = h.points.iter().map(|p| DVec3::from(*p)).collect();
                Part { name: h.name, cloud: cloud(&points), points, rounding: h.rounding, on_bench: k >= 2 }
            })
            .collect();
        // The tool in tool0: its body box where the cup plate puts it, and the adapter from the
        // flange to it (a disc of ADAPTER_RADIUS on the flange), as one convex hull.
        let body = cell.tool.tcp_in_flange().then_local(&tool_body(cell, &Frame::IDENTITY));
        let half = DVec3::from(cell.tool.body_size) * 0.5;
        let mut points: Vec<DVec3> = (0..8)
            .map(|k| {
                let s = |bit: u32| if k & bit == 0 { -1.0 } else { 1.0 };
                body.point(half * DVec3::new(s(1), s(2), s(4)))
            })
            .collect();
        points.extend((0..8).map(|k| {
            let a = f64::from(k) * std::f64::consts::FRAC_PI_4;
            DVec3::new(libm::cos(a), libm::sin(a), 0.0) * ADAPTER_RADIUS
        }));
        parts.push(Part { name: TOOL, cloud: cloud(&points), points, rounding: 0.0, on_bench: true });
        Scene { carton, cell, robot, obstacles, parts }
    }

    /// Each part's frame in the bench frame for joints `q`.
    fn part_frames(&self, q: &[f64; 6]) -> [Frame; 8] {
        let base = &self.robot.base;
        let links = robot::link_frames(q);
        let mut out = [Frame::IDENTITY; 8];
        for (o, l) in out.iter_mut().zip(&links) {
            *o = base.then_local(l);
        }
        out[7] = base.then_local(&robot::forward(q, 0.0));
        out
    }

    /// How far any point of each part of the arm and tool can move between joints `a` and `b`
    /// (mm), the joints moving together: the farthest one of its hull vertices moves (a body's
    /// farthest-moving point is a vertex, the move being affine in the point), plus what its
    /// rounding turns through, plus the bow of a turn off its chord (r θ² / 8 for r up to
    /// [`SPAN`]), θ summing the joints that carry the part (none for the base, all six for the
    /// tool).
    fn motion_bound(&self, a: &[f64; 6], b: &[f64; 6]) -> Bounds {
        self.motion_bound_posed(a, b, &self.part_frames(a), &self.part_frames(b))
    }

    /// [`motion_bound`](Self::motion_bound) with the parts already posed at `a` and `b`.
    fn motion_bound_posed(&self, a: &[f64; 6], b: &[f64; 6], fa: &[Frame; 8], fb: &[Frame; 8]) -> Bounds {
        let mut out = [0.0; 8];
        for (k, ((p, x), y)) in self.parts.iter().zip(fa).zip(fb).enumerate() {
            // Link k rides on joints 1..k; the tool (the last part) on all six.
            let turn: f64 = a.iter().zip(b).take(k.min(6)).map(|(x, y)| (x - y).abs().to_radians()).sum();
            let mut far = 0.0f64;
            for v in &p.points {
                far = far.max((x.point(*v) - y.point(*v)).length() + p.rounding * turn);
            }
            out[k] = far + SPAN * turn * turn / 8.0;
        }
        out
    }

    /// Every obstacle placed with the panels at `frames`: its frame and its box.
    fn place(&self, frames: &[Frame]) -> Placed {
        self.obstacles
            .iter()
            .map(|o| {
                let f = o.panel.map_or(Frame::IDENTITY, |p| frames[p]);
                (f, Aabb::of(o.corners.iter().map(|c| f.point(*c))))
            })
            .collect()
    }

    /// The first body that comes closer than `need` (mm) at joints `q` with the obstacles
    /// `placed`: the part, what it meets and how close it comes (negative: into it); else the
    /// least clearance beyond `need`.
    fn clearance(&self, q: &[f64; 6], placed: &Placed, need: &Bounds, held: u128) -> Result<f64, String> {
        self.clearance_posed(&self.part_frames(q), placed, need, held)
    }

    /// [`clearance`](Self::clearance) with the parts already posed.
    fn clearance_posed(
        &self,
        posed: &[Frame; 8],
        placed: &Placed,
        need: &Bounds,
        held: u128,
    ) -> Result<f64, String> {
        let mut least = f64::INFINITY;
        for ((part, pf), &need) in self.parts.iter().zip(posed).zip(need) {
            let pb = Aabb::of(part.points.iter().map(|v| pf.point(*v)));
            if part.on_bench {
                let z = pb.min.z - part.rounding;
                if z < need {
                    return Err(format!("{} comes {} mm from the bench surface", part.name, mm(z)));
                }
                least = least.min(z - need);
            }
            let reach = part.rounding + need;
            let tool = part.name == TOOL;
            for (o, (of, ob)) in self.obstacles.iter().zip(placed) {
                if tool && o.panel.is_some_and(|p| held & (1u128 << p) != 0) {
                    continue;
                }
                // Bodies more than 50 mm apart are clear, and not counted in the least clearance.
                if !pb.overlaps(ob, reach + 50.0) {
                    continue;
                }
                let pos12 = to_pose(&pf.inverse().then_local(of));
                let d = f64::from(distance_support_map_support_map(&pos12, &part.cloud, &o.cloud))
                    - part.rounding;
                if d < need {
                    return Err(format!("{} comes {} mm from {}", part.name, mm(d), o.name));
                }
                least = least.min(d - need);
            }
        }
        Ok(least)
    }

    /// The distinct joint solutions of a TCP frame (bench), from a spread of seeds.
    fn solutions(&self, tcp: &Frame, near: &[f64; 6]) -> Vec<[f64; 6]> {
        let target = self.robot.base.inverse().then_local(&self.cell.tool.straight(tcp));
        let len = self.cell.tool.tcp_length;
        let p = target.translation;
        let towards = libm::atan2(p.y, p.x).to_degrees();
        let back = if towards > 0.0 { towards - 180.0 } else { towards + 180.0 };
        let mut seeds = vec![*near];
        if *near != self.robot.home {
            seeds.push(self.robot.home);
        }
        for j1 in [towards, back] {
            for (j2, j3) in [(-20.0, 20.0), (30.0, -30.0), (-30.0, -150.0)] {
                let j2 = if j1 == back { -j2 } else { j2 };
                for (j4, j5, j6) in [
                    (0.0, 60.0, 0.0),
                    (90.0, 60.0, -90.0),
                    (-90.0, 60.0, 90.0),
                    (180.0, -60.0, 180.0),
                    (0.0, -60.0, 0.0),
                ] {
                    seeds.push([j1, j2, j3, j4, j5, j6]);
                }
            }
        }
        let mut out: Vec<[f64; 6]> = Vec::new();
        for s in &seeds {
            if let Some(q) = robot::inverse_within(&target, len, s, SEED_ITERATIONS) {
                if !out.iter().any(|o| max_step(o, &q) < 2.0) {
                    out.push(q);
                }
            }
        }
        // Nearest `near` first: the shortest joint move from there.
        out.sort_by(|a, b| max_step(a, near).total_cmp(&max_step(b, near)));
        out
    }

    /// Checks the joint move from `a` to `b` among the obstacles `placed`.
    fn joint_move(&self, a: &[f64; 6], b: &[f64; 6], placed: &Placed) -> Result<(), String> {
        let n = (max_step(a, b) / JOINT_STEP).ceil().max(1.0) as usize;
        let at =
            |k: usize| -> [f64; 6] { std::array::from_fn(|j| a[j] + (b[j] - a[j]) * k as f64 / n as f64) };
        let (s0, s1) = (self.motion_bound(a, &at(1)), self.motion_bound(b, &at(n - 1)));
        let need = need(&larger(&s0, &s1));
        for k in 0..=n {
            self.clearance(&at(k), placed, &need, 0)?;
        }
        Ok(())
    }

    /// Checks the move from `from` to `to` with the panels at `frames`: straight, else lifted
    /// (each of [`LIFTS`]), else through home; the first that is clear.
    ///
    /// # Errors
    /// What the straight move meets, when none is clear.
    pub fn joint_move_from(
        &self,
        from: &[f64; 6],
        to: &[f64; 6],
        frames: &[Frame],
    ) -> Result<Transfer, String> {
        self.joint_move_among(from, to, &self.place(frames))
    }

    /// [`joint_move_from`](Self::joint_move_from) among obstacles already placed.
    fn joint_move_among(&self, from: &[f64; 6], to: &[f64; 6], placed: &Placed) -> Result<Transfer, String> {
        let why = match self.joint_move(from, to, placed) {
            Ok(()) => return Ok(Transfer::Direct),
            Err(why) => why,
        };
        let len = self.cell.tool.tcp_length;
        let raised = |q: &[f64; 6], h: f64| {
            let mut f = self.robot.base.then_local(&robot::forward(q, len));
            f.translation.z += h;
            robot::inverse(&self.robot.base.inverse().then_local(&f), len, q)
        };
        for h in LIFTS {
            let (Some(a), Some(b)) = (raised(from, h), raised(to, h)) else { continue };
            let clear =
                [(from, &a), (&a, &b), (&b, to)].iter().all(|(x, y)| self.joint_move(x, y, placed).is_ok());
            if clear {
                return Ok(Transfer::Lifted([a, b]));
            }
        }
        let home = &self.robot.home;
        if self.joint_move(from, home, placed).is_ok() && self.joint_move(home, to, placed).is_ok() {
            Ok(Transfer::ViaHome)
        } else {
            Err(why)
        }
    }

    /// Tracks the path: the first branch (nearest `near` first) whose legs pass, and, given
    /// `from`, whose joint move from there passes too; with the joints at every station; else the
    /// branch that got farthest.
    fn track(&self, path: &Path, near: &[f64; 6], from: Option<&[f64; 6]>) -> Result<Tracked, Stop> {
        let len = self.cell.tool.tcp_length;
        let mut best =
            Stop { reached: 0, why: format!("at {} no joint solution is found", path.stations[0].at) };
        for q0 in self.solutions(&path.stations[0].tcp, near) {
            // A first look at the approach pose alone (the full test, with the sampling bound,
            // comes once the next station is solved).
            if let Err(why) = self.clearance(&q0, &path.states[0], &[CLEARANCE; 8], path.held) {
                if best.reached == 0 {
                    best.why = format!("at {} {why}", path.stations[0].at);
                }
                continue;
            }
            let mut joints = vec![q0];
            let (mut least, mut dexterity) = (f64::INFINITY, f64::INFINITY);
            let failed = (|| -> Result<(), Stop> {
                // Station k's clearance is checked once k + 1 is solved: the sampling bound
                // takes the larger step on either side.
                let mut before: Bounds = [0.0; 8];
                // The parts posed at each station, posed once.
                let mut posed = vec![self.part_frames(&joints[0])];
                let check =
                    |k: usize, bound: Bounds, least: &mut f64, posed: &[[Frame; 8]]| -> Result<(), Stop> {
                        let s = &path.stations[k];
                        let c = self
                            .clearance_posed(&posed[k], &path.states[s.state], &need(&bound), path.held)
                            .map_err(|why| Stop { reached: k, why: format!("at {} {why}", s.at) })?;
                        *least = least.min(c);
                        Ok(())
                    };
                for k in 1..path.stations.len() {
                    let s = &path.stations[k];
                    let prev = joints[k - 1];
                    let stop = |why: String| Stop { reached: k, why: format!("at {} {why}", s.at) };
                    let target = self.robot.base.inverse().then_local(&self.cell.tool.straight(&s.tcp));
                    let q = robot::inverse(&target, len, &prev)
                        .ok_or_else(|| stop("no joint solution follows on".to_owned()))?;
                    let jump = max_step(&prev, &q);
                    // The previous station's target, only for a step that needs halving.
                    let last_target = || {
                        self.robot
                            .base
                            .inverse()
                            .then_local(&self.cell.tool.straight(&path.stations[k - 1].tcp))
                    };
                    if jump > MAX_JUMP && !bridged(&prev, &q, &last_target(), &target, len, REFINE_DEPTH) {
                        return Err(stop(format!(
                            "a joint jumps {}° (the branch does not continue)",
                            mm(jump)
                        )));
                    }
                    let dex = robot::dexterity(&q, len);
                    if dex < MIN_DEXTERITY {
                        return Err(stop(format!(
                            "the arm is near a singularity (dexterity {} mm/rad)",
                            mm(dex)
                        )));
                    }
                    dexterity = dexterity.min(dex);
                    joints.push(q);
                    posed.push(self.part_frames(&q));
                    let after = self.motion_bound_posed(&prev, &q, &posed[k - 1], &posed[k]);
                    check(k - 1, larger(&before, &after), &mut least, &posed)?;
                    before = after;
                }
                check(joints.len() - 1, before, &mut least, &posed)
            })();
            let stop = match failed {
                Ok(()) => match from.map(|f| self.joint_move_among(f, &q0, &path.states[0])) {
                    None => return Ok((joints, Transfer::Direct, least, dexterity)),
                    Some(Ok(transfer)) => return Ok((joints, transfer, least, dexterity)),
                    Some(Err(why)) => Stop {
                        reached: 0,
                        why: format!("on the joint move to {} {why}", path.stations[0].at),
                    },
                },
                Err(stop) => stop,
            };
            if stop.reached >= best.reached {
                best = stop;
            }
        }
        Err(best)
    }

    /// Judges folding `c` from the state `folded`: the first of
    /// [`grasps`] (in that order) whose tool stays clear, whose cups sit on the panel and whose
    /// primitive tracks, or the first two-stage fold that does (see [`fold_with`](Self::fold_with)).
    ///
    /// # Errors
    /// The reason of the attempt that went farthest.
    pub fn fold(
        &self,
        checker: &mut Checker<'_>,
        folded: u64,
        c: CreaseId,
    ) -> Result<FoldMotion, NotExecutable> {
        self.fold_with(checker, folded, c, &grasps())
    }

    /// [`fold`](Self::fold) trying only `choices`, in their order: each alone over the whole
    /// fold, then as two stages, the panel turned `SWITCHES` of the way with one grasp and the
    /// rest with a grasp of the other face.
    ///
    /// # Errors
    /// The reason of the attempt that went farthest.
    pub fn fold_with(
        &self,
        checker: &mut Checker<'_>,
        folded: u64,
        c: CreaseId,
        choices: &[Grasp],
    ) -> Result<FoldMotion, NotExecutable> {
        let crease = &self.carton.creases[c.index()];
        let (a0, a1) = (crease.initial, crease.final_angle);
        let mut best: Option<(usize, String)> = None;
        let keep = |stop: (usize, String), best: &mut Option<(usize, String)>| {
            if best.as_ref().is_none_or(|b| stop.0 > b.0) {
                *best = Some(stop);
            }
        };
        for &grasp in choices {
            match self.stage(Some(&mut *checker), folded, c, None, grasp, a0, a1) {
                Ok(s) => return self.with_support(folded, c, vec![s]),
                Err(stop) => keep(stop, &mut best),
            }
        }
        for share in SWITCHES {
            let at = a0 + (a1 - a0) * share;
            let mut firsts = 0;
            for &g1 in choices {
                let first = match self.stage(None, folded, c, None, g1, a0, at) {
                    Ok(s) => s,
                    Err((n, why)) => {
                        keep((n, format!("turning it to {}° first {why}", mm(at))), &mut best);
                        continue;
                    }
                };
                let Some(end) = first.path.last().copied() else { continue };
                for &g2 in choices.iter().filter(|g| g.face != g1.face) {
                    match self.stage(None, folded, c, Some(&end), g2, at, a1) {
                        Ok(second) => return self.with_support(folded, c, vec![first, second]),
                        Err((n, why)) => keep(
                            (first.path.len() + n, format!("after turning it to {}°, {why}", mm(at))),
                            &mut best,
                        ),
                    }
                }
                firsts += 1;
                if firsts == SWITCH_FIRSTS {
                    break;
                }
            }
        }
        Err(NotExecutable { reason: best.map_or_else(|| "no grasp was tried".to_owned(), |b| b.1) })
    }

    /// The fold made of `stages`, with the L-support after it where the cell takes one.
    fn with_support(
        &self,
        folded: u64,
        c: CreaseId,
        stages: Vec<Stage>,
    ) -> Result<FoldMotion, NotExecutable> {
        let (Some(dispenser), true) = (self.cell.dispenser, takes_support(self.carton, self.cell, c)) else {
            return Ok(FoldMotion { stages, support: None });
        };
        let from = stages.last().and_then(|s| s.path.last().copied()).unwrap_or(self.robot.home);
        let done = folded | c.bit();
        let angles = self.carton.angles(done);
        let placed = self.place(&poses(self.carton, &angles));
        let (pick, places) = support_frames(self.carton, self.cell, done, c, dispenser, 2.0 * CLEARANCE);
        let approach = self.cell.motion.approach;
        let pick = self
            .leg(&placed, &pick, approach, "the dispenser", &from)
            .map_err(|why| NotExecutable { reason: format!("picking the L-support: {why}") })?;
        let after = pick.path.last().copied().unwrap_or(from);
        let mut why = String::new();
        for (place, how) in places.iter().zip(["along", "across"]) {
            match self.leg(&placed, place, approach, "the corner", &after) {
                Ok(place) => return Ok(FoldMotion { stages, support: Some(SupportMotion { pick, place }) }),
                Err(w) if why.is_empty() => why = format!("the tool {how} the crease: {w}"),
                Err(_) => {}
            }
        }
        Err(NotExecutable { reason: format!("pressing the L-support into the corner, {why}") })
    }

    /// The leg from `approach` mm in front of `at` to it and back, tracked from `from` with
    /// the obstacles `placed` (nothing held).
    fn leg(
        &self,
        placed: &Placed,
        at: &Frame,
        approach: f64,
        what: &str,
        from: &[f64; 6],
    ) -> Result<Leg, String> {
        let front = backed_off(at, approach);
        let mut path = Path { stations: Vec::new(), states: vec![placed.clone()], held: 0 };
        path.stations.push(Station { tcp: front, state: 0, angle: 0.0, at: format!("in front of {what}") });
        let n = (approach / LINE_STEP).ceil().max(1.0) as usize;
        for (a, b, name) in [(&front, at, "in"), (at, &front, "out")] {
            for k in 1..=n {
                let s = k as f64 / n as f64;
                path.stations.push(Station {
                    tcp: Frame {
                        rotation: a.rotation.slerp(b.rotation, s),
                        translation: a.translation.lerp(b.translation, s),
                    },
                    state: 0,
                    angle: 0.0,
                    at: format!("{} mm on the way {name} at {what}", mm(s * approach)),
                });
            }
        }
        let (path_joints, transfer, clearance, _) = self.track(&path, from, Some(from)).map_err(|s| s.why)?;
        Ok(Leg {
            transfer,
            tcps: path.stations.iter().map(|s| s.tcp).collect(),
            path: path_joints,
            marks: [0, n],
            clearance,
        })
    }

    /// One stage: `grasp` turning the crease from `a` to `b`; given `from`, the joint move from
    /// there is checked too (else it is the caller's, and branches are tried nearest home first).
    /// With a checker the tool body is also checked continuously over the stage (which must be
    /// the whole fold); the sampled check covers it either way.
    #[allow(clippy::too_many_arguments)]
    fn stage(
        &self,
        checker: Option<&mut Checker<'_>>,
        folded: u64,
        c: CreaseId,
        from: Option<&[f64; 6]>,
        grasp: Grasp,
        a: f64,
        b: f64,
    ) -> Result<Stage, (usize, String)> {
        let Grasp { face, along, edge, roll } = grasp;
        let named = format!(
            "with the {} face at {} % of the crease and {} mm from the edge, tool at {}°",
            if face == Face::Inside { "inside" } else { "outside" },
            mm(along * 100.0),
            mm(edge),
            mm(roll)
        );
        let local = grasp_at(self.carton, c, face, along, edge, roll);
        if let Some(checker) = checker {
            let child = self.carton.creases[c.index()].child;
            if let Err((body, angle)) = checker.check_tool(folded, c, child, tool_body(self.cell, &local)) {
                return Err((
                    0,
                    format!("{named}: the tool body hits {} at {}°", body.name(self.carton), mm(angle)),
                ));
            }
        }
        if let Some(off) = cups_off(self.carton, self.cell, c, &local) {
            return Err((0, format!("{named}: {off}")));
        }
        let (path, marks) = self.fold_path(folded, c, &local, a, b);
        match self.track(&path, from.unwrap_or(&self.robot.home), from) {
            Ok((joints, transfer, clearance, dexterity)) => Ok(Stage {
                grasp,
                from: a,
                to: b,
                transfer,
                marks,
                tcps: path.stations.iter().map(|s| s.tcp).collect(),
                angles: path.stations.iter().map(|s| s.angle).collect(),
                path: joints,
                clearance,
                dexterity,
            }),
            Err(stop) => Err((stop.reached, format!("{named}: {}", stop.why))),
        }
    }

    /// The fold's stations and the indices of the exported targets among them.
    fn fold_path(&self, folded: u64, c: CreaseId, grasp: &Frame, a0: f64, a1: f64) -> (Path, Vec<usize>) {
        let carton = self.carton;
        let crease = &carton.creases[c.index()];
        let segments = ((a1 - a0).abs() / MAX_SEGMENT).ceil().max(1.0) as usize;
        let mut angles = carton.angles(folded);
        angles[c.index()] = a0;
        let frames = poses(carton, &angles);
        let parent = frames[crease.parent.index()];
        let approach = self.cell.motion.approach;
        let mut path =
            Path { stations: Vec::new(), states: vec![self.place(&frames)], held: carton.moved[c.index()] };
        let mut marks = Vec::new();
        let start = tcp_at(carton, &parent, c, grasp, a0);
        let line = |path: &mut Path, from: &Frame, to: &Frame, state: usize, angle: f64, what: &str| {
            let n = ((to.translation - from.translation).length() / LINE_STEP).ceil().max(1.0) as usize;
            for k in 1..=n {
                let s = k as f64 / n as f64;
                let tcp = Frame {
                    rotation: from.rotation.slerp(to.rotation, s),
                    translation: from.translation.lerp(to.translation, s),
                };
                path.stations.push(Station {
                    tcp,
                    state,
                    angle,
                    at: format!("{} mm along the {what}", mm(s * approach)),
                });
            }
        };
        path.stations.push(Station {
            tcp: backed_off(&start, approach),
            state: 0,
            angle: a0,
            at: "the approach".to_owned(),
        });
        marks.push(0);
        line(&mut path, &backed_off(&start, approach), &start, 0, a0, "approach line");
        marks.push(path.stations.len() - 1);
        // The arc: each exported segment in an even number of steps, so its middle is a station.
        let axis =
            crease_axis(carton, c, if crease.initial != 0.0 { crease.initial } else { crease.final_angle });
        let radius = (start.translation - parent.point(axis.point)).length();
        let seg = (a1 - a0) / segments as f64;
        let by_length = (seg.abs().to_radians() * radius / LINE_STEP).ceil();
        let half = ((seg.abs() / ARC_STEP).ceil().max(by_length) / 2.0).ceil().max(1.0) as usize;
        for k in 0..segments {
            for j in 1..=2 * half {
                let a = a0 + seg * (k as f64 + j as f64 / (2 * half) as f64);
                angles[c.index()] = a;
                path.states.push(self.place(&poses(carton, &angles)));
                let state = path.states.len() - 1;
                path.stations.push(Station {
                    tcp: tcp_at(carton, &parent, c, grasp, a),
                    state,
                    angle: a,
                    at: format!("{}° of the arc", mm(a)),
                });
                if j == half || j == 2 * half {
                    marks.push(path.stations.len() - 1);
                }
            }
        }
        let end = tcp_at(carton, &parent, c, grasp, a1);
        let last = path.states.len() - 1;
        line(&mut path, &end, &backed_off(&end, approach), last, a1, "retreat");
        marks.push(path.stations.len() - 1);
        (path, marks)
    }
}

/// The grasps [`Scene::fold`] tries, in order: the inside face before the outside, the crease's
/// middle before `GRASP_POINTS`' others, then `ROLLS` in order.
#[must_use]
pub fn grasps() -> Vec<Grasp> {
    let mut out = Vec::new();
    for face in [Face::Inside, Face::Outside] {
        for along in GRASP_POINTS {
            for edge in EDGES {
                for roll in ROLLS {
                    out.push(Grasp { face, along, edge, roll });
                }
            }
        }
    }
    out
}

/// Whether one branch runs from `a` (joints at the frame `fa`) to `b` (at `fb`) with no joint
/// stepping more than `MAX_JUMP`: the step halved, by the frame halfway (position and turn
/// interpolated: off a 1° arc by under 0.01 mm at 200 mm), up to `depth` times. A branch that
/// only moves fast halves its steps; a switch to another branch keeps its jump however fine
/// the step.
fn bridged(a: &[f64; 6], b: &[f64; 6], fa: &Frame, fb: &Frame, len: f64, depth: u32) -> bool {
    if max_step(a, b) <= MAX_JUMP {
        return true;
    }
    if depth == 0 {
        return false;
    }
    let mid = Frame {
        rotation: fa.rotation.slerp(fb.rotation, 0.5),
        translation: fa.translation.lerp(fb.translation, 0.5),
    };
    let Some(m) = robot::inverse(&mid, len, a) else { return false };
    // From the middle the branch must arrive at `b` itself.
    let Some(end) = robot::inverse(fb, len, &m) else { return false };
    max_step(&end, b) < 0.5
        && bridged(a, &m, fa, &mid, len, depth - 1)
        && bridged(&m, b, &mid, fb, len, depth - 1)
}

/// The largest joint difference (degrees).
fn max_step(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// A length or angle to one decimal, for messages.
fn mm(v: f64) -> String {
    round(v, 1).to_string()
}

/// Says which cups of the grasp `grasp` (in the crease child's frame) are not wholly on the
/// panel, or `None` when every cup seals.
fn cups_off(carton: &Carton, cell: &Cell, c: CreaseId, grasp: &Frame) -> Option<String> {
    let off = crate::cell::reach::cups_off_panel(carton, cell, c, grasp);
    let most = off.iter().map(|(_, d)| *d).fold(0.0, f64::max);
    (!off.is_empty())
        .then(|| format!("{} suction cup(s) hang off the panel by up to {} mm", off.len(), mm(most)))
}

/// A robot base placement around the blank: the base origin on the bench and its yaw, facing the
/// blank's centre.
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    /// E.g. "+y side, 250 mm off, shifted -25 %".
    pub label: String,
    /// The base origin in the workbench frame (mm).
    pub position: [f64; 3],
    /// The base's turn about z (degrees).
    pub yaw: f64,
}

/// The placements [`suggest`] tries: each side of the blank's bounding box, `SUGGEST_GAPS` off
/// its edge, centred on it or shifted a quarter of its length either way, facing the centre.
#[must_use]
pub fn placements(carton: &Carton) -> Vec<Placement> {
    let (lo, hi) = carton.extents();
    let centre = (lo + hi) * 0.5;
    let half = (hi - lo) * 0.5;
    let mut out = Vec::new();
    for (side, dir) in
        [("+y", glam::DVec2::Y), ("-y", -glam::DVec2::Y), ("+x", glam::DVec2::X), ("-x", -glam::DVec2::X)]
    {
        let across = glam::DVec2::new(-dir.y, dir.x);
        for gap in SUGGEST_GAPS {
            for shift in [0.0, -0.25, 0.25] {
                let at = centre
                    + dir * (dir.abs().dot(half) + gap)
                    + across * shift * 2.0 * across.abs().dot(half);
                let yaw = libm::atan2(-dir.y, -dir.x).to_degrees();
                let label = if shift == 0.0 {
                    format!("{side} side, {gap} mm off, centred")
                } else {
                    format!("{side} side, {gap} mm off, shifted {} %", mm(shift * 100.0))
                };
                out.push(Placement {
                    label,
                    position: [at.x, at.y, 0.0],
                    yaw: if yaw == 0.0 { 0.0 } else { yaw },
                });
            }
        }
    }
    out
}

/// How far off the blank's edge [`placements`] puts the base (mm).
pub const SUGGEST_GAPS: [f64; 3] = [100.0, 250.0, 400.0];

/// How one sequence fares as motions.
#[derive(Clone, Debug, PartialEq)]
pub struct SequenceMotion {
    /// The folds that are executable (each tried from where the arm ends the fold before, or home
    /// after one that is not).
    pub executable: usize,
    /// The folds.
    pub folds: usize,
    /// The first fold that is not, and why.
    pub first_failure: Option<(CreaseId, String)>,
}

/// Where a fold's motion starts and ends (joints, degrees): all a sequence needs of it to check
/// the moves between folds.
pub type Ends = ([f64; 6], [f64; 6]);

/// Verdicts kept by key: the value, or why there is none.
type Verdicts<K, V> = RefCell<HashMap<K, Result<V, String>>>;

/// Each distinct fold of one carton run as a motion once ([`Scene::fold`]): the verdicts kept by
/// folded set and crease, and the moves between two folds by the pair.
pub struct FoldCache<'a> {
    scene: Scene<'a>,
    folds: Verdicts<(u64, usize), Ends>,
    moves: Verdicts<(u64, usize, usize), ()>,
}

impl<'a> FoldCache<'a> {
    /// The cache of `carton`'s cell, `None` when the cell has no robot.
    #[must_use]
    pub fn new(carton: &'a Carton) -> Option<Self> {
        let cell = carton.cell.as_ref()?;
        let robot = cell.robot.as_ref()?;
        Some(FoldCache {
            scene: Scene::new(carton, cell, robot),
            folds: RefCell::default(),
            moves: RefCell::default(),
        })
    }

    /// The verdict on folding `c` from `folded`: the fold's ends, or why it cannot be run.
    ///
    /// # Errors
    /// Why the fold is not executable ([`NotExecutable`]).
    pub fn fold(&self, checker: &mut Checker<'_>, folded: u64, c: CreaseId) -> Result<Ends, String> {
        if let Some(v) = self.folds.borrow().get(&(folded, c.index())) {
            return v.clone();
        }
        let home = self.scene.robot.home;
        let v = self
            .scene
            .fold(checker, folded, c)
            .map(|m| (m.stages[0].path.first().copied().unwrap_or(home), m.end().unwrap_or(home)))
            .map_err(|e| e.reason);
        self.folds.borrow_mut().insert((folded, c.index()), v.clone());
        v
    }

    /// How many distinct folds have been run.
    #[must_use]
    pub fn judged(&self) -> usize {
        self.folds.borrow().len()
    }

    /// Judges every fold of `order`, in order, each with the move to it from where the arm ends
    /// the fold before (home before the first, and after one that is not executable).
    #[must_use]
    pub fn sequence(&self, checker: &mut Checker<'_>, order: &[CreaseId]) -> SequenceMotion {
        let home = self.scene.robot.home;
        let mut out = SequenceMotion { executable: 0, folds: order.len(), first_failure: None };
        let (mut folded, mut from, mut before) = (0u64, home, None::<CreaseId>);
        for &c in order {
            let judged = self
                .fold(checker, folded, c)
                .and_then(|(start, end)| self.transfer(folded, before, c, &from, &start).map(|()| end));
            match judged {
                Ok(end) => {
                    out.executable += 1;
                    (from, before) = (end, Some(c));
                }
                Err(why) => {
                    (from, before) = (home, None);
                    if out.first_failure.is_none() {
                        out.first_failure = Some((c, why));
                    }
                }
            }
            folded |= c.bit();
        }
        out
    }

    /// Whether every fold of `order` runs alone, and whether the sequence runs (the moves
    /// between folds too), looking no further than the first fold that does not run alone.
    #[must_use]
    pub fn runs(&self, checker: &mut Checker<'_>, order: &[CreaseId]) -> (bool, bool) {
        let mut runs = true;
        let (mut folded, mut from, mut before) = (0u64, self.scene.robot.home, None::<CreaseId>);
        for &c in order {
            let Ok((start, end)) = self.fold(checker, folded, c) else { return (false, false) };
            runs = runs && self.transfer(folded, before, c, &from, &start).is_ok();
            (folded, from, before) = (folded | c.bit(), end, Some(c));
        }
        (true, runs)
    }

    /// The move from `from` (where the fold of `before`, or home, left the arm) to `start`, the
    /// first station of folding `c` from `folded`.
    fn transfer(
        &self,
        folded: u64,
        before: Option<CreaseId>,
        c: CreaseId,
        from: &[f64; 6],
        start: &[f64; 6],
    ) -> Result<(), String> {
        let key = (folded, before.map_or(usize::MAX, CreaseId::index), c.index());
        if let Some(v) = self.moves.borrow().get(&key) {
            return v.clone();
        }
        let frames = poses(self.scene.carton, &self.scene.carton.angles(folded));
        let v = self
            .scene
            .joint_move_from(from, start, &frames)
            .map(|_| ())
            .map_err(|why| format!("the joint move to its approach is not clear: {why}"));
        self.moves.borrow_mut().insert(key, v.clone());
        v
    }
}

/// The reach of the carton's cell with the motion check: [`CellReach`]'s verdict for
/// `outOfReach`, and each distinct fold run as a motion once ([`FoldCache`]) for `executable`.
/// The criterion judges the fold alone (from the branch nearest home); the move to it from the
/// fold before depends on both, so a sequence's moves are checked by [`FoldCache::sequence`]
/// (the study, the export).
pub struct MotionReach<'a> {
    cell: CellReach<'a>,
    /// The folds' verdicts, `None` without a robot.
    pub cache: Option<FoldCache<'a>>,
}

impl<'a> MotionReach<'a> {
    /// The reach of `carton`'s cell.
    #[must_use]
    pub fn new(carton: &'a Carton) -> Self {
        MotionReach { cell: CellReach { carton }, cache: FoldCache::new(carton) }
    }
}

impl Reach for MotionReach<'_> {
    fn executable(&self, checker: &mut Checker<'_>, folded: u64, c: CreaseId) -> bool {
        self.cell.executable(checker, folded, c)
    }

    fn has_motion(&self) -> bool {
        true
    }

    fn runs(&self, checker: &mut Checker<'_>, folded: u64, c: CreaseId) -> bool {
        self.cache.as_ref().is_none_or(|m| m.fold(checker, folded, c).is_ok())
    }
}

/// Judges every fold of `order` with the carton's cell (which must have a robot), in order
/// ([`FoldCache::sequence`]).
#[must_use]
pub fn sequence_motion(carton: &Carton, order: &[CreaseId]) -> Option<SequenceMotion> {
    let cache = FoldCache::new(carton)?;
    let mut checker = Checker::new(carton, crate::collision::CheckOptions::default()).ok()?;
    Some(cache.sequence(&mut checker, order))
}

/// Each of `placements` with the robot of `template` (a cell spec with a robot) moved there,
/// judged on every one of `orders`: one entry per placement, in order, with one
/// [`SequenceMotion`] per order; `Err` names a placement the cell refuses.
///
/// # Errors
/// The carton refuses the cell at a placement (a fixture overlapping the base, say).
pub fn suggest(
    carton: &Carton,
    template: &crate::cell::CellSpec,
    placements: &[Placement],
    orders: &[Vec<CreaseId>],
) -> Result<Vec<Vec<SequenceMotion>>, String> {
    let judge = |p: &Placement| -> Result<Vec<SequenceMotion>, String> {
        let mut spec = template.clone();
        let robot = spec.robot.as_mut().ok_or("the cell has no robot")?;
        robot.position = p.position;
        robot.yaw = p.yaw;
        let placed = carton.with_cell(spec).map_err(|e| format!("{}: {e}", p.label))?;
        Ok(orders.iter().filter_map(|o| sequence_motion(&placed, o)).collect())
    };
    // Two halves at once where threads exist (the native command line); one after the other in
    // wasm. The answer is the same either way.
    #[cfg(not(target_arch = "wasm32"))]
    {
        let (a, b) = placements.split_at(placements.len() / 2);
        let (left, right) = std::thread::scope(|s| {
            let h = s.spawn(|| a.iter().map(judge).collect::<Vec<_>>());
            let right: Vec<_> = b.iter().map(judge).collect();
            (h.join(), right)
        });
        let left = left.map_err(|_| "a placement's check failed".to_owned())?;
        left.into_iter().chain(right).collect()
    }
    #[cfg(target_arch = "wasm32")]
    {
        placements.iter().map(judge).collect()
    }
}
