//! The paper's future work, measured: over a sweep of box styles, sizes and board thicknesses,
//! how many sequences a ranking makes the robot try before one runs.
//!
//! For each carton (with the paper's cell placed for its blank) the sequences are listed under
//! the paper's ranking (aerial folds, then MaxDim) and tried in that order, each fold run as a
//! motion ([`FoldCache`]) and each move between folds checked, until one runs: its place in the
//! list is the paper's number of attempts. Ours ranks by `executable` first (the folds that do
//! not run alone, fewest first), then the paper's criteria: its first sequences are those of the
//! paper's list whose folds all run alone, in the paper's order, so its number of attempts is
//! one more than the count of such sequences before the first that runs (one whose move between
//! two folds is not clear). The same plan ranked by `executable` lists them in that order (a
//! test holds the two to each other). Our first-ranked sequence is then exported as a program:
//! refused unless every primitive is verified.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::Serialize;

use crate::cell::reach::CellReach;
use crate::cell::ZONES;
use crate::collision::Checker;
use crate::cost::Criterion;
use crate::export::{export_cell, gofa_program, rapid, ExportOptions};
use crate::model::{Carton, CreaseId};
use crate::motion::FoldCache;
use crate::order::parse_order;
use crate::plan::{Plan, PlanOptions};
use crate::presets::{preset, presets, PresetParams};

/// The sizes of the sweep, as shares of each style's default L, W and H, each with its board
/// thickness (mm): five sizes, 0.5 to 5 mm board.
pub const SIZES: [(f64, f64); 5] = [(0.6, 0.5), (0.8, 1.0), (1.0, 2.0), (1.2, 3.0), (1.4, 5.0)];

/// How many of the paper's ranked sequences are tried per carton, by default.
pub const TRIED: usize = 5000;

/// One carton of the sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct StudyRow {
    /// The preset style.
    pub style: String,
    /// Inside length, width, wall height and board thickness (mm).
    #[serde(rename = "L")]
    pub l: f64,
    #[serde(rename = "W")]
    #[allow(missing_docs)]
    pub w: f64,
    #[serde(rename = "H")]
    #[allow(missing_docs)]
    pub h: f64,
    #[allow(missing_docs)]
    pub t: f64,
    /// The carton's valid sequences (the plan's count, exact).
    pub sequences: String,
    /// The sequences tried, at most: the paper's first ones.
    pub listed: usize,
    /// The distinct folds run as motions.
    pub folds_run: usize,
    /// The place of the first sequence that runs under the paper's ranking (attempts), or
    /// none among the listed.
    pub paper_attempts: Option<usize>,
    /// The same under ours.
    pub our_attempts: Option<usize>,
    /// The first sequence that runs.
    pub runs: Option<Vec<String>>,
    /// Our first-ranked sequence's export (the paper's first where no listed sequence has all
    /// its folds run alone): `ok` with its sizes, or why it was refused.
    pub export: String,
    /// Whether the export's RAPID module is ASCII with only predefined zones (true when none).
    pub rapid_clean: bool,
}

/// The sweep's totals under one ranking.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Totals {
    /// `paper (aerialFolds, maxDim)` or `ours (executable, aerialFolds, maxDim)`.
    pub ranking: String,
    /// Cartons whose first-ranked sequence runs.
    pub first_try: usize,
    /// Cartons with a sequence that runs.
    pub runnable: usize,
    /// The mean attempts over those.
    pub mean_attempts: f64,
    /// The most attempts.
    pub most_attempts: usize,
    /// Cartons with no sequence that runs among the listed.
    pub none: usize,
}

/// The study: every carton's row and the totals, the paper's ranking first.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Study {
    /// The rows, style by style, small to large.
    pub rows: Vec<StudyRow>,
    /// Paper, then ours.
    pub totals: [Totals; 2],
}

/// The cartons of the sweep: every preset style at each of `SIZES`.
#[must_use]
pub fn sweep() -> Vec<(String, PresetParams)> {
    let mut out = Vec::new();
    for info in presets() {
        for (scale, t) in SIZES {
            let [l, w, h, _] = info.defaults;
            let at = |v: f64| Some(crate::geometry::round(v * scale, 0));
            out.push((info.name.to_owned(), PresetParams { l: at(l), w: at(w), h: at(h), t: Some(t) }));
        }
    }
    out
}

/// Studies the cartons `cartons` (style and sizes), trying at most `tried` of each one's
/// sequences, on two threads; `progress` hears of each row as it is done.
///
/// # Errors
/// A style the presets do not have, or sizes a preset refuses.
pub fn study(
    cartons: &[(String, PresetParams)],
    tried: usize,
    progress: &(dyn Fn(&StudyRow) + Sync),
) -> Result<Study, String> {
    let next = AtomicUsize::new(0);
    let rows: Mutex<Vec<Option<Result<StudyRow, String>>>> = Mutex::new(vec![None; cartons.len()]);
    let work = || loop {
        let i = next.fetch_add(1, Ordering::SeqCst);
        let Some((style, params)) = cartons.get(i) else { break };
        let row = study_one(style, params, tried);
        if let Ok(r) = &row {
            progress(r);
        }
        if let Ok(mut rows) = rows.lock() {
            rows[i] = Some(row);
        }
    };
    std::thread::scope(|s| {
        s.spawn(work);
        work();
    });
    let rows: Vec<StudyRow> = rows
        .into_inner()
        .map_err(|_| "a carton's study failed".to_owned())?
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err("a carton's study failed".to_owned())))
        .collect::<Result<_, _>>()?;
    let totals = [
        totals("paper (aerialFolds, maxDim)", rows.iter().map(|r| r.paper_attempts)),
        totals("ours (executable, aerialFolds, maxDim)", rows.iter().map(|r| r.our_attempts)),
    ];
    Ok(Study { rows, totals })
}

