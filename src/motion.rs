//! Whether the robot can run a fold as a motion: one inverse-kinematics branch tracked along the
//! whole primitive, the whole arm clear of the bench, the carton and the fixtures.
//!
//! A fold's primitive is a joint move (MoveJ) from where the arm is to the approach pose, a line
//! onto the grasp, the arc about the crease, and a line back off the released panel. The check:
//! - **One branch.** The approach pose's joint solutions are found from a spread of seeds; each is
//!   tracked along the primitive, every station solved from the one before, at most
//!   [`ARC_STEP`] of crease angle and [`LINE_STEP`] of TCP travel apart. A branch fails where no
//!   solution is found, where a joint steps more than [`MAX_JUMP`] between stations (a branch
//!   switch or a wrist flip: the controller would not follow it) or where the dexterity (the
//!   weighted Jacobian's smallest singular value, [`robot::dexterity`]) drops under
//!   [`MIN_DEXTERITY`] mm/rad on a Cartesian leg. Solutions stay within the joint limits.
//! - **Clear.** At every station and along the joint move (sampled every [`JOINT_STEP`] of the
//!   joint that moves most) each link of [`robot::ARM`] and the tool body keep [`CLEARANCE`] plus
//!   half the sampling bound from the bench surface, every panel (posed at that station's crease
//!   angle) and every fixture. The sampling bound is how far any point of the arm can move
//!   between two stations: Σ |Δq_k| · r_k, with r_k the farthest point of the bodies joint k moves
//!   from its origin, so the swept arm between two clear stations is clear too. The bench is
//!   z = 0; the base and the first link stand on it and are tested against the carton only. The
//!   suction cups, which touch the grasped panel by design, are not bodies.
//! - **Grasps.** The choices are tried in a fixed order, the first that passes is kept: the inside
//!   face then the outside, the grasp point at the crease's middle then at 30 % and 70 % of it, the
//!   tool turned 0°, 180°, 90° and 270° about its axis; each must also keep the tool body clear
//!   for the whole fold (the continuous check) and every cup on the panel.
//! - **The joint move** goes from the arm's last joints straight to the branch's approach
//!   solution, or, when that is not clear, through the home position.

use glam::DVec3;
use parry3d::math::{Pose, Vector};
use parry3d::query::details::distance_support_map_support_map;
use parry3d::shape::SupportMap;

use crate::cell::{Cell, Robot};
use crate::collision::Checker;
use crate::kinematics::{crease_axis, poses, Frame};
use crate::model::{Carton, CreaseId};
use crate::reach::{backed_off, grasp_at, tcp_at, tool_body, Face};
use crate::robot::{self, ARM};

/// The largest crease angle between two stations of an arc (degrees).
pub const ARC_STEP: f64 = 1.0;
/// The largest TCP travel between two stations (mm).
pub const LINE_STEP: f64 = 2.0;
/// The largest step of any joint between two samples of a joint move (degrees).
pub const JOINT_STEP: f64 = 1.0;
/// The largest step of any joint between two stations of a Cartesian leg (degrees).
pub const MAX_JUMP: f64 = 5.0;
/// The least dexterity on a Cartesian leg (mm/rad): below it the arm is near a singularity (a
/// 2 mm step would ask more than 0.05 rad, 2.9°, of some joint combination).
pub const MIN_DEXTERITY: f64 = 40.0;
/// The clearance every body keeps beyond the sampling bound (mm).
pub const CLEARANCE: f64 = 2.0;
/// The farthest any point of the arm and tool gets from a joint axis (mm): the arm's reach,
/// 950 mm, plus the tool.
pub const SPAN: f64 = 1300.0;
/// The tool body's name in messages.
const TOOL: &str = "tool body";
/// The grasp points tried, as fractions of the crease.
pub const GRASP_POINTS: [f64; 3] = [0.5, 0.3, 0.7];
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

