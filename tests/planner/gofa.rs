//! The robot cell and the GoFa export.

use cartonfold::paper_cell;
use cartonfold::{gofa_program, rapid, ExportOptions, Primitive, Program};

use cartonfold::grasp_local;
use cartonfold::poses;
use cartonfold::PlanOptions;
use cartonfold::DEFAULT_BUDGET;
use cartonfold::{plan, preset, Carton, Criterion, ErrorCode, PresetParams};
use serde_json::Value;

fn with_paper_cell(name: &str) -> Carton {
    let c = Carton::from_spec(preset(name, &PresetParams::default()).unwrap()).unwrap();
    c.with_cell(paper_cell(&c)).unwrap()
}

/// Export options that draft: the program comes out with its unsafe points marked.
fn draft() -> ExportOptions {
    ExportOptions { allow_unsafe: true, ..ExportOptions::default() }
}

/// The first-ranked sequence's program, as a draft.
fn best_program(c: &Carton, rank: Vec<Criterion>) -> Program {
    // The lidded tray ranked by reach spends about 3.5 × 10⁸ units, past the default budget.
    let p =
        plan(c, &PlanOptions { rank, top: 1, budget: 4 * DEFAULT_BUDGET, ..PlanOptions::default() }).unwrap();
    gofa_program(
        c,
        &p.sequences[0].order,
        &ExportOptions { allow_unsafe: true, ..ExportOptions::of_plan(&p, 1) },
    )
    .unwrap()
}

/// By the one-grasp envelope test `outOfReach`, the paper's ranking puts folds the robot cannot
/// reach first and ranking by it avoids them. (The motion check disagrees on paper-tray: it runs
/// the paper's rank 1 whole; see tests/planner/motion.rs.)
#[test]
fn the_papers_ranking_puts_out_of_reach_folds_first_and_ranking_by_reach_avoids_them() {
    let c = with_paper_cell("paper-tray");
    let paper = plan(&c, &PlanOptions { top: 6, ..PlanOptions::default() }).unwrap();
    let bad: Vec<f64> =
        paper.sequences.iter().map(|s| s.metrics.get(Criterion::OutOfReach).unwrap()).collect();
    assert_eq!(bad.len(), 6);
    assert!(bad.iter().all(|&n| n > 0.0), "the paper-ranked top six cannot all be executed: {bad:?}");
    let ours = plan(
        &c,
        &PlanOptions {
            rank: vec![Criterion::OutOfReach, Criterion::AerialFolds, Criterion::MaxDim],
            top: 6,
            ..PlanOptions::default()
        },
    )
    .unwrap();
    assert_eq!(
        ours.sequences[0].metrics.get(Criterion::OutOfReach),
        Some(0.0),
        "an executable sequence comes first"
    );
    assert!(
        ours.sequences[0].metrics.get(Criterion::AerialFolds).unwrap()
            >= paper.sequences[0].metrics.get(Criterion::AerialFolds).unwrap()
    );
    assert_eq!(ours.count, paper.count);
    // Every pose of the sequence the reach ranking puts first has a joint solution; but not
    // every fold of it runs as a motion (one branch along it, the arm clear), so the export
    // refuses it unless drafted: reach is not the criterion to rank by (`executable` is).
    let e = gofa_program(&c, &ours.sequences[0].order, &ExportOptions::of_plan(&ours, 1)).unwrap_err();
    assert_eq!(e.code, ErrorCode::Unsafe);
    assert!(e.message.contains("it does not run as a motion"), "{e}");
    let draft = ExportOptions { allow_unsafe: true, ..ExportOptions::of_plan(&ours, 1) };
    let program = gofa_program(&c, &ours.sequences[0].order, &draft).unwrap();
    let json = serde_json::to_value(&program).unwrap();
    let mut verdicts = Vec::new();
    poses_in(&json, &mut verdicts);
    assert!(verdicts.len() > 40);
    assert!(verdicts
        .iter()
        .all(|v| v["reachable"] == true && v["joints"].as_array().is_some_and(|j| j.len() == 6)));
}

fn poses_in(v: &Value, out: &mut Vec<Value>) {
    match v {
        Value::Object(m) if m.contains_key("reachable") => out.push(v.clone()),
        Value::Object(m) => m.values().for_each(|x| poses_in(x, out)),
        Value::Array(a) => a.iter().for_each(|x| poses_in(x, out)),
        _ => {}
    }
}