fn totals(ranking: &str, attempts: impl Iterator<Item = Option<usize>>) -> Totals {
    let all: Vec<Option<usize>> = attempts.collect();
    let found: Vec<usize> = all.iter().flatten().copied().collect();
    Totals {
        ranking: ranking.to_owned(),
        first_try: found.iter().filter(|&&a| a == 1).count(),
        runnable: found.len(),
        mean_attempts: if found.is_empty() {
            0.0
        } else {
            crate::geometry::round(found.iter().sum::<usize>() as f64 / found.len() as f64, 2)
        },
        most_attempts: found.iter().copied().max().unwrap_or(0),
        none: all.len() - found.len(),
    }
}

/// The carton of `style` at `params` with the paper's cell placed for its blank.
///
/// # Errors
/// The preset or the cell refuses.
pub fn study_carton(style: &str, params: &PresetParams) -> Result<Carton, String> {
    let spec = preset(style, params).map_err(|e| e.to_string())?;
    let bare = Carton::from_spec(spec).map_err(|e| e.to_string())?;
    match export_cell(&bare) {
        Some((cell, _)) => bare.with_cell(cell).map_err(|e| e.to_string()),
        None => Ok(bare),
    }
}

/// How the two rankings fare on one carton (see the module's docs).
#[derive(Clone, Debug)]
pub struct Attempts {
    /// The plan under the paper's ranking, listing the sequences tried.
    pub plan: Plan,
    /// The place of the first sequence that runs in the paper's list.
    pub paper: Option<usize>,
    /// The place it has under ours.
    pub ours: Option<usize>,
    /// Our first-ranked sequence when it is one whose folds all run alone (the paper's first
    /// such); `None` when no listed sequence has one.
    pub ours_first: Option<Vec<String>>,
    /// The first sequence that runs.
    pub runs: Option<Vec<String>>,
    /// The distinct folds run as motions.
    pub folds_run: usize,
}

/// Tries `carton`'s sequences (its cell must have a robot) in the paper's order, at most
/// `tried` of them, until one runs as a motion.
///
/// # Errors
/// The plan refuses the carton, or its cell has no robot.
pub fn attempts(carton: &Carton, tried: usize) -> Result<Attempts, String> {
    let options = PlanOptions { top: tried, budget: crate::plan::MAX_BUDGET, ..PlanOptions::default() };
    let reach = CellReach { carton };
    let plan = crate::search::plan(carton, &options, &reach, &mut |_| true).map_err(|e| e.to_string())?;
    let cache = FoldCache::new(carton).ok_or("the cell has no robot")?;
    let mut checker = Checker::new(carton, plan.check.options()).map_err(|e| e.to_string())?;
    let (mut paper, mut ours, mut ours_first, mut runs) = (None, None, None, None);
    let mut alone_before = 0;
    for (i, s) in plan.sequences.iter().enumerate() {
        let order: Vec<CreaseId> = parse_order(carton, &s.order).map_err(|e| e.to_string())?;
        let (alone, whole) = cache.runs(&mut checker, &order);
        if alone && ours_first.is_none() {
            ours_first = Some(s.order.clone());
        }
        if whole {
            (paper, ours, runs) = (Some(i + 1), Some(alone_before + 1), Some(s.order.clone()));
            break;
        }
        if alone {
            alone_before += 1;
        }
    }
    Ok(Attempts { folds_run: cache.judged(), plan, paper, ours, ours_first, runs })
}

