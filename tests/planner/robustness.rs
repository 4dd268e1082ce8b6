//! The reproducers of `../shared/robustness/` (inputs that once hung the planner, exhausted its
//! memory or trapped the wasm module): each now ends in a clear error, within a bound that holds
//! before the work. Bounds are asserted in counted work units, never in seconds.

use std::path::PathBuf;

use cartonfold::ErrorCode;
use cartonfold::{plan, plan_with_progress, preset, Carton, PresetParams, SearchMode};
use cartonfold::{Format, ImportOptions, MAX_NEAR_PAIRS};
use cartonfold::{PlanOptions, PlanOptionsSpec};
use cartonfold::{DEFAULT_BUDGET, TICK};

fn shared(name: &str) -> Option<String> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/robustness").join(name);
    match std::fs::read_to_string(&path) {
        Ok(text) => Some(text),
        Err(_) => {
            println!("skipped: ../shared/robustness/{name} is absent");
            None
        }
    }
}

fn options() -> ImportOptions {
    ImportOptions { thickness: Some(1.0), unit: Some("mm".to_owned()), ..ImportOptions::default() }
}

#[test]
fn d1_thousands_of_coincident_lines_are_read_once_and_refused_for_what_is_left() {
    for (name, format) in [
        ("d1-coincident-lines-nested.cf2", Format::Cf2),
        ("d1-coincident-lines-flat-19990.cf2", Format::Cf2),
        ("d1-coincident-lines-19990.dxf", Format::Dxf),
        ("d1-coincident-edges-19990.fold", Format::Fold),
    ] {
        let Some(text) = shared(name) else { continue };
        let e = cartonfold::import_dieline(&text, format, &options()).unwrap_err();
        // One line is left once the repeats are read once: no closed outline.
        assert_eq!(e.code, ErrorCode::OpenOutline, "{name}: {e}");
    }
}

#[test]
fn lines_overlapping_in_millions_of_pairs_are_refused_before_they_are_collected() {
    // 19,990 collinear cuts, each shifted 10 µm along the last: no two repeat, all overlap.
    let mut text = String::from("$BOF\nV2\nORDER\nMAIN,shifted\nUM\n");
    for i in 0..19_990 {
        let d = f64::from(i) * 1e-5;
        text += &format!("L,1,1,0,0,{d:.5},100,{:.5}\n", 100.0 + d);
    }
    text += "END\n$EOF\n";
    let e = cartonfold::import_dieline(&text, Format::Cf2, &options()).unwrap_err();
    assert_eq!(e.code, ErrorCode::TooMany, "{e}");
    assert!(e.message.contains(&MAX_NEAR_PAIRS.to_string()), "{e}");
}

#[test]
fn d2_ignored_items_count_against_the_expansion_bound() {
    for (name, format) in
        [("d2-ignored-lines-x1000.cf2", Format::Cf2), ("d2-ignored-entities-x1000.dxf", Format::Dxf)]
    {
        let Some(text) = shared(name) else { continue };
        let e = cartonfold::import_dieline(&text, format, &options()).unwrap_err();
        assert_eq!(e.code, ErrorCode::TooMany, "{name}: {e}");
        assert!(e.message.contains("ignored ones included"), "{name}: {e}");
    }
}