#[test]
fn arc_end_points_are_the_grasp_point_moved_by_the_kinematics() {
    for name in ["paper-tray", "tray", "lidded-tray"] {
        let c = with_paper_cell(name);
        let program = best_program(&c, vec![Criterion::OutOfReach, Criterion::AerialFolds]);
        let mut folded = 0u64;
        let mut grasp_at = None;
        for p in &program.primitives {
            match p {
                Primitive::Grasp { crease, pose, face, .. } => {
                    let k = c.crease_by_id(crease).unwrap();
                    let g = grasp_local(&c, k, *face);
                    let start =
                        poses(&c, &c.angles(folded))[c.creases()[k.index()].child.index()].then_local(&g);
                    assert!(
                        (start.translation - glam::DVec3::from(pose.position)).length() < 0.01,
                        "{name} {crease}: grasp"
                    );
                    grasp_at = Some(g);
                }
                Primitive::Fold { crease, segments, angle, .. } => {
                    let k = c.crease_by_id(crease).unwrap();
                    let child = c.creases()[k.index()].child.index();
                    folded |= k.bit();
                    let end = poses(&c, &c.angles(folded))[child].then_local(&grasp_at.unwrap());
                    let last = &segments.last().unwrap().end;
                    assert!(
                        (end.translation - glam::DVec3::from(last.position)).length() < 0.01,
                        "{name} {crease}: arc end"
                    );
                    let total: f64 = segments.iter().map(|s| s.sweep).sum();
                    assert!((total - angle).abs() < 1e-6);
                    for s in segments {
                        assert!(s.sweep.abs() <= 90.0 + 1e-9, "{name} {crease}: a MoveC of {}°", s.sweep);
                    }
                }
                _ => {}
            }
        }
        assert_eq!(folded, c.full_mask());
    }
}

fn quaternions(v: &Value, out: &mut Vec<Vec<f64>>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                if let (true, Some(q)) = (k == "orientation", x.as_array()) {
                    out.push(q.iter().map(|q| q.as_f64().unwrap()).collect());
                } else {
                    quaternions(x, out);
                }
            }
        }
        Value::Array(a) => a.iter().for_each(|x| quaternions(x, out)),
        _ => {}
    }
}

#[test]
fn every_quaternion_is_unit_and_rapid_declares_before_use() {
    for name in ["paper-tray", "tray", "lidded-tray"] {
        let c = with_paper_cell(name);
        let program = best_program(&c, vec![Criterion::AerialFolds, Criterion::MaxDim]);
        let json = serde_json::to_value(&program).unwrap();
        let mut qs = Vec::new();
        quaternions(&json, &mut qs);
        assert!(qs.len() > 20);
        for q in &qs {
            let n: f64 = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((n - 1.0).abs() < 1e-5, "{name}: |q| = {n} for {q:?}");
            assert!(q[0] >= 0.0, "w first and non-negative");
        }
        let text = rapid(&program);
        assert_eq!(text, rapid(&program), "deterministic");
        let lines: Vec<&str> = text.lines().map(str::trim).collect();
        assert_eq!(lines.first(), Some(&"MODULE CartonFold"));
        assert_eq!(lines.last(), Some(&"ENDMODULE"));
        assert_eq!(lines.iter().filter(|l| l.starts_with("PROC ")).count(), 1);
        assert_eq!(lines.iter().filter(|l| **l == "ENDPROC").count(), 1);
        let mut declared = std::collections::HashSet::new();
        let mut moves = 0;
        for l in &lines {
            if let Some(rest) = l.strip_prefix("CONST robtarget ") {
                declared.insert(rest.split(' ').next().unwrap().to_owned());
            }
            for mv in ["MoveJ ", "MoveL ", "MoveC "] {
                if let Some(args) = l.strip_prefix(mv) {
                    moves += 1;
                    let n = if mv == "MoveC " { 2 } else { 1 };
                    for t in args.split(", ").take(n) {
                        assert!(declared.contains(t), "{name}: {t} used before its declaration");
                    }
                }
            }
        }
        assert!(moves > 10);
        let arcs = lines.iter().filter(|l| l.starts_with("MoveC ")).count();
        let segments: usize = program
            .primitives
            .iter()
            .map(|p| if let Primitive::Fold { segments, .. } = p { segments.len() } else { 0 })
            .sum();
        assert_eq!(arcs, segments);
        assert!(lines.iter().any(|l| l.starts_with("CirPathMode \\PathFrame")));
        assert!(lines.iter().any(|l| l.starts_with("MoveAbsJ jHome")));
    }
}

#[test]
fn a_180_fold_is_two_arcs() {
    let c = with_paper_cell("paper-tray");
    let order: Vec<String> = ["1", "2", "5", "4", "6", "3", "7"].iter().map(|s| s.to_string()).collect();
    let program = gofa_program(&c, &order, &draft()).unwrap();
    let liner = program.primitives.iter().find_map(|p| match p {
        Primitive::Fold { crease, segments, .. } if crease == "7" => Some(segments.len()),
        _ => None,
    });
    assert_eq!(liner, Some(2));
    // An order that collides is refused, naming the step.
    let bad: Vec<String> = ["2", "3", "5", "1", "4", "6", "7"].iter().map(|s| s.to_string()).collect();
    let e = gofa_program(&c, &bad, &draft()).unwrap_err();
    assert_eq!((e.path.as_str(), e.code), ("order[2]", ErrorCode::Collision));
    let e = gofa_program(&c, &order[..6], &draft()).unwrap_err();
    assert_eq!((e.path.as_str(), e.code), ("order", ErrorCode::BadOrder));
}

