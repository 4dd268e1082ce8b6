//! A structure-aware fuzzer of every input cartonfold reads: carton specs, plan options, cells,
//! fold orders and CF2/DXF/FOLD texts, each made from a valid one (a preset, a random carton,
//! the shared corpus when present) by a few mutations; and the round-trip property (a valid
//! random carton written as CF2, DXF and FOLD reads back the same).
//!
//! ```text
//! cargo run --profile fuzz --example fuzz -- [--secs N | --count N] [--seed S]
//! ```
//!
//! (The `fuzz` profile is the release profile with unwinding; under `--release`, which aborts
//! on a panic, a panic ends the run with the input's number and seed printed.)
//!
//! Every input runs under `catch_unwind`, timed, with the heap's peak measured by a counting
//! allocator. It prints the inputs run per kind, panics, round-trip failures, the slowest input
//! and the largest peak heap; it exits 1 on a panic, a round-trip failure or an input over 2 s.
//! A panicking or slow input is written to `artifacts/fuzz/` to be replayed.

mod gen;

use std::alloc::{GlobalAlloc, Layout, System};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use cartonfold::PlanOptionsSpec;
use cartonfold::{gofa_program, ExportOptions};
use cartonfold::{paper_cell, CellSpec};
use cartonfold::{plan, preset, presets, Carton, CartonSpec, PresetParams};
use cartonfold::{Format, ImportOptions};
use gen::{mutate_json, mutate_text, random_carton, round_trip, Rng};
use serde_json::{json, Value};

/// Counts the bytes the program holds and the most it held since the last reset.
struct Counting;

static HELD: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
/// The input being run, for a panic that aborts.
static CURRENT: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = HELD.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        HELD.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// A plan in the fuzzer never spends more than this (about 7 ms): the budget's own bound is
/// tested by the robustness tests; here it keeps a million inputs within half an hour.
const FUZZ_BUDGET: u64 = 2_000_000;
/// An input slower than this fails the run.
const SLOW: Duration = Duration::from_secs(2);

const KINDS: [&str; 7] = ["spec", "options", "cell", "order", "dieline", "corpus", "round-trip"];

struct Seeds {
    specs: Vec<CartonSpec>,
    /// (format, text) of the shared corpus and robustness files, when `../shared` is present.
    files: Vec<(Format, String)>,
}

fn seeds() -> Seeds {
    let specs = presets().iter().map(|p| preset(p.name, &PresetParams::default()).unwrap()).collect();
    let mut files = Vec::new();
    let shared = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared");
    for dir in
        ["real-dielines/corpus/cf2", "real-dielines/corpus/dxf", "real-dielines/corpus/fold", "robustness"]
    {
        let Ok(entries) = std::fs::read_dir(format!("{shared}/{dir}")) else { continue };
        let mut paths: Vec<_> = entries.flatten().map(|e| e.path()).collect();
        paths.sort();
        for path in paths {
            let Some(format) = path.to_str().and_then(Format::from_path) else { continue };
            if let Ok(text) = std::fs::read_to_string(&path) {
                files.push((format, text));
            }
        }
    }
    if files.is_empty() {
        println!("fuzz: ../shared is absent: corpus inputs skipped");
    }
    Seeds { specs, files }
}

/// The carton of a mutated spec, for the kinds that need a valid one to go on.
fn carton_from(rng: &mut Rng, seeds: &Seeds) -> Carton {
    loop {
        let spec = if rng.chance(0.2) { rng.pick(&seeds.specs).clone() } else { random_carton(rng, 6) };
        if let Ok(c) = Carton::from_spec(spec) {
            return c;
        }
    }
}

fn random_options(rng: &mut Rng) -> Value {
    let mut o = serde_json::Map::new();
    let choices: [(&str, Value); 9] = [
        ("rank", json!(*rng.pick(&["aerial,maxDim", "volume", "outOfReach", "maxDim,volume,aerial", "x"]))),
        ("top", json!(rng.below(50))),
        ("maxSequences", json!(rng.below(100))),
        ("mode", json!(*rng.pick(&["memo", "tree", "memo", "x"]))),
        ("check", json!(*rng.pick(&["continuous", "sampled"]))),
        ("toleranceAngle", json!(*rng.pick(&[1.0, 5.0, 0.5, 0.001, 0.0]))),
        ("contactTolerance", json!(*rng.pick(&[0.05, 0.5, 1e-300, 1e-6, 10.0]))),
        ("maxStates", json!(*rng.pick(&[1, 100, 1 << 18]))),
        ("budget", json!(*rng.pick(&[1u64, 1000, 1_000_000, FUZZ_BUDGET]))),
    ];
    for (k, v) in choices {
        if rng.chance(0.3) {
            o.insert(k.to_owned(), v);
        }
    }
    let mut v = Value::Object(o);
    if rng.chance(0.5) {
        mutate_json(rng, &mut v);
    }
    v
}

