//! The builder: a validated order becomes a program, checked fold by fold with the plan's own check
//! options and reported with its ranking.

use glam::{DQuat, DVec3};

use super::program::*;
use crate::cell::ik as robot;
use crate::cell::reach::cups_off_panel;
use crate::cell::reach::{
    backed_off, fold_reach, grasp_at, grasp_local, reaches, support_frames, takes_support, tcp_at, FoldReach,
};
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
use crate::motion::{FoldMotion, Leg, Scene, Transfer, CLEARANCE as MOTION_CLEARANCE, MAX_SEGMENT};
use crate::order::parse_order;
use crate::plan::{CheckUsed, Plan};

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
    /// Leave out the motion check (a fast draft: every fold is then marked as not run as a
    /// motion, so only a draft comes out).
    pub skip_motion: bool,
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
            skip_motion: false,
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
/// rankBy, allowUnsafe, skipMotion }`, where `check` is a plan's `check` as the plan reports it.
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
    /// Leave out the motion check (a draft only).
    pub skip_motion: Option<bool>,
}

impl Read for ExportOptionsSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["cell", "check", "rank", "rankBy", "allowUnsafe", "skipMotion"])?;
        Ok(ExportOptionsSpec {
            cell: o.opt("cell")?,
            check: o.opt("check")?,
            rank: o.opt("rank")?,
            rank_by: o.opt("rankBy")?,
            allow_unsafe: o.opt("allowUnsafe")?,
            skip_motion: o.opt("skipMotion")?,
        })
    }
}