#[test]
fn bad_cells_name_the_field() {
    let c = Carton::from_spec(preset("tray", &PresetParams::default()).unwrap()).unwrap();
    let cell = || paper_cell(&c);
    let mut inside = cell();
    inside.robot.as_mut().unwrap().position = [150.0, 100.0, 0.0];
    let mut nan = cell();
    nan.robot.as_mut().unwrap().position[0] = f64::NAN;
    let mut variant = cell();
    variant.robot.as_mut().unwrap().variant = "CRB 15000-3/0.5".to_owned();
    let mut zone = cell();
    zone.motion.as_mut().unwrap().travel_zone = "z999".to_owned();
    let mut signal = cell();
    signal.motion.as_mut().unwrap().vacuum_signal = "do vacuum".to_owned();
    let mut tilt = cell();
    tilt.tool.as_mut().unwrap().plate_tilt = 120.0;
    for (spec, path, code) in [
        (inside, "cell.robot.position", ErrorCode::OutOfRange),
        (nan, "cell.robot.position[0]", ErrorCode::NotFinite),
        (variant, "cell.robot.variant", ErrorCode::UnknownId),
        (zone, "cell.motion.travelZone", ErrorCode::OutOfRange),
        (signal, "cell.motion.vacuumSignal", ErrorCode::BadId),
        (tilt, "cell.tool.plateTilt", ErrorCode::OutOfRange),
    ] {
        let e = c.with_cell(spec).unwrap_err();
        assert_eq!((e.path.as_str(), e.code), (path, code), "{e}");
    }
    // Ranking by reach needs a robot.
    let e =
        plan(&c, &PlanOptions { rank: vec![Criterion::OutOfReach], ..PlanOptions::default() }).unwrap_err();
    assert_eq!(e.path, "options.rank");
}

#[test]
fn without_a_robot_the_export_uses_the_papers_cell_and_says_so() {
    let c = Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let p = plan(&c, &PlanOptions { top: 1, ..PlanOptions::default() }).unwrap();
    assert_eq!(p.sequences[0].metrics.get(Criterion::OutOfReach), None, "no robot, no reach figure");
    let program = gofa_program(&c, &p.sequences[0].order, &draft()).unwrap();
    assert_eq!(program.header.provenance.cell, "paper default");
    assert_eq!(program.header.robot.variant, "CRB 15000-5/0.95");
}

#[test]
fn what_the_export_cannot_verify_heads_the_rapid_module() {
    // The tray's first row under the paper's ranking: folds that do not run as motions (each
    // said once, with why), their targets solved one by one.
    let c = with_paper_cell("tray");
    let program = best_program(&c, vec![Criterion::AerialFolds, Criterion::MaxDim]);
    let unverified = program.unverified();
    let hits =
        program.primitives.iter().filter(|p| matches!(p, Primitive::Fold { tool_clear: false, .. })).count();
    assert_eq!(
        unverified
            .iter()
            .filter(|l| l.contains("the tool body hits") && l.ends_with("during the fold"))
            .count(),
        hits,
        "{unverified:?}"
    );
    let not_run = unverified.iter().filter(|l| l.contains(": it does not run as a motion: ")).count();
    assert!(not_run > 0, "{unverified:?}");
    // Once per fold that does not run.
    let approaches = program
        .primitives
        .iter()
        .filter(|p| matches!(p, Primitive::Approach { unsafe_because, .. } if unsafe_because.iter().any(|r| r.starts_with("it does not run"))))
        .count();
    assert_eq!(not_run, approaches);
    let text = rapid(&program);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("MODULE CartonFold"));
    let head = lines.next().unwrap_or_default();
    assert!(head.starts_with("  ! WARNING: NOT VERIFIED SAFE"), "{head}");
    for line in &unverified {
        assert!(text.contains(&format!("  !   {line}\n")), "{line}");
    }
    assert!(unverified.iter().all(|l| l.is_ascii()));
}

/// A stabilizer id used twice is refused at its second use, whatever the ids' order.
#[test]
fn a_repeated_stabilizer_id_is_refused_where_it_repeats() {
    let c = Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let mut cell = paper_cell(&c);
    let cup = cell.stabilizers.first().cloned().expect("the paper cell has stabilizers");
    let named = |id: &str| cartonfold::StabilizerSpec { id: id.to_owned(), ..cup.clone() };
    cell.stabilizers = vec![named("z"), named("b"), named("a"), named("b"), named("z")];
    let e = c.clone().with_cell(cell.clone()).unwrap_err();
    assert_eq!(e.code, ErrorCode::BadId);
    assert!(e.path.ends_with("stabilizers[3].id"), "{}", e.path);
    cell.stabilizers.truncate(3);
    assert!(c.with_cell(cell).is_ok());
}