fn to_pose(f: &Frame) -> Pose {
    Pose::from_parts(f.translation.as_vec3(), f.rotation.as_quat())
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

/// One station of a Cartesian leg: the TCP in the bench frame and the carton's state there.
#[derive(Clone, Debug)]
struct Station {
    tcp: Frame,
    /// Index into the path's panel frames.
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
    /// Panel frames of each state the stations name; the joint move is made in state 0.
    states: Vec<Vec<Frame>>,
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
    /// The tool's turn about its axis (degrees).
    pub roll: f64,
}

/// A fold the robot can run.
#[derive(Clone, Debug, PartialEq)]
pub struct FoldMotion {
    /// The grasp chosen.
    pub grasp: Grasp,
    /// The joint move goes through home.
    pub via_home: bool,
    /// The joints (degrees) at the approach, grasp, each arc segment's middle and end (for
    /// `segments` segments, the exporter's), and the retreat.
    pub targets: Vec<[f64; 6]>,
    /// The joints (degrees) at every station of the primitive, in order: the approach, the
    /// approach line, the arc, the retreat line.
    pub path: Vec<[f64; 6]>,
    /// The TCP (bench frame) at every station.
    pub tcps: Vec<Frame>,
    /// The crease angle (degrees) at every station.
    pub angles: Vec<f64>,
    /// The least clearance met beyond the sampling bound (mm).
    pub clearance: f64,
    /// The least dexterity met on the Cartesian legs (mm/rad).
    pub dexterity: f64,
}

/// Why a fold cannot be run: the attempt that went farthest, said in words.
#[derive(Clone, Debug, PartialEq)]
pub struct NotExecutable {
    /// E.g. "with the inside face at 50 % of the crease, tool at 0°: at 47° of the arc link_5
    /// comes 12.3 mm below the bench surface".
    pub reason: String,
}

/// A passed track: the joints at every station, whether the joint move goes through home, the
/// least clearance and the least dexterity.
type Tracked = (Vec<[f64; 6]>, bool, f64, f64);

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
    parts: Vec<Part>,
    /// The tool body's centre in the flange (tool0) frame.
    tool_at: Frame,
}

fn cloud(points: &[DVec3]) -> Cloud {
    Cloud(points.iter().map(|p| p.as_vec3()).collect())
}

fn bounds(points: impl Iterator<Item = DVec3>) -> (DVec3, DVec3) {
    points.fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), p| {
        (lo.min(p), hi.max(p))
    })
}

