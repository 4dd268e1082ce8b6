//! Facts about the planner a user would recognise, on the public API.

use cartonfold::PlanOptions;
use cartonfold::DEFAULT_BUDGET;
use cartonfold::{centres, connectivity, dimensions, poses};
use cartonfold::{plan, preset, Body, Carton, Criterion, ErrorCode, PresetParams, SearchMode};
use cartonfold::{CheckMode, CheckOptions, Checker};
use serde_json::{json, Value};

fn carton(v: Value) -> Carton {
    Carton::from_json(&v.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

fn preset_carton(name: &str) -> Carton {
    Carton::from_spec(preset(name, &PresetParams::default()).unwrap()).unwrap()
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Value {
    json!([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
}

/// A base with one wall on its south edge.
fn two_panels(final_angle: f64) -> Value {
    json!({
        "format": "cartonfold/carton@1", "name": "two panels", "thickness": 2, "base": "B",
        "panels": [
            { "id": "B", "outline": rect(0.0, 0.0, 300.0, 200.0) },
            { "id": "F", "outline": rect(0.0, -80.0, 300.0, 0.0) }
        ],
        "creases": [{ "id": "1", "parent": "B", "child": "F", "line": [[300, 0], [0, 0]], "final": final_angle }]
    })
}

#[test]
fn a_two_panel_blank_has_exactly_one_sequence() {
    let p = plan(&carton(two_panels(90.0)), &PlanOptions::default()).unwrap();
    assert_eq!(p.count.as_deref(), Some("1"));
    assert!(p.complete);
    assert_eq!(p.sequences.len(), 1);
    assert_eq!(p.sequences[0].order, ["1"]);
    assert!(p.blocked.is_empty());
    // The wall started flat on the table: not an aerial fold.
    assert_eq!(p.sequences[0].metrics.get(Criterion::AerialFolds), Some(0.0));
}

#[test]
fn a_wall_at_plus_90_stands_along_plus_z() {
    let c = carton(two_panels(90.0));
    let frames = poses(&c, &[90.0]);
    let f = frames[1];
    // The wall's far edge (y = -80) goes up to z = t + 80, just outside the base's edge.
    let far = f.point(glam::DVec3::new(150.0, -80.0, 0.0));
    assert!((far - glam::DVec3::new(150.0, -2.0, 82.0)).length() < 1e-9, "{far}");
    let inner = f.point(glam::DVec3::new(150.0, -80.0, 2.0));
    assert!((inner - glam::DVec3::new(150.0, 0.0, 82.0)).length() < 1e-9, "{inner}");
    // A mountain fold turns the wall down, into the table.
    let p = plan(&carton(two_panels(-90.0)), &PlanOptions::default()).unwrap();
    assert_eq!(p.count.as_deref(), Some("0"));
    assert_eq!(p.blocked[0].other, "table");
}

#[test]
fn a_180_fold_lays_the_child_flat_on_its_parent_and_181_is_refused() {
    let c = carton(two_panels(180.0));
    let p = plan(&c, &PlanOptions::default()).unwrap();
    assert_eq!(p.count.as_deref(), Some("1"));
    let f = poses(&c, &[180.0])[1];
    for (x, y) in [(0.0, -80.0), (300.0, 0.0)] {
        let bottom = f.point(glam::DVec3::new(x, y, 0.0));
        assert!((bottom.z - 4.0).abs() < 1e-9, "the outside face lies at z = 2t: {bottom}");
        let top = f.point(glam::DVec3::new(x, y, 2.0));
        assert!((top.z - 2.0).abs() < 1e-9, "the inside faces touch at z = t: {top}");
    }
    let e = Carton::from_json(&two_panels(181.0).to_string()).unwrap_err();
    assert_eq!(e.path, "creases[0].final");
    assert_eq!(e.code, ErrorCode::OutOfRange);
}

/// A base with a wall E on its east edge and a long flap W on its west edge that folds 180°
/// over the base and past E's line.
fn wall_and_flap() -> Carton {
    carton(json!({
        "format": "cartonfold/carton@1", "name": "wall and flap", "thickness": 2, "base": "B",
        "panels": [
            { "id": "B", "outline": rect(0.0, 0.0, 200.0, 100.0) },
            { "id": "E", "outline": rect(200.0, 0.0, 300.0, 100.0) },
            { "id": "W", "outline": rect(-250.0, 0.0, 0.0, 100.0) }
        ],
        "creases": [
            { "id": "e", "parent": "B", "child": "E", "line": [[200, 0], [200, 100]], "final": 90 },
            { "id": "w", "parent": "B", "child": "W", "line": [[0, 0], [0, 100]], "final": 180 }
        ]
    }))
}

#[test]
fn a_wall_cannot_fold_through_a_raised_flap_and_the_report_names_both() {
    let c = wall_and_flap();
    let e = c.crease_by_id("e").unwrap();
    let w = c.crease_by_id("w").unwrap();
    let mut checker = Checker::new(&c, CheckOptions::default()).unwrap();
    // Wall E raised first: W's tip comes down on E's top edge. W pivots on (x = 0, z = 2) and
    // E's inner top corner is at (200, 102): W's lower face reaches it near 180° − 26.6°.
    let hit = checker.check_fold(e.bit(), w).unwrap_err();
    assert_eq!(Body::Panel(hit.moving).name(&c), "W");
    assert_eq!(hit.other.name(&c), "E");
    assert!((hit.angle - 153.4).abs() < 1.0, "first contact at {}", hit.angle);
    // Flap W laid over E first: E cannot rise through it.
    let hit = checker.check_fold(w.bit(), e).unwrap_err();
    assert_eq!(Body::Panel(hit.moving).name(&c), "E");
    assert_eq!(hit.other.name(&c), "W");
    assert!(hit.angle < 1.0);
    // So there is no valid sequence, and the plan says why rather than failing.
    let p = plan(&c, &PlanOptions::default()).unwrap();
    assert_eq!(p.count.as_deref(), Some("0"));
    assert!(p.sequences.is_empty());
    let names: Vec<(&str, &str, &str)> =
        p.blocked.iter().map(|b| (b.crease.as_str(), b.moving.as_str(), b.other.as_str())).collect();
    assert_eq!(names, [("e", "E", "W"), ("w", "W", "E")]);
}

#[test]
fn the_continuous_check_catches_a_thin_obstacle_the_5_degree_sampled_check_tunnels_through() {
    // A 0.5 mm flap 400 mm long turns to 180°; a 1 mm fin stands in its path at 87.5°, between
    // the 85° and 90° samples. At radius 300 mm a 2.5° step is 13 mm: the flap skips the fin.
    let t = 0.5;
    let (cx, cz) = (0.0, t);
    let angle = 87.5f64.to_radians();
    // The flap at fold angle a points along (cos(180° − a), sin(180° − a)) from the pivot.
    let (dx, dz) = (-(angle.cos()), angle.sin());
    let (fx, fz) = (cx + 300.0 * dx, cz + 300.0 * dz);
    let spec = json!({
        "format": "cartonfold/carton@1", "name": "fin", "thickness": t, "base": "B",
        "panels": [
            { "id": "B", "outline": rect(0.0, 0.0, 100.0, 100.0) },
            { "id": "flap", "outline": rect(-400.0, 0.0, 0.0, 100.0) }
        ],
        "creases": [{ "id": "1", "parent": "B", "child": "flap", "line": [[0, 0], [0, 100]], "final": 180 }],
        "cell": { "fixtures": [{ "id": "fin", "min": [fx - 0.5, 20.0, fz - 5.0], "max": [fx + 0.5, 80.0, fz + 5.0] }] }
    });
    let c = carton(spec);
    let sampled = CheckOptions { mode: CheckMode::Sampled { step_deg: 5.0 }, ..CheckOptions::default() };
    let mut coarse = Checker::new(&c, sampled).unwrap();
    assert!(coarse.check_fold(0, c.crease_by_id("1").unwrap()).is_ok(), "the 5° samples miss the fin");
    let mut fine = Checker::new(&c, CheckOptions::default()).unwrap();
    let hit = fine.check_fold(0, c.crease_by_id("1").unwrap()).unwrap_err();
    assert_eq!(hit.other.name(&c), "fin");
    assert!((hit.angle - 87.5).abs() < 1.0, "caught at {}", hit.angle);
    // The plan reports it.
    let p = plan(&c, &PlanOptions::default()).unwrap();
    assert_eq!(p.count.as_deref(), Some("0"));
    assert_eq!(p.blocked[0].other, "fin");
}

#[test]
fn the_paper_tray_has_more_than_100_sequences_ranked_by_aerial_then_maxdim() {
    let c = preset_carton("paper-tray");
    assert_eq!(c.creases().len(), 7);
    let options = PlanOptions { top: 10_000, ..PlanOptions::default() };
    let p = plan(&c, &options).unwrap();
    let count: u64 = p.count.as_deref().unwrap().parse().unwrap();
    assert!(count > 100, "{count} sequences");
    assert!(p.complete);
    assert_eq!(p.sequences.len() as u64, count);
    assert_eq!(p.rank_by, ["aerialFolds", "maxDim"]);
    for pair in p.sequences.windows(2) {
        let (a, b) = (&pair[0].metrics, &pair[1].metrics);
        assert!(a.get(Criterion::AerialFolds).unwrap() <= b.get(Criterion::AerialFolds).unwrap());
        if a.get(Criterion::AerialFolds).unwrap() == b.get(Criterion::AerialFolds).unwrap() {
            assert!(
                a.get(Criterion::MaxDim).unwrap() <= b.get(Criterion::MaxDim).unwrap(),
                "equal-aerial blocks are ordered by maxDim"
            );
            if a.get(Criterion::MaxDim).unwrap() == b.get(Criterion::MaxDim).unwrap() {
                assert!(pair[0].order < pair[1].order, "ties are ordered by the crease ids");
            }
        }
    }
    // More than one aerial-fold class exists, so the ranking has something to do.
    assert!(
        p.sequences.last().unwrap().metrics.get(Criterion::AerialFolds).unwrap()
            > p.sequences[0].metrics.get(Criterion::AerialFolds).unwrap()
    );
}

#[test]
fn memo_and_tree_searches_give_the_same_plan() {
    for name in ["paper-tray", "tray"] {
        let c = preset_carton(name);
        for rank in [vec![Criterion::AerialFolds, Criterion::MaxDim], vec![Criterion::Volume]] {
            let memo = PlanOptions { rank: rank.clone(), top: 300, ..PlanOptions::default() };
            // The tree search of the tray spends about 1.4 × 10⁹ units, beyond the default budget.
            let tree = PlanOptions { mode: SearchMode::Tree, budget: 40 * DEFAULT_BUDGET, ..memo.clone() };
            let (a, b) = (plan(&c, &memo).unwrap(), plan(&c, &tree).unwrap());
            assert_eq!(a.count, b.count, "{name}");
            assert_eq!(a.sequences, b.sequences, "{name}");
            assert_eq!(a.blocked, b.blocked, "{name}");
            assert!(
                a.stats.transitions_checked * 5 < b.stats.transitions_checked,
                "{name}: {:?} {:?}",
                a.stats,
                b.stats
            );
        }
    }
}

#[test]
fn the_top_k_is_exact_when_the_list_is_cut() {
    let c = preset_carton("tray");
    let all = plan(&c, &PlanOptions { top: 10_000, ..PlanOptions::default() }).unwrap();
    assert!(all.complete);
    let top = plan(&c, &PlanOptions { top: 25, ..PlanOptions::default() }).unwrap();
    assert!(!top.complete);
    assert_eq!(top.count, all.count);
    assert_eq!(top.sequences[..], all.sequences[..25]);
    // maxSequences caps the list whatever top asks.
    let capped = plan(&c, &PlanOptions { top: 10_000, max_sequences: 40, ..PlanOptions::default() }).unwrap();
    assert_eq!(capped.sequences[..], all.sequences[..40]);
}

#[test]
fn the_count_is_exact_beyond_what_is_listed() {
    // Ten flaps round a decagon base fold independently: 10! orders.
    let n = 10;
    let r = 100.0;
    let corner = |k: usize| {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        [r * a.cos(), r * a.sin()]
    };
    let base: Vec<[f64; 2]> = (0..n).map(corner).collect();
    let mut panels = vec![json!({ "id": "base", "outline": base })];
    let mut creases = Vec::new();
    for k in 0..n {
        let (p, q) = (corner(k), corner(k + 1));
        let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
        let len = (mid[0] * mid[0] + mid[1] * mid[1]).sqrt();
        let out = [mid[0] / len * 20.0, mid[1] / len * 20.0];
        panels.push(json!({ "id": format!("f{k}"), "outline": [p, [p[0] + out[0], p[1] + out[1]], [q[0] + out[0], q[1] + out[1]], q] }));
        creases.push(json!({ "id": format!("c{k}"), "parent": "base", "child": format!("f{k}"), "line": [p, q], "final": 90 }));
    }
    let c = carton(
        json!({ "format": "cartonfold/carton@1", "thickness": 1, "base": "base", "panels": panels, "creases": creases }),
    );
    let p = plan(&c, &PlanOptions::default()).unwrap();
    assert_eq!(p.count.as_deref(), Some("3628800"));
    assert_eq!(p.sequences.len(), 100);
    assert_eq!(p.stats.states_expanded, 1 << n);
}

#[test]
fn every_preset_folds_into_a_collision_free_box() {
    for name in ["paper-tray", "tray", "lidded-tray"] {
        let c = preset_carton(name);
        let mut checker = Checker::new(&c, CheckOptions::default()).unwrap();
        let finals: Vec<f64> = c.creases().iter().map(|k| k.final_angle).collect();
        assert!(checker.collisions(&finals).is_empty(), "{name}: {:?}", checker.collisions(&finals));
        let p = plan(&c, &PlanOptions { top: 1, ..PlanOptions::default() }).unwrap();
        assert!(p.count.as_deref() != Some("0"), "{name} has a valid sequence");
    }
}

#[test]
fn collisions_reports_overlapping_panels() {
    // Fold the flap of the wall-and-flap carton flat over a raised wall: they overlap.
    let c = wall_and_flap();
    let mut checker = Checker::new(&c, CheckOptions::default()).unwrap();
    let pairs = checker.collisions(&[90.0, 180.0]);
    let names: Vec<(String, String)> = pairs.iter().map(|(a, b)| (a.name(&c), b.name(&c))).collect();
    assert_eq!(names, [("E".to_owned(), "W".to_owned())]);
    assert!(checker.collisions(&[0.0, 0.0]).is_empty(), "the flat blank only touches");
}

#[test]
fn plans_are_identical_run_after_run() {
    let c = preset_carton("lidded-tray");
    let options = PlanOptions { top: 50, ..PlanOptions::default() };
    let a = plan(&c, &options).unwrap().to_json();
    let b = plan(&c, &options).unwrap().to_json();
    assert_eq!(a, b);
    let v: Value = serde_json::from_str(&a).unwrap();
    assert_eq!(v["format"], "cartonfold/plan@1");
    assert!(v["count"].is_string(), "counts are decimal strings: exact in JSON");
}

#[test]
fn the_papers_matrices_describe_the_tree() {
    let c = preset_carton("paper-tray");
    let ids: Vec<&str> = c.panels().iter().map(|p| p.id.as_str()).collect();
    let at = |id: &str| ids.iter().position(|p| *p == id).unwrap();
    let cm = connectivity(&c);
    assert_eq!(cm[at("back")][at("back-left")], 1, "the back wall carries its corner flap");
    assert_eq!(cm[at("back-left")][at("back")], 0);
    assert_eq!(cm[at("front")][at("liner")], 1);
    assert_eq!(cm[at("base")].iter().sum::<u8>() as usize, ids.len() - 1);
    assert_eq!(cm[at("left")].iter().sum::<u8>(), 0);
    let d = dimensions(&c);
    assert_eq!(d[at("base")], [240.0, 330.0, 2.0]);
    assert_eq!(d[at("front")], [140.0, 330.0, 2.0]);
    let flat = centres(&c, &c.angles(0));
    assert_eq!(flat[at("base")], [165.0, 120.0, 1.0]);
    let up = centres(&c, &c.angles(c.full_mask()));
    assert!((up[at("front")][2] - 72.0).abs() < 1e-9, "the raised front wall's centre is at t + H/2");
}

#[test]
fn bad_input_names_the_field_and_never_panics() {
    let good = two_panels(90.0);
    let cases: Vec<(Value, &str, ErrorCode)> = vec![
        (json!({"format": "cartonfold/carton@2"}), "thickness", ErrorCode::Syntax),
        (patch(&good, |v| v["format"] = json!("cartonfold/carton@2")), "format", ErrorCode::Format),
        (patch(&good, |v| v["thickness"] = json!(-2)), "thickness", ErrorCode::OutOfRange),
        (patch(&good, |v| v["thickness"] = json!("thick")), "thickness", ErrorCode::Syntax),
        (patch(&good, |v| v["colour"] = json!("brown")), "colour", ErrorCode::Syntax),
        (
            patch(&good, |v| v["panels"][1]["outline"][2][0] = json!(1e12)),
            "panels[1].outline[2][0]",
            ErrorCode::OutOfRange,
        ),
        (patch(&good, |v| v["base"] = json!("lid")), "base", ErrorCode::UnknownId),
        (
            patch(&good, |v| v["creases"][0]["parent"] = json!("lid")),
            "creases[0].parent",
            ErrorCode::UnknownId,
        ),
        (patch(&good, |v| v["creases"][0]["child"] = json!("B")), "creases[0].child", ErrorCode::NotATree),
        (patch(&good, |v| v["panels"][1]["id"] = json!("B")), "panels[1].id", ErrorCode::BadId),
        (
            patch(&good, |v| v["creases"][0]["line"] = json!([[0, 50], [300, 50]])),
            "creases[0].line",
            ErrorCode::NotOnOutline,
        ),
        (
            patch(&good, |v| v["creases"][0]["line"] = json!([[0, 0], [0, 0]])),
            "creases[0].line",
            ErrorCode::Degenerate,
        ),
        (
            patch(&good, |v| v["creases"][0]["initial"] = json!(-200)),
            "creases[0].initial",
            ErrorCode::OutOfRange,
        ),
        (patch(&good, |v| v["creases"][0]["final"] = json!(null)), "creases[0].final", ErrorCode::Syntax),
        (
            patch(&good, |v| v["panels"][1]["outline"] = json!([[0, -80], [300, -80], [0, 0], [300, 0]])),
            "panels[1].outline",
            ErrorCode::Degenerate,
        ),
        (
            patch(&good, |v| v["panels"][1]["outline"] = json!([[0, -80], [300, -80], [0, 0], [200, 30]])),
            "panels[1].outline",
            ErrorCode::SelfCrossing,
        ),
        (
            patch(&good, |v| v["panels"][1]["outline"] = json!([[0, -80], [150, -40], [300, 0]])),
            "panels[1].outline",
            ErrorCode::Degenerate,
        ),
        (patch(&good, |v| v["creases"] = json!([])), "panels[1].id", ErrorCode::NotATree),
        (
            patch(&good, |v| {
                v["cell"] = json!({"fixtures": [{"id": "F", "min": [0, 0, 0], "max": [1, 1, 1]}]})
            }),
            "cell.fixtures[0].id",
            ErrorCode::BadId,
        ),
        (
            patch(&good, |v| {
                v["cell"] = json!({"fixtures": [{"id": "x", "min": [0, 0, 0], "max": [1, 0, 1]}]})
            }),
            "cell.fixtures[0].max[1]",
            ErrorCode::Degenerate,
        ),
        (patch(&good, |v| v["cell"] = json!({"robot": "GoFa"})), "cell.robot", ErrorCode::Syntax),
    ];
    for (spec, path, code) in cases {
        let e = Carton::from_json(&spec.to_string()).expect_err(path);
        assert_eq!((e.path.as_str(), e.code), (path, code), "{e}");
        assert!(e.to_string().starts_with(path), "the message names the field: {e}");
    }
    assert_eq!(Carton::from_json("{ not json").unwrap_err().code, ErrorCode::Syntax);
    // A number beyond f64 is a syntax error at its field.
    let huge = good.to_string().replace("\"thickness\":2", "\"thickness\":1e400");
    assert_eq!(Carton::from_json(&huge).unwrap_err().path, "thickness");
    // NaN cannot be written in JSON but can be built in code (and arrives from JavaScript).
    let mut spec: cartonfold::CartonSpec = cartonfold::from_json(&good.to_string()).unwrap();
    spec.creases[0].final_angle = f64::NAN;
    let e = Carton::from_spec(spec).unwrap_err();
    assert_eq!((e.path.as_str(), e.code), ("creases[0].final", ErrorCode::NotFinite));
}

#[test]
fn creases_must_form_a_tree_rooted_at_the_base() {
    // A and C hang from each other, and neither from the base: a cycle.
    let cycle = json!({
        "format": "cartonfold/carton@1", "thickness": 1, "base": "B",
        "panels": [
            { "id": "B", "outline": rect(0.0, 0.0, 10.0, 10.0) },
            { "id": "A", "outline": rect(10.0, 0.0, 20.0, 10.0) },
            { "id": "C", "outline": rect(20.0, 0.0, 30.0, 10.0) }
        ],
        "creases": [
            { "id": "1", "parent": "C", "child": "A", "line": [[20, 0], [20, 10]], "final": 90 },
            { "id": "2", "parent": "A", "child": "C", "line": [[20, 0], [20, 10]], "final": 90 }
        ]
    });
    let e = Carton::from_json(&cycle.to_string()).unwrap_err();
    assert_eq!(e.code, ErrorCode::NotATree);
    assert!(e.message.contains("cycle"), "{e}");
    // Two parents for one panel.
    let twice = patch(&cycle, |v| {
        v["creases"] = json!([
            { "id": "1", "parent": "B", "child": "A", "line": [[10, 0], [10, 10]], "final": 90 },
            { "id": "2", "parent": "C", "child": "A", "line": [[20, 0], [20, 10]], "final": 90 }
        ])
    });
    let e = Carton::from_json(&twice.to_string()).unwrap_err();
    assert_eq!((e.path.as_str(), e.code), ("creases[1].child", ErrorCode::NotATree));
    // Too many creases.
    let mut panels = vec![json!({ "id": "B", "outline": rect(0.0, 0.0, 10.0, 10.0) })];
    let mut creases = Vec::new();
    for k in 0..65 {
        let x = 10.0 * (k + 1) as f64;
        panels.push(json!({ "id": format!("p{k}"), "outline": rect(x, 0.0, x + 10.0, 10.0) }));
        let parent = if k == 0 { "B".to_owned() } else { format!("p{}", k - 1) };
        creases.push(json!({ "id": format!("c{k}"), "parent": parent, "child": format!("p{k}"), "line": [[x, 0], [x, 10]], "final": 10 }));
    }
    let many = json!({ "format": "cartonfold/carton@1", "thickness": 1, "base": "B", "panels": panels, "creases": creases });
    let e = Carton::from_json(&many.to_string()).unwrap_err();
    assert_eq!(e.code, ErrorCode::TooMany);
}

#[test]
fn bad_options_name_the_option() {
    let c = carton(two_panels(90.0));
    let o = PlanOptions {
        check: CheckOptions { contact_tolerance: f64::NAN, ..CheckOptions::default() },
        ..PlanOptions::default()
    };
    assert_eq!(plan(&c, &o).unwrap_err().path, "options.contactTolerance");
    let o = PlanOptions {
        check: CheckOptions { contact_tolerance: 5.0, ..CheckOptions::default() },
        ..PlanOptions::default()
    };
    assert_eq!(plan(&c, &o).unwrap_err().path, "options.contactTolerance");
    let o = PlanOptions {
        check: CheckOptions { mode: CheckMode::Sampled { step_deg: 0.0 }, ..CheckOptions::default() },
        ..PlanOptions::default()
    };
    assert_eq!(plan(&c, &o).unwrap_err().path, "options.toleranceAngle");
    let o = PlanOptions { rank: vec![], ..PlanOptions::default() };
    assert_eq!(plan(&c, &o).unwrap_err().path, "options.rank");
    let o = PlanOptions {
        check: CheckOptions { mode: CheckMode::Sampled { step_deg: 1e-9 }, ..CheckOptions::default() },
        ..PlanOptions::default()
    };
    assert_eq!(plan(&c, &o).unwrap_err().path, "options.toleranceAngle");
    let o = PlanOptions { max_sequences: usize::MAX, ..PlanOptions::default() };
    assert_eq!(plan(&c, &o).unwrap_err().path, "options.maxSequences");
    let o = PlanOptions { max_states: usize::MAX, ..PlanOptions::default() };
    assert_eq!(plan(&c, &o).unwrap_err().path, "options.maxStates");
    let lidded = preset_carton("lidded-tray");
    let o = PlanOptions { max_states: 100, ..PlanOptions::default() };
    assert_eq!(plan(&lidded, &o).unwrap_err().path, "options.maxStates");
}

#[test]
fn a_cancelled_search_says_so() {
    let c = preset_carton("lidded-tray");
    let mut calls = 0;
    let p = cartonfold::plan_with_progress(&c, &PlanOptions::default(), &mut |progress| {
        calls += 1;
        assert!(progress.states_done <= progress.states_total);
        calls < 3
    })
    .unwrap();
    assert!(p.cancelled);
    assert_eq!(p.count, None);
    assert_eq!(calls, 3);
}

fn patch(v: &Value, f: impl FnOnce(&mut Value)) -> Value {
    let mut v = v.clone();
    f(&mut v);
    v
}

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len() as u64) as usize]
    }
}

/// A random carton of at most 6 creases: walls on some base edges (the south and north ones
/// sometimes inset so corner flaps fit inside the end walls), corner flaps at the ends of the
/// south and north walls, flaps on far edges, random fold angles (valley, mountain, 180°), and
/// sometimes a fixture.
fn random_carton(rng: &mut Rng) -> Carton {
    let t = 1.0 + rng.below(3) as f64;
    let (l, w) = (100.0 + rng.below(100) as f64, 60.0 + rng.below(80) as f64);
    let mut b =
        Builder { panels: vec![json!({ "id": "B", "outline": rect(0.0, 0.0, l, w) })], creases: Vec::new() };
    let angles = [90.0, 90.0, 90.0, 90.0, 90.0, 90.0, 180.0, 135.0, 60.0, -90.0, 170.0];
    let mut sides: Vec<u64> = (0..4).collect();
    for k in 0..4 {
        sides.swap(k, k + rng.below(4 - k as u64) as usize);
    }
    for side in sides {
        if b.creases.len() >= 6 || rng.below(5) == 0 {
            continue;
        }
        let h = 20.0 + rng.below(60) as f64;
        let e = if side % 2 == 0 && rng.below(4) != 0 { t + 1.0 } else { 0.0 };
        let a = rng.pick(&angles);
        match side {
            0 | 2 => {
                let (y0, y1, edge) = if side == 0 { (-h, 0.0, 0.0) } else { (w, w + h, w) };
                let wall = b.add("B", rect(e, y0, l - e, y1), json!([[e, edge], [l - e, edge]]), a);
                for (x, dir) in [(e, -1.0), (l - e, 1.0)] {
                    if b.creases.len() < 6 && rng.below(2) == 0 {
                        let f = (10.0 + rng.below(40) as f64).min(w / 3.0);
                        let (fy0, fy1) = (y0 + 1.0, y1 - 1.0);
                        let (fx0, fx1) = if dir < 0.0 { (x - f, x) } else { (x, x + f) };
                        b.add(
                            &wall,
                            rect(fx0, fy0, fx1, fy1),
                            json!([[x, fy0], [x, fy1]]),
                            rng.pick(&angles),
                        );
                    }
                }
                if b.creases.len() < 6 && rng.below(3) == 0 {
                    let (far, out) = if side == 0 { (y0, -1.0) } else { (y1, 1.0) };
                    let f = 10.0 + rng.below(50) as f64;
                    let (fy0, fy1) = if out < 0.0 { (far - f, far) } else { (far, far + f) };
                    b.add(
                        &wall,
                        rect(e, fy0, l - e, fy1),
                        json!([[e, far], [l - e, far]]),
                        rng.pick(&angles),
                    );
                }
            }
            _ => {
                let (x0, x1, edge) = if side == 1 { (l, l + h, l) } else { (-h, 0.0, 0.0) };
                let wall = b.add("B", rect(x0, 0.0, x1, w), json!([[edge, 0], [edge, w]]), a);
                if b.creases.len() < 6 && rng.below(3) == 0 {
                    let (far, out) = if side == 1 { (x1, 1.0) } else { (x0, -1.0) };
                    let f = 10.0 + rng.below(50) as f64;
                    let (fx0, fx1) = if out < 0.0 { (far - f, far) } else { (far, far + f) };
                    b.add(&wall, rect(fx0, 0.0, fx1, w), json!([[far, 0], [far, w]]), rng.pick(&angles));
                }
            }
        }
    }
    if b.creases.is_empty() {
        b.add("B", rect(0.0, -30.0, l, 0.0), json!([[0, 0], [l, 0]]), 90.0);
    }
    let mut spec = json!({ "format": "cartonfold/carton@1", "thickness": t, "base": "B", "panels": b.panels, "creases": b.creases });
    if rng.below(4) == 0 {
        let x = rng.below(l as u64) as f64;
        spec["cell"] = json!({ "fixtures": [{ "id": "post", "min": [x, -150.0, 0.0], "max": [x + 5.0, -145.0, 200.0] }] });
    }
    carton(spec)
}

struct Builder {
    panels: Vec<Value>,
    creases: Vec<Value>,
}

impl Builder {
    fn add(&mut self, parent: &str, outline: Value, line: Value, angle: f64) -> String {
        let id = format!("p{}", self.panels.len());
        self.panels.push(json!({ "id": id, "outline": outline }));
        self.creases.push(json!({ "id": format!("c{}", self.creases.len()), "parent": parent, "child": id, "line": line, "final": angle }));
        id
    }
}

/// Counts valid orders by trying all n! permutations, folding one crease at a time.
fn brute_force(c: &Carton) -> u64 {
    let creases: Vec<_> = c.folded_creases().collect();
    let mut checker = Checker::new(c, CheckOptions::default()).unwrap();
    let mut order: Vec<usize> = (0..creases.len()).collect();
    let mut count = 0;
    loop {
        let mut mask = 0u64;
        if order.iter().all(|&k| {
            let ok = checker.check_fold(mask, creases[k]).is_ok();
            mask |= creases[k].bit();
            ok
        }) {
            count += 1;
        }
        // Next permutation in lexicographic order.
        let Some(i) = (1..order.len()).rev().find(|&i| order[i - 1] < order[i]) else { break };
        let j = (i..order.len()).rev().find(|&j| order[j] > order[i - 1]).unwrap();
        order.swap(i - 1, j);
        order[i..].reverse();
    }
    count
}

#[test]
fn on_random_small_cartons_memo_tree_and_brute_force_counts_agree() {
    let mut rng = Rng(0x5eed_cafe_f00d_0001);
    let mut nonzero = 0;
    let mut partial = 0;
    for _ in 0..60 {
        let c = random_carton(&mut rng);
        let memo = plan(&c, &PlanOptions { top: 1000, ..PlanOptions::default() }).unwrap();
        let tree =
            plan(&c, &PlanOptions { top: 1000, mode: SearchMode::Tree, ..PlanOptions::default() }).unwrap();
        let brute = brute_force(&c);
        let n = c.folded_creases().count();
        let factorial: u64 = (1..=n as u64).product();
        assert_eq!(memo.count, Some(brute.to_string()), "memo vs brute force on {:?}", c.spec());
        assert_eq!(tree.count, memo.count);
        assert_eq!(tree.sequences, memo.sequences);
        assert_eq!(tree.blocked, memo.blocked);
        nonzero += usize::from(brute > 0);
        partial += usize::from(brute > 0 && brute < factorial);
    }
    // The generator exercises both outcomes: some orders blocked, some valid.
    assert!(nonzero >= 12 && partial >= 8, "{nonzero} with sequences, {partial} partly blocked");
}
#[test]
fn a_non_convex_panel_collides_with_every_piece() {
    // An L-shaped flap (two convex pieces) and a short flap both fold flat onto the base; they
    // meet only over the L's long arm, so neither order is valid.
    let spec = |with_short: bool| {
        let mut v = json!({
            "format": "cartonfold/carton@1", "name": "L", "thickness": 2, "base": "B",
            "panels": [
                { "id": "B", "outline": rect(0.0, 0.0, 200.0, 100.0) },
                { "id": "L", "outline": [[0, 0], [0, -100], [200, -100], [200, -50], [50, -50], [50, 0]] },
                { "id": "F", "outline": rect(100.0, 100.0, 200.0, 140.0) }
            ],
            "creases": [
                { "id": "l", "parent": "B", "child": "L", "line": [[0, 0], [50, 0]], "final": 180 },
                { "id": "f", "parent": "B", "child": "F", "line": [[100, 100], [200, 100]], "final": 180 }
            ]
        });
        if !with_short {
            v["panels"].as_array_mut().unwrap().pop();
            v["creases"].as_array_mut().unwrap().pop();
        }
        carton(v)
    };
    let c = spec(true);
    assert_eq!(c.panels()[1].pieces.len(), 2);
    let p = plan(&c, &PlanOptions::default()).unwrap();
    assert_eq!(p.count.as_deref(), Some("0"));
    assert_eq!(p.blocked.len(), 2, "{:?}", p.blocked);
    assert_eq!(plan(&spec(false), &PlanOptions::default()).unwrap().count.as_deref(), Some("1"));
    // Folded, the two overlap by the board's thickness, measured on the nominal shapes.
    let mut checker = Checker::new(&c, CheckOptions::default()).unwrap();
    let overlaps = checker.penetrations(&[180.0, 180.0]);
    assert_eq!(overlaps.len(), 1, "{overlaps:?}");
    let (a, b, depth) = overlaps[0];
    assert_eq!((a.index(), b), (1, Body::Panel(cartonfold::PanelId(2))));
    assert!((depth - 2.0).abs() < 1e-6, "{depth}");
    // The plan names them: no order can fold this design.
    let named: Vec<(&str, &str, f64)> =
        p.final_overlaps.iter().map(|o| (o.a.as_str(), o.b.as_str(), o.depth)).collect();
    assert_eq!(named, [("L", "F", 2.0)]);
}

mod cli;
mod corpus;
mod dieline;
/// The fuzzer's generator and round-trip checks, shared with `examples/fuzz`.
#[path = "../../examples/fuzz/gen.rs"]
mod gen;
mod gofa;
mod groups;
mod json;
mod mirrors;
mod modules;
mod motion;
mod relevance;
mod robustness;
mod roundtrip;
mod subtrees;
mod types;
