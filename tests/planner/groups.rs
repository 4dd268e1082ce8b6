//! Independent groups: a fold's verdict never depends on another group's state, and a carton
//! counted group by group gets the plan the whole lattice gives.

use cartonfold::groups;
use cartonfold::PlanOptions;
use cartonfold::{plan, preset, Carton, CartonSpec, CreaseId, PresetParams};
use cartonfold::{CheckOptions, Checker};
use cartonfold::{CreaseSpec, PanelSpec, CARTON_FORMAT};

use crate::gen::{random_carton, Rng};

/// A base strip with two to four modules along its front edge, some close enough to meet:
/// each a chain of two or three flaps (each narrower than the last, folded ±90° or ±180°), the
/// kind of part a display or a multi-compartment tray repeats.
fn modules(rng: &mut Rng) -> CartonSpec {
    let k = 2 + rng.below(3);
    let mut x = 10.0;
    let mut spans = Vec::new();
    for _ in 0..k {
        let w: f64 = rng.range(30.0, 90.0).round();
        spans.push((x, x + w));
        x += w + rng.range(2.0, 120.0).round();
    }
    let length = x + 10.0;
    let mut panels = vec![PanelSpec {
        id: "base".into(),
        outline: vec![[0.0, 0.0], [length, 0.0], [length, 60.0], [0.0, 60.0]],
    }];
    let mut creases = Vec::new();
    for (m, &(x0, x1)) in spans.iter().enumerate() {
        let (mut a, mut b, mut y, mut parent) = (x0, x1, 0.0, "base".to_owned());
        for level in 0..2 + rng.below(2) {
            let depth = rng.range(15.0, 70.0).round();
            let inset = ((b - a) * rng.range(0.0, 0.2)).round();
            let id = format!("m{m}p{level}");
            let (y1, a1, b1) = (y - depth, a + inset, b - inset);
            panels.push(PanelSpec { id: id.clone(), outline: vec![[a, y], [a1, y1], [b1, y1], [b, y]] });
            creases.push(CreaseSpec {
                id: format!("m{m}c{level}"),
                parent: parent.clone(),
                child: id.clone(),
                line: [[a, y], [b, y]],
                initial: 0.0,
                final_angle: *rng.pick(&[90.0, -90.0, 180.0, -180.0, 90.0]),
            });
            (a, b, y, parent) = (a1, b1, y1, id);
        }
    }
    CartonSpec {
        format: CARTON_FORMAT.to_owned(),
        name: format!("modules {}", rng.below(1 << 20)),
        thickness: *rng.pick(&[0.5, 1.0, 2.0]),
        base: "base".into(),
        panels,
        creases,
        cell: None,
    }
}

/// Random cartons that split into more than one group.
fn split_cartons(rng: &mut Rng, wanted: usize) -> Vec<(Carton, Vec<u64>)> {
    let mut out = Vec::new();
    for i in 0..20_000 {
        // Half the fuzzer's random cartons (those that split have few creases), half modules.
        let spec = if i % 2 == 0 { random_carton(rng, 9) } else { modules(rng) };
        let carton = Carton::from_spec(spec).unwrap();
        let g = groups(&carton, carton.full_mask());
        if g.len() > 1 {
            out.push((carton, g));
            if out.len() == wanted {
                break;
            }
        }
    }
    out
}