#[test]
fn d3_a_thousand_vertex_flap_stops_at_the_budget_reporting_progress_at_a_fixed_rate_of_work() {
    let Some(text) = shared("d3-outline-1003-vertices.json") else { return };
    let carton = Carton::from_json(&text).unwrap();
    let e = plan(&carton, &PlanOptions::default()).unwrap_err();
    assert_eq!(e.path, "options.budget", "{e}");

    // Progress comes every TICK units wherever the work is (here inside separation tests of the
    // 1,003-vertex prism), so a cancel is seen within a tick of work.
    let small = PlanOptions { budget: 40 * TICK, ..PlanOptions::default() };
    let mut seen = Vec::new();
    let over = plan_with_progress(&carton, &small, &mut |p| {
        seen.push(p.work);
        true
    })
    .unwrap_err();
    assert_eq!(over.path, "options.budget");
    assert!(seen.len() >= 35, "{} progress calls in {} units", seen.len(), 40 * TICK);
    let largest_gap = seen.windows(2).map(|w| w[1] - w[0]).max().unwrap();
    assert!(largest_gap < 2 * TICK, "{largest_gap} units between two progress calls");

    let mut calls = 0;
    let cancelled = plan_with_progress(&carton, &PlanOptions::default(), &mut |_| {
        calls += 1;
        calls < 3
    })
    .unwrap();
    assert!(cancelled.cancelled && cancelled.count.is_none());
    assert!(cancelled.stats.work < 4 * TICK, "cancelled after {} units", cancelled.stats.work);
}

#[test]
fn d6_the_tree_search_honours_max_states_and_the_budget() {
    let Some(text) = shared("d6-comb64.json") else { return };
    let carton = Carton::from_json(&text).unwrap();
    let tree = PlanOptions {
        mode: SearchMode::Tree,
        top: 1,
        max_sequences: 1,
        max_states: 1,
        ..PlanOptions::default()
    };
    assert_eq!(plan(&carton, &tree).unwrap_err().path, "options.maxStates");
    let tree = PlanOptions { max_states: cartonfold::MAX_STATES, ..tree };
    assert_eq!(plan(&carton, &tree).unwrap_err().path, "options.budget");
    // 2⁶⁴ folded sets cannot be visited, but the bounded best-first search still answers; the
    // 64 independent flaps count 64! group by group (without the groups, the count is unknown).
    let memo = PlanOptions { top: 1, ..PlanOptions::default() };
    let best = plan(&carton, &memo).unwrap();
    assert_eq!((best.count.map(|c| c.len()), best.sequences.len()), (Some(90), 1));
    let best = plan(&carton, &PlanOptions { groups: false, ..memo }).unwrap();
    assert_eq!((best.count, best.sequences.len()), (None, 1));
    assert!(best.count_unknown.is_some_and(|w| w.contains("maxStates")));
}

#[test]
fn d7_a_sampled_check_too_fine_for_its_sweeps_is_refused_before_any_sample() {
    let carton = Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let spec = PlanOptionsSpec {
        check: Some("sampled".to_owned()),
        tolerance_angle: Some(0.001),
        ..PlanOptionsSpec::default()
    };
    let e = plan(&carton, &spec.to_options().unwrap()).unwrap_err();
    assert_eq!(e.path, "options.toleranceAngle", "{e}");
    assert!(e.message.contains("180000 samples"), "{e}");
    // 0.1° (1,800 samples per 180° sweep) is within the bound and plans as the 1° check does.
    let fine = PlanOptionsSpec { tolerance_angle: Some(0.1), budget: Some(4 * DEFAULT_BUDGET), ..spec };
    assert_eq!(plan(&carton, &fine.to_options().unwrap()).unwrap().count.as_deref(), Some("2352"));
}

#[test]
fn a_contact_tolerance_below_a_nanometre_and_a_budget_beyond_2_53_are_refused() {
    let carton = Carton::from_spec(preset("paper-tray", &PresetParams::default()).unwrap()).unwrap();
    let at = |tol: f64| {
        let spec = PlanOptionsSpec { contact_tolerance: Some(tol), ..PlanOptionsSpec::default() };
        plan(&carton, &spec.to_options().unwrap())
    };
    assert_eq!(at(1e-300).unwrap_err().path, "options.contactTolerance");
    let huge = PlanOptionsSpec { budget: Some(u64::MAX), ..PlanOptionsSpec::default() };
    assert_eq!(huge.to_options().unwrap_err().path, "options.budget");
    assert_eq!(at(1e-6).unwrap().count.as_deref(), Some("2352"));
}