fn apart(a: &(DVec3, DVec3), b: &(DVec3, DVec3), gap: f64) -> bool {
    (a.0 - b.1).max_element() > gap || (b.0 - a.1).max_element() > gap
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
        let half = DVec3::from(cell.tool.body_size) * 0.5;
        let box_corners: Vec<DVec3> = (0..8)
            .map(|k| {
                let s = |bit: u32| if k & bit == 0 { -1.0 } else { 1.0 };
                half * DVec3::new(s(1), s(2), s(4))
            })
            .collect();
        parts.push(Part {
            name: TOOL,
            cloud: cloud(&box_corners),
            points: box_corners,
            rounding: 0.0,
            on_bench: true,
        });
        // The tool body's centre in tool0: the TCP is tcp_length out along z.
        let tcp = Frame {
            rotation: glam::DQuat::IDENTITY,
            translation: DVec3::new(0.0, 0.0, cell.tool.tcp_length),
        };
        let tool_at = tcp.then_local(&tool_body(cell, &Frame::IDENTITY));
        Scene { carton, cell, robot, obstacles, parts, tool_at }
    }

    /// Each part's frame in the bench frame for joints `q`.
    fn part_frames(&self, q: &[f64; 6]) -> [Frame; 8] {
        let base = &self.robot.base;
        let links = robot::link_frames(q);
        let mut out = [Frame::IDENTITY; 8];
        for (o, l) in out.iter_mut().zip(&links) {
            *o = base.then_local(l);
        }
        out[7] = base.then_local(&robot::forward(q, 0.0)).then_local(&self.tool_at);
        out
    }

    /// How far any point of the arm and tool can move between joints `a` and `b` (mm), the
    /// joints moving together: the farthest a hull vertex moves (a body's farthest-moving point is
    /// a vertex, the move being affine in the point), plus what a rounding turns through, plus
    /// the bow of a turn off its chord (r θ² / 8 for r up to [`SPAN`]).
    fn motion_bound(&self, a: &[f64; 6], b: &[f64; 6]) -> f64 {
        let (fa, fb) = (self.part_frames(a), self.part_frames(b));
        let turn: f64 = a.iter().zip(b).map(|(x, y)| (x - y).abs().to_radians()).sum();
        let mut far = 0.0f64;
        for ((p, x), y) in self.parts.iter().zip(&fa).zip(&fb) {
            for v in &p.points {
                far = far.max((x.point(*v) - y.point(*v)).length() + p.rounding * turn);
            }
        }
        far + SPAN * turn * turn / 8.0
    }

    /// The first body that comes closer than `need` (mm) at joints `q` with the panels at
    /// `frames`: the part, what it meets and how close it comes (negative: into it); else the
    /// least clearance beyond `need`.
    fn clearance(&self, q: &[f64; 6], frames: &[Frame], need: f64, held: u128) -> Result<f64, String> {
        let posed = self.part_frames(q);
        let mut least = f64::INFINITY;
        let placed: Vec<(Frame, (DVec3, DVec3))> = self
            .obstacles
            .iter()
            .map(|o| {
                let f = o.panel.map_or(Frame::IDENTITY, |p| frames[p]);
                let b = bounds(o.corners.iter().map(|c| f.point(*c)));
                (f, b)
            })
            .collect();
        for (part, pf) in self.parts.iter().zip(&posed) {
            let pb = bounds(part.points.iter().map(|v| pf.point(*v)));
            if part.on_bench {
                let z = pb.0.z - part.rounding;
                if z < need {
                    return Err(format!("{} comes {} mm from the bench surface", part.name, mm(z)));
                }
                least = least.min(z - need);
            }
            let reach = part.rounding + need;
            let tool = part.name == TOOL;
            for (o, (of, ob)) in self.obstacles.iter().zip(&placed) {
                if tool && o.panel.is_some_and(|p| held & (1u128 << p) != 0) {
                    continue;
                }
                if apart(&pb, ob, reach + 50.0) {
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
        let target = self.robot.base.inverse().then_local(tcp);
        let len = self.cell.tool.tcp_length;
        let p = target.translation;
        let towards = libm::atan2(p.y, p.x).to_degrees();
        let back = if towards > 0.0 { towards - 180.0 } else { towards + 180.0 };
        let mut seeds = vec![*near, self.robot.home];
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
            if let Some(q) = robot::inverse(&target, len, s) {
                if !out.iter().any(|o| max_step(o, &q) < 2.0) {
                    out.push(q);
                }
            }
        }
        // Nearest the arm's joints first: the shortest joint move.
        out.sort_by(|a, b| max_step(a, near).total_cmp(&max_step(b, near)));
        out
    }

    /// Checks the joint move from `a` to `b` with the panels at `frames`.
    fn joint_move(&self, a: &[f64; 6], b: &[f64; 6], frames: &[Frame]) -> Result<(), String> {
        let n = (max_step(a, b) / JOINT_STEP).ceil().max(1.0) as usize;
        let at =
            |k: usize| -> [f64; 6] { std::array::from_fn(|j| a[j] + (b[j] - a[j]) * k as f64 / n as f64) };
        let step = self.motion_bound(a, &at(1)).max(self.motion_bound(b, &at(n - 1)));
        for k in 0..=n {
            self.clearance(&at(k), frames, CLEARANCE + 0.5 * step, 0)?;
        }
        Ok(())
    }

    /// Tracks the path from joints `from`: the first branch whose joint move and legs pass, with
    /// the joints at every station; else the branch that got farthest.
    fn track(&self, path: &Path, from: &[f64; 6]) -> Result<Tracked, Stop> {
        let len = self.cell.tool.tcp_length;
        let mut best =
            Stop { reached: 0, why: format!("at {} no joint solution is found", path.stations[0].at) };
        for q0 in self.solutions(&path.stations[0].tcp, from) {
            // A first look at the approach pose alone (the full test, with the sampling bound,
            // comes once the next station is solved).
            if let Err(why) = self.clearance(&q0, &path.states[0], CLEARANCE, path.held) {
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
                let mut before = 0.0;
                let check =
                    |k: usize, bound: f64, least: &mut f64, joints: &[[f64; 6]]| -> Result<(), Stop> {
                        let s = &path.stations[k];
                        let c = self
                            .clearance(&joints[k], &path.states[s.state], CLEARANCE + 0.5 * bound, path.held)
                            .map_err(|why| Stop { reached: k, why: format!("at {} {why}", s.at) })?;
                        *least = least.min(c);
                        Ok(())
                    };
                for k in 1..path.stations.len() {
                    let s = &path.stations[k];
                    let prev = joints[k - 1];
                    let stop = |why: String| Stop { reached: k, why: format!("at {} {why}", s.at) };
                    let target = self.robot.base.inverse().then_local(&s.tcp);
                    let q = robot::inverse(&target, len, &prev)
                        .ok_or_else(|| stop("no joint solution follows on".to_owned()))?;
                    let jump = max_step(&prev, &q);
                    if jump > MAX_JUMP {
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
                    let after = self.motion_bound(&prev, &q);
                    check(k - 1, f64::max(before, after), &mut least, &joints)?;
                    before = after;
                }
                check(joints.len() - 1, before, &mut least, &joints)
            })();
            let stop = match failed {
                Ok(()) => {
                    let frames = &path.states[0];
                    let direct = self.joint_move(from, &q0, frames);
                    let via_home = direct.is_err()
                        && self.joint_move(from, &self.robot.home, frames).is_ok()
                        && self.joint_move(&self.robot.home, &q0, frames).is_ok();
                    match direct {
                        Ok(()) => return Ok((joints, false, least, dexterity)),
                        Err(_) if via_home => return Ok((joints, true, least, dexterity)),
                        Err(why) => Stop {
                            reached: 0,
                            why: format!("on the joint move to {} {why}", path.stations[0].at),
                        },
                    }
                }
                Err(stop) => stop,
            };
            if stop.reached >= best.reached {
                best = stop;
            }
        }
        Err(best)
    }

    /// Judges folding `c` from the state `folded` with the arm at joints `from`: the first of
    /// [`grasps`] (in that order) whose tool stays clear, whose cups sit on the panel and whose
    /// primitive tracks; `segments` arc segments as the exporter writes them.
    ///
    /// # Errors
    /// The reason of the attempt that went farthest.
    pub fn fold(
        &self,
        checker: &mut Checker<'_>,
        folded: u64,
        c: CreaseId,
        from: &[f64; 6],
        segments: usize,
    ) -> Result<FoldMotion, NotExecutable> {
        self.fold_with(checker, folded, c, from, segments, &grasps())
    }

    /// [`fold`](Self::fold) trying only `choices`, in their order.
    ///
    /// # Errors
    /// The reason of the attempt that went farthest.
    pub fn fold_with(
        &self,
        checker: &mut Checker<'_>,
        folded: u64,
        c: CreaseId,
        from: &[f64; 6],
        segments: usize,
        choices: &[Grasp],
    ) -> Result<FoldMotion, NotExecutable> {
        let mut best: Option<(usize, String)> = None;
        for &grasp in choices {
            let Grasp { face, along, roll } = grasp;
            let named = format!(
                "with the {} face at {} % of the crease, tool at {}°",
                if face == Face::Inside { "inside" } else { "outside" },
                mm(along * 100.0),
                mm(roll)
            );
            let local = grasp_at(self.carton, c, face, along, roll);
            let child = self.carton.creases[c.index()].child;
            if let Err((body, angle)) = checker.check_tool(folded, c, child, tool_body(self.cell, &local)) {
                let why = format!("{named}: the tool body hits {} at {}°", body.name(self.carton), mm(angle));
                if best.is_none() {
                    best = Some((0, why));
                }
                continue;
            }
            if let Some(off) = cups_off(self.carton, self.cell, c, &local) {
                if best.as_ref().is_none_or(|b| b.0 == 0) {
                    best = Some((0, format!("{named}: {off}")));
                }
                continue;
            }
            let (path, marks) = self.fold_path(folded, c, &local, segments);
            match self.track(&path, from) {
                Ok((joints, via_home, clearance, dexterity)) => {
                    return Ok(FoldMotion {
                        grasp,
                        via_home,
                        targets: marks.iter().map(|&m| joints[m]).collect(),
                        tcps: path.stations.iter().map(|s| s.tcp).collect(),
                        angles: path.stations.iter().map(|s| s.angle).collect(),
                        path: joints,
                        clearance,
                        dexterity,
                    })
                }
                Err(stop) => {
                    if best.as_ref().is_none_or(|b| stop.reached > b.0) {
                        best = Some((stop.reached, format!("{named}: {}", stop.why)));
                    }
                }
            }
        }
        Err(NotExecutable { reason: best.map_or_else(|| "no grasp was tried".to_owned(), |b| b.1) })
    }

    /// The fold's stations and the indices of the exported targets among them.
    fn fold_path(&self, folded: u64, c: CreaseId, grasp: &Frame, segments: usize) -> (Path, Vec<usize>) {
        let carton = self.carton;
        let crease = &carton.creases[c.index()];
        let (a0, a1) = (crease.initial, crease.final_angle);
        let mut angles = carton.angles(folded);
        let frames = poses(carton, &angles);
        let parent = frames[crease.parent.index()];
        let approach = self.cell.motion.approach;
        let mut path =
            Path { stations: Vec::new(), states: vec![frames.clone()], held: carton.moved[c.index()] };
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
        let axis = crease_axis(carton, c, if a0 != 0.0 { a0 } else { a1 });
        let radius = (start.translation - parent.point(axis.point)).length();
        let seg = (a1 - a0) / segments as f64;
        let by_length = (seg.abs().to_radians() * radius / LINE_STEP).ceil();
        let half = ((seg.abs() / ARC_STEP).ceil().max(by_length) / 2.0).ceil().max(1.0) as usize;
        for k in 0..segments {
            for j in 1..=2 * half {
                let a = a0 + seg * (k as f64 + j as f64 / (2 * half) as f64);
                angles[c.index()] = a;
                path.states.push(poses(carton, &angles));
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
/// middle before [`GRASP_POINTS`]' others, then [`ROLLS`] in order.
#[must_use]
pub fn grasps() -> Vec<Grasp> {
    let mut out = Vec::new();
    for face in [Face::Inside, Face::Outside] {
        for along in GRASP_POINTS {
            for roll in ROLLS {
                out.push(Grasp { face, along, roll });
            }
        }
    }
    out
}

/// The largest joint difference (degrees).
fn max_step(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// A length or angle to one decimal, for messages.
fn mm(v: f64) -> String {
    let r = libm::round(v * 10.0) / 10.0;
    format!("{}", if r == 0.0 { 0.0 } else { r })
}

/// Says which cups of the grasp `grasp` (in the crease child's frame) are not wholly on the
/// panel, or `None` when every cup seals.
fn cups_off(carton: &Carton, cell: &Cell, c: CreaseId, grasp: &Frame) -> Option<String> {
    let off = crate::export::cups_off_panel(carton, cell, c, grasp);
    let most = off.iter().map(|(_, d)| *d).fold(0.0, f64::max);
    (!off.is_empty())
        .then(|| format!("{} suction cup(s) hang off the panel by up to {} mm", off.len(), mm(most)))
}
