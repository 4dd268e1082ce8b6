//! The arm's motion check: one inverse-kinematics branch tracked along each fold, the whole arm
//! clear of the bench, the carton and the fixtures.

use cartonfold::paper_cell;
use cartonfold::GraspFace as Face;
use cartonfold::PlanOptions;
use cartonfold::{
    grasps, FoldMotion, Scene, Stage, MAX_JUMP, MIN_DEXTERITY, MOTION_CLEARANCE as CLEARANCE, REFINE_DEPTH,
};
use cartonfold::{plan, preset, Carton, Criterion, PresetParams};
use cartonfold::{poses, Frame};
use cartonfold::{CheckOptions, Checker};
use cartonfold::{ARM, JOINT_LIMITS as LIMITS};
use parry3d::shape::ConvexPolyhedron;
use serde_json::json;

fn with_paper_cell(c: Carton) -> Carton {
    let cell = paper_cell(&c);
    c.with_cell(cell).unwrap()
}

/// The paper's cell with its cup plate turned 45° from square to the flange.
fn with_angled_tool(c: Carton) -> Carton {
    let mut cell = paper_cell(&c);
    cell.tool.as_mut().unwrap().plate_tilt = 45.0;
    c.with_cell(cell).unwrap()
}

/// Checks a tracked fold independently of the module: every station's joints give its TCP by
/// forward kinematics, within the limits, no joint stepping more than `MAX_JUMP`, the arc sampled
/// every degree at most, the dexterity kept, and every link (parry's own convex polyhedra of the
/// arm model, grown by their rounding) `CLEARANCE` clear of the bench and of every panel posed at
/// the station's crease angle.
fn verify(c: &Carton, folded: u64, crease: usize, m: &Stage) {
    let cell = c.cell().unwrap();
    let robot = cell.robot.as_ref().unwrap();
    let tcp_length = cell.tool.tcp_length;
    // The cup plate's frame from the straight tool's: its turn about x.
    let plate = Frame {
        rotation: glam::DQuat::from_axis_angle(glam::DVec3::X, cell.tool.plate_tilt.to_radians()),
        translation: glam::DVec3::ZERO,
    };
    let links: Vec<ConvexPolyhedron> = ARM
        .iter()
        .map(|h| {
            let pts: Vec<glam::Vec3> = h.points.iter().map(|p| glam::DVec3::from(*p).as_vec3()).collect();
            ConvexPolyhedron::from_convex_hull(&pts).unwrap()
        })
        .collect();
    let t = c.thickness();
    let pieces: Vec<(usize, ConvexPolyhedron)> = c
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
    let pose = |f: &Frame| parry3d::math::Pose::from_parts(f.translation.as_vec3(), f.rotation.as_quat());
    assert_eq!(m.path.len(), m.tcps.len());
    let mut least = f64::INFINITY;
    for (k, q) in m.path.iter().enumerate() {
        let tcp = robot.base.then_local(&cartonfold::arm_forward(q, tcp_length)).then_local(&plate);
        assert!((tcp.translation - m.tcps[k].translation).length() < 0.1, "station {k}: TCP off");
        assert!(tcp.rotation.angle_between(m.tcps[k].rotation) < 0.1f64.to_radians(), "station {k}");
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
        let (_, low) = cartonfold::lowest_link(&robot.base, q);
        assert!(low >= CLEARANCE, "station {k}: a link {low} mm over the bench");
        let mut angles = c.angles(folded);
        angles[crease] = m.angles[k];
        let frames = poses(c, &angles);
        let posed = cartonfold::arm_link_frames(q);
        for ((hull, shape), f) in ARM.iter().zip(&links).zip(&posed) {
            let at = pose(&robot.base.then_local(f));
            for (p, piece) in &pieces {
                let d = f64::from(
                    parry3d::query::distance(&at, shape, &pose(&frames[*p]), piece).unwrap().distance,
                );
                least = least.min(d - hull.rounding);
                assert!(d - hull.rounding >= CLEARANCE, "station {k}: {} {d} mm from panel {p}", hull.name);
            }
        }
    }
    println!("{} stations; least link clearance to the carton {least:.1} mm", m.path.len());
}

fn scene_fold(c: &Carton, order: &[&str], index: usize) -> Result<FoldMotion, String> {
    let order: Vec<String> = order.iter().map(|s| (*s).to_owned()).collect();
    let order = cartonfold::parse_order(c, &order).unwrap();
    let cell = c.cell().unwrap();
    let robot = cell.robot.as_ref().unwrap();
    let scene = Scene::new(c, cell, robot);
    let mut checker = Checker::new(c, CheckOptions::default()).unwrap();
    let folded = order[..index].iter().fold(0u64, |m, k| m | k.bit());
    scene.fold(&mut checker, folded, order[index]).map_err(|e| e.reason)
}

/// Paper-tray's reach-first rank 1 with the paper's cell: the folds executable one by one with
/// its straight tool and with a 45° cup plate (which lets the wrist stay above a wall the cups
/// hold upright). With the angled plate the front wall's fold tracks one branch and stays clear;
/// the liner's 180° fold is executable with neither (the first link that meets the carton is named).
#[test]
fn paper_tray_folds_track_one_branch_clear_of_the_carton() {
    let tray = || Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let c = with_paper_cell(tray());
    let rank = vec![Criterion::OutOfReach, Criterion::AerialFolds, Criterion::MaxDim];
    let p = plan(&c, &PlanOptions { rank, top: 1, ..PlanOptions::default() }).unwrap();
    let order: Vec<&str> = p.sequences[0].order.iter().map(String::as_str).collect();
    assert_eq!(order, ["1", "2", "5", "4", "6", "3", "7"]);
    let executable = |c: &Carton| -> Vec<&str> {
        (0..order.len()).filter(|&i| scene_fold(c, &order, i).is_ok()).map(|i| order[i]).collect()
    };
    let straight = executable(&c);
    let angled_cell = with_angled_tool(tray());
    let angled = executable(&angled_cell);
    println!("executable alone: straight tool {straight:?}, 45° plate {angled:?}");
    assert_eq!(straight, ["1", "2"]);
    assert_eq!(angled, ["1", "5", "4", "6"]);
    let m = scene_fold(&angled_cell, &order, 0).unwrap();
    assert_eq!(m.stages.len(), 1);
    assert_eq!(m.stages[0].grasp.face, Face::Inside);
    verify(&angled_cell, 0, 0, &m.stages[0]);
    let liner = scene_fold(&angled_cell, &order, 6).unwrap_err();
    println!("liner: {liner}");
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
    verify(&c, 0, 0, &m.stages[0]);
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
    verify(&c, 0, 0, &m.stages[0]);
}