/// One carton's row.
fn study_one(style: &str, params: &PresetParams, tried: usize) -> Result<StudyRow, String> {
    let carton = study_carton(style, params)?;
    let Attempts { plan, paper, ours, ours_first, runs, folds_run } =
        attempts(&carton, tried).map_err(|e| format!("{style}: {e}"))?;
    // Our first-ranked sequence, or the paper's first when no listed sequence has all its folds
    // run alone (ours is then one with the fewest that do not, which only the full criterion
    // finds; the export refuses either).
    let ours_first = ours_first.or_else(|| plan.sequences.first().map(|s| s.order.clone()));
    let (export, rapid_clean) = match ours_first {
        None => ("no sequence".to_owned(), true),
        Some(order) => {
            let o = ExportOptions {
                check: plan.check.options(),
                rank: Some(1),
                rank_by: [Criterion::Executable, Criterion::AerialFolds, Criterion::MaxDim]
                    .iter()
                    .map(|c| c.name().to_owned())
                    .collect(),
                ..ExportOptions::default()
            };
            match gofa_program(&carton, &order, &o) {
                Ok(program) => {
                    let text = rapid(&program);
                    let moves = text.lines().filter(|l| l.trim_start().starts_with("Move")).count();
                    (
                        format!("ok: {} primitives, {moves} moves, 0 unverified", program.primitives.len()),
                        rapid_is_clean(&text),
                    )
                }
                Err(e) => (format!("refused at {}: {}", e.path, e.message), true),
            }
        }
    };
    Ok(StudyRow {
        style: style.to_owned(),
        l: params.l.unwrap_or(0.0),
        w: params.w.unwrap_or(0.0),
        h: params.h.unwrap_or(0.0),
        t: params.t.unwrap_or(0.0),
        sequences: plan.count.clone().unwrap_or_else(|| "unknown".to_owned()),
        listed: plan.sequences.len(),
        folds_run,
        paper_attempts: paper,
        our_attempts: ours,
        runs,
        export,
        rapid_clean,
    })
}

/// Whether a RAPID module is ASCII and every move's zone is one of RAPID's predefined zonedata.
#[must_use]
pub fn rapid_is_clean(text: &str) -> bool {
    text.is_ascii()
        && text.lines().map(str::trim_start).filter(|l| l.starts_with("Move")).all(|l| {
            let args: Vec<&str> = l.trim_end_matches(';').split(", ").collect();
            let zone = if l.starts_with("MoveC ") { args.get(3) } else { args.get(2) };
            zone.is_some_and(|z| ZONES.contains(z))
        })
}

/// The study as CSV: one line per carton.
#[must_use]
pub fn csv(study: &Study) -> String {
    let mut out = String::from(
        "style,L,W,H,t,sequences,listed,foldsRun,paperAttempts,ourAttempts,runs,export,rapidClean\n",
    );
    let opt = |v: Option<usize>| v.map_or_else(String::new, |v| v.to_string());
    for r in &study.rows {
        out += &format!(
            "{},{},{},{},{},{},{},{},{},{},\"{}\",\"{}\",{}\n",
            r.style,
            r.l,
            r.w,
            r.h,
            r.t,
            r.sequences,
            r.listed,
            r.folds_run,
            opt(r.paper_attempts),
            opt(r.our_attempts),
            r.runs.as_ref().map_or_else(String::new, |o| o.join(" ")),
            r.export.replace('"', "'"),
            r.rapid_clean
        );
    }
    out
}

/// The study as an SVG chart: per carton, the attempts to the first sequence that runs under
/// each ranking (a log scale), a cross where none runs.
#[must_use]
pub fn svg(study: &Study) -> String {
    let n = study.rows.len().max(1);
    let (left, top, bar, height) = (60.0, 30.0, 18.0, 240.0);
    let width = left + n as f64 * bar * 2.5 + 110.0;
    let most =
        study.rows.iter().filter_map(|r| r.paper_attempts.max(r.our_attempts)).max().unwrap_or(1).max(10);
    let decades = (most as f64).log10().ceil().max(1.0);
    let y = |a: usize| top + height * (1.0 - (a as f64).log10() / decades);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{:.0}\" \
         font-family=\"sans-serif\" font-size=\"10\">\n",
        top + height + 150.0
    );
    s += "<text x=\"10\" y=\"16\" font-size=\"12\">Attempts to the first sequence that runs \
          (log scale): grey the paper's ranking, blue ours; x: none runs</text>\n";
    for k in 0..=decades as u32 {
        let v = 10usize.pow(k);
        let yy = y(v);
        s += &format!(
            "<line x1=\"{left}\" x2=\"{:.0}\" y1=\"{yy:.1}\" y2=\"{yy:.1}\" stroke=\"#ddd\"/>\
             <text x=\"{:.0}\" y=\"{:.1}\" text-anchor=\"end\">{v}</text>\n",
            width - 10.0,
            left - 4.0,
            yy + 3.0
        );
    }
    let base = top + height;
    for (i, r) in study.rows.iter().enumerate() {
        let x = left + i as f64 * bar * 2.5 + 4.0;
        for (k, (a, colour)) in [(r.paper_attempts, "#999"), (r.our_attempts, "#2a6fdb")].iter().enumerate() {
            let bx = x + k as f64 * bar;
            match a {
                Some(a) => {
                    // One attempt still shows: a bar from just under 1.
                    let top_y = y(*a).min(base - 3.0);
                    s += &format!(
                        "<rect x=\"{bx:.1}\" y=\"{top_y:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{colour}\"/>\n",
                        bar - 2.0,
                        base - top_y
                    );
                }
                None => {
                    s += &format!(
                        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" fill=\"{colour}\">x</text>\n",
                        bx + bar / 2.0,
                        base - 3.0
                    );
                }
            }
        }
        s += &format!(
            "<text transform=\"translate({:.1},{:.1}) rotate(60)\">{} {}x{}x{} t{}</text>\n",
            x + 4.0,
            base + 8.0,
            r.style,
            r.l,
            r.w,
            r.h,
            r.t
        );
    }
    s += "</svg>\n";
    s
}
