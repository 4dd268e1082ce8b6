//! The arm's motion check: one inverse-kinematics branch tracked along each fold, the whole arm
//! clear of the bench, the carton and the fixtures.

use cartonfold::paper_cell;
use cartonfold::GraspFace as Face;
use cartonfold::PlanOptions;
use cartonfold::{
    grasps, FoldMotion, Scene, Stage, MAX_JUMP, MIN_DEXTERITY, MOTION_CLEARANCE as CLEARANCE, REFINE_DEPTH,
};
use cartonfold::{plan, preset, sequence_motion, Carton, PresetParams, Transfer};
use cartonfold::{poses, Frame};
use cartonfold::{CheckOptions, Checker};
use cartonfold::{ARM, JOINT_LIMITS as LIMITS};
use parry3d::shape::ConvexPolyhedron;
use serde_json::json;

fn with_paper_cell(c: Carton) -> Carton {
    let cell = paper_cell(&c);
    c.with_cell(cell).unwrap()
}

/// The paper's cell with its cup plate turned 45° (not 30°) from square to the flange.
fn with_angled_tool(c: Carton) -> Carton {
    let mut cell = paper_cell(&c);
    cell.tool.as_mut().unwrap().plate_tilt = 45.0;
    c.with_cell(cell).unwrap()
}

/// The arm model and the carton's pieces as parry's own convex polyhedra, for checks
/// independent of the module.
struct Shapes {
    links: Vec<ConvexPolyhedron>,
    pieces: Vec<(usize, ConvexPolyhedron)>,
}

impl Shapes {
    fn new(c: &Carton) -> Self {
        let links = ARM
            .iter()
            .map(|h| {
                let pts: Vec<glam::Vec3> = h.points.iter().map(|p| glam::DVec3::from(*p).as_vec3()).collect();
                ConvexPolyhedron::from_convex_hull(&pts).unwrap()
            })
            .collect();
        let t = c.thickness();
        let pieces = c
            .panels()
            .iter()
            .enumerate()
            .flat_map(|(p, panel)| {
                panel.pieces.iter().map(move |piece| {
                    let pts: Vec<glam::Vec3> =
                        piece.iter().flat_map(|v| [v.extend(0.0).as_vec3(), v.extend(t).as_vec3()]).collect();
                    (p, ConvexPolyhedron::from_convex_hull(&pts).unwrap())
                })
            })
            .collect();
        Shapes { links, pieces }
    }

    /// Asserts that at joints `q` every link (grown by its rounding) keeps `CLEARANCE` from the
    /// bench and from every panel posed at `angles`; the least clearance to the carton.
    fn assert_clear(&self, c: &Carton, angles: &[f64], q: &[f64; 6], at: &str) -> f64 {
        let robot = c.cell().unwrap().robot.as_ref().unwrap();
        let pose = |f: &Frame| parry3d::math::Pose::from_parts(f.translation.as_vec3(), f.rotation.as_quat());
        let (_, low) = cartonfold::lowest_link(&robot.base, q);
        assert!(low >= CLEARANCE, "{at}: a link {low} mm over the bench");
        let frames = poses(c, angles);
        let mut least = f64::INFINITY;
        for ((hull, shape), f) in ARM.iter().zip(&self.links).zip(&cartonfold::arm_link_frames(q)) {
            let link = pose(&robot.base.then_local(f));
            for (p, piece) in &self.pieces {
                let d = f64::from(
                    parry3d::query::distance(&link, shape, &pose(&frames[*p]), piece).unwrap().distance,
                );
                least = least.min(d - hull.rounding);
                assert!(d - hull.rounding >= CLEARANCE, "{at}: {} {d} mm from panel {p}", hull.name);
            }
        }
        least
    }

    /// Asserts a straight joint move from `a` to `b`, sampled every 1° of the joint that moves
    /// most, clear with the panels at `angles`.
    fn assert_move_clear(&self, c: &Carton, angles: &[f64], a: &[f64; 6], b: &[f64; 6], what: &str) {
        let most = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        let n = most.ceil().max(1.0) as usize;
        for k in 0..=n {
            let s = k as f64 / n as f64;
            let q: [f64; 6] = std::array::from_fn(|j| a[j] + (b[j] - a[j]) * s);
            self.assert_clear(c, angles, &q, &format!("{what}, {:.0} % of the way", s * 100.0));
        }
    }
}

