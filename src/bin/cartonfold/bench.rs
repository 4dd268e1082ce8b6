//! `cartonfold bench`: memo vs tree search and continuous vs sampled checks, measured side by
//! side in one run on the presets. Ratios, not absolute times, are the result: this machine is
//! shared, so every figure is the median of several runs taken back to back.

use std::collections::HashSet;
use std::time::{Duration, Instant};

use cartonfold::{plan, preset, Carton, CreaseId, PresetParams};
use cartonfold::{tree_work, PlanOptions, SearchMode};
use cartonfold::{CheckMode, CheckOptions, Checker};

/// The tree search is run (not only counted) when it makes at most this many fold checks.
const TREE_RUN_LIMIT: u64 = 400_000;
/// The reference check: sampled finer than a 2 mm board's thickness at 1 m radius (0.11°).
const REFERENCE_STEP: f64 = 0.05;
/// A folding-boxboard thickness (mm) for the thin-board rows.
const THIN_BOARD: f64 = 0.4;

fn median(mut runs: Vec<Duration>) -> Duration {
    runs.sort();
    runs[runs.len() / 2]
}

/// Runs `f` `reps` times (at least once): the median time and the last result.
fn timed<T>(reps: usize, mut f: impl FnMut() -> T) -> (Duration, T) {
    let mut start = Instant::now();
    let mut out = f();
    let mut runs = vec![start.elapsed()];
    for _ in 1..reps {
        start = Instant::now();
        out = f();
        runs.push(start.elapsed());
    }
    (median(runs), out)
}

fn ms(d: Duration) -> String {
    format!("{:.1} ms", d.as_secs_f64() * 1e3)
}

/// The transitions among `transitions` that `check` finds blocked, and the time it took.
fn blocked_by(
    carton: &Carton,
    check: CheckOptions,
    transitions: &[(u64, CreaseId)],
    reps: usize,
) -> Result<(Duration, HashSet<usize>), String> {
    let mut checker = Checker::new(carton, check).map_err(|e| e.to_string())?;
    Ok(timed(reps, || {
        transitions
            .iter()
            .enumerate()
            .filter(|(_, &(mask, c))| checker.check_fold(mask, c).is_err())
            .map(|(i, _)| i)
            .collect()
    }))
}

/// Plan options with no work budget: the bench measures the work, it does not bound it.
fn unbounded() -> PlanOptions {
    PlanOptions { budget: u64::MAX, ..PlanOptions::default() }
}