/// The first-ranked sequence of every style, exported with the carton's own (no) cell and with
/// the paper's: every primitive the export could not verify — a tool body that hits, a pose out
/// of reach, a pose below the bench — is named in the program's header (`unverified`, the same
/// lines as the RAPID module's opening warning block), so none leaves silently.
#[test]
fn no_unsafe_primitive_of_any_style_leaves_unmarked() {
    let mut unsafe_seen = 0;
    for info in cartonfold::presets() {
        let bare = Carton::from_spec(preset(info.name, &PresetParams::default()).unwrap()).unwrap();
        for c in [bare.clone(), with_paper_cell(info.name)] {
            // fefco-0427 in the paper's cell checks reach on 15,008 sets: past four budgets.
            let options = PlanOptions { top: 1, budget: 16 * DEFAULT_BUDGET, ..PlanOptions::default() };
            let p = plan(&c, &options).unwrap();
            let options = ExportOptions { allow_unsafe: true, ..ExportOptions::of_plan(&p, 1) };
            let program = gofa_program(&c, &p.sequences[0].order, &options).unwrap();
            let json = serde_json::to_value(&program).unwrap();
            let listed: Vec<String> = json["header"]["unverified"]
                .as_array()
                .map_or(Vec::new(), |a| a.iter().map(|l| l.as_str().unwrap().to_owned()).collect());
            assert_eq!(listed, program.unverified(), "{}", info.name);
            let named = |crease: &str| listed.iter().any(|l| l.starts_with(&format!("crease {crease}:")));
            // The robot's base as the header places it, for the arm's links.
            let base = &json["header"]["robot"]["base"];
            let [x, y, z] = [0, 1, 2].map(|k| base["position"][k].as_f64().unwrap());
            let [w, qx, qy, qz] = [0, 1, 2, 3].map(|k| base["orientation"][k].as_f64().unwrap());
            let base = cartonfold::Frame {
                rotation: glam::DQuat::from_xyzw(qx, qy, qz, w),
                translation: glam::DVec3::new(x, y, z),
            };
            for p in json["primitives"].as_array().unwrap() {
                let crease = p["crease"].as_str().unwrap_or("");
                let mut poses = Vec::new();
                poses_in(p, &mut poses);
                let link_low = |q: &Value| {
                    q["joints"].as_array().is_some_and(|j| {
                        let j: [f64; 6] = std::array::from_fn(|k| j[k].as_f64().unwrap());
                        // The exported joints are rounded to 0.001°: a link within 0.1 mm of the
                        // bench may land either side.
                        cartonfold::lowest_link(&base, &j).1 < -0.1
                    })
                };
                let bad = p["toolClear"] == false
                    || poses.iter().any(|q| {
                        q["reachable"] == false || q["position"][2].as_f64().unwrap() < 0.0 || link_low(q)
                    });
                if bad {
                    unsafe_seen += 1;
                    assert!(named(crease), "{}: {p} is not in {listed:?}", info.name);
                }
            }
            let text = rapid(&program);
            let warned = text.lines().nth(1).is_some_and(|l| l.contains("WARNING: NOT VERIFIED SAFE"));
            assert_eq!(warned, !listed.is_empty(), "{}", info.name);
            // Without a draft, exactly the programs with something listed are refused.
            let strict = gofa_program(&c, &p.sequences[0].order, &ExportOptions::of_plan(&p, 1));
            assert_eq!(strict.is_err(), !listed.is_empty(), "{}", info.name);
            if let Err(e) = strict {
                assert_eq!(e.code, ErrorCode::Unsafe, "{}: {e}", info.name);
            }
            println!("{} ({}): {} unsafe point(s)", info.name, program.header.provenance.cell, listed.len());
        }
    }
    // The styles' first sequences do hit and dip below the bench: the check meets real cases.
    assert!(unsafe_seen > 0);
}