#[test]
fn the_groups_partition_the_folded_creases_and_the_presets_are_one_group() {
    for name in [
        "paper-tray",
        "tray",
        "lidded-tray",
        "fefco-0201",
        "fefco-0427",
        "square-box",
        "hex-box",
        "octagon-box",
    ] {
        let carton = Carton::from_spec(preset(name, &PresetParams::default()).unwrap()).unwrap();
        assert_eq!(groups(&carton, carton.full_mask()), vec![carton.full_mask()], "{name}");
    }
    let shelves = Carton::from_spec(preset("shelf-display", &PresetParams::default()).unwrap()).unwrap();
    let g = groups(&shelves, shelves.full_mask());
    assert_eq!(g.iter().map(|m| m.count_ones()).collect::<Vec<_>>(), vec![4; 8]);
    // The corpus's hex box: every wall's region meets its neighbours', so it is one group.
    match std::fs::read_to_string("../shared/real-dielines/corpus/fold/rabbitear_hex-box-new.fold") {
        Ok(text) => {
            use cartonfold::{Format, ImportOptions};
            let options =
                ImportOptions { scale: Some(0.5), thickness: Some(0.5), ..ImportOptions::default() };
            let hex = cartonfold::import_dieline(&text, Format::Fold, &options).unwrap().carton;
            assert_eq!(groups(&hex, hex.full_mask()).len(), 1);
        }
        Err(_) => eprintln!("skipped: ../shared is not here (the corpus hex box)"),
    }
    let mut rng = Rng::new(0x6709_05e5_0000_0001);
    for (carton, g) in split_cartons(&mut rng, 30) {
        assert_eq!(g.iter().fold(0, |m, x| m | x), carton.full_mask());
        for (i, a) in g.iter().enumerate() {
            assert!(g[i + 1..].iter().all(|b| a & b == 0));
        }
    }
}