pub fn run(quick: bool, only_scale: bool) -> Result<String, String> {
    let reps = if quick { 1 } else { 5 };
    if only_scale {
        return scale_table(reps);
    }
    let mut search = String::from(
        "search on the presets (continuous check): memo vs the paper's tree\n\
         preset        creases  sets  sequences     memo checks  tree checks          checks ratio  memo time   tree time   time ratio\n",
    );
    let mut checks = format!(
        "\nthe fold check on every transition the memo search makes: continuous vs sampled at 1°,\n\
         blocked transitions against a reference sampled every {REFERENCE_STEP}°\n\
         preset              transitions  continuous  sampled 1°  sampled/cont.  blocked: cont. / 1° / ref.  missed by 1°  missed by cont.  extra in cont.\n"
    );
    let mut native = Vec::new();
    for name in ["paper-tray", "tray", "lidded-tray"] {
        let carton = preset_carton(name, None)?;
        let options = unbounded();
        let work = tree_work(&carton, &options).map_err(|e| e.to_string())?;
        let (memo_time, memo) = timed(reps, || plan(&carton, &options));
        let memo = memo.map_err(|e| e.to_string())?;
        native.push((name, memo_time));
        let counted = work.checks.to_u64();
        let tree_options = PlanOptions { mode: SearchMode::Tree, ..options.clone() };
        let (tree_checks, tree_time) = match counted {
            Some(n) if n <= TREE_RUN_LIMIT => {
                let (t, tree) = timed(reps.min(3), || plan(&carton, &tree_options));
                let tree = tree.map_err(|e| e.to_string())?;
                if tree.stats.transitions_checked != n || tree.count != memo.count {
                    return Err(format!("{name}: the tree search disagrees with its count"));
                }
                (format!("{n} measured"), Some(t))
            }
            _ => (format!("{} counted", work.checks), None),
        };
        let ratio = work.checks.to_f64() / memo.stats.transitions_checked as f64;
        let (tree_ms, time_ratio) = match tree_time {
            Some(t) => (ms(t), format!("{:.0}×", t.as_secs_f64() / memo_time.as_secs_f64())),
            None => ("not run".to_owned(), "—".to_owned()),
        };
        search += &format!(
            "{name:<13} {:>7} {:>5} {:>10}  {:>14}  {:<20} {:>11.0}×  {:>9}  {:>10}  {:>10}\n",
            carton.creases().len(),
            memo.stats.states_expanded,
            memo.count.as_deref().unwrap_or("?"),
            memo.stats.transitions_checked,
            tree_checks,
            ratio,
            ms(memo_time),
            tree_ms,
            time_ratio,
        );

        checks += &compare_checks(name, &carton, &work.transitions, reps)?;
        // Folding boxboard is 0.3–0.6 mm: thin boards are where sampling tunnels.
        let thin = preset_carton(name, Some(THIN_BOARD))?;
        let thin_work = tree_work(&thin, &options).map_err(|e| e.to_string())?;
        checks += &compare_checks(&format!("{name} t={THIN_BOARD}"), &thin, &thin_work.transitions, reps)?;
    }
    let wasm = wasm_table(&native, reps);
    let scale = scale_table(reps)?;
    let dielines = dieline_table(reps)?;
    Ok(format!(
        "{search}{checks}{wasm}{scale}{dielines}\n\
         'measured' tree checks come from running the tree search; 'counted' ones are exact counts of\n\
         what it would do (every collision-free prefix times the creases it tries next), summed over\n\
         the folded-set graph. Times are medians of {reps} back-to-back runs on this machine.\n"
    ))
}

fn preset_carton(name: &str, t: Option<f64>) -> Result<Carton, String> {
    let spec = preset(name, &PresetParams { t, ..PresetParams::default() }).map_err(|e| e.to_string())?;
    Carton::from_spec(spec).map_err(|e| e.to_string())
}

/// One row of the check table: the three checks on the same transitions.
fn compare_checks(name: &str, carton: &Carton, t: &[(u64, CreaseId)], reps: usize) -> Result<String, String> {
    let sampled = CheckOptions { mode: CheckMode::Sampled { step_deg: 1.0 }, ..CheckOptions::default() };
    let reference =
        CheckOptions { mode: CheckMode::Sampled { step_deg: REFERENCE_STEP }, ..CheckOptions::default() };
    let (cont_time, cont) = blocked_by(carton, CheckOptions::default(), t, reps)?;
    let (samp_time, samp) = blocked_by(carton, sampled, t, reps)?;
    let (_, refr) = blocked_by(carton, reference, t, 1)?;
    Ok(format!(
        "{name:<19} {:>11}  {:>10}  {:>10}  {:>12.2}×  {:>10} / {} / {}  {:>12}  {:>15}  {:>14}\n",
        t.len(),
        ms(cont_time),
        ms(samp_time),
        samp_time.as_secs_f64() / cont_time.as_secs_f64(),
        cont.len(),
        samp.len(),
        refr.len(),
        refr.difference(&samp).count(),
        refr.difference(&cont).count(),
        cont.difference(&refr).count(),
    ))
}