/// Checks a tracked fold independently of the module: every station's joints give its TCP by
/// forward kinematics, within the limits, no joint stepping more than `MAX_JUMP` (or a step the
/// module halved), the arc sampled every degree at most, the dexterity kept, and every link
/// (parry's own convex polyhedra of the arm model, grown by their rounding) `CLEARANCE` clear of
/// the bench and of every panel posed at the station's crease angle.
fn verify(c: &Carton, shapes: &Shapes, folded: u64, crease: usize, m: &Stage) {
    let cell = c.cell().unwrap();
    let robot = cell.robot.as_ref().unwrap();
    let tcp_length = cell.tool.tcp_length;
    // The cup plate's frame from the straight tool's: its turn about x.
    let plate = Frame {
        rotation: glam::DQuat::from_axis_angle(glam::DVec3::X, cell.tool.plate_tilt.to_radians()),
        translation: glam::DVec3::ZERO,
    };
    assert_eq!(m.path.len(), m.tcps.len());
    let mut least = f64::INFINITY;
    for (k, q) in m.path.iter().enumerate() {
        let tcp = robot.base.then_local(&cartonfold::arm_forward(q, tcp_length)).then_local(&plate);
        assert!((tcp.translation - m.tcps[k].translation).length() < 0.1, "station {k}: TCP off");
        // (q and -q are one turn.)
        let turn = 2.0 * tcp.rotation.dot(m.tcps[k].rotation).abs().min(1.0).acos();
        assert!(turn < 0.1f64.to_radians(), "station {k}: TCP turned {turn} rad off");
        for (j, l) in LIMITS.iter().enumerate() {
            assert!(q[j] >= l[0] - 1e-9 && q[j] <= l[1] + 1e-9, "station {k}: J{} {}", j + 1, q[j]);
        }
        if k > 0 {
            let step = q.iter().zip(&m.path[k - 1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            // A step over MAX_JUMP is one the module showed to be one branch at finer steps.
            let most = MAX_JUMP * f64::from(1u32 << REFINE_DEPTH);
            assert!(step <= most, "station {k}: a joint steps {step}°");
            assert!((m.angles[k] - m.angles[k - 1]).abs() <= 1.0 + 1e-9, "station {k}: the arc jumps");
            assert!(cartonfold::arm_dexterity(q, tcp_length) >= MIN_DEXTERITY, "station {k}");
        }
        let mut angles = c.angles(folded);
        angles[crease] = m.angles[k];
        least = least.min(shapes.assert_clear(c, &angles, q, &format!("station {k}")));
    }
    println!("{} stations; least link clearance to the carton {least:.1} mm", m.path.len());
}

/// Checks a straight leg (the L-support's) independently: forward kinematics gives each
/// station's TCP, the joints stay in their limits and step at most what the module may halve,
/// and the arm is clear with the panels at `angles`.
fn verify_leg(c: &Carton, shapes: &Shapes, angles: &[f64], leg: &cartonfold::Leg, what: &str) {
    let cell = c.cell().unwrap();
    let robot = cell.robot.as_ref().unwrap();
    let plate = Frame {
        rotation: glam::DQuat::from_axis_angle(glam::DVec3::X, cell.tool.plate_tilt.to_radians()),
        translation: glam::DVec3::ZERO,
    };
    for (k, q) in leg.path.iter().enumerate() {
        let tcp = robot.base.then_local(&cartonfold::arm_forward(q, cell.tool.tcp_length)).then_local(&plate);
        assert!((tcp.translation - leg.tcps[k].translation).length() < 0.1, "{what} station {k}: TCP off");
        for (j, l) in LIMITS.iter().enumerate() {
            assert!(q[j] >= l[0] - 1e-9 && q[j] <= l[1] + 1e-9, "{what} station {k}: J{} {}", j + 1, q[j]);
        }
        if k > 0 {
            let step = q.iter().zip(&leg.path[k - 1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(step <= MAX_JUMP * f64::from(1u32 << REFINE_DEPTH), "{what} station {k}: {step}°");
        }
        shapes.assert_clear(c, angles, q, &format!("{what} station {k}"));
    }
    // In front of the work, at it, and back out.
    assert_eq!(leg.tcps[leg.marks[0]].translation, leg.tcps.last().unwrap().translation);
}

/// Asserts each leg of `transfer` from `a` to `b` clear (panels at `angles`).
fn assert_transfer(s: &Shapes, c: &Carton, angles: &[f64], a: &[f64; 6], b: &[f64; 6], transfer: Transfer) {
    let home = c.cell().unwrap().robot.as_ref().unwrap().home;
    let legs: Vec<([f64; 6], [f64; 6])> = match transfer {
        Transfer::Direct => vec![(*a, *b)],
        Transfer::Lifted([u, v]) => vec![(*a, u), (u, v), (v, *b)],
        Transfer::ViaHome => vec![(*a, home), (home, *b)],
    };
    for (k, (x, y)) in legs.iter().enumerate() {
        s.assert_move_clear(c, angles, x, y, &format!("{transfer:?} leg {k}"));
    }
}

/// Paper-tray's first-ranked sequence (the paper's ranking, `7 2 5 1 4 6 3`) with the paper's
/// cell (a 30° cup plate, the robot beside the blank's high-x edge): every fold tracks one branch
/// and stays clear, and so does every move between folds, each re-checked independently. With the
/// paper's straight tool at the same place, or the plate with the robot behind the high-y edge
/// (the paper cell's placement before `suggest` found this one), fewer folds run.
#[test]
fn paper_tray_rank_1_runs_as_a_motion() {
    let tray = || Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let c = with_paper_cell(tray());
    let p = plan(&c, &PlanOptions { top: 1, ..PlanOptions::default() }).unwrap();
    let order = cartonfold::parse_order(&c, &p.sequences[0].order).unwrap();
    assert_eq!(p.sequences[0].order, ["7", "2", "5", "1", "4", "6", "3"]);
    let m = sequence_motion(&c, &order).unwrap();
    assert_eq!((m.executable, m.folds), (7, 7), "{:?}", m.first_failure);
    let cell = c.cell().unwrap();
    let robot = cell.robot.as_ref().unwrap();
    let scene = Scene::new(&c, cell, robot);
    let mut checker = Checker::new(&c, CheckOptions::default()).unwrap();
    let shapes = Shapes::new(&c);
    let (mut folded, mut at) = (0u64, robot.home);
    for &k in &order {
        let mut angles = c.angles(folded);
        let fold = scene.fold(&mut checker, folded, k).unwrap();
        let first = fold.stages[0].path[0];
        let transfer = scene.joint_move_from(&at, &first, &poses(&c, &angles)).unwrap();
        assert_transfer(&shapes, &c, &angles, &at, &first, transfer);
        for (i, stage) in fold.stages.iter().enumerate() {
            if i > 0 {
                angles[k.index()] = stage.from;
                let end = *fold.stages[i - 1].path.last().unwrap();
                assert_transfer(&shapes, &c, &angles, &end, &stage.path[0], stage.transfer);
            }
            verify(&c, &shapes, folded, k.index(), stage);
        }
        if let Some(support) = &fold.support {
            // The L-support's legs: from the fold's end to the dispenser, then to the corner,
            // with the crease folded.
            let mut angles = c.angles(folded | k.bit());
            angles[k.index()] = c.creases()[k.index()].final_angle;
            let mut from = *fold.stages.last().unwrap().path.last().unwrap();
            for (what, leg) in [("pick", &support.pick), ("place", &support.place)] {
                assert_transfer(&shapes, &c, &angles, &from, &leg.path[0], leg.transfer);
                verify_leg(&c, &shapes, &angles, leg, what);
                from = *leg.path.last().unwrap();
            }
        }
        println!(
            "fold {}: {} stage(s), moved there {transfer:?}",
            c.creases()[k.index()].id,
            fold.stages.len()
        );
        at = fold.end().unwrap();
        folded |= k.bit();
    }
    let mut straight = paper_cell(&c);
    straight.tool.as_mut().unwrap().plate_tilt = 0.0;
    let mut behind = paper_cell(&c);
    let (lo, hi) = c.extents();
    behind.robot.as_mut().unwrap().position = [(lo.x + hi.x) * 0.5, hi.y + 250.0, 0.0];
    behind.robot.as_mut().unwrap().yaw = -90.0;
    for (name, cell) in [("straight tool", straight), ("robot behind the high-y edge", behind)] {
        let other = tray().with_cell(cell).unwrap();
        let m = sequence_motion(&other, &order).unwrap();
        println!("{name}: {} of 7 folds; first stop {:?}", m.executable, m.first_failure);
        assert!(m.executable < 7, "{name}");
    }
}

/// The front wall of paper-tray grasped 30 % along its crease with a 45° cup plate: with the tool turned 180° about its
/// axis the angled plate puts the wrist over the bench side, and link 5 meets the bench; turned
/// 0° it clears.
#[test]
fn a_fold_only_another_tool_roll_clears() {
    let c =
        with_angled_tool(Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap());
    let cell = c.cell().unwrap();
    let robot = cell.robot.as_ref().unwrap();
    let scene = Scene::new(&c, cell, robot);
    let mut checker = Checker::new(&c, CheckOptions::default()).unwrap();
    let order: Vec<String> = ["1", "2", "3", "4", "5", "6", "7"].map(str::to_owned).to_vec();
    let front = cartonfold::parse_order(&c, &order).unwrap()[0];
    let grasp = |roll: f64| {
        grasps()
            .into_iter()
            .find(|g| g.face == Face::Inside && g.along == 0.3 && g.edge == 40.0 && g.roll == roll)
    };
    let e = scene.fold_with(&mut checker, 0, front, &[grasp(180.0).unwrap()]).unwrap_err();
    println!("tool at 180°: {}", e.reason);
    assert!(e.reason.contains("link_5 comes"), "{}", e.reason);
    let m = scene.fold_with(&mut checker, 0, front, &[grasp(0.0).unwrap()]).unwrap();
    assert_eq!(m.stages.len(), 1);
    assert_eq!(m.stages[0].grasp.roll, 0.0);
    verify(&c, &Shapes::new(&c), 0, 0, &m.stages[0]);
}

/// A wall standing at 90° folded down onto the base: grasped on its inside face, the tool would be
/// pressed between wall and base; only the outside face makes it.
#[test]
fn a_fold_only_the_outside_face_can_make() {
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| json!([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]);
    let spec = json!({
        "format": "cartonfold/carton@1", "name": "lid down", "thickness": 2, "base": "B",
        "panels": [
            { "id": "B", "outline": rect(0.0, 0.0, 300.0, 200.0) },
            { "id": "W", "outline": rect(0.0, -150.0, 300.0, 0.0) }
        ],
        "creases": [{ "id": "1", "parent": "B", "child": "W", "line": [[300, 0], [0, 0]], "initial": 90, "final": 178 }]
    });
    let c = with_paper_cell(Carton::from_json(&spec.to_string()).unwrap());
    let cell = c.cell().unwrap();
    let robot = cell.robot.as_ref().unwrap();
    let scene = Scene::new(&c, cell, robot);
    let mut checker = Checker::new(&c, CheckOptions::default()).unwrap();
    let crease = cartonfold::parse_order(&c, &["1".to_owned()]).unwrap()[0];
    let inside: Vec<_> = grasps().into_iter().filter(|g| g.face == Face::Inside).collect();
    let e = scene.fold_with(&mut checker, 0, crease, &inside).unwrap_err();
    println!("inside: {}", e.reason);
    let m: FoldMotion = scene.fold(&mut checker, 0, crease).unwrap();
    assert_eq!(m.stages.len(), 1);
    assert_eq!(m.stages[0].grasp.face, Face::Outside);
    verify(&c, &Shapes::new(&c), 0, 0, &m.stages[0]);
}

/// Ranked by `executable`, the search runs each distinct fold as a motion once, and each listed
/// sequence's count is the number of its folds that do not run (recounted fold by fold from the
/// verdicts); the study's shortcut finds the same first sequence, which the paper's ranking
/// lists third. Paper-tray with only its four walls folding keeps the test short (32 folds).
#[test]
fn ranking_by_executable_runs_each_distinct_fold_once() {
    use cartonfold::{Criterion, FoldCache, MotionReach};
    let mut spec = preset("paper-tray", &PresetParams::default()).unwrap();
    for crease in &mut spec.creases {
        if !["1", "2", "3", "4"].contains(&crease.id.as_str()) {
            crease.final_angle = crease.initial;
        }
    }
    let c = with_paper_cell(Carton::from_spec(spec).unwrap());
    let rank = vec![Criterion::Executable, Criterion::AerialFolds, Criterion::MaxDim];
    let options = PlanOptions { rank, top: 100, ..PlanOptions::default() };
    let reach = MotionReach::new(&c);
    let p = cartonfold::plan_with_reach(&c, &options, &reach, &mut |_| true).unwrap();
    assert_eq!(p.sequences.len(), 24);
    // Every (folded set, crease) pair once: 4 creases × 2³ sets each.
    let cache = reach.cache.as_ref().unwrap();
    assert_eq!(cache.judged(), 32);
    let fresh = FoldCache::new(&c).unwrap();
    let mut checker = Checker::new(&c, CheckOptions::default()).unwrap();
    let mut last = 0.0;
    for s in &p.sequences {
        let order = cartonfold::parse_order(&c, &s.order).unwrap();
        let mut folded = 0u64;
        let mut failing = 0;
        for &k in &order {
            failing += usize::from(fresh.fold(&mut checker, folded, k).is_err());
            folded |= k.bit();
        }
        let counted = s.metrics.get(Criterion::Executable).unwrap();
        assert_eq!(counted, failing as f64, "{:?}", s.order);
        assert!(counted >= last, "fewest first");
        last = counted;
    }
    println!("rank 1 {:?}: {last} at the last rank", p.sequences[0].order);
    // The study's shortcut gives the same first sequence: the paper's first whose folds all run
    // alone is the executable ranking's first (ties broken alike), and it runs.
    let a = cartonfold::study::attempts(&c, 100).unwrap();
    assert_eq!(p.sequences[0].metrics.get(Criterion::Executable), Some(0.0));
    assert_eq!(a.ours_first.as_ref(), Some(&p.sequences[0].order));
    assert_eq!(a.ours, Some(1));
    // Here the paper's ranking puts sequences that do not run first (its first runnable is third).
    assert!(a.paper.unwrap() > 1, "{:?}", a.paper);
    println!("paper's list: the first that runs is at {:?}; {} folds run", a.paper, a.folds_run);
    // The planner's own reach has no motion check: ranking by executable is refused there.
    let e = cartonfold::plan_with_reach(&c, &options, &cartonfold::CellReach { carton: &c }, &mut |_| true)
        .unwrap_err();
    assert_eq!((e.path.as_str(), e.code), ("rank", cartonfold::ErrorCode::BadOption), "{e}");
}

/// The study on one carton: paper-tray at its own size runs its first-ranked sequence under
/// either ranking, and our first-ranked sequence exports with nothing left unverified.
#[test]
fn the_study_of_paper_tray_finds_its_first_sequence_runs() {
    use cartonfold::study::{rapid_is_clean, study};
    let s = study(&[("paper-tray".to_owned(), PresetParams::default())], 20, &|_| {}).unwrap();
    let r = &s.rows[0];
    assert_eq!((r.paper_attempts, r.our_attempts), (Some(1), Some(1)), "{r:?}");
    assert_eq!(r.runs.as_deref(), Some(&["7", "2", "5", "1", "4", "6", "3"].map(String::from)[..]));
    assert!(r.export.starts_with("ok: ") && r.export.ends_with("0 unverified"), "{}", r.export);
    assert!(r.rapid_clean);
    assert_eq!((s.totals[0].first_try, s.totals[1].first_try, s.totals[1].none), (1, 1, 0));
    assert!(!rapid_is_clean("    MoveL p1, v100, z7, tool0;\n"));
    assert!(!rapid_is_clean("    ! 90°\n"));
    assert!(rapid_is_clean(
        "    MoveC p1, p2, vFold, z10, tSuction;\n    MoveAbsJ j1, vTravel, fine, tSuction;\n"
    ));
}
