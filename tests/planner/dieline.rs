//! Dielines in and out: round trips of every style through CF2, DXF and FOLD, hand-written
//! fixtures of each format, and bad files that must be refused by name.

use std::collections::BTreeMap;

use crate::gen::vertices;
use cartonfold::PlanOptions;
use cartonfold::DEFAULT_BUDGET;
use cartonfold::{plan, preset, presets, Carton, CartonSpec, PresetParams};
use cartonfold::{Criterion, ErrorCode};
use cartonfold::{Format, ImportOptions};
use glam::DVec2;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/dieline");

fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!("{FIXTURES}/{name}")).unwrap()
}

fn validated(spec: &CartonSpec) -> Carton {
    Carton::from_spec(spec.clone()).unwrap_or_else(|e| panic!("{e}"))
}

fn write(spec: &CartonSpec, format: Format) -> String {
    cartonfold::write_dieline(&validated(spec), format)
}

/// The imported panel and crease ids of each original one, matched by geometry.
fn match_ids(original: &Carton, imported: &Carton) -> (BTreeMap<String, String>, BTreeMap<String, String>) {
    crate::gen::match_ids(original, imported).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_style_round_trips_through_cf2_dxf_and_fold_to_the_same_carton_and_plan() {
    for info in presets() {
        let spec = preset(info.name, &PresetParams::default()).unwrap();
        let original = validated(&spec);
        // FEFCO 0427 spends about 1.1 × 10⁹ units, beyond the default budget.
        let ample = PlanOptions { budget: 40 * DEFAULT_BUDGET, ..PlanOptions::default() };
        let reference = plan(&original, &ample).unwrap();
        for format in [Format::Fold, Format::Cf2, Format::Dxf] {
            let text = write(&spec, format);
            let what = format!("{} via {format:?}", info.name);
            // First read as a user would (CF2 and DXF carry no angles), then with the base and the
            // angles the generator meant, named by the imported ids.
            let first = cartonfold::import_dieline(&text, format, &ImportOptions::default())
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            let (pmap, cmap) = match_ids(&original, &validated(first.carton.spec()));
            let options = ImportOptions {
                base: Some(pmap[&spec.base].clone()),
                angles: original.creases().iter().map(|c| (cmap[&c.id].clone(), c.final_angle)).collect(),
                thickness: Some(spec.thickness),
                ..ImportOptions::default()
            };
            let imported =
                validated(cartonfold::import_dieline(&text, format, &options).unwrap().carton.spec());
            assert!(first.warnings.iter().all(|w| !w.contains("waste")), "{what}: {:?}", first.warnings);

            // Same panels (outlines), creases (line, parent, child, angle) and so the same tree.
            assert_eq!(imported.panels().len(), original.panels().len(), "{what}");
            assert_eq!(imported.creases().len(), original.creases().len(), "{what}");
            assert_eq!(imported.base(), imported.panel_by_id(&pmap[&spec.base]).unwrap(), "{what}");
            for (i, p) in original.panels().iter().enumerate() {
                let j = imported.panel_by_id(&pmap[&p.id]).unwrap();
                assert_eq!(vertices(&original, i), vertices(&imported, j.index()), "{what}: panel {}", p.id);
            }
            for c in original.creases() {
                let d = &imported.creases()[imported.crease_by_id(&cmap[&c.id]).unwrap().index()];
                assert_eq!(
                    imported.panels()[d.parent.index()].id,
                    pmap[&original.panels()[c.parent.index()].id],
                    "{what}"
                );
                assert_eq!(
                    imported.panels()[d.child.index()].id,
                    pmap[&original.panels()[c.child.index()].id],
                    "{what}"
                );
                assert_eq!(d.final_angle, c.final_angle, "{what}: crease {}", c.id);
            }
            if format == Format::Fold {
                // FOLD keeps cartonfold's ids, thickness and base: nothing to map.
                assert!(pmap.iter().all(|(a, b)| a == b) && cmap.iter().all(|(a, b)| a == b), "{what}");
                assert_eq!(first.carton.spec().thickness, spec.thickness);
            }

            // The same plan: count, and the top sequence once named back.
            let got = plan(&imported, &ample).unwrap();
            assert_eq!(got.count, reference.count, "{what}");
            let back: BTreeMap<&str, &str> = cmap.iter().map(|(a, b)| (b.as_str(), a.as_str())).collect();
            let top: Vec<&str> = got.sequences[0].order.iter().map(|id| back[id.as_str()]).collect();
            // Sequences the ranking ties on its criteria (terms rounded to 1e-6), though their
            // float sums may differ in the last bits.
            let near = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(1.0);
            let rank_by = got.rank_by.clone();
            let tie = |a: &cartonfold::Metrics, b: &cartonfold::Metrics| {
                rank_by.iter().all(|c| {
                    let c = Criterion::parse(c).unwrap();
                    near(a.get(c).unwrap_or(0.0), b.get(c).unwrap_or(0.0))
                })
            };
            let same_cost =
                got.sequences.iter().take_while(|s| tie(&s.metrics, &got.sequences[0].metrics)).count();
            if same_cost == 1 || format == Format::Fold {
                assert_eq!(top, reference.sequences[0].order, "{what}");
            } else {
                // Ties are broken by crease id, so renamed creases may order tied sequences
                // differently: the reference's top must be among the imported plan's tied best.
                let tied: Vec<Vec<&str>> = got.sequences[..same_cost]
                    .iter()
                    .map(|s| s.order.iter().map(|id| back[id.as_str()]).collect())
                    .collect();
                assert!(tied.iter().any(|t| *t == reference.sequences[0].order), "{what}");
                assert!(tie(&got.sequences[0].metrics, &reference.sequences[0].metrics), "{what}");
            }
        }
    }
}

#[test]
fn the_cf2_fixture_with_a_sub_call_and_the_dxf_fixture_with_inserts_and_bulges_make_the_same_carton() {
    let cf2 = cartonfold::import_dieline(&fixture("two-flaps.cf2"), Format::Cf2, &ImportOptions::default())
        .unwrap();
    let dxf = cartonfold::import_dieline(&fixture("two-flaps.dxf"), Format::Dxf, &ImportOptions::default())
        .unwrap();
    for imported in [&cf2, &dxf] {
        let c = validated(imported.carton.spec());
        assert_eq!(c.panels().len(), 3);
        assert_eq!(c.creases().len(), 2);
        // The base is the largest panel: the 100 × 60 rectangle with its rounded left side, a
        // 90° arc of radius 42.4 mm split into 17 pieces (each 0.05 mm off the arc at most):
        // 16 inner points plus 4 corners.
        let base = &c.panels()[c.base().index()];
        assert_eq!(base.outline.len(), 20, "{:?}", base.outline);
        let min_x = base.outline.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
        // The middle piece straddles the leftmost point, at 180° ± 45°/17.
        let r = 1800f64.sqrt();
        assert!((min_x - (30.0 - r * (45f64 / 17.0).to_radians().cos())).abs() < 1e-6, "{min_x}");
        for w in base.outline.windows(2) {
            let mid = (w[0] + w[1]) * 0.5;
            if mid.x < 0.0 {
                let off = r - mid.distance(DVec2::new(30.0, 30.0));
                assert!(off > 0.0 && off <= 0.05, "{off}");
            }
        }
        for crease in c.creases() {
            assert_eq!(crease.parent, c.base());
            assert_eq!(crease.final_angle, 90.0);
            let ys = [crease.start.y, crease.end.y];
            assert!(ys == [0.0, 0.0] || ys == [60.0, 60.0], "{ys:?}");
            assert_eq!((crease.start.x - crease.end.x).abs(), 100.0);
        }
        let flap = &c.panels()[c.creases()[0].child.index()];
        assert_eq!(vertices(&c, c.creases()[0].child.index()).len(), 4, "{flap:?}");
        assert_eq!(plan(&c, &PlanOptions::default()).unwrap().count.as_deref(), Some("2"));
    }
    let (a, b) = (validated(cf2.carton.spec()), validated(dxf.carton.spec()));
    for i in 0..3 {
        assert_eq!(vertices(&a, i).len(), vertices(&b, i).len());
        for (p, q) in a.panels()[i].outline.iter().zip(&b.panels()[i].outline) {
            assert!(p.distance(*q) < 1e-6, "{p} {q}");
        }
    }
    // The DXF's TEXT on layer DIM is skipped silently; only the board thickness was guessed.
    assert_eq!(dxf.warnings.len(), 1, "{:?}", dxf.warnings);
    assert!(dxf.warnings[0].contains("no board thickness: planned with 2 mm"), "{:?}", dxf.warnings);
}

#[test]
fn cf2_units_and_line_type_maps_apply() {
    let mm = validated(
        cartonfold::import_dieline(&fixture("two-flaps.cf2"), Format::Cf2, &ImportOptions::default())
            .unwrap()
            .carton
            .spec(),
    );
    let inches = fixture("two-flaps.cf2").replace("\nUM\n", "\nUI\n");
    let c = validated(
        cartonfold::import_dieline(&inches, Format::Cf2, &ImportOptions::default()).unwrap().carton.spec(),
    );
    let ((lo, hi), (mlo, mhi)) = (c.extents(), mm.extents());
    assert!((lo - mlo * 25.4).length() < 1e-9 && (hi - mhi * 25.4).length() < 1e-9, "{lo} {hi}");
    // With line type 2 read as a cut, the flaps fall off: three separate regions, no crease.
    let options =
        ImportOptions { line_types: [("2".into(), cartonfold::Role::Cut)].into(), ..Default::default() };
    let e = cartonfold::import_dieline(&fixture("two-flaps.cf2"), Format::Cf2, &options).unwrap_err();
    assert_eq!(e.code, ErrorCode::Empty, "{e}");
}

#[test]
fn the_fold_fixture_reads_units_assignments_angles_flat_edges_and_face_names() {
    let imported =
        cartonfold::import_dieline(&fixture("square-tray.fold"), Format::Fold, &ImportOptions::default())
            .unwrap();
    let c = validated(imported.carton.spec());
    assert_eq!(c.thickness(), 1.5);
    // The F diagonal is no fold: the two base triangles are one panel, named by the first face.
    let ids: Vec<&str> = c.panels().iter().map(|p| p.id.as_str()).collect();
    assert_eq!(ids, ["base", "front-wall", "right-wall", "back-wall"]);
    assert_eq!(c.panels()[0].outline.len(), 4);
    let (lo, hi) = c.extents();
    assert_eq!((lo.x, lo.y, hi.x, hi.y), (0.0, -40.0, 140.0, 140.0), "cm → mm");
    let angle = |id: &str| c.creases()[c.crease_by_id(id).unwrap().index()].final_angle;
    assert_eq!((angle("front"), angle("right"), angle("back")), (120.0, 90.0, -90.0));
    // Drawn outside up: turned over, the mountain fold becomes a valley and vice versa.
    let flipped = cartonfold::import_dieline(
        &fixture("square-tray.fold"),
        Format::Fold,
        &ImportOptions { flip: true, ..Default::default() },
    )
    .unwrap();
    let f = validated(flipped.carton.spec());
    let angle = |id: &str| f.creases()[f.crease_by_id(id).unwrap().index()].final_angle;
    assert_eq!((angle("front"), angle("right"), angle("back")), (-120.0, -90.0, 90.0));
    assert_eq!(f.extents().1.x, 0.0);
}

#[test]
fn fold_frames_export_one_valid_frame_per_state() {
    let carton = validated(&preset("paper-tray", &PresetParams::default()).unwrap());
    let order: Vec<String> = ["1", "2", "5", "4", "6", "3", "7"].map(String::from).to_vec();
    let text = cartonfold::fold_frames(&carton, &order).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["file_spec"], 1.2);
    assert_eq!(v["file_classes"], serde_json::json!(["animation"]));
    assert_eq!(v["cartonfold:thickness"], 2.0);
    let frames = v["file_frames"].as_array().unwrap();
    assert_eq!(frames.len(), order.len() + 1, "S0 … S7");
    check_fold_rules(&v);
    let n = v["vertices_coords"].as_array().unwrap().len();
    for (k, f) in frames.iter().enumerate() {
        assert_eq!(f["frame_inherit"], true);
        assert_eq!(f["frame_parent"], 0);
        assert_eq!(f["vertices_coords"].as_array().unwrap().len(), n);
        assert_eq!(f["cartonfold:folded"].as_array().unwrap().len(), k);
        for key in f.as_object().unwrap().keys() {
            assert!(!key.starts_with("file_"), "frames cannot hold file_ fields: {key}");
        }
    }
    // The last frame: every crease at its final angle, the walls standing (some vertex high up).
    let last = &frames[order.len()];
    let angles: Vec<f64> =
        last["edges_foldAngle"].as_array().unwrap().iter().map(|a| a.as_f64().unwrap()).collect();
    assert!(angles.contains(&180.0) && angles.contains(&90.0));
    let top = last["vertices_coords"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p[2].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!((top - 141.0).abs() < 1.5, "{top}");
    // The crease pattern re-imports to the carton itself.
    let back = validated(
        cartonfold::import_dieline(&text, Format::Fold, &ImportOptions::default()).unwrap().carton.spec(),
    );
    assert_eq!(back.creases().len(), 7);
    assert_eq!(plan(&back, &PlanOptions::default()).unwrap().count.as_deref(), Some("2352"));
    // A bad order is refused by name.
    let e = cartonfold::fold_frames(&carton, &["1".to_owned(), "9".to_owned()]).unwrap_err();
    assert_eq!(e.path, "order[1]");
}

/// The FOLD 1.2 field rules this exporter must keep.
fn check_fold_rules(v: &serde_json::Value) {
    let obj = v.as_object().unwrap();
    for key in obj.keys() {
        let known = key.starts_with("file_")
            || key.starts_with("frame_")
            || key.starts_with("vertices_")
            || key.starts_with("edges_")
            || key.starts_with("faces_");
        assert!(known || key.contains(':'), "custom fields need a namespace: {key}");
    }
    let nv = v["vertices_coords"].as_array().unwrap().len();
    let edges = v["edges_vertices"].as_array().unwrap();
    assert_eq!(v["edges_assignment"].as_array().unwrap().len(), edges.len());
    assert_eq!(v["edges_foldAngle"].as_array().unwrap().len(), edges.len());
    for e in edges {
        let e = e.as_array().unwrap();
        assert_eq!(e.len(), 2);
        assert!(e.iter().all(|i| (i.as_u64().unwrap() as usize) < nv));
    }
    for a in v["edges_assignment"].as_array().unwrap() {
        assert!(["B", "M", "V", "F", "C"].contains(&a.as_str().unwrap()));
    }
    for a in v["edges_foldAngle"].as_array().unwrap() {
        assert!(a.as_f64().unwrap().abs() <= 180.0);
    }
    let coords: Vec<[f64; 2]> = v["vertices_coords"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect();
    for f in v["faces_vertices"].as_array().unwrap() {
        let f: Vec<usize> = f.as_array().unwrap().iter().map(|i| i.as_u64().unwrap() as usize).collect();
        let area2: f64 = (0..f.len())
            .map(|k| {
                let (p, q) = (coords[f[k]], coords[f[(k + 1) % f.len()]]);
                p[0] * q[1] - p[1] * q[0]
            })
            .sum();
        assert!(area2 > 0.0, "faces are counter-clockwise");
    }
}

/// A rectangle of cut lines as CF2 `L` records.
fn cf2_rect(x0: f64, y0: f64, x1: f64, y1: f64) -> String {
    format!("L,1,1,0,{x0},{y0},{x1},{y0}\nL,1,1,0,{x1},{y0},{x1},{y1}\nL,1,1,0,{x1},{y1},{x0},{y1}\nL,1,1,0,{x0},{y1},{x0},{y0}\n")
}

fn cf2(body: &str) -> String {
    format!("$BOF\nV2\nORDER\nMAIN,bad\nUM\n{body}END\n$EOF\n")
}

#[test]
fn bad_files_are_refused_naming_the_line_entity_or_panel() {
    let read =
        |text: &str, format| cartonfold::import_dieline(text, format, &ImportOptions::default()).unwrap_err();
    // Open outline: the base's left side is missing; the cut that stops is named by its line.
    let open = cf2("L,1,2,0,0,0,100,0\nL,1,1,0,100,0,100,60\nL,1,1,0,100,60,0,60\nL,1,1,0,0,0,0,-40\nL,1,1,0,0,-40,100,-40\nL,1,1,0,100,-40,100,0\n");
    let e = read(&open, Format::Cf2);
    assert_eq!(e.code, ErrorCode::OpenOutline, "{e}");
    assert_eq!(e.path, "line 8", "{e}");
    // A dangling crease: a score line that stops inside the base.
    let dangling = cf2(&(cf2_rect(0.0, 0.0, 100.0, 60.0) + "L,1,2,0,50,0,50,30\n"));
    let e = read(&dangling, Format::Cf2);
    assert_eq!(e.code, ErrorCode::DanglingCrease, "{e}");
    assert_eq!(e.path, "line 10", "{e}");
    // A closed loop: four panels round a point, each joined to both neighbours.
    let grid = cf2(&(cf2_rect(0.0, 0.0, 200.0, 200.0) + "L,1,2,0,100,0,100,200\nL,1,2,0,0,100,200,100\n"));
    let e = read(&grid, Format::Cf2);
    assert_eq!(e.code, ErrorCode::ClosedLoop, "{e}");
    assert!(e.message.contains("closes the loop of panels p1 – "), "{e}");
    assert!(e.path.starts_with("line "), "{e}");
    // A non-convex panel: an L-shaped base with one flap.
    let ell = cf2(
        "L,1,1,0,0,0,100,0\nL,1,1,0,100,0,100,50\nL,1,1,0,100,50,50,50\nL,1,1,0,50,50,50,100\n\
         L,1,1,0,50,100,0,100\nL,1,2,0,0,100,0,0\nL,1,1,0,0,0,-30,0\nL,1,1,0,-30,0,-30,100\nL,1,1,0,-30,100,0,100\n",
    );
    // It is one rigid body of two convex pieces, with one real crease: no rigid joints.
    let imported = cartonfold::import_dieline(&ell, Format::Cf2, &ImportOptions::default()).unwrap();
    let c = validated(imported.carton.spec());
    assert_eq!((c.panels().len(), c.creases().len()), (2, 1));
    let l = &c.panels()[c.panel_by_id("p1").unwrap().index()];
    assert_eq!((l.outline.len(), l.pieces.len()), (6, 2));
    assert!(
        imported
            .warnings
            .iter()
            .any(|w| w.contains("panel p1 is not convex (at (50, 50)") && w.contains("2 convex pieces")),
        "{:?}",
        imported.warnings
    );
    let p = plan(&c, &PlanOptions::default()).unwrap();
    assert_eq!((p.count.as_deref(), p.creases.as_slice()), (Some("1"), &["c1".to_owned()][..]));
    // A tray's front wall with a locking tab on its free edge: one panel, one crease.
    let tab = cf2("L,1,2,0,0,0,100,0\nL,1,1,0,100,0,100,60\nL,1,1,0,100,60,0,60\nL,1,1,0,0,60,0,0\n\
         L,1,1,0,0,0,0,-40\nL,1,1,0,0,-40,40,-40\nL,1,1,0,40,-40,45,-50\nL,1,1,0,45,-50,55,-50\n\
         L,1,1,0,55,-50,60,-40\nL,1,1,0,60,-40,100,-40\nL,1,1,0,100,-40,100,0\n");
    let c = validated(
        cartonfold::import_dieline(&tab, Format::Cf2, &ImportOptions::default()).unwrap().carton.spec(),
    );
    assert_eq!((c.panels().len(), c.creases().len()), (2, 1));
    assert_eq!(plan(&c, &PlanOptions::default()).unwrap().count.as_deref(), Some("1"));
    // A hand hole inside a panel is left out with a warning, the panel planned as solid; a second
    // piece beside the blank is refused.
    let flap = "L,1,2,0,0,0,100,0\nL,1,1,0,0,0,0,-40\nL,1,1,0,0,-40,100,-40\nL,1,1,0,100,-40,100,0\n";
    let base = "L,1,1,0,100,0,100,60\nL,1,1,0,100,60,0,60\nL,1,1,0,0,60,0,0\n";
    let holed = cf2(&format!("{base}{flap}{}", cf2_rect(40.0, 20.0, 60.0, 40.0)));
    let imported = cartonfold::import_dieline(&holed, Format::Cf2, &ImportOptions::default()).unwrap();
    assert_eq!(imported.carton.spec().panels.len(), 2);
    assert_eq!(imported.carton.spec().panels[0].outline.len(), 4, "the base is planned solid");
    assert!(
        imported.warnings.iter().any(|w| w.contains("(40, 20) (line 13) is a hole inside the blank")),
        "{:?}",
        imported.warnings
    );
    let beside = cf2(&format!("{base}{flap}{}", cf2_rect(200.0, 0.0, 260.0, 60.0)));
    let e = read(&beside, Format::Cf2);
    assert_eq!((e.code, e.path.as_str()), (ErrorCode::Disconnected, "line 13"), "{e}");
    // A SUB that calls itself, and one that is missing.
    let recursive = "$BOF\nMAIN,x\nUM\nC,s,0,0\nEND\nSUB,s\nC,s,1,1\nEND\n$EOF\n";
    let e = read(recursive, Format::Cf2);
    assert!(e.message.contains("calls itself"), "{e}");
    assert!(read("MAIN,x\nC,nope,0,0\nEND\n", Format::Cf2).message.contains("not defined"));
    // Calls that multiply (a thousand calls of a thousand calls of ...) are bounded, not run.
    let calls = |name: &str, to: &str| format!("SUB,{name}\n{}END\n", format!("C,{to},0,0\n").repeat(1000));
    let bomb = format!(
        "MAIN,x\nC,a,0,0\nEND\n{}{}{}SUB,d\nEND\n",
        calls("a", "b"),
        calls("b", "c"),
        calls("c", "d")
    );
    assert_eq!(read(&bomb, Format::Cf2).code, ErrorCode::TooMany);
    // So are lines that cross each other everywhere: a 400 × 400 grid of cuts.
    let grid: String = (0..400)
        .flat_map(|k| [format!("L,1,1,0,{k},-1,{k},400\n"), format!("L,1,1,0,-1,{k},400,{k}\n")])
        .collect();
    assert_eq!(read(&cf2(&grid), Format::Cf2).code, ErrorCode::TooMany);

    // DXF: the dangling crease is named by entity, handle and line.
    let dxf_text = fixture("two-flaps.dxf").replace(
        "10\n0.0\n20\n60.0\n30\n0.0\n11\n100.0\n21\n60.0",
        "10\n0.0\n20\n60.0\n30\n0.0\n11\n50.0\n21\n60.0",
    );
    let e = read(&dxf_text, Format::Dxf);
    assert_eq!(e.code, ErrorCode::DanglingCrease, "{e}");
    assert!(e.path.starts_with("LINE #4 (handle 2D, line "), "{e}");
    // An unreadable number in an INSERTed block is named inside the block.
    let e = read(&fixture("two-flaps.dxf").replacen("-40.0", "-4O", 1), Format::Dxf);
    assert_eq!(e.code, ErrorCode::Syntax);
    assert!(e.path.starts_with("LWPOLYLINE #1 of block FLAP (handle 1F"), "{e}");
    assert!(e.path.ends_with("inserted by INSERT #5 (handle 2E, line 183)"), "{e}");
    // A DXF whose layers mean nothing to the reader says which layers it saw.
    let e = read(&fixture("two-flaps.dxf").replace("Knife", "L1").replace("Crease lines", "L2"), Format::Dxf);
    assert_eq!(e.code, ErrorCode::Empty);
    assert!(e.message.contains("L1, L2"), "{e}");
    let mapped = ImportOptions {
        layers: [("l1".into(), cartonfold::Role::Cut), ("L2".into(), cartonfold::Role::Crease)].into(),
        ..Default::default()
    };
    let renamed = fixture("two-flaps.dxf").replace("Knife", "L1").replace("Crease lines", "L2");
    assert_eq!(
        cartonfold::import_dieline(&renamed, Format::Dxf, &mapped).unwrap().carton.spec().creases.len(),
        2
    );

    // FOLD: unknown assignment, a folded form, a missing field, bad JSON.
    let f = fixture("square-tray.fold");
    let e = read(&f.replacen("\"M\"", "\"X\"", 1), Format::Fold);
    assert_eq!((e.code, e.path.as_str()), (ErrorCode::UnknownRecord, "edges_assignment[2]"), "{e}");
    let e = read(&f.replacen("[0,0],[10,0]", "[0,0,5],[10,0]", 1), Format::Fold);
    assert_eq!((e.code, e.path.as_str()), (ErrorCode::Unsupported, "vertices_coords[0]"), "{e}");
    let e = read(&f.replacen("\"edges_assignment\"", "\"edges_nothing\"", 1), Format::Fold);
    assert_eq!(e.path, "edges_assignment", "{e}");
    assert_eq!(read("{\"vertices_coords\": [", Format::Fold).code, ErrorCode::Syntax);
    // Options: an unknown base and an angle for no crease.
    let opts = ImportOptions { base: Some("nope".into()), ..Default::default() };
    assert_eq!(cartonfold::import_dieline(&f, Format::Fold, &opts).unwrap_err().path, "options.base");
    let opts = ImportOptions { angles: [("nope".into(), 90.0)].into(), ..Default::default() };
    assert_eq!(cartonfold::import_dieline(&f, Format::Fold, &opts).unwrap_err().path, "options.angles.nope");
}

/// A small deterministic generator (xorshift).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// `text` with one random line deleted, duplicated, truncated or one number changed.
fn mutate(text: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let k = rng.below(lines.len());
    match rng.below(5) {
        0 => {
            lines.remove(k);
        }
        1 => {
            let l = lines[k].clone();
            lines.insert(k, l);
        }
        2 => {
            let cut = rng.below(lines[k].len() + 1);
            lines[k] = lines[k].chars().take(cut).collect();
        }
        3 => {
            let values = ["0", "-1", "1e308", "NaN", "1e-9", "99999", "x", "", "180", "2"];
            let v = values[rng.below(values.len())];
            let parts: Vec<&str> = lines[k].split(',').collect();
            let i = rng.below(parts.len());
            let mut parts: Vec<String> = parts.iter().map(|s| (*s).to_owned()).collect();
            parts[i] = v.to_owned();
            lines[k] = parts.join(",");
        }
        _ => {
            let other = rng.below(lines.len());
            lines.swap(k, other);
        }
    }
    lines.join("\n")
}

#[test]
fn random_mutations_of_dielines_never_panic() {
    let mut rng = Rng(0x5eed_cafe);
    let spec = preset("fefco-0427", &PresetParams::default()).unwrap();
    let sources = [
        (fixture("two-flaps.cf2"), Format::Cf2),
        (fixture("two-flaps.dxf"), Format::Dxf),
        (fixture("square-tray.fold"), Format::Fold),
        (cartonfold::write_cf2(&spec), Format::Cf2),
        (cartonfold::write_dxf(&spec), Format::Dxf),
    ];
    let (mut ok, mut refused) = (0, 0);
    for round in 0..1500 {
        let (text, format) = &sources[round % sources.len()];
        let mut t = text.clone();
        for _ in 0..=rng.below(3) {
            t = mutate(&t, &mut rng);
        }
        let options = ImportOptions { flip: round % 2 == 1, ..ImportOptions::default() };
        match cartonfold::import_dieline(&t, *format, &options) {
            Ok(imported) => {
                validated(imported.carton.spec());
                ok += 1;
            }
            Err(e) => {
                assert!(!e.message.is_empty());
                refused += 1;
            }
        }
    }
    assert!(ok > 50 && refused > 50, "{ok} imported, {refused} refused");
}

/// A base 100 × 60 with one 40 mm flap below it, as CF2 body records.
const BASE_AND_FLAP: &str = "L,1,1,0,100,0,100,60\nL,1,1,0,100,60,0,60\nL,1,1,0,0,60,0,0\n\
    L,1,2,0,0,0,100,0\nL,1,1,0,0,0,0,-40\nL,1,1,0,0,-40,100,-40\nL,1,1,0,100,-40,100,0\n";

fn import_ok(text: &str, format: Format, options: &ImportOptions) -> cartonfold::Imported {
    cartonfold::import_dieline(text, format, options).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn cf2_as_cad_tools_write_it_order_blocks_text_trailing_commas_crlf() {
    let plain = ImportOptions::default();
    // ORDER as a block (empty, with MAIN/SUB names, with free text), no $BOF/V2/$EOF, CRLF,
    // trailing commas, a text record with its string on the next line, an unknown record.
    for order in ["ORDER\nEND\n", "ORDER\nMAIN,box\nEND\n", "ORDER\n%1 : DXF2Diecut\nEND\n", "ORDER\n"] {
        let text = format!(
            "{order}MAIN, box\nUM\nLL,-1,-41,\nUR,101,61,\nSCALE,1,1,\n{BASE_AND_FLAP}T,10,1,0,50,30,0,5,40\nLID\nX,1,2\nEND\n"
        )
        .replace('\n', "\r\n");
        let imported = import_ok(&text, Format::Cf2, &plain);
        assert_eq!(imported.carton.spec().panels.len(), 2, "{order:?}");
        assert_eq!(imported.carton.spec().name, "box");
        let skipped =
            imported.warnings.iter().find(|w| w.contains("records that draw no board skipped")).unwrap();
        assert!(skipped.contains("(text)") && skipped.contains("(\"X\")"), "{skipped}");
    }
    // The writer's files are read by the same reader: ORDER closed by END like the others.
    let spec = preset("tray", &PresetParams::default()).unwrap();
    let text = write(&spec, Format::Cf2);
    assert!(text.starts_with("$BOF\nV2\nORDER\nEND\nMAIN,"), "{text}");
    assert_eq!(import_ok(&text, Format::Cf2, &plain).carton.spec().creases.len(), spec.creases.len());
}

#[test]
fn dxf_as_cad_tools_write_it_polylines_units_and_layer_words() {
    let header = |units: &str| format!("0\nSECTION\n2\nHEADER\n9\n$ACADVER\n1\nAC1009\n{units}0\nENDSEC\n");
    // Three sides of the base as one open old-style POLYLINE, a hand hole inside it as a closed
    // two-vertex POLYLINE whose bulges make it a circle; the flap's crease on a HALFCUT layer,
    // the flap on "Cut lines", the base's fourth side being the crease.
    let vertex = |x: f64, y: f64, bulge: f64| format!("0\nVERTEX\n8\nCUT\n10\n{x}\n20\n{y}\n42\n{bulge}\n");
    let polyline = format!(
        "0\nPOLYLINE\n8\nCUT\n66\n1\n70\n0\n{}{}{}{}0\nSEQEND\n0\nPOLYLINE\n8\nCUT\n66\n1\n70\n1\n{}{}0\nSEQEND\n",
        vertex(4.0, 0.0, 0.0),
        vertex(4.0, 2.4, 0.0),
        vertex(0.0, 2.4, 0.0),
        vertex(0.0, 0.0, 0.0),
        vertex(1.5, 1.2, 1.0),
        vertex(2.5, 1.2, 1.0),
    );
    let line = |layer: &str, a: [f64; 2], b: [f64; 2]| {
        format!("0\nLINE\n8\n{layer}\n10\n{}\n20\n{}\n11\n{}\n21\n{}\n", a[0], a[1], b[0], b[1])
    };
    let entities = format!(
        "0\nSECTION\n2\nENTITIES\n{polyline}{}{}{}{}0\nENDSEC\n0\nEOF\n",
        line("HALFCUT", [0.0, 0.0], [4.0, 0.0]),
        line("Cut lines", [0.0, 0.0], [0.0, -1.6]),
        line("Cut lines", [0.0, -1.6], [4.0, -1.6]),
        line("Cut lines", [4.0, -1.6], [4.0, 0.0]),
    );
    // Inches, named in the HEADER section's own groups: 4 in = 101.6 mm.
    let inch = format!("{}{entities}", header("9\n$INSUNITS\n70\n1\n"));
    let imported = import_ok(&inch, Format::Dxf, &ImportOptions::default());
    let c = &imported.carton;
    assert_eq!((c.panels().len(), c.creases().len()), (2, 1), "{:?}", imported.warnings);
    let (lo, hi) = c.extents();
    assert!((hi.x - lo.x - 101.6).abs() < 1e-9, "{lo} {hi}");
    assert!(
        imported.warnings.iter().any(|w| w.contains("is a hole inside the blank")),
        "{:?}",
        imported.warnings
    );
    assert_eq!(plan(c, &PlanOptions::default()).unwrap().count.as_deref(), Some("1"));
    // Unitless and R12 files are read as mm, and say so; an unknown code is refused.
    for units in ["9\n$INSUNITS\n70\n0\n", ""] {
        let imported =
            import_ok(&format!("{}{entities}", header(units)), Format::Dxf, &ImportOptions::default());
        assert!(imported.warnings.iter().any(|w| w.contains("read as mm")), "{:?}", imported.warnings);
        assert!((imported.carton.extents().1.x - 4.0).abs() < 1e-9);
    }
    let e = cartonfold::import_dieline(
        &format!("{}{entities}", header("9\n$INSUNITS\n70\n3\n")),
        Format::Dxf,
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e.code, ErrorCode::Unit, "{e}");
    // Layer roles by whole words.
    use cartonfold::{layer_role, Role};
    for (layer, role) in [
        ("HALFCUT", Some(Role::Crease)),
        ("half-cut", Some(Role::Crease)),
        ("PARTIAL", Some(Role::Crease)),
        ("BEND", Some(Role::Crease)),
        ("Crease lines", Some(Role::Crease)),
        ("SCORING", Some(Role::Crease)),
        ("CUTTING", Some(Role::Cut)),
        ("Cut", Some(Role::Cut)),
        ("PERF", Some(Role::Ignore)),
        ("DIMENSIONS", Some(Role::Ignore)),
        ("SHORTCUTS", None),
        ("10", None),
    ] {
        assert_eq!(layer_role(layer), role, "{layer}");
    }
}

#[test]
fn slits_relief_cuts_and_short_creases_are_manufacturing_details_not_structure() {
    // A slit inside the base, a relief cut running in from the flap's edge, and a crease that
    // stops 1 mm short of the outline: two panels, one crease, each detail named.
    let body = format!("{BASE_AND_FLAP}L,1,1,0,30,20,60,20\nL,1,1,0,100,-20,94,-20\n")
        .replace("L,1,2,0,0,0,100,0", "L,1,2,0,1,0,100,0");
    let imported = import_ok(&cf2(&body), Format::Cf2, &ImportOptions::default());
    let c = &imported.carton;
    assert_eq!((c.panels().len(), c.creases().len()), (2, 1), "{:?}", imported.warnings);
    let w = imported.warnings.join("\n");
    assert!(w.contains(", 20) (30.0 mm of cut): a slit, relief cut or notch"), "{w}");
    assert!(w.contains("ends free at (94, -20) (6.0 mm of cut)"), "{w}");
    assert!(w.contains("stops 1.00 mm short of the line at (0, 0): extended to it"), "{w}");
    assert_eq!(plan(c, &PlanOptions::default()).unwrap().count.as_deref(), Some("1"));
    // A long crooked loose chain is an open outline, not a slit.
    let open = cf2("L,1,2,0,0,0,100,0\nL,1,1,0,100,0,100,60\nL,1,1,0,100,60,0,60\nL,1,1,0,0,0,0,-40\nL,1,1,0,0,-40,100,-40\nL,1,1,0,100,-40,100,0\n");
    let e = cartonfold::import_dieline(&open, Format::Cf2, &ImportOptions::default()).unwrap_err();
    assert_eq!(e.code, ErrorCode::OpenOutline, "{e}");
    assert!(e.message.contains("too long or crooked for a slit"), "{e}");
}

#[test]
fn an_offset_crease_keeps_its_place_unless_asked_to_move() {
    // A slotted-case flap: its crease 0.5 mm below the body's edge, between 2 mm slot ends.
    let body =
        "L,1,1,0,0,0,2,0\nL,1,1,0,98,0,100,0\nL,1,1,0,100,0,100,60\nL,1,1,0,100,60,0,60\nL,1,1,0,0,60,0,0\n\
        L,1,1,0,2,0,2,-40\nL,1,1,0,98,0,98,-40\nL,1,1,0,2,-40,98,-40\nL,1,2,0,2,-0.5,98,-0.5\n";
    let kept = import_ok(&cf2(body), Format::Cf2, &ImportOptions::default());
    let c = &kept.carton;
    let base = &c.panels()[c.base().index()];
    assert_eq!(base.pieces.len(), 2, "the body with its 0.5 mm step is one rigid body: {:?}", base.outline);
    assert_eq!(c.creases()[0].start.y, -0.5);
    let moved = ImportOptions { snap_offset_creases: true, ..ImportOptions::default() };
    let snapped = import_ok(&cf2(body), Format::Cf2, &moved);
    let c = &snapped.carton;
    assert_eq!(c.panels()[c.base().index()].pieces.len(), 1);
    assert_eq!(c.creases()[0].start.y, 0.0);
    assert!(
        snapped.warnings.iter().any(|w| w.contains("sits 0.50 mm off the panel edge")),
        "{:?}",
        snapped.warnings
    );
}

#[test]
fn units_and_board_are_explicit() {
    // FOLD without frame_unit: a unit or a scale is needed.
    let square = r#"{"vertices_coords": [[0,0],[1,0],[1,1],[0,1],[0,2],[1,2]],
        "edges_vertices": [[0,1],[1,2],[2,3],[3,0],[2,5],[5,4],[4,3]],
        "edges_assignment": ["B","B","V","B","B","B","B"]}"#;
    let e = cartonfold::import_dieline(square, Format::Fold, &ImportOptions::default()).unwrap_err();
    assert_eq!((e.code, e.path.as_str()), (ErrorCode::Unit, "options.unit"), "{e}");
    let scaled =
        import_ok(square, Format::Fold, &ImportOptions { scale: Some(150.0), ..ImportOptions::default() });
    assert_eq!(scaled.carton.extents().1, DVec2::new(150.0, 300.0));
    let inches = import_ok(
        square,
        Format::Fold,
        &ImportOptions { unit: Some("in".into()), ..ImportOptions::default() },
    );
    assert_eq!(inches.carton.extents().1.x, 25.4);
    // No board thickness in the file: the default is used and said; given, it is silent.
    assert!(scaled.warnings.iter().any(|w| w.contains("no board thickness: planned with 2 mm")));
    let given = import_ok(
        square,
        Format::Fold,
        &ImportOptions { scale: Some(150.0), thickness: Some(0.5), ..ImportOptions::default() },
    );
    assert_eq!(given.carton.thickness(), 0.5);
    assert!(given.warnings.is_empty(), "{:?}", given.warnings);
    let both = ImportOptions { scale: Some(1.0), unit: Some("mm".into()), ..ImportOptions::default() };
    assert_eq!(cartonfold::import_dieline(square, Format::Fold, &both).unwrap_err().path, "options.scale");
}

#[test]
fn a_knife_bridge_drawn_as_a_gap_in_the_cut_is_closed() {
    // The flap's bottom edge broken by a 0.8 mm gap.
    let body = BASE_AND_FLAP
        .replace("L,1,1,0,0,-40,100,-40\n", "L,1,1,0,0,-40,49.6,-40\nL,1,1,0,50.4,-40,100,-40\n");
    let imported = import_ok(&cf2(&body), Format::Cf2, &ImportOptions::default());
    assert_eq!(imported.carton.spec().panels.len(), 2);
    assert!(
        imported.warnings.iter().any(|w| w.contains("a 0.80 mm gap in the cut at")),
        "{:?}",
        imported.warnings
    );
    // Wider than creaseOffset, it is an open outline.
    let wide =
        BASE_AND_FLAP.replace("L,1,1,0,0,-40,100,-40\n", "L,1,1,0,0,-40,45,-40\nL,1,1,0,55,-40,100,-40\n");
    let e = cartonfold::import_dieline(&cf2(&wide), Format::Cf2, &ImportOptions::default()).unwrap_err();
    assert_eq!(e.code, ErrorCode::OpenOutline, "{e}");
}