/// Every style written as CF2, DXF and FOLD and read back: file size, import time beside the
/// style's own plan time, and whether the import plans to the same count.
fn dieline_table(reps: usize) -> Result<String, String> {
    use cartonfold::{Format, ImportOptions};
    let mut out = String::from(
        "\nevery style through its dielines: import (arrangement, panels, tree) vs planning it\n\
         style            creases  sequences      plan     format    bytes    import   import/plan  same count\n",
    );
    for info in cartonfold::presets() {
        let carton = preset_carton(info.name, None)?;
        let (plan_time, reference) = timed(reps.min(3), || plan(&carton, &unbounded()));
        let reference = reference.map_err(|e| e.to_string())?;
        for format in [Format::Cf2, Format::Dxf, Format::Fold] {
            let text = cartonfold::write_dieline(&carton, format);
            // The generator's angles and base, named by the imported ids (CF2 and DXF carry none).
            let first = cartonfold::import_dieline(&text, format, &ImportOptions::default())
                .map_err(|e| e.to_string())?;
            let options = same_angles(&carton, first.carton.spec());
            let (t, imported) = timed(reps, || cartonfold::import_dieline(&text, format, &options));
            let imported = imported.map_err(|e| e.to_string())?.carton;
            let count = plan(&imported, &unbounded()).map_err(|e| e.to_string())?.count;
            out += &format!(
                "{:<16} {:>7} {:>10} {:>9}  {:<6} {:>9} {:>9} {:>12.4}  {}\n",
                info.name,
                carton.creases().len(),
                reference.count.as_deref().unwrap_or("?"),
                ms(plan_time),
                format!("{format:?}").to_lowercase(),
                text.len(),
                ms(t),
                t.as_secs_f64() / plan_time.as_secs_f64(),
                if count == reference.count { "yes" } else { "NO" },
            );
        }
    }
    Ok(out)
}

/// Import options giving `imported` the original's base and fold angles, matched by geometry.
fn same_angles(original: &Carton, imported: &cartonfold::CartonSpec) -> cartonfold::ImportOptions {
    let near = |a: [f64; 2], b: glam::DVec2| (a[0] - b.x).abs() < 1e-6 && (a[1] - b.y).abs() < 1e-6;
    let angles = imported
        .creases
        .iter()
        .filter_map(|c| {
            let o = original.creases().iter().find(|o| {
                (near(c.line[0], o.start) && near(c.line[1], o.end))
                    || (near(c.line[0], o.end) && near(c.line[1], o.start))
            })?;
            Some((c.id.clone(), o.final_angle))
        })
        .collect();
    let base = &original.panels()[original.base().index()].outline;
    let base = imported
        .panels
        .iter()
        .find(|p| {
            p.outline.len() == base.len() && base.iter().all(|v| p.outline.iter().any(|q| near(*q, *v)))
        })
        .map(|p| p.id.clone());
    cartonfold::ImportOptions { base, angles, thickness: Some(original.thickness()), ..Default::default() }
}

/// The same plans in WebAssembly under node (`scripts/bench-wasm.mjs`), beside the native times
/// measured moments before, and the module's size.
fn wasm_table(native: &[(&str, Duration)], reps: usize) -> String {
    let Some(v) = run_wasm(&serde_json::json!({ "reps": reps })) else {
        return "\nthe same memo plans in WebAssembly vs native\n\
                \x20 (skipped: build the package with scripts/build-wasm and run from the repository root)\n"
            .to_owned();
    };
    let mut out = format!("\nthe same memo plans in WebAssembly {} vs native\n", under(&v));
    out += "preset        native      wasm (node)  wasm/native\n";
    for (name, t) in native {
        let wasm_ms = v["plans"]
            .as_array()
            .and_then(|p| p.iter().find(|p| p["name"] == *name))
            .and_then(|p| p["ms"].as_f64());
        if let Some(w) = wasm_ms {
            let n = t.as_secs_f64() * 1e3;
            out += &format!("{name:<13} {:>9.1} ms {:>9.1} ms {:>10.2}×\n", n, w, w / n);
        }
    }
    let kb = |key: &str| v[key].as_f64().unwrap_or(0.0) / 1024.0;
    out + &format!(
        "wasm module: {:.0} KB raw after wasm-opt, {:.0} KB gzipped\n",
        kb("wasmBytes"),
        kb("gzipBytes")
    )
}