impl ExportOptionsSpec {
    /// The options, defaults filled in (the cell stays with the spec).
    ///
    /// # Errors
    /// Names the first option that cannot be used (`options.check.mode`, `options.rankBy`, ...).
    pub fn to_options(&self) -> Result<ExportOptions, Error> {
        let bad = |path: &str, message: String| {
            Error::new(ErrorCode::BadOption, format!("options.{path}"), message)
        };
        let mut o = ExportOptions {
            rank: self.rank,
            allow_unsafe: self.allow_unsafe.unwrap_or(false),
            skip_motion: self.skip_motion.unwrap_or(false),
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
            let target = self.robot.base.inverse().then_local(&self.cell.tool.straight(f));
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
            with_paper =
                carton.with_cell(cell).map_err(|e| Error::new(ErrorCode::BadCell, e.path, e.message))?;
            (&with_paper, name)
        }
    };
    let sequence = parse_order(carton, order)?;
    let Some((cell, robot)) = carton.cell.as_ref().and_then(|c| c.robot.as_ref().map(|r| (c, r))) else {
        return Err(Error::new(ErrorCode::BadCell, "cell.robot", "the program needs a robot"));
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
    let modelled = robot.variant.name == crate::cell::VARIANTS[0].name;
    let scene = (modelled && !options.skip_motion).then(|| Scene::new(carton, cell, robot));
    // Where the arm is: home, then the end of each fold's motion.
    let mut at = robot.home;
    for (i, &c) in sequence.iter().enumerate() {
        let crease = &carton.creases[c.index()];
        if let Err(hit) = checker.check_fold(folded, c) {
            return Err(Error::new(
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
        // The fold as a motion, and the move to it from where the arm is.
        let motion = match &scene {
            None if !modelled => Err(None),
            None => Err(Some(
                "it was not run as a motion (the export was asked to skip the motion check)".to_owned(),
            )),
            Some(scene) => scene
                .fold(&mut checker, folded, c)
                .map_err(|e| format!("it does not run as a motion: {}", e.reason))
                .and_then(|m| {
                    let start = m.stages[0].path.first().copied().unwrap_or(robot.home);
                    scene
                        .joint_move_from(&at, &start, &frames)
                        .map(|t| (m, t))
                        .map_err(|why| format!("no joint move to its approach is clear: {why}"))
                })
                .map_err(Some),
        };
        let terms = Terms::of_state(carton, &frames).with_fold(FoldFacts {
            aerial: is_aerial_in(carton, &frames, c),
            out_of_reach: !verdict.ok(),
            unexecutable: motion.is_err() && scene.is_some(),
        });
        total = total.plus(terms);
        match motion {
            Ok((m, first)) => {
                emit_motion(carton, cell, robot, &frames, c, &m, first, &mut primitives);
                at = m.end().unwrap_or(robot.home);
                poser.seed = at;
                folded |= c.bit();
            }
            Err(why) => {
                let mut fold = target_by_target(carton, cell, &mut poser, &frames, c, &verdict);
                if let (Some(why), Some(Primitive::Approach { unsafe_because, .. })) = (why, fold.first_mut())
                {
                    // The program's lines stay ASCII, as its RAPID comments must.
                    unsafe_because.push(why.replace('°', " deg"));
                }
                primitives.append(&mut fold);
                folded |= c.bit();
                if let Some(dispenser) = cell.dispenser.filter(|_| takes_support(carton, cell, c)) {
                    primitives.push(support(carton, cell, &mut poser, folded, c, dispenser));
                    primitives.push(Primitive::Wait { seconds: 0.5 });
                }
                // The next fold's move starts where these targets leave the arm.
                at = poser.seed;
            }
        }
    }
    // Home at the end, by a move the check finds clear.
    if let (Some(scene), Some(last)) = (&scene, sequence.last()) {
        let frames = poses(carton, &carton.angles(folded));
        let id = carton.creases[last.index()].id.clone();
        match scene.joint_move_from(&at, &robot.home, &frames) {
            Ok(t) => primitives.extend(vias(&id, t, robot)),
            Err(why) => {
                let retreat = primitives.iter_mut().rev().find_map(|p| match p {
                    Primitive::Retreat { unsafe_because, .. }
                    | Primitive::PlaceSupport { unsafe_because, .. } => Some(unsafe_because),
                    _ => None,
                });
                if let Some(list) = retreat {
                    list.push(format!("no joint move home is clear: {why}").replace('°', " deg"));
                }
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
            tcp: placement(&cell.tool.tcp_in_flange()),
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
            metrics: Metrics::of(total, true, scene.is_some()),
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
            return Err(Error::new(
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
            return Err(Error::new(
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

/// Crease `c`'s axis in the bench frame, its parent posed at `parent`, at the fold's start.
fn axis_out(carton: &Carton, c: CreaseId, parent: &Frame) -> AxisOut {
    let crease = &carton.creases[c.index()];
    let (a0, a1) = (crease.initial, crease.final_angle);
    let axis = crease_axis(carton, c, if a0 != 0.0 { a0 } else { a1 });
    AxisOut {
        origin: parent.point(axis.point).to_array().map(|v| round(v, 3)),
        direction: parent.vector(axis.direction).to_array().map(|v| round(v, 6)),
    }
}

/// A pose the motion check tracked: the TCP frame `tcp` (bench) with the joints `q` of the branch.
fn tracked(tcp: &Frame, q: &[f64; 6]) -> Pose {
    Pose {
        position: tcp.translation.to_array().map(|v| round(v, 3)),
        orientation: quat(tcp.rotation),
        reachable: true,
        joints: Some(q.map(|a| round(a, 3))),
        link_below: None,
    }
}

/// The joint positions a transfer passes on its way (raised, or home).
fn vias(crease: &str, t: Transfer, robot: &Robot) -> Vec<Primitive> {
    let via = |q: [f64; 6]| Primitive::Via { crease: crease.to_owned(), joints: q.map(|a| round(a, 3)) };
    match t {
        Transfer::Direct => Vec::new(),
        Transfer::Lifted([a, b]) => vec![via(a), via(b)],
        Transfer::ViaHome => vec![via(robot.home)],
    }
}

/// The primitives of a fold the motion check ran (`m`, reached by `first` from where the arm
/// was): each stage's targets with the joints of its branch, then the L-support's.
#[allow(clippy::too_many_arguments)]
fn emit_motion(
    carton: &Carton,
    cell: &Cell,
    robot: &Robot,
    frames: &[Frame],
    c: CreaseId,
    m: &FoldMotion,
    first: Transfer,
    out: &mut Vec<Primitive>,
) {
    let crease = &carton.creases[c.index()];
    let id = &crease.id;
    let panel = &carton.panels[crease.child.index()].id;
    let parent = frames[crease.parent.index()];
    let dwell = cell.motion.dwell;
    for (k, stage) in m.stages.iter().enumerate() {
        out.extend(vias(id, if k == 0 { first } else { stage.transfer }, robot));
        let pose = |i: usize| tracked(&stage.tcps[i], &stage.path[i]);
        let marks = &stage.marks;
        let g = stage.grasp;
        out.push(Primitive::Approach {
            crease: id.clone(),
            pose: pose(marks[0]),
            unsafe_because: Vec::new(),
        });
        let local = grasp_at(carton, c, g.face, g.along, g.edge, g.roll);
        out.push(Primitive::Grasp {
            crease: id.clone(),
            panel: panel.clone(),
            face: g.face,
            pose: pose(marks[1]),
            cup_rows: vec![0, 1],
            cups_off: cups_off_panel(carton, cell, c, &local),
            dwell,
            unsafe_because: Vec::new(),
        });
        // Each segment's middle and end, after the grasp and before the retreat.
        let arc = &marks[2..marks.len() - 1];
        let mut from = stage.from;
        let segments = arc
            .chunks_exact(2)
            .map(|pair| {
                let to = stage.angles[pair[1]];
                let seg = Segment {
                    to_angle: round(to, 6),
                    sweep: round(to - from, 6),
                    circle_point: pose(pair[0]),
                    end: pose(pair[1]),
                };
                from = to;
                seg
            })
            .collect();
        out.push(Primitive::Fold {
            crease: id.clone(),
            panel: panel.clone(),
            axis: axis_out(carton, c, &parent),
            angle: round(stage.to - stage.from, 6),
            from_angle: stage.from,
            segments,
            tool_clear: true,
            tool_hit: None,
            unsafe_because: Vec::new(),
        });
        out.push(Primitive::Release { crease: id.clone(), dwell });
        out.push(Primitive::Retreat {
            crease: id.clone(),
            pose: pose(marks[marks.len() - 1]),
            unsafe_because: Vec::new(),
        });
    }
    if let Some(s) = &m.support {
        out.extend(vias(id, s.pick.transfer, robot));
        let at = |leg: &Leg, i: usize| tracked(&leg.tcps[leg.marks[i]], &leg.path[leg.marks[i]]);
        let place_via = vias(id, s.place.transfer, robot)
            .into_iter()
            .filter_map(|p| match p {
                Primitive::Via { joints, .. } => Some(joints),
                _ => None,
            })
            .collect();
        out.push(Primitive::PlaceSupport {
            crease: id.clone(),
            pick_approach: at(&s.pick, 0),
            pick: at(&s.pick, 1),
            place_via,
            place_approach: at(&s.place, 0),
            place: at(&s.place, 1),
            cup: [0, 0],
            unsafe_because: Vec::new(),
        });
        out.push(Primitive::Wait { seconds: 0.5 });
    }
}

/// A fold's primitives solved target by target (a fold the motion check did not pass, or a
/// variant without an arm model): the grasp of the reach verdict, the joints of each target
/// solved from the one before.
fn target_by_target(
    carton: &Carton,
    cell: &Cell,
    poser: &mut Poser<'_>,
    frames: &[Frame],
    c: CreaseId,
    verdict: &FoldReach,
) -> Vec<Primitive> {
    let m = &cell.motion;
    let crease = &carton.creases[c.index()];
    let grasp = grasp_local(carton, c, verdict.face);
    let (a0, a1) = (crease.initial, crease.final_angle);
    let parent = frames[crease.parent.index()];
    let start = tcp_at(carton, &parent, c, &grasp, a0);
    let id = crease.id.clone();
    let panel = carton.panels[crease.child.index()].id.clone();
    let mut out = vec![
        Primitive::Approach {
            crease: id.clone(),
            pose: poser.pose(&backed_off(&start, m.approach)),
            unsafe_because: Vec::new(),
        },
        Primitive::Grasp {
            crease: id.clone(),
            panel: panel.clone(),
            face: verdict.face,
            pose: poser.pose(&start),
            cup_rows: vec![0, 1],
            cups_off: cups_off_panel(carton, cell, c, &grasp),
            dwell: m.dwell,
            unsafe_because: Vec::new(),
        },
    ];
    let pieces = ((a1 - a0).abs() / MAX_SEGMENT).ceil().max(1.0) as usize;
    let segments = (0..pieces)
        .map(|k| {
            let (s0, s1) =
                (a0 + (a1 - a0) * k as f64 / pieces as f64, a0 + (a1 - a0) * (k + 1) as f64 / pieces as f64);
            Segment {
                to_angle: round(s1, 6),
                sweep: round(s1 - s0, 6),
                circle_point: poser.pose(&tcp_at(carton, &parent, c, &grasp, 0.5 * (s0 + s1))),
                end: poser.pose(&tcp_at(carton, &parent, c, &grasp, s1)),
            }
        })
        .collect();
    out.push(Primitive::Fold {
        crease: id.clone(),
        panel,
        axis: axis_out(carton, c, &parent),
        angle: round(a1 - a0, 6),
        from_angle: a0,
        segments,
        tool_clear: verdict.tool_hit.is_none(),
        tool_hit: verdict.tool_hit.map(|(b, a)| format!("{} at {:.3}°", b.name(carton), a)),
        unsafe_because: Vec::new(),
    });
    out.push(Primitive::Release { crease: id.clone(), dwell: m.dwell });
    let end = tcp_at(carton, &parent, c, &grasp, a1);
    out.push(Primitive::Retreat {
        crease: id,
        pose: poser.pose(&backed_off(&end, m.approach)),
        unsafe_because: Vec::new(),
    });
    out
}

/// An L-support into the inner corner of crease `c` (folded in `folded`), its targets solved one
/// by one: the first way [`support_frames`] tries.
fn support(
    carton: &Carton,
    cell: &Cell,
    poser: &mut Poser<'_>,
    folded: u64,
    c: CreaseId,
    dispenser: DVec3,
) -> Primitive {
    let (pick, [place, _]) = support_frames(carton, cell, folded, c, dispenser, 2.0 * MOTION_CLEARANCE);
    let approach = cell.motion.approach;
    Primitive::PlaceSupport {
        crease: carton.creases[c.index()].id.clone(),
        pick_approach: poser.pose(&backed_off(&pick, approach)),
        pick: poser.pose(&pick),
        place_via: Vec::new(),
        place_approach: poser.pose(&backed_off(&place, approach)),
        place: poser.pose(&place),
        cup: [0, 0],
        unsafe_because: Vec::new(),
    }
}