/// The tray's first row under the paper's ranking does not run as a motion with the paper's
/// cell: the export refuses it, naming the first unsafe fold, unless a draft is asked for — whose
/// primitives then carry their own `unsafe` lists, the header's lines in program order.
#[test]
fn an_unsafe_program_is_refused_naming_the_fold_unless_drafted() {
    let c = with_paper_cell("tray");
    let p = plan(&c, &PlanOptions { top: 1, ..PlanOptions::default() }).unwrap();
    let order = &p.sequences[0].order;
    let e = gofa_program(&c, order, &ExportOptions::of_plan(&p, 1)).unwrap_err();
    assert_eq!(e.code, ErrorCode::Unsafe, "{e}");
    let program =
        gofa_program(&c, order, &ExportOptions { allow_unsafe: true, ..ExportOptions::of_plan(&p, 1) })
            .unwrap();
    let (first, reasons) = program
        .primitives
        .iter()
        .filter_map(Primitive::unsafe_because)
        .find(|(_, r)| !r.is_empty())
        .expect("the draft marks its unsafe steps");
    let at = order.iter().position(|id| id == first).unwrap();
    assert_eq!(e.path, format!("order[{at}]"));
    assert!(e.message.contains(&format!("folding \"{first}\"")) && e.message.contains(&reasons[0]), "{e}");
    let json = serde_json::to_value(&program).unwrap();
    let mut lines = Vec::new();
    for step in json["primitives"].as_array().unwrap() {
        for r in step["unsafe"].as_array().into_iter().flatten() {
            let line = format!("crease {}: {}", step["crease"].as_str().unwrap(), r.as_str().unwrap());
            if lines.last() != Some(&line) {
                lines.push(line);
            }
        }
    }
    // The steps' lines, in program order (the modelled arm adds none of its own).
    assert_eq!(lines, program.header.unverified);
    assert_eq!(json["header"]["provenance"]["rank"], 1);
    assert_eq!(json["header"]["provenance"]["rankBy"], serde_json::json!(["aerialFolds", "maxDim"]));
    assert!(rapid(&program).lines().nth(1).unwrap().contains("WARNING: NOT VERIFIED SAFE"));
}

/// A carton with fixtures of its own but no robot: the export adds the paper's robot and keeps
/// the carton's fixtures (the ones its plan was checked against), not the paper's profiles.
#[test]
fn a_no_robot_export_keeps_the_cartons_fixtures() {
    let mut spec = preset("paper-tray", &PresetParams::default()).unwrap();
    let fence = cartonfold::FixtureSpec {
        id: "fence".to_owned(),
        min: [-400.0, -400.0, 0.0],
        max: [-380.0, 400.0, 30.0],
    };
    spec.cell = Some(cartonfold::CellSpec { fixtures: vec![fence], ..cartonfold::CellSpec::default() });
    let c = Carton::from_spec(spec).unwrap();
    let p = plan(&c, &PlanOptions { top: 1, ..PlanOptions::default() }).unwrap();
    let program = gofa_program(&c, &p.sequences[0].order, &draft()).unwrap();
    assert_eq!(program.header.provenance.cell, "carton with the paper's robot");
    let ids: Vec<&str> = program.header.fixtures.iter().map(|f| f.id.as_str()).collect();
    assert_eq!(ids, ["fence"]);
    assert_eq!(program.header.robot.variant, "CRB 15000-5/0.95");
    // Without a cell at all, the paper's profiles are the fixtures.
    let bare = Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let program = gofa_program(&bare, &p.sequences[0].order, &draft()).unwrap();
    let ids: Vec<&str> = program.header.fixtures.iter().map(|f| f.id.as_str()).collect();
    assert_eq!(ids, ["profile-x", "profile-y"]);
}

/// A coarse sampled check lists orders the continuous check refuses: the export checks each
/// fold as the plan did, so what a plan lists it exports (and says which check in provenance).
#[test]
fn the_export_checks_the_folds_as_the_plan_did() {
    use cartonfold::CheckMode;
    let mut found = 0;
    for name in ["paper-tray", "tray", "lidded-tray", "fefco-0201"] {
        let c = Carton::from_spec(preset(name, &PresetParams::default()).unwrap()).unwrap();
        let options = PlanOptions {
            top: 200,
            check: cartonfold::CheckOptions {
                mode: CheckMode::Sampled { step_deg: 45.0 },
                ..Default::default()
            },
            ..PlanOptions::default()
        };
        let p = plan(&c, &options).unwrap();
        // Drafts without the motion check: this test is about the collision check alone.
        let quick = ExportOptions { skip_motion: true, ..draft() };
        for s in &p.sequences {
            let continuous = gofa_program(&c, &s.order, &quick);
            if continuous.as_ref().is_err_and(|e| e.code == ErrorCode::Collision) {
                found += 1;
                let as_planned = ExportOptions {
                    allow_unsafe: true,
                    skip_motion: true,
                    ..ExportOptions::of_plan(&p, s.rank)
                };
                let program = gofa_program(&c, &s.order, &as_planned).unwrap();
                assert_eq!(program.header.provenance.check.tolerance_angle, Some(45.0));
                assert_eq!(program.header.provenance.rank, Some(s.rank));
            }
        }
    }
    assert!(found > 0, "a 45° sampled plan lists an order the continuous check refuses");
}