/// Today's memo search (relevance off) is run beside the relevance search when it makes at most
/// this many fold checks; past it the table gives its fold checks (the same transitions) only.
const PLAIN_RUN_LIMIT: u64 = 200_000;

/// A scale-table plan shorter than this is repeated until it has run this long, and timed per
/// plan (on both sides): one sub-millisecond run is mostly timer and cache noise.
const SHORT_PLAN: Duration = Duration::from_millis(20);

/// One timed plan of the scale table: the plan and its hand-over, as the JSON text the command
/// line prints (the wasm side's time includes building the JS object), repeated while shorter
/// than [`SHORT_PLAN`]; the time per plan.
fn scale_plan(case: &ScaleCase) -> (Duration, Result<cartonfold::Plan, cartonfold::Error>) {
    let start = Instant::now();
    let mut runs = 0u32;
    loop {
        let planned = cartonfold::plan(&case.carton, &case.options);
        if let Ok(p) = &planned {
            std::hint::black_box(serde_json::to_string(p).map(|t| t.len()).unwrap_or(0));
        }
        runs += 1;
        let spent = start.elapsed();
        if spent >= SHORT_PLAN {
            return (spent / runs, planned);
        }
    }
}

/// A carton of the scale table: where it comes from and how it is planned.
struct ScaleCase {
    name: String,
    carton: Carton,
    options: PlanOptions,
    /// The options as the JS API takes them, for the wasm run.
    js_options: serde_json::Value,
}

/// The cartons of the scale table: fefco-0427 and its 16-crease mailer with dust flaps, the
/// 17-crease two-compartment tray, the polygon boxes of 16 to 31 creases, the
/// 20-crease header display and the 32-crease shelf display (independent groups) and, when
/// `../shared` is there, the 30-crease hex box of the dieline corpus. Each is planned with the
/// default options (maxStates 2^18: from 19 creases on, the lattice is counted over its live
/// sets) but a budget of 40 s of work (the octagon box, which cannot be counted, 5 s).
fn scale_cases() -> Result<Vec<ScaleCase>, String> {
    let budget = 40 * cartonfold::UNITS_PER_SECOND;
    let counted = |top: usize| PlanOptions { top, budget, ..PlanOptions::default() };
    let short = |top: usize| PlanOptions { budget: budget / 8, ..counted(top) };
    let js = |o: &PlanOptions| serde_json::json!({ "top": o.top, "budget": o.budget, "maxStates": o.max_states, "count": o.count });
    let mut cases = Vec::new();
    for (name, options) in [
        ("fefco-0427", counted(10)),
        ("mailer", counted(10)),
        ("square-box", counted(10)),
        ("twin-tray", counted(10)),
        ("pentagon-box", counted(10)),
        ("header-display", counted(10)),
        ("hex-box", counted(10)),
        ("octagon-box", short(10)),
        ("shelf-display", counted(10)),
    ] {
        let carton = preset_carton(name, None)?;
        cases.push(ScaleCase { name: name.to_owned(), carton, js_options: js(&options), options });
    }
    let corpus = std::path::Path::new("../shared/real-dielines/corpus/fold/rabbitear_hex-box-new.fold");
    match std::fs::read_to_string(corpus) {
        Ok(text) => {
            use cartonfold::{Format, ImportOptions};
            let options =
                ImportOptions { scale: Some(0.5), thickness: Some(0.5), ..ImportOptions::default() };
            let carton =
                cartonfold::import_dieline(&text, Format::Fold, &options).map_err(|e| e.to_string())?.carton;
            let options = counted(10);
            cases.push(ScaleCase {
                name: "corpus hex box".to_owned(),
                carton,
                js_options: js(&options),
                options,
            });
        }
        Err(_) => eprintln!("bench: ../shared is not here; the corpus hex box row is skipped"),
    }
    Ok(cases)
}