/// Folding a crease of one group gives the same verdict whatever the other groups' states.
#[test]
fn a_folds_verdict_ignores_the_other_groups() {
    let mut rng = Rng::new(0x6709_05e5_0000_0002);
    let cartons = split_cartons(&mut rng, 40);
    assert!(cartons.len() >= 20, "only {} split cartons", cartons.len());
    let mut compared = 0;
    for (carton, g) in &cartons {
        let mut checker = Checker::new(carton, CheckOptions::default()).unwrap();
        let active: Vec<CreaseId> = carton.folded_creases().collect();
        for _ in 0..30 {
            let mask = active.iter().filter(|_| rng.chance(0.5)).fold(0, |m, c| m | c.bit());
            for &c in &active {
                if mask & c.bit() != 0 {
                    continue;
                }
                let own = *g.iter().find(|&&m| m & c.bit() != 0).unwrap();
                let alone = checker.check_fold(mask & own, c);
                assert_eq!(
                    checker.check_fold(mask, c),
                    alone,
                    "{}: {} from {mask:#x}",
                    carton.name(),
                    c.index()
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 1000, "{compared}");
}

/// Counted group by group or whole (groups off): the same count, ranked list and blocked
/// report.
#[test]
fn counting_group_by_group_gives_the_whole_lattices_plan() {
    let mut rng = Rng::new(0x6709_05e5_0000_0003);
    let (mut grouped, mut with_blocked) = (0, 0);
    for (carton, _) in split_cartons(&mut rng, 40) {
        for top in [1, 30] {
            let whole = plan(&carton, &PlanOptions { top, groups: false, ..PlanOptions::default() }).unwrap();
            let split = plan(&carton, &PlanOptions { top, ..PlanOptions::default() }).unwrap();
            assert_eq!(split.count, whole.count, "{}", carton.name());
            assert_eq!(split.sequences, whole.sequences, "{}", carton.name());
            assert_eq!(split.blocked, whole.blocked, "{}", carton.name());
            assert_eq!(split.complete, whole.complete, "{}", carton.name());
            grouped += usize::from(split.stats != whole.stats);
            with_blocked += usize::from(!whole.blocked.is_empty());
        }
    }
    assert!(grouped >= 20, "only {grouped} plans went through the groups");
    assert!(with_blocked >= 10, "only {with_blocked} plans had blocked folds to compare");
}

/// The 64 independent flaps of robustness D6 (2^64 folded sets): 64! sequences, exactly.
#[test]
fn the_comb_of_64_flaps_counts_64_factorial() {
    let Ok(text) = std::fs::read_to_string("../shared/robustness/d6-comb64.json") else {
        eprintln!("skipped: ../shared is not here (robustness D6)");
        return;
    };
    let carton = Carton::from_json(&text).unwrap();
    assert_eq!(groups(&carton, carton.full_mask()).len(), 64);
    let p = plan(&carton, &PlanOptions { top: 3, ..PlanOptions::default() }).unwrap();
    let factorial = (2..=64u64).fold(cartonfold::Count::one(), |f, k| f.times(k));
    assert_eq!(p.count, Some(factorial.to_string()));
    assert_eq!(p.sequences.len(), 3);
    assert!(p.blocked.is_empty());
    // Without the groups, the 2^64 sets are not counted.
    let off = plan(&carton, &PlanOptions { top: 3, groups: false, ..PlanOptions::default() }).unwrap();
    assert!(off.count.is_none() && off.count_unknown.is_some());
    assert_eq!(off.sequences, p.sequences);
}

/// A folded carton with bodies inside each other has no valid sequence: every random carton
/// whose whole lattice can be counted and whose folded state overlaps counts 0, and one too
/// large to count (or not counted) says 0 at once instead of searching its lattice.
#[test]
fn an_overlapping_folded_carton_counts_zero_without_a_search() {
    let mut rng = Rng::new(0x6709_05e5_0000_0004);
    let mut overlapping = 0;
    for i in 0..300 {
        let spec = if i % 2 == 0 { random_carton(&mut rng, 9) } else { modules(&mut rng) };
        let carton = Carton::from_spec(spec).unwrap();
        let whole = plan(&carton, &PlanOptions { top: 5, ..PlanOptions::default() }).unwrap();
        if whole.final_overlaps.is_empty() {
            continue;
        }
        overlapping += 1;
        assert_eq!(whole.count.as_deref(), Some("0"), "{}", carton.name());
        assert!(whole.sequences.is_empty());
        for options in [
            PlanOptions { top: 5, count: false, ..PlanOptions::default() },
            PlanOptions { top: 5, max_states: 2, groups: false, ..PlanOptions::default() },
        ] {
            let quick = plan(&carton, &options).unwrap();
            assert_eq!(quick.count.as_deref(), Some("0"), "{}", carton.name());
            assert!(quick.sequences.is_empty() && quick.count_unknown.is_none());
            // Not counted: not a single fold checked.
            assert!(options.count || quick.stats.transitions_checked == 0);
        }
    }
    assert!(overlapping >= 20, "only {overlapping} overlapping cartons");
}

/// The corpus's hex box (30 creases, 24 pairs of flaps in one plane when folded). With the
/// default options its 2^30 sets would be explored through their live sets; none is live (no
/// sequence completes a carton whose folded state overlaps), so the plan says 0 from the overlaps
/// alone. Visiting every set instead outlasts `maxStates`, or a budget too small to reach it,
/// and the plan still says 0 instead of refusing.
#[test]
fn the_corpus_hex_box_counts_zero_within_the_default_budget() {
    let Ok(text) = std::fs::read_to_string("../shared/real-dielines/corpus/fold/rabbitear_hex-box-new.fold")
    else {
        eprintln!("skipped: ../shared is not here (the corpus hex box)");
        return;
    };
    use cartonfold::{Format, ImportOptions};
    let options = ImportOptions { unit: Some("mm".into()), ..ImportOptions::default() };
    let hex = cartonfold::import_dieline(&text, Format::Fold, &options).unwrap().carton;
    let p = plan(&hex, &PlanOptions::default()).unwrap();
    assert_eq!((p.count.as_deref(), p.sequences.len(), p.final_overlaps.len()), (Some("0"), 0, 24));
    assert_eq!((p.stats.states_expanded, p.stats.subtree_sets), (0, 0), "answered from the overlaps");
    let every = PlanOptions { live: false, max_states: 4096, ..PlanOptions::default() };
    let e = plan(&hex, &every).unwrap();
    assert_eq!((e.count.as_deref(), e.sequences.len()), (Some("0"), 0));
    assert!(e.stats.states_expanded > 0, "it visits sets until maxStates stops it");
    let small = PlanOptions { budget: e.stats.work / 4, ..every };
    let q = plan(&hex, &small).unwrap();
    assert_eq!((q.count.as_deref(), q.sequences.len()), (Some("0"), 0));
    assert!(q.stats.states_expanded < e.stats.states_expanded, "the budget stopped it first");
}