/// Plans `carton` with `options` (JSON), the budget capped; then exports the best sequence.
fn plan_and_export(rng: &mut Rng, carton: &Carton, options: &Value) {
    let Ok(spec) = cartonfold::from_json::<PlanOptionsSpec>(&options.to_string()) else { return };
    let Ok(mut options) = spec.to_options() else { return };
    options.budget = options.budget.min(FUZZ_BUDGET);
    let Ok(p) = plan(carton, &options) else { return };
    if let Some(best) = p.sequences.first() {
        let mut order = best.order.clone();
        if rng.chance(0.3) && !order.is_empty() {
            let k = rng.below(order.len());
            order[k] = (*rng.pick(&["c1", "", "base"])).to_owned();
        }
        // Both ways: refused as unsafe, and drafted.
        let draft = rng.below(2) == 0;
        let _ = gofa_program(
            carton,
            &order,
            &ExportOptions { rank: Some(1), allow_unsafe: draft, ..ExportOptions::default() },
        );
        let _ = cartonfold::fold_frames(carton, &order);
    }
}

/// An input as text (to replay it), and when the library started on it: the time an input
/// takes is the library's, not the generator's.
struct Input {
    text: String,
    started: Instant,
}

impl Input {
    fn set(&mut self, text: String) {
        self.text = text;
        self.started = Instant::now();
    }
}