/// RAPID modules are ASCII whatever the carton's names, and name only RAPID's predefined zones.
#[test]
fn rapid_is_ascii_and_names_only_predefined_zones() {
    let mut spec = preset("paper-tray", &PresetParams::default()).unwrap();
    spec.name = "Bäckerei-Schachtel — 30×20".to_owned();
    for p in &mut spec.panels {
        if p.id == "liner" {
            p.id = "Einlage°".to_owned();
        }
    }
    for c in &mut spec.creases {
        for end in [&mut c.parent, &mut c.child] {
            if end == "liner" {
                *end = "Einlage°".to_owned();
            }
        }
    }
    let c = Carton::from_spec(spec).unwrap();
    let c = c.with_cell(paper_cell(&c)).unwrap();
    let program = best_program(&c, vec![Criterion::AerialFolds, Criterion::MaxDim]);
    let text = rapid(&program);
    assert!(text.is_ascii(), "{}", text.lines().find(|l| !l.is_ascii()).unwrap_or_default());
    assert!(
        text.contains("carton \"B?ckerei-Schachtel - 30?20\""),
        "{}",
        text.lines().nth(1).unwrap_or_default()
    );
    assert!(text.contains("panel Einlage deg"));
    for line in text.lines().filter(|l| l.trim_start().starts_with("Move")) {
        let zone = line.split(", ").nth(if line.trim_start().starts_with("MoveC") { 3 } else { 2 }).unwrap();
        assert!(cartonfold::ZONES.contains(&zone), "{line}");
    }
    // A zone RAPID does not predefine is refused where the cell names it.
    let mut cell = paper_cell(&c);
    cell.motion.as_mut().unwrap().fold_zone = "z7".to_owned();
    let e = c.with_cell(cell).unwrap_err();
    assert_eq!((e.path.as_str(), e.code), ("cell.motion.foldZone", ErrorCode::OutOfRange), "{e}");
    assert!(e.message.contains("z5, z10"), "{e}");
}

/// Each link's shape holds every vertex of the link's collision mesh (ROS-Industrial's, in
/// `../shared/gofa-crb15000/`), so every triangle (the shape is convex), and is tight.
#[test]
fn each_link_shape_contains_its_collision_mesh() {
    use parry3d::query::PointQuery;
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/gofa-crb15000/meshes/collision");
    if !dir.exists() {
        println!("skipped: ../shared/gofa-crb15000 is absent");
        return;
    }
    for hull in cartonfold::ARM {
        let bytes = std::fs::read(dir.join(format!("{}.stl", hull.name))).unwrap();
        let count = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
        assert_eq!(bytes.len(), 84 + 50 * count, "{}: a binary STL", hull.name);
        let points: Vec<glam::Vec3> = hull.points.iter().map(|p| glam::DVec3::from(*p).as_vec3()).collect();
        let shape = parry3d::shape::ConvexPolyhedron::from_convex_hull(&points).unwrap();
        let mut worst = 0.0f64;
        for t in 0..count {
            for k in 0..3 {
                let at = 84 + 50 * t + 12 + 12 * k;
                let v: Vec<f32> = (0..3)
                    .map(|i| f32::from_le_bytes(bytes[at + 4 * i..at + 4 * i + 4].try_into().unwrap()))
                    .collect();
                // Metres in the mesh, millimetres in the model.
                let p = glam::Vec3::new(v[0], v[1], v[2]) * 1000.0;
                worst = worst.max(f64::from(shape.distance_to_local_point(p, true)));
            }
        }
        assert!(
            worst <= hull.rounding,
            "{}: a vertex {worst:.3} mm outside, rounding {}",
            hull.name,
            hull.rounding
        );
        assert!(worst > hull.rounding - 0.2, "{}: the rounding is loose ({worst:.2} mm needed)", hull.name);
        println!(
            "{}: {count} triangles, the farthest vertex {worst:.2} mm out of the hull, rounding {}",
            hull.name, hull.rounding
        );
    }
}