/// The scale table: today's search (fold and pair caches, broad phase, groups, live sets)
/// against the memo search without them on larger cartons, native and wasm, measured in one run.
fn scale_table(reps: usize) -> Result<String, String> {
    let mut out = String::from(
        "\nlarger cartons: today's search (relevance, groups, live sets) vs today's memo search (none of them), top 10\n\
         carton           creases  count          sets   fold checks  fold checks        cache hits  queries   queries   native      today's     time     wasm (node)  wasm/    wasm\n\
         \x20                                                      (today's memo, ×)             (now)     (memo)    (now)       memo       ratio                 native   memory\n",
    );
    // The node that ran the wasm side, as the last run named it.
    let mut engine = None;
    for case in &scale_cases()? {
        // One node process per carton: wasm memory only grows, so the instance's memory after
        // the plan is that plan's peak.
        // Native and wasm alternate, one plan each per round (the wasm one in a fresh node
        // process after its warm-up plans), so that both meet the same load on a shared machine.
        // A plan over two seconds is timed once.
        let spec =
            serde_json::json!({ "name": case.name, "spec": case.carton.spec(), "options": case.js_options });
        let (first, mut planned) = scale_plan(case);
        let long = first.as_secs_f64() > 2.0;
        let rounds = if long { 1 } else { reps.min(5) };
        let (mut native_runs, mut wasm_runs, mut wasm) = (vec![first], Vec::new(), None);
        for round in 0..rounds {
            if round > 0 {
                let (t, p) = scale_plan(case);
                native_runs.push(t);
                planned = p;
            }
            wasm = run_wasm(&serde_json::json!({ "reps": 1, "warm": !long, "cases": [spec.clone()] }));
            engine = wasm.as_ref().map(under).or(engine);
            let ms = wasm.as_ref().and_then(|v| v["cases"][0]["ms"].as_f64());
            wasm_runs.extend(ms);
        }
        // The fastest round of each: on a shared machine a round is only ever slowed down.
        let t = native_runs.iter().copied().min().unwrap_or(first);
        if let (Some(w), Some(fastest)) = (wasm.as_mut(), wasm_runs.iter().copied().reduce(f64::min)) {
            w["cases"][0]["ms"] = serde_json::json!(fastest);
        }
        let (count, sets, checks, hits, queries, native) = match planned {
            Ok(p) => (
                p.count.clone().unwrap_or_else(|| "unknown".to_owned()),
                p.stats.states_expanded.to_string(),
                p.stats.transitions_checked,
                p.stats.fold_cache_hits,
                p.stats.collision_queries.to_string(),
                ms(t),
            ),
            Err(e) => (format!("({})", e.path), "—".into(), 0, 0, "—".into(), format!("{} (refused)", ms(t))),
        };
        // Today's memo search: every reachable set visited, every fold swept (no caches, groups
        // or live sets). Its fold checks are the whole lattice's transitions, counted with the
        // caches on where the lattice is at most 2^19 sets; it is timed where they are few.
        let plain = PlanOptions {
            relevance: false,
            groups: false,
            live: false,
            max_states: 1 << 22,
            ..case.options.clone()
        };
        let n = case.carton.folded_creases().count();
        let today_checks = (n <= 19)
            .then(|| cartonfold::plan(&case.carton, &PlanOptions { relevance: true, ..plain.clone() }))
            .and_then(|p| p.ok().filter(|p| p.count.is_some()))
            .map(|p| p.stats.transitions_checked);
        let fewer = match today_checks {
            Some(c) if checks > 0 => format!("{c} ({:.0}×)", c as f64 / checks as f64),
            Some(c) => c.to_string(),
            None => "—".to_owned(),
        };
        let (today_queries, today, ratio) = match today_checks {
            Some(c) if c <= PLAIN_RUN_LIMIT && checks > 0 => {
                let (tp, p) = timed(1, || cartonfold::plan(&case.carton, &plain));
                let q = p.map(|p| p.stats.collision_queries.to_string()).unwrap_or_else(|e| e.path);
                (q, ms(tp), format!("{:.0}×", tp.as_secs_f64() / t.as_secs_f64()))
            }
            _ => ("not run".to_owned(), "—".to_owned(), "—".to_owned()),
        };
        let w = wasm
            .as_ref()
            .and_then(|v| v["cases"].as_array()?.iter().find(|w| w["name"] == case.name.as_str()).cloned());
        let (wasm_ms, wasm_ratio, memory) = match w {
            Some(w) if w["ms"].is_number() => {
                let wm = w["ms"].as_f64().unwrap_or(0.0);
                (
                    format!("{wm:.1} ms"),
                    format!("{:.2}×", wm / (t.as_secs_f64() * 1e3)),
                    format!("{:.0} MiB", w["memory"].as_f64().unwrap_or(0.0) / 1048576.0),
                )
            }
            Some(w) => (w["error"].as_str().unwrap_or("failed").to_owned(), "—".into(), "—".into()),
            None => ("(no wasm)".into(), "—".into(), "—".into()),
        };
        out += &format!(
            "{:<16} {:>7}  {:<13} {:>7} {:>11} {:>18} {:>11}  {:>9} {:>9}  {:>10}  {:>10}  {:>7}  {:>11}  {:>6}  {:>7}\n",
            case.name,
            n,
            count,
            sets,
            checks,
            fewer,
            hits,
            queries,
            today_queries,
            native,
            today,
            ratio,
            wasm_ms,
            wasm_ratio,
            memory
        );
    }
    if let Some(engine) = engine {
        out += &format!("wasm {engine} (CARTONFOLD_NODE names another node binary)\n");
    }
    let rounds = match reps.min(5) {
        1 => "one round each".to_owned(),
        n => format!("the fastest of {n} alternating rounds each (one, for a plan over two seconds)"),
    };
    Ok(out
        + "'today's memo' is the memo search with the relevance caches, broad phase, groups and live sets off:\n\
           every reachable folded set visited, each fold swept. Its fold checks are counted exactly where its\n\
           lattice has at most 2^19 sets, and it is timed where they are at most 200,000. 'count unknown': the\n\
           live sets outnumber maxStates (the bounded best-first search); a refusal names the option that\n\
           stopped it. A carton whose folded state overlaps counts 0 at once. Native and wasm times: "
        + &rounds
        + ",\n\
           each a plan and its hand-over (native: the JSON text; wasm: the JS object), repeated for 20 ms\n\
           when shorter.\n")
}

/// The node that runs the wasm side: `CARTONFOLD_NODE` (a path) when set, else `node` on the
/// path. The ratio depends on the engine (node 24's V8 runs these plans 8–13 % faster than node
/// 20's), so every wasm table names the version it measured.
fn node() -> std::ffi::OsString {
    std::env::var_os("CARTONFOLD_NODE").unwrap_or_else(|| "node".into())
}

/// `under node vX` for a table's title, from what `scripts/bench-wasm.mjs` printed.
fn under(v: &serde_json::Value) -> String {
    format!("under node {}", v["node"].as_str().unwrap_or("(unknown version)"))
}

/// Runs `scripts/bench-wasm.mjs` with `request` (JSON) and returns what it prints, if it ran.
fn run_wasm(request: &serde_json::Value) -> Option<serde_json::Value> {
    let run = std::process::Command::new(node())
        .arg("scripts/bench-wasm.mjs")
        .arg(request.to_string())
        .output()
        .ok()?;
    if !run.status.success() {
        return None;
    }
    serde_json::from_slice(&run.stdout).ok()
}