/// One input of `kind`; `Err` for a property failure (a round trip).
fn run_one(kind: &str, rng: &mut Rng, seeds: &Seeds, saved: &mut Input) -> Result<(), String> {
    match kind {
        "spec" => {
            let spec = if rng.chance(0.5) { rng.pick(&seeds.specs).clone() } else { random_carton(rng, 10) };
            let mut v = serde_json::to_value(&spec).unwrap();
            for _ in 0..1 + rng.below(3) {
                mutate_json(rng, &mut v);
            }
            let text = v.to_string();
            saved.set(text.clone());
            if let Ok(c) = Carton::from_json(&text) {
                if rng.chance(0.2) {
                    plan_and_export(rng, &c, &json!({ "top": 3 }));
                }
                for format in [Format::Cf2, Format::Dxf, Format::Fold] {
                    let _ = cartonfold::write_dieline(&c, format);
                }
            }
        }
        "options" => {
            let carton = carton_from(rng, seeds);
            let options = random_options(rng);
            saved.set(format!("{}\n{options}", serde_json::to_string(&carton.spec()).unwrap()));
            plan_and_export(rng, &carton, &options);
        }
        "cell" => {
            let carton = carton_from(rng, seeds);
            let mut v = serde_json::to_value(paper_cell(&carton)).unwrap();
            for _ in 0..1 + rng.below(3) {
                mutate_json(rng, &mut v);
            }
            saved.set(format!("{}\n{v}", serde_json::to_string(&carton.spec()).unwrap()));
            if let Ok(cell) = cartonfold::from_json::<CellSpec>(&v.to_string()) {
                if let Ok(with) = carton.with_cell(cell) {
                    let rank = if rng.chance(0.5) { "outOfReach,aerial" } else { "aerial,maxDim" };
                    plan_and_export(rng, &with, &json!({ "top": 2, "rank": rank }));
                }
            }
        }
        "order" => {
            let carton = carton_from(rng, seeds);
            let mut ids: Vec<String> = carton.creases().iter().map(|c| c.id.clone()).collect();
            let mut v = json!(ids);
            if rng.chance(0.7) {
                mutate_json(rng, &mut v);
            }
            saved.set(format!("{}\n{v}", serde_json::to_string(&carton.spec()).unwrap()));
            if let Ok(order) = serde_json::from_value::<Vec<String>>(v) {
                ids = order;
            }
            let _ = gofa_program(
                &carton,
                &ids,
                &ExportOptions { allow_unsafe: true, ..ExportOptions::default() },
            );
            let _ = cartonfold::fold_frames(&carton, &ids);
        }
        "dieline" | "corpus" => {
            let (format, text) = if kind == "corpus" && !seeds.files.is_empty() {
                let (f, t) = rng.pick(&seeds.files);
                (*f, t.clone())
            } else {
                let carton = carton_from(rng, seeds);
                let format = *rng.pick(&[Format::Cf2, Format::Dxf, Format::Fold]);
                (format, cartonfold::write_dieline(&carton, format))
            };
            let text = if rng.chance(0.9) { mutate_text(rng, &text) } else { text };
            let mut options = json!({ "thickness": 1.0, "unit": "mm" });
            if rng.chance(0.5) {
                mutate_json(rng, &mut options);
            }
            saved.set(format!("{format:?}\n{options}\n{text}"));
            let Ok(options) = cartonfold::from_json::<ImportOptions>(&options.to_string()) else {
                return Ok(());
            };
            if let Ok(imported) = cartonfold::import_dieline(&text, format, &options) {
                if rng.chance(0.1) {
                    plan_and_export(rng, &imported.carton, &json!({ "top": 2 }));
                }
            }
        }
        _ => {
            let spec = random_carton(rng, 8);
            saved.set(serde_json::to_string(&spec).unwrap());
            for format in [Format::Cf2, Format::Dxf, Format::Fold] {
                round_trip(&spec, format)?;
            }
        }
    }
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |name: &str| {
        args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse::<u64>().ok())
    };
    let secs = flag("--secs");
    let count = flag("--count").unwrap_or(if secs.is_some() { u64::MAX } else { 2_000 });
    let seed = flag("--seed").unwrap_or(1);
    let seeds = seeds();
    let mut rng = Rng::new(seed);
    // Quiet for a caught panic; where panics abort (`--release`), say which input it was.
    std::panic::set_hook(Box::new(move |info| {
        if cfg!(panic = "abort") {
            eprintln!("fuzz: panic on input {} of seed {seed}: {info}", CURRENT.load(Ordering::Relaxed));
        }
    }));
    let started = Instant::now();
    let mut per_kind = [0u64; KINDS.len()];
    let mut time_of_kind = [Duration::ZERO; KINDS.len()];
    let (mut panics, mut failures) = (0u64, 0u64);
    let (mut slowest, mut slowest_kind) = (Duration::ZERO, "");
    let (mut peak, mut peak_kind) = (0usize, "");
    let mut slow = 0u64;
    let mut kept = 0u32;
    let out_dir = concat!(env!("CARGO_MANIFEST_DIR"), "/artifacts/fuzz");
    let mut n = 0u64;
    while n < count && secs.is_none_or(|s| started.elapsed() < Duration::from_secs(s)) {
        CURRENT.store(n as usize, Ordering::Relaxed);
        let k = rng.below(KINDS.len());
        let kind = KINDS[k];
        // Each input gets its own stream, so a saved input replays from (seed, n) alone.
        let mut input_rng = Rng::new(rng.next());
        let mut saved = Input { text: String::new(), started: Instant::now() };
        let held = HELD.load(Ordering::Relaxed);
        PEAK.store(held, Ordering::Relaxed);
        let result = catch_unwind(AssertUnwindSafe(|| run_one(kind, &mut input_rng, &seeds, &mut saved)));
        let took = saved.started.elapsed();
        let grew = PEAK.load(Ordering::Relaxed).saturating_sub(held);
        per_kind[k] += 1;
        time_of_kind[k] += took;
        if grew > peak {
            (peak, peak_kind) = (grew, kind);
        }
        if took > slowest {
            (slowest, slowest_kind) = (took, kind);
        }
        // The first few of each finding, each at most 1 MB (a bigger one replays from its seed).
        let mut keep = |what: &str| {
            kept += 1;
            if kept <= 30 && saved.text.len() <= 1 << 20 {
                let _ = std::fs::create_dir_all(out_dir);
                let _ = std::fs::write(format!("{out_dir}/{what}-seed{seed}-{n}-{kind}.txt"), &saved.text);
            }
        };
        match result {
            Err(_) => {
                panics += 1;
                keep("panic");
            }
            Ok(Err(why)) => {
                failures += 1;
                if failures <= 5 {
                    println!("round trip failed (input {n}): {why}");
                }
                keep("round-trip");
            }
            Ok(Ok(())) => {}
        }
        if took > SLOW {
            slow += 1;
            keep("slow");
        }
        n += 1;
    }
    let elapsed = started.elapsed().as_secs_f64();
    println!("fuzz: seed {seed}, {n} inputs in {elapsed:.1} s ({:.0}/s)", n as f64 / elapsed);
    for ((kind, k), t) in KINDS.iter().zip(per_kind).zip(time_of_kind) {
        println!("  {kind:<11} {k:>9} inputs, {:>8.3} ms each", t.as_secs_f64() * 1e3 / k.max(1) as f64);
    }
    println!("panics: {panics}");
    println!("round-trip failures: {failures}");
    println!(
        "slowest input: {:.3} s ({slowest_kind}); inputs over {} s: {slow}",
        slowest.as_secs_f64(),
        SLOW.as_secs()
    );
    println!("largest peak heap of one input: {:.1} MB ({peak_kind})", peak as f64 / 1e6);
    if panics > 0 || failures > 0 || slow > 0 {
        std::process::exit(1);
    }
}