/// The link check on poses built to be clear and to hit: the zero pose stands well above the
/// bench; a pose that folds the arm down to a low horizontal wrist puts a link below it.
#[test]
fn the_lowest_link_is_found_in_the_bench_frame() {
    use cartonfold::Frame;
    use cartonfold::{arm_link_frames as link_frames, lowest_link, ARM};
    let base = Frame::IDENTITY;
    let frames = link_frames(&[0.0; 6]);
    let low = |k: usize, frames: &[Frame; 7]| {
        ARM[k].points.iter().map(|p| frames[k].point(glam::DVec3::from(*p)).z).fold(f64::INFINITY, f64::min)
            - ARM[k].rounding
    };
    let (_, z) = lowest_link(&base, &[0.0; 6]);
    assert_eq!(z, (2..7).map(|k| low(k, &frames)).fold(f64::INFINITY, f64::min));
    // Zero pose: link_2 upright from the shoulder (265 mm), its mesh's foot 65.7 mm below it.
    assert!(z > 150.0 && z < 265.0 - 60.0, "{z}");
    // Raised by the robot's base frame.
    let raised = Frame { translation: glam::DVec3::new(0.0, 0.0, 100.0), ..Frame::IDENTITY };
    assert!((lowest_link(&raised, &[0.0; 6]).1 - z - 100.0).abs() < 1e-9);
    // Leaning 90 deg forward at J2 points the forearm straight down, into the bench.
    let (name, low_z) = lowest_link(&base, &[0.0, 90.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(low_z < 0.0, "{name} {low_z}");
    let frames = link_frames(&[0.0, 90.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(low_z, (2..7).map(|k| low(k, &frames)).fold(f64::INFINITY, f64::min));
}

/// Every suction cup must seal on the grasped panel: on the tray's narrow corner flaps the outer
/// cups hang off (the grasp is marked unsafe, naming them), on its walls every cup is on the board.
#[test]
fn cups_that_hang_off_the_grasped_panel_are_named() {
    let c = Carton::from_spec(preset("tray", &PresetParams::default()).unwrap()).unwrap();
    let p = plan(&c, &PlanOptions { top: 1, ..PlanOptions::default() }).unwrap();
    let program = gofa_program(&c, &p.sequences[0].order, &draft()).unwrap();
    assert_eq!(program.header.tool.cup_diameter, 16.0);
    let mut off = 0;
    for step in &program.primitives {
        let Primitive::Grasp { panel, unsafe_because, .. } = step else { continue };
        let cups: Vec<&String> =
            unsafe_because.iter().filter(|r| r.contains("suction cup(s) hang off")).collect();
        if panel.contains('-') {
            // back-left, front-right, ...: corner flaps narrower than the cup rows.
            assert_eq!(cups.len(), 1, "{panel}: {unsafe_because:?}");
            assert!(
                cups[0].starts_with(&format!("4 suction cup(s) hang off panel {panel}, by up to ")),
                "{}",
                cups[0]
            );
            assert!(cups[0].ends_with("(row 1 cup(s) 1, 4; row 2 cup(s) 1, 4)"), "{}", cups[0]);
            off += 1;
        } else {
            assert!(cups.is_empty(), "{panel}: {cups:?}");
        }
    }
    assert_eq!(off, 4);
    // A cup diameter the tool cannot have is refused where the cell names it.
    let mut cell = paper_cell(&c);
    cell.tool.as_mut().unwrap().cup_diameter = 0.0;
    let e = c.with_cell(cell).unwrap_err();
    assert_eq!((e.path.as_str(), e.code), ("cell.tool.cupDiameter", ErrorCode::OutOfRange), "{e}");
}

/// The 10/1.52 and 12/1.27 have no arm model here: their programs say so in the header, head the
/// RAPID module's warning block with it, and are refused unless drafted.
#[test]
fn a_variant_without_an_arm_model_is_marked_envelope_only() {
    let c = Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let p = plan(&c, &PlanOptions { top: 1, ..PlanOptions::default() }).unwrap();
    for variant in ["CRB 15000-10/1.52", "CRB 15000-12/1.27"] {
        let mut cell = paper_cell(&c);
        cell.robot.as_mut().unwrap().variant = variant.to_owned();
        let big = c.with_cell(cell).unwrap();
        let e = gofa_program(&big, &p.sequences[0].order, &ExportOptions::default()).unwrap_err();
        assert_eq!((e.code, e.path.as_str()), (ErrorCode::Unsafe, "cell.robot.variant"), "{e}");
        let program = gofa_program(&big, &p.sequences[0].order, &draft()).unwrap();
        assert!(!program.header.robot.arm_model);
        let first = &program.header.unverified[0];
        assert!(first.starts_with(&format!("the {variant} has no arm model here")), "{first}");
        assert!(rapid(&program).lines().nth(2).unwrap().contains("has no arm model here"));
    }
    let modelled = gofa_program(&with_paper_cell("paper-tray"), &p.sequences[0].order, &draft()).unwrap();
    assert!(modelled.header.robot.arm_model);
}

/// Every pose with joints in `v`: its frame (workbench) and the joints.
fn posed_joints(v: &Value, out: &mut Vec<(cartonfold::Frame, [f64; 6])>) {
    match v {
        Value::Object(m) => {
            if let (Some(p), Some(o), Some(j)) = (m.get("position"), m.get("orientation"), m.get("joints")) {
                let f = |x: &Value| -> Vec<f64> {
                    x.as_array().unwrap().iter().map(|a| a.as_f64().unwrap()).collect()
                };
                let (p, o, j) = (f(p), f(o), f(j));
                let frame = cartonfold::Frame {
                    rotation: glam::DQuat::from_xyzw(o[1], o[2], o[3], o[0]),
                    translation: glam::DVec3::new(p[0], p[1], p[2]),
                };
                out.push((frame, [j[0], j[1], j[2], j[3], j[4], j[5]]));
            }
            m.values().for_each(|x| posed_joints(x, out));
        }
        Value::Array(a) => a.iter().for_each(|x| posed_joints(x, out)),
        _ => {}
    }
}

/// A cup plate turned 45° from square to the flange: RAPID's tooldata carries the turn, and the
/// exported joints put the plate (not the flange axis) at every target.
#[test]
fn an_angled_cup_plate_is_in_the_tooldata_and_the_joints() {
    let c = Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let mut cell = paper_cell(&c);
    cell.tool.as_mut().unwrap().plate_tilt = 45.0;
    let c = c.with_cell(cell).unwrap();
    let program = best_program(&c, vec![Criterion::AerialFolds, Criterion::MaxDim]);
    let text = rapid(&program);
    let tool = text.lines().find(|l| l.contains("tooldata tSuction")).unwrap();
    assert!(tool.contains("[[0,0,130],[0.923880,0.382683,0.000000,0.000000]]"), "{tool}");
    let robot = c.cell().unwrap().robot.as_ref().unwrap();
    let plate = cartonfold::Frame {
        rotation: glam::DQuat::from_axis_angle(glam::DVec3::X, 45f64.to_radians()),
        translation: glam::DVec3::ZERO,
    };
    let mut poses = Vec::new();
    posed_joints(&serde_json::to_value(&program).unwrap(), &mut poses);
    assert!(poses.len() > 20, "{}", poses.len());
    for (target, q) in &poses {
        let tcp = robot.base.then_local(&cartonfold::arm_forward(q, 130.0)).then_local(&plate);
        assert!((tcp.translation - target.translation).length() < 0.1, "{target:?} vs {tcp:?}");
        // (q and -q are one turn.) The arcs' circle points are 0.131° off their joints with a
        // straight tool too (RAPID's MoveC takes only their position); a plate turn left out
        // of the joints would be 45°.
        let turn = 2.0 * tcp.rotation.dot(target.rotation).abs().min(1.0).acos();
        assert!(turn < 0.2f64.to_radians(), "{}°: {target:?} vs {tcp:?}", turn.to_degrees());
    }
}

/// Paper-tray's first-ranked sequence runs as a motion with the paper's cell, so its program
/// exports without a draft and with nothing unverified: every target carries the joints of the
/// tracked branch (forward kinematics gives the target back), the moves between folds pass the
/// raised or home positions the check found clear, each 90° wall gets its L-support, and the
/// module is ASCII with only predefined zones, holding the controller to each target's confdata.
#[test]
fn paper_tray_rank_1_exports_its_verified_motion() {
    let c = with_paper_cell("paper-tray");
    let p = plan(&c, &PlanOptions { top: 1, ..PlanOptions::default() }).unwrap();
    let program = gofa_program(&c, &p.sequences[0].order, &ExportOptions::of_plan(&p, 1)).unwrap();
    assert!(program.header.unverified.is_empty(), "{:?}", program.header.unverified);
    let cell = c.cell().unwrap();
    let robot = cell.robot.as_ref().unwrap();
    let plate = cartonfold::Frame {
        rotation: glam::DQuat::from_axis_angle(glam::DVec3::X, cell.tool.plate_tilt.to_radians()),
        translation: glam::DVec3::ZERO,
    };
    let json = serde_json::to_value(&program).unwrap();
    let mut poses = 0;
    let mut check = |pose: &serde_json::Value| {
        let q: [f64; 6] = serde_json::from_value(pose["joints"].clone()).expect("joints at every target");
        let at: [f64; 3] = serde_json::from_value(pose["position"].clone()).unwrap();
        let tcp =
            robot.base.then_local(&cartonfold::arm_forward(&q, cell.tool.tcp_length)).then_local(&plate);
        // Joints to 0.001° (up to 0.02 mm at the TCP) and positions to 0.001 mm.
        assert!((tcp.translation - glam::DVec3::from(at)).length() < 0.1, "{pose}");
        poses += 1;
    };
    let (mut supports, mut vias) = (0, 0);
    for step in json["primitives"].as_array().unwrap() {
        assert!(step.get("unsafe").is_none(), "{step}");
        match step["type"].as_str().unwrap() {
            "approach" | "grasp" | "retreat" => check(&step["pose"]),
            "fold" => {
                for seg in step["segments"].as_array().unwrap() {
                    check(&seg["circlePoint"]);
                    check(&seg["end"]);
                }
            }
            "place_support" => {
                supports += 1;
                vias += step["placeVia"].as_array().map_or(0, Vec::len);
                for k in ["pickApproach", "pick", "placeApproach", "place"] {
                    check(&step[k]);
                }
            }
            "via" => vias += 1,
            _ => {}
        }
    }
    // The six walls and flaps end at 90°; the liner's 180° takes no support.
    assert_eq!(supports, 6);
    println!("{poses} targets checked, {vias} via positions, {} primitives", program.primitives.len());
    let text = rapid(&program);
    assert!(cartonfold::study::rapid_is_clean(&text));
    assert!(!text.contains("WARNING"));
    assert!(text.contains("    ConfL \\On;") && text.contains("    SingArea \\Wrist;"));
    assert_eq!(text.matches("MoveAbsJ j").count() - text.matches("MoveAbsJ jHome").count(), vias);
}
