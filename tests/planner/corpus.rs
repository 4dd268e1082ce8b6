//! The shared corpus of dielines other tools wrote (`../shared/real-dielines/corpus/`): every file
//! imports and plans, or is refused for the right reason, as this table says. The files are read
//! where they lie, never copied; without the folder the test says so and passes.

use std::path::PathBuf;

use cartonfold::plan;
use cartonfold::ErrorCode as E;
use cartonfold::PlanOptions;
use cartonfold::DEFAULT_BUDGET;
use cartonfold::{Format, ImportOptions};
use serde_json::json;

/// What a file should give.
enum Expect {
    /// Imports to this many panels and creases; plans to `count` valid sequences (`None`: not
    /// planned here, the lattice is too large for a test).
    Plans { panels: usize, creases: usize, count: Option<&'static str> },
    /// Imports, and no sequence exists because the folded box itself has panels that overlap:
    /// the plan counts 0 and the final state has at least this many overlapping pairs.
    Overlaps { panels: usize, creases: usize, pairs: usize },
    /// Refused with this code and a message containing the text.
    Refused(E, &'static str),
}
use Expect::*;

/// (file, import options, expectation). Thickness is given for every real carton blank: the
/// pinits and open-dieline tuck-end and tray blanks are folding-carton board (0.5 mm), the
/// DXF2Diecut tray corrugated (3 mm); unit-square FOLD patterns are read as 200 mm sheets, the
/// Rabbit Ear hex boxes (drawn in px) at 0.5 mm per px.
fn table() -> Vec<(&'static str, serde_json::Value, Expect)> {
    let board = json!({"thickness": 0.5});
    let unit_square = json!({"scale": 200, "thickness": 0.5});
    vec![
        (
            "cf2/aspose_WineBottle_Die.cf2",
            json!({"thickness": 1}),
            Refused(E::Disconnected, "8 separate pieces"),
        ),
        (
            "cf2/dielinestudio_cf2-test-SAMPLE.cf2",
            json!({}),
            Refused(E::OpenOutline, "no closed cut contour"),
        ),
        (
            "cf2/dielinestudio_test-engine-mirror-after-rotation.cf2",
            json!({}),
            Refused(E::OpenOutline, "no closed cut contour: every cut ends free (this one at (0, 1))"),
        ),
        (
            "cf2/dielinestudio_test-engine-nested-mirror.cf2",
            json!({}),
            Refused(E::OpenOutline, "no closed cut contour"),
        ),
        (
            "cf2/dielinestudio_test-engine-subroutines-inches.cf2",
            json!({}),
            Refused(E::OpenOutline, "every cut ends free (this one at (25.4, 25.4))"),
        ),
        ("cf2/treeDiM_sample.cf2", json!({"thickness": 3}), Overlaps { panels: 13, creases: 12, pairs: 1 }),
        ("dxf/boxgen_box.dxf", json!({"layers": {"0": "cut"}}), Refused(E::Disconnected, "separate pieces")),
        ("dxf/danst0_box.dxf", json!({"layers": {"0": "cut"}}), Refused(E::Disconnected, "separate pieces")),
        (
            "dxf/davidingles_bandeja-120x80.dxf",
            json!({"thickness": 2}),
            Plans { panels: 5, creases: 4, count: Some("24") },
        ),
        ("dxf/opendieline_rte-default.dxf", board.clone(), Overlaps { panels: 13, creases: 12, pairs: 1 }),
        (
            "dxf/opendieline_synthetic-all-types.dxf",
            json!({}),
            Refused(E::OpenOutline, "no closed cut contour"),
        ),
        (
            "dxf/opendieline_telescope-base.dxf",
            json!({"thickness": 2}),
            Refused(E::OpenOutline, "too long or crooked"),
        ),
        (
            "dxf/opendieline_telescope-default.dxf",
            json!({"thickness": 2}),
            Refused(E::OpenOutline, "too long or crooked"),
        ),
        (
            "dxf/opendieline_telescope-lid.dxf",
            json!({"thickness": 2}),
            Refused(E::DanglingCrease, "outer contour"),
        ),
        (
            "dxf/opendieline_telescope-liner.dxf",
            json!({"thickness": 2}),
            Plans { panels: 5, creases: 4, count: Some("24") },
        ),
        ("dxf/pinits_becf-1010a.dxf", board.clone(), Overlaps { panels: 13, creases: 12, pairs: 1 }),
        ("dxf/pinits_becf-11d01.dxf", board.clone(), Overlaps { panels: 13, creases: 12, pairs: 1 }),
        ("dxf/pinits_becf-12001.dxf", board.clone(), Overlaps { panels: 13, creases: 12, pairs: 1 }),
        (
            "dxf/treeDiM_2429.dxf",
            json!({"thickness": 3, "layers": {"10": "cut", "20": "crease"}}),
            Overlaps { panels: 13, creases: 12, pairs: 1 },
        ),
        ("fold/edemaine_box.fold", json!({}), Refused(E::Unsupported, "not a folded form")),
        (
            "fold/edemaine_cube-cp.fold",
            unit_square.clone(),
            Plans { panels: 6, creases: 5, count: Some("120") },
        ),
        ("fold/edemaine_cube-folded.fold", json!({}), Refused(E::Unsupported, "not a folded form")),
        (
            "fold/edemaine_diagonal-cp.fold",
            unit_square.clone(),
            Plans { panels: 2, creases: 1, count: Some("1") },
        ),
        (
            "fold/edemaine_diagonal-folded.fold",
            unit_square.clone(),
            Refused(E::Unsupported, "the frame is a folded form"),
        ),
        ("fold/edemaine_squaretwist.fold", json!({}), Refused(E::Unsupported, "not a folded form")),
        (
            "fold/rabbitear_crane-cp.fold",
            unit_square.clone(),
            Refused(E::ClosedLoop, "closes the loop of panels"),
        ),
        (
            "fold/rabbitear_cube-octagon.fold",
            unit_square.clone(),
            Refused(E::ClosedLoop, "closes the loop of panels"),
        ),
        (
            "fold/rabbitear_hex-box-bad-tab.fold",
            json!({"scale": 0.5, "thickness": 0.5}),
            Plans { panels: 31, creases: 30, count: None },
        ),
        (
            "fold/rabbitear_hex-box-new.fold",
            json!({"scale": 0.5, "thickness": 0.5}),
            Plans { panels: 31, creases: 30, count: None },
        ),
        ("fold/rabbitear_panels-5.fold", unit_square.clone(), Refused(E::DanglingCrease, "outer contour")),
        (
            "fold/rabbitear_panels-zig-zag.fold",
            unit_square.clone(),
            Plans { panels: 5, creases: 4, count: Some("7") },
        ),
        (
            "fold/rabbitear_square-tube-with-overlap.fold",
            unit_square.clone(),
            Refused(E::ClosedLoop, "closes the loop of panels"),
        ),
        (
            "fold/rabbitear_strip-with-angle.fold",
            unit_square.clone(),
            Plans { panels: 6, creases: 5, count: Some("0") },
        ),
        ("fold/rabbitear_windmill.fold", unit_square, Refused(E::ClosedLoop, "closes the loop of panels")),
    ]
}

fn corpus() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/real-dielines/corpus");
    dir.is_dir().then_some(dir)
}

#[test]
fn every_corpus_file_imports_and_plans_or_is_refused_for_its_reason() {
    let Some(dir) = corpus() else {
        println!("skipped: ../shared/real-dielines/corpus is absent");
        return;
    };
    let rows = table();
    let files = ["cf2", "dxf", "fold"].iter().flat_map(|d| std::fs::read_dir(dir.join(d)).unwrap()).count();
    assert_eq!(files, rows.len(), "every corpus file has a row");
    let mut failures = Vec::new();
    for (file, options, expect) in rows {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        let format = Format::from_path(file).unwrap();
        let options: ImportOptions = cartonfold::from_json(&options.to_string()).unwrap();
        let result = cartonfold::import_dieline(&text, format, &options);
        let line = match (&expect, result) {
            (Refused(code, text), Err(e)) if e.code == *code && e.to_string().contains(text) => {
                format!("refused ({}): {e}", e.code.as_str())
            }
            (Plans { panels, creases, count }, Ok(imp))
                if imp.carton.panels().len() == *panels && imp.carton.creases().len() == *creases =>
            {
                match count {
                    None => format!("{panels} panels, {creases} creases (not planned here)"),
                    Some(want) => {
                        let p = plan(&imp.carton, &PlanOptions::default()).unwrap();
                        let got = p.count;
                        if got.as_deref() != Some(*want) {
                            failures.push(format!("{file}: plan count {got:?}, expected {want}"));
                        }
                        if *want != "0" && !p.final_overlaps.is_empty() {
                            failures.push(format!("{file}: a box that folds cannot overlap when folded"));
                        }
                        format!("{panels} panels, {creases} creases, {got:?} sequences")
                    }
                }
            }
            (Overlaps { panels, creases, pairs }, Ok(imp))
                if imp.carton.panels().len() == *panels && imp.carton.creases().len() == *creases =>
            {
                // The plan names the overlaps of the folded box; each is deeper than the
                // tolerance, and while there are any no order is valid.
                let ample = PlanOptions { budget: 40 * DEFAULT_BUDGET, ..PlanOptions::default() };
                let got = plan(&imp.carton, &ample).unwrap();
                let deep: Vec<_> = got.final_overlaps.iter().filter(|o| o.depth > 0.05).collect();
                if deep.len() < *pairs || deep.len() != got.final_overlaps.len() {
                    failures.push(format!("{file}: the folded box's overlaps: {:?}", got.final_overlaps));
                }
                if got.count.as_deref() != Some("0") {
                    failures.push(format!("{file}: plan count {:?}, expected 0", got.count));
                }
                let shown: Vec<String> =
                    deep.iter().map(|o| format!("{}–{} {:.2} mm", o.a, o.b, o.depth)).collect();
                format!(
                    "{panels} panels, {creases} creases, 0 sequences; folded, these overlap: {}",
                    shown.join(", ")
                )
            }
            (_, Ok(imp)) => {
                failures.push(format!(
                    "{file}: imported ({} panels, {} creases), not as expected",
                    imp.carton.panels().len(),
                    imp.carton.creases().len()
                ));
                continue;
            }
            (_, Err(e)) => {
                failures.push(format!("{file}: refused ({}): {e}", e.code.as_str()));
                continue;
            }
        };
        println!("{file}: {line}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
