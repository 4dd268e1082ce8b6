//! The `cartonfold` command line: presets, plans and the benchmark.

use std::collections::BTreeMap;
use std::process::ExitCode;

use cartonfold::ExportOptions;
use cartonfold::{paper_cell, CellSpec, CELL_FORMAT};
use cartonfold::{preset, presets, Carton, Plan, PlanOptions, PresetParams};
use cartonfold::{Criterion, ErrorCode};
use cartonfold::{Format, ImportOptions};
use cartonfold::{PlanOptionsSpec, Progress, RankSpec};
use clap::{Args, Parser, Subcommand};

mod bench;

/// Plans how a robot folds a flat carton blank into a box.
///
/// Lengths in mm, angles in degrees, positive angles are valley folds.
#[derive(Parser)]
#[command(name = "cartonfold", version, after_help = EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

const EXIT_CODES: &str = "\
Exit codes: 0 done; 2 bad input (a file, an option or a carton the planner refuses: the message
names the field); 1 any other failure (an output file that cannot be written, a bench that cannot
run).";

#[derive(Subcommand)]
enum Command {
    /// Lists the presets: name, creases, default sizes, description.
    Presets,
    /// Prints a preset's carton JSON; --cf2/--dxf/--fold also write its blank as a dieline.
    Preset {
        /// A preset name (see `cartonfold presets`).
        name: String,
        #[command(flatten)]
        size: Size,
        /// Writes the blank as CF2.
        #[arg(long, value_name = "out.cf2")]
        cf2: Option<String>,
        /// Writes the blank as DXF.
        #[arg(long, value_name = "out.dxf")]
        dxf: Option<String>,
        /// Writes the blank as a FOLD crease pattern.
        #[arg(long, value_name = "out.fold")]
        fold: Option<String>,
    },
    /// Reads a dieline (.fold, .cf2 or .dxf) and prints the carton JSON; warnings go to stderr.
    Import {
        /// The dieline file.
        file: String,
        #[command(flatten)]
        import: ImportArgs,
    },
    /// Plans a carton: every valid fold order counted, the best listed (cartonfold/plan@1 JSON).
    ///
    /// A long plan shows its progress on stderr when stderr is a terminal.
    Plan(Box<PlanArgs>),
    /// Tries robot base placements around the blank and reports, for each, how many folds of
    /// the best-ranked sequences the arm can run as motions (one joint branch, the whole arm
    /// clear); the best placement first. --write-cell writes it as a cell file for --cell.
    Suggest(Box<SuggestArgs>),
    /// The paper's future work: over every style at five sizes (board 0.5–5 mm), with the
    /// paper's cell, how many sequences each ranking has the robot try before one runs as a
    /// motion (the paper's aerial, maxDim against ours, executable first); our first-ranked
    /// sequence of each exported. Prints the table and the totals.
    Study(StudyArgs),
    /// Measures the planner (native and wasm side by side) and prints the tables.
    ///
    /// The wasm side runs the built package (scripts/build-wasm) under `node`, or under the node
    /// binary that the environment variable CARTONFOLD_NODE names; the tables name its version.
    Bench {
        /// Fewer repetitions.
        #[arg(long)]
        quick: bool,
        /// Only the larger cartons' table (the scale benchmark).
        #[arg(long)]
        scale: bool,
    },
}

/// `cartonfold plan`.
#[derive(Args)]
struct PlanArgs {
    #[command(flatten)]
    carton: CartonArgs,
    #[command(flatten)]
    search: SearchArgs,
    /// A ranked table instead of JSON.
    #[arg(long)]
    table: bool,
    /// Replaces the carton's cell: `paper` (the paper's cell placed for this blank) or a
    /// cartonfold/cell@1 file.
    #[arg(long, value_name = "paper|cell.json")]
    cell: Option<String>,
    /// Writes the sequence ranked --pick as a GoFa program (JSON).
    #[arg(long, value_name = "out.json")]
    gofa: Option<String>,
    /// Writes the sequence ranked --pick as a RAPID module.
    #[arg(long, value_name = "out.mod")]
    rapid: Option<String>,
    /// Writes the sequence ranked --pick as a multi-frame FOLD animation.
    #[arg(long, value_name = "out.fold")]
    fold: Option<String>,
    /// The rank of the sequence --gofa, --rapid and --fold write.
    #[arg(long, value_name = "RANK", default_value_t = 1)]
    pick: usize,
    /// Writes --gofa and --rapid even when the program is not verified safe (a tool that hits
    /// something, a target out of reach or below the bench), each such point marked; without it
    /// such a program is refused, naming the fold.
    #[arg(long)]
    draft: bool,
}

/// The carton a command plans: its source, and how to size or read it.
#[derive(Args)]
struct CartonArgs {
    /// FILE.json (a cartonfold/carton@1 spec), a dieline FILE.(fold|cf2|dxf), or preset:NAME.
    source: String,
    #[command(flatten)]
    size: Size,
    #[command(flatten)]
    import: ImportArgs,
}

impl CartonArgs {
    fn load(&self) -> Result<Carton, Fail> {
        load(&self.source, &self.size, &self.import)
    }
}

/// `cartonfold suggest`.
#[derive(Args)]
struct SuggestArgs {
    #[command(flatten)]
    carton: CartonArgs,
    #[command(flatten)]
    search: SearchArgs,
    /// The cell whose robot is moved: `paper` or a cartonfold/cell@1 file (default: the
    /// carton's, completed by the paper's as the export does).
    #[arg(long, value_name = "paper|cell.json")]
    cell: Option<String>,
    /// Writes the best placement's cell (cartonfold/cell@1) to this file.
    #[arg(long, value_name = "out.json")]
    write_cell: Option<String>,
}

/// `cartonfold study`.
#[derive(Args)]
struct StudyArgs {
    /// Only these styles (comma-separated preset names; default every one).
    #[arg(long, value_name = "tray,...")]
    styles: Option<String>,
    /// How many of the paper's ranked sequences are tried per carton.
    #[arg(long, value_name = "N", default_value_t = cartonfold::study::TRIED)]
    tried: usize,
    /// Writes the rows as CSV.
    #[arg(long, value_name = "out.csv")]
    csv: Option<String>,
    /// Writes the study (rows and totals) as JSON.
    #[arg(long, value_name = "out.json")]
    json: Option<String>,
    /// Writes the chart of attempts per carton as SVG.
    #[arg(long, value_name = "out.svg")]
    svg: Option<String>,
}

/// A preset's sizes (mm), over its defaults.
#[derive(Args)]
struct Size {
    /// Length (preset sources only).
    #[arg(long = "L", value_name = "MM")]
    l: Option<f64>,
    /// Width (preset sources only).
    #[arg(long = "W", value_name = "MM")]
    w: Option<f64>,
    /// Height (preset sources only).
    #[arg(long = "H", value_name = "MM")]
    h: Option<f64>,
    /// Board thickness (preset sources only).
    #[arg(long = "t", value_name = "MM")]
    t: Option<f64>,
}

impl Size {
    fn given(&self) -> bool {
        [self.l, self.w, self.h, self.t].iter().any(Option::is_some)
    }

    fn params(&self) -> PresetParams {
        PresetParams { l: self.l, w: self.w, h: self.h, t: self.t }
    }
}

/// How a dieline is read (dieline sources only); a flag overrides the options file.
#[derive(Args)]
struct ImportArgs {
    /// The panel that stays on the bench (default: the largest).
    #[arg(long, value_name = "PANEL")]
    base: Option<String>,
    /// Final angles by crease id, as JSON: {"c3": 180, ...}.
    #[arg(long, value_name = "angles.json")]
    angles: Option<String>,
    /// The drawing shows the outside: turn the blank over.
    #[arg(long)]
    flip: bool,
    /// Board thickness (mm).
    #[arg(long, value_name = "MM")]
    thickness: Option<f64>,
    /// The length unit of the drawing's coordinates (needed for a FOLD file without frame_unit).
    #[arg(long, value_name = "mm|cm|m|in|ft|pt")]
    unit: Option<String>,
    /// Millimetres per drawing unit, instead of --unit.
    #[arg(long, value_name = "MM_PER_UNIT")]
    scale: Option<f64>,
    /// Line ends closer than this meet (mm).
    #[arg(long, value_name = "MM")]
    snap: Option<f64>,
    /// How far a crease may stop short of a line and be extended to it (mm, default 1.5).
    #[arg(long, value_name = "MM")]
    crease_offset: Option<f64>,
    /// Also move creases drawn up to --crease-offset off the panel edge onto it.
    #[arg(long)]
    snap_offset_creases: bool,
    /// Import options as JSON (also CF2 lineTypes, DXF layers and colors mapped to "cut",
    /// "crease" or "ignore").
    #[arg(long, value_name = "import-options.json")]
    options: Option<String>,
}

impl ImportArgs {
    fn given(&self) -> bool {
        self.base.is_some()
            || self.angles.is_some()
            || self.flip
            || self.thickness.is_some()
            || self.unit.is_some()
            || self.scale.is_some()
            || self.snap.is_some()
            || self.crease_offset.is_some()
            || self.snap_offset_creases
            || self.options.is_some()
    }

    fn options(&self) -> Result<ImportOptions, Fail> {
        let mut options: ImportOptions = match &self.options {
            Some(path) => read_json(path)?,
            None => ImportOptions::default(),
        };
        if let Some(path) = &self.angles {
            let angles: BTreeMap<String, f64> = read_json(path)?;
            options.angles.extend(angles);
        }
        options.base = self.base.clone().or(options.base);
        options.unit = self.unit.clone().or(options.unit);
        options.thickness = self.thickness.or(options.thickness);
        options.snap = self.snap.or(options.snap);
        options.scale = self.scale.or(options.scale);
        options.crease_offset = self.crease_offset.or(options.crease_offset);
        options.flip |= self.flip;
        options.snap_offset_creases |= self.snap_offset_creases;
        Ok(options)
    }
}

/// The search's options (`cartonfold/plan@1` options).
#[derive(Args)]
struct SearchArgs {
    /// Criteria, most important first: volume, maxDim, aerial, aerialFolds, outOfReach.
    #[arg(long, value_name = "aerial,maxDim,...")]
    rank: Option<String>,
    /// How many ranked sequences to list.
    #[arg(long, value_name = "K")]
    top: Option<usize>,
    /// The most sequences the tree search enumerates.
    #[arg(long, value_name = "N")]
    max_sequences: Option<usize>,
    /// memo (every folded set once) or tree (the paper's search).
    #[arg(long, value_name = "memo|tree")]
    mode: Option<String>,
    /// continuous (swept, the default) or sampled.
    #[arg(long, value_name = "continuous|sampled")]
    check: Option<String>,
    /// The sampled check's step (degrees).
    #[arg(long, value_name = "DEG")]
    tolerance_angle: Option<f64>,
    /// Penetration that counts as contact (mm).
    #[arg(long, value_name = "MM")]
    contact_tolerance: Option<f64>,
    /// The most folded sets the counting search visits.
    #[arg(long, value_name = "N")]
    max_states: Option<usize>,
    /// The most work units a plan may spend (default 300000000, about a second here).
    #[arg(long, value_name = "UNITS")]
    budget: Option<u64>,
    /// Check every fold directly, without the verdict caches.
    #[arg(long)]
    no_relevance: bool,
    /// Find the exact top K without counting every sequence.
    #[arg(long)]
    no_count: bool,
    /// Do not count independent groups of creases apart (a carton with more folded sets than
    /// --max-states is then not counted).
    #[arg(long)]
    no_groups: bool,
    /// Visit every reachable folded set of a carton with more than --max-states possible ones
    /// (not only the live ones, those that can still be completed).
    #[arg(long)]
    no_live: bool,
}

/// Why a command failed: its input (exit 2) or anything else (exit 1).
enum Fail {
    Input(String),
    Other(String),
}

impl From<String> for Fail {
    fn from(message: String) -> Self {
        Fail::Input(message)
    }
}

impl From<&str> for Fail {
    fn from(message: &str) -> Self {
        Fail::Input(message.to_owned())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(out) => {
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(Fail::Input(message)) => {
            eprintln!("cartonfold: {message}");
            ExitCode::from(2)
        }
        Err(Fail::Other(message)) => {
            eprintln!("cartonfold: {message}");
            ExitCode::from(1)
        }
    }
}

/// Writes an output file; a failure is not the input's fault.
fn write(path: &str, text: &str) -> Result<(), Fail> {
    std::fs::write(path, text).map_err(|e| Fail::Other(format!("{path}: {e}")))
}

fn run(command: Command) -> Result<String, Fail> {
    match command {
        Command::Presets => {
            let mut out = String::new();
            for p in presets() {
                let [l, w, h, t] = p.defaults;
                out += &format!(
                    "{:<12} {:>2} creases  L={l} W={w} H={h} t={t}  {}\n",
                    p.name, p.creases, p.description
                );
            }
            Ok(out)
        }
        Command::Preset { name, size, cf2, dxf, fold } => {
            let spec = preset(&name, &size.params()).map_err(|e| e.to_string())?;
            write_dielines(&spec, &[(cf2, Format::Cf2), (dxf, Format::Dxf), (fold, Format::Fold)])?;
            Ok(json(&spec)?)
        }
        Command::Import { file, import } => {
            let carton = import_file(&file, &import.options()?)?;
            Ok(json(&carton.spec())?)
        }
        Command::Plan(plan) => {
            let PlanArgs { carton, search, table, cell, gofa, rapid, fold, pick, draft } = *plan;
            let mut carton = carton.load()?;
            if let Some(cell) = cell {
                carton = with_cell(&carton, &cell)?;
            }
            let options = plan_options(&search)?;
            let plan = plan_with_progress_line(&carton, &options)?;
            if gofa.is_some() || rapid.is_some() {
                export(&carton, &plan, pick, draft, gofa.as_deref(), rapid.as_deref())?;
            }
            if let Some(path) = fold {
                let chosen = picked(&plan, pick)?;
                let text = cartonfold::fold_frames(&carton, &chosen.order).map_err(|e| e.to_string())?;
                write(&path, &(text + "\n"))?;
            }
            Ok(if table { render_table(&plan) } else { plan.to_json() + "\n" })
        }
        Command::Suggest(args) => suggest(*args),
        Command::Study(args) => study(&args),
        // A bench that cannot run (no wasm build, no node) is not bad input.
        Command::Bench { quick, scale } => bench::run(quick, scale).map_err(Fail::Other),
    }
}

/// `cartonfold study`: the table, one row per carton, and the totals under each ranking.
fn study(args: &StudyArgs) -> Result<String, Fail> {
    use cartonfold::study;
    let mut cartons = study::sweep();
    if let Some(list) = &args.styles {
        let wanted: Vec<&str> = list.split(',').map(str::trim).collect();
        for w in &wanted {
            if !cartons.iter().any(|(s, _)| s == w) {
                return Err(Fail::Input(format!("--styles: no preset style \"{w}\"")));
            }
        }
        cartons.retain(|(s, _)| wanted.contains(&s.as_str()));
    }
    if args.tried == 0 {
        return Err(Fail::Input("--tried: at least one sequence must be tried".to_owned()));
    }
    let line = |r: &study::StudyRow| {
        let a = |v: Option<usize>| v.map_or_else(|| "none".to_owned(), |v| v.to_string());
        format!(
            "{:<15} {:>4}x{:<4}x{:>4} t{:<4} {:>9} {:>6} {:>6} {:>7} {:>5}  {}",
            r.style,
            r.l,
            r.w,
            r.h,
            r.t,
            r.sequences,
            r.listed,
            r.folds_run,
            a(r.paper_attempts),
            a(r.our_attempts),
            // The refusal's place only (the CSV and JSON have its reason).
            r.export.split(": ").next().unwrap_or_default()
        )
    };
    eprintln!("studying {} cartons, up to {} sequences each ...", cartons.len(), args.tried);
    let result = study::study(&cartons, args.tried, &|r| eprintln!("  {}", line(r))).map_err(Fail::Input)?;
    let write = |path: &Option<String>, text: String| -> Result<(), Fail> {
        match path {
            Some(p) => std::fs::write(p, text).map_err(|e| Fail::Other(format!("{p}: {e}"))),
            None => Ok(()),
        }
    };
    write(&args.csv, study::csv(&result))?;
    write(&args.json, serde_json::to_string_pretty(&result).map_err(|e| Fail::Other(e.to_string()))? + "\n")?;
    write(&args.svg, study::svg(&result))?;
    let mut out = format!(
        "{:<15} {:>14} {:<5} {:>9} {:>6} {:>6} {:>7} {:>5}  {}\n",
        "style",
        "L x W x H",
        "t",
        "sequences",
        "tried",
        "folds",
        "paper",
        "ours",
        "our first-ranked, exported"
    );
    for r in &result.rows {
        out += &line(r);
        out.push('\n');
    }
    out += "\nranking                                  first try  runnable  mean attempts  most  none\n";
    for t in &result.totals {
        out += &format!(
            "{:<40} {:>9} {:>9} {:>14} {:>5} {:>5}\n",
            t.ranking, t.first_try, t.runnable, t.mean_attempts, t.most_attempts, t.none
        );
    }
    Ok(out)
}

/// `cartonfold suggest`: the placements' table, best first (most sequences every fold of which
/// runs, then most executable folds in one sequence, then in all; ties keep the order tried).
fn suggest(args: SuggestArgs) -> Result<String, Fail> {
    use cartonfold::{placements, suggest};
    let SuggestArgs { carton, mut search, cell, write_cell } = args;
    let mut carton = carton.load()?;
    if let Some(cell) = cell {
        carton = with_cell(&carton, &cell)?;
    }
    let template = match cartonfold::export_cell(&carton) {
        Some((spec, _)) => spec,
        None => carton.spec().cell.clone().ok_or("the carton has no cell")?,
    };
    search.top = Some(search.top.unwrap_or(3));
    let options = plan_options(&search)?;
    let plan =
        plan_with_progress_line(&carton.with_cell(template.clone()).map_err(|e| e.to_string())?, &options)?;
    let orders = plan
        .sequences
        .iter()
        .map(|s| cartonfold::parse_order(&carton, &s.order).map_err(|e| Fail::Other(e.to_string())))
        .collect::<Result<Vec<_>, _>>()?;
    let tried = placements(&carton);
    let judged = suggest(&carton, &template, &tried, &orders).map_err(Fail::Input)?;
    let score = |j: &[cartonfold::SequenceMotion]| {
        let whole = j.iter().filter(|s| s.executable == s.folds).count();
        let most = j.iter().map(|s| s.executable).max().unwrap_or(0);
        let all: usize = j.iter().map(|s| s.executable).sum();
        (whole, most, all)
    };
    let mut rows: Vec<usize> = (0..tried.len()).collect();
    rows.sort_by(|&a, &b| score(&judged[b]).cmp(&score(&judged[a])));
    let folds = orders.first().map_or(0, Vec::len);
    let mut out = format!(
        "{} placements × the {} best sequences ({}); executable folds of each sequence, of {folds}:\n",
        tried.len(),
        orders.len(),
        plan.rank_by.join(",")
    );
    for &r in &rows {
        let p = &tried[r];
        let counts: Vec<String> = judged[r].iter().map(|s| s.executable.to_string()).collect();
        let _ = std::fmt::Write::write_fmt(
            &mut out,
            format_args!(
                "{:<36} base {:>7.1} {:>7.1} yaw {:>6.1}  {}\n",
                p.label,
                p.position[0],
                p.position[1],
                p.yaw,
                counts.join(" ")
            ),
        );
    }
    let best = &tried[rows[0]];
    let failure =
        judged[rows[0]].iter().max_by_key(|s| s.executable).and_then(|s| s.first_failure.clone()).map(
            |(c, why)| {
                format!("; its best sequence first stops at crease {}: {why}", carton.creases()[c.index()].id)
            },
        );
    out += &format!("best: {}{}\n", best.label, failure.unwrap_or_default());
    if let Some(path) = write_cell {
        let mut spec = template;
        spec.format = Some(CELL_FORMAT.to_owned());
        if let Some(robot) = spec.robot.as_mut() {
            robot.position = best.position;
            robot.yaw = best.yaw;
        }
        write(&path, &json(&spec)?)?;
    }
    Ok(out)
}

fn json<T: serde::Serialize>(value: &T) -> Result<String, Fail> {
    serde_json::to_string_pretty(value).map(|t| t + "\n").map_err(|e| Fail::Other(e.to_string()))
}

/// Plans, with a progress line on stderr when it is a terminal (overwritten in place, cleared
/// at the end); silent when stderr is a file or a pipe.
fn plan_with_progress_line(carton: &Carton, options: &PlanOptions) -> Result<Plan, Fail> {
    use std::io::{IsTerminal, Write};
    let terminal = std::io::stderr().is_terminal();
    let start = std::time::Instant::now();
    let mut shown = false;
    let mut last = start;
    let mut progress = |p: Progress| {
        let now = std::time::Instant::now();
        if terminal
            && now.duration_since(start).as_millis() >= 500
            && now.duration_since(last).as_millis() >= 200
        {
            last = now;
            shown = true;
            let budget = 100.0 * p.work as f64 / p.budget.max(1) as f64;
            eprint!(
                "\rcartonfold: {} / {} folded sets, {} sequences, {budget:.0} % of the budget, {:.1} s ",
                p.states_done,
                p.states_total,
                p.sequences_found,
                now.duration_since(start).as_secs_f64()
            );
            let _ = std::io::stderr().flush();
        }
        true
    };
    let plan = cartonfold::plan_with_progress(carton, options, &mut progress);
    if shown {
        eprint!("\r\x1b[2K");
    }
    plan.map_err(|e| Fail::Input(e.to_string()))
}

fn load(source: &str, size: &Size, import: &ImportArgs) -> Result<Carton, Fail> {
    if let Some(name) = source.strip_prefix("preset:") {
        if import.given() {
            return Err("the import options apply to dieline sources only".into());
        }
        let spec = preset(name, &size.params()).map_err(|e| e.to_string())?;
        return Ok(Carton::from_spec(spec).map_err(|e| e.to_string())?);
    }
    if size.given() {
        return Err("--L, --W, --H and --t apply to preset:NAME sources only".into());
    }
    if Format::from_path(source).is_some() {
        let carton = import_file(source, &import.options()?)?;
        if carton.name().is_empty() {
            // DXF has no title: the plan names the file.
            let file = std::path::Path::new(source).file_name().map(|n| n.to_string_lossy().into_owned());
            return Ok(carton.renamed(&file.unwrap_or_default()));
        }
        return Ok(carton);
    }
    if import.given() {
        return Err("the import options apply to dieline sources only".into());
    }
    let text = std::fs::read_to_string(source).map_err(|e| format!("{source}: {e}"))?;
    Ok(Carton::from_json(&text).map_err(|e| format!("{source}: {e}"))?)
}

/// Reads a JSON file into `T`, naming the field at fault.
fn read_json<T: cartonfold::FromJson>(path: &str) -> Result<T, Fail> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    Ok(cartonfold::from_json(&text).map_err(|e| format!("{path}: {e}"))?)
}

/// Imports a FOLD, CF2 or DXF file (by its extension), printing its warnings on stderr.
fn import_file(path: &str, options: &ImportOptions) -> Result<Carton, String> {
    let format = Format::from_path(path).ok_or_else(|| format!("{path}: not a .fold, .cf2 or .dxf file"))?;
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let imported = cartonfold::import_dieline(&text, format, options).map_err(|e| format!("{path}: {e}"))?;
    for w in &imported.warnings {
        eprintln!("cartonfold: {path}: warning: {w}");
    }
    Ok(imported.carton)
}

/// Writes the blank of `spec` to each `(path, format)` given.
fn write_dielines(spec: &cartonfold::CartonSpec, files: &[(Option<String>, Format)]) -> Result<(), Fail> {
    if files.iter().all(|(path, _)| path.is_none()) {
        return Ok(());
    }
    let carton = Carton::from_spec(spec.clone()).map_err(|e| e.to_string())?;
    for (path, format) in files {
        if let Some(path) = path {
            let mut text = cartonfold::write_dieline(&carton, *format);
            if !text.ends_with('\n') {
                text.push('\n');
            }
            write(path, &text)?;
        }
    }
    Ok(())
}

fn picked(plan: &Plan, pick: usize) -> Result<&cartonfold::RankedSequence, String> {
    plan.sequences.iter().find(|s| s.rank == pick).ok_or_else(|| {
        format!("--pick: rank {pick} is not among the {} listed sequences", plan.sequences.len())
    })
}

/// Writes the program for the sequence ranked `pick` as JSON and/or RAPID, checked as the plan
/// checked it; a draft writes an unsafe program marked instead of refusing it.
fn export(
    carton: &Carton,
    plan: &Plan,
    pick: usize,
    draft: bool,
    gofa: Option<&str>,
    rapid: Option<&str>,
) -> Result<(), Fail> {
    let chosen = picked(plan, pick)?;
    let options = ExportOptions { allow_unsafe: draft, ..ExportOptions::of_plan(plan, pick) };
    // A refused unsafe program is not bad input: the sequence is valid, the cell cannot run it.
    let program = cartonfold::gofa_program(carton, &chosen.order, &options).map_err(|e| {
        if e.code == ErrorCode::Unsafe {
            Fail::Other(format!("--pick {pick}: {e}"))
        } else {
            Fail::Input(format!("--pick {pick}: {e}"))
        }
    })?;
    for line in &program.header.unverified {
        eprintln!("cartonfold: warning: the draft program is not verified safe: {line}");
    }
    if let Some(path) = gofa {
        write(path, &json(&program)?)?;
    }
    if let Some(path) = rapid {
        write(path, &cartonfold::rapid(&program))?;
    }
    Ok(())
}

/// `--cell paper` (the paper's cell, placed for this blank) or a `cartonfold/cell@1` file.
fn with_cell(carton: &Carton, source: &str) -> Result<Carton, String> {
    let spec = if source == "paper" {
        paper_cell(carton)
    } else {
        let text = std::fs::read_to_string(source).map_err(|e| format!("{source}: {e}"))?;
        let spec: CellSpec = cartonfold::from_json(&text).map_err(|e| format!("{source}: {e}"))?;
        if spec.format.as_deref() != Some(CELL_FORMAT) {
            return Err(format!("{source}: format: expected \"{CELL_FORMAT}\""));
        }
        spec
    };
    carton.with_cell(spec).map_err(|e| format!("{source}: {e}"))
}

fn plan_options(search: &SearchArgs) -> Result<PlanOptions, Fail> {
    let spec = PlanOptionsSpec {
        rank: search.rank.clone().map(RankSpec::Text),
        top: search.top,
        max_sequences: search.max_sequences,
        mode: search.mode.clone(),
        check: search.check.clone(),
        tolerance_angle: search.tolerance_angle,
        contact_tolerance: search.contact_tolerance,
        max_states: search.max_states,
        budget: search.budget,
        relevance: search.no_relevance.then_some(false),
        count: search.no_count.then_some(false),
        groups: search.no_groups.then_some(false),
        live: search.no_live.then_some(false),
    };
    Ok(spec.to_options().map_err(|e| e.to_string())?)
}

fn render_table(plan: &Plan) -> String {
    let mut out = format!(
        "{}: {} valid sequences of creases [{}] ({} listed, ranked by {})\n\n",
        plan.carton,
        plan.count.as_deref().unwrap_or("?"),
        plan.creases.join(", "),
        plan.sequences.len(),
        plan.rank_by.join(", ")
    );
    out += &format!("{:>5}  {:<40}", "rank", "order");
    for c in Criterion::TABLE {
        let (heading, width, _) = c.info().column;
        out += &format!(" {heading:>width$}");
    }
    out += "\n";
    for s in &plan.sequences {
        out += &format!("{:>5}  {:<40}", s.rank, s.order.join(" "));
        for c in Criterion::TABLE {
            let (_, width, decimals) = c.info().column;
            match s.metrics.get(c) {
                Some(v) => out += &format!(" {v:>width$.decimals$}"),
                None => out += &format!(" {:>width$}", "-"),
            }
        }
        out += "\n";
    }
    if !plan.final_overlaps.is_empty() {
        out += "\nfolded, these bodies are inside each other (no order can avoid it):\n";
        for o in &plan.final_overlaps {
            out += &format!("  {} and {}: {} mm\n", o.a, o.b, o.depth);
        }
    }
    if !plan.blocked.is_empty() {
        out += "\nblocked folds (first contact, smallest folded set):\n";
        for b in &plan.blocked {
            out += &format!(
                "  crease {:<12} after [{}]: {} hits {} at {}° ({} folded sets)\n",
                b.crease,
                b.folded.join(", "),
                b.moving,
                b.other,
                b.angle,
                b.states
            );
        }
    }
    out += &format!(
        "\n{} folded sets expanded, {} folds checked, {} collision queries\n",
        plan.stats.states_expanded, plan.stats.transitions_checked, plan.stats.collision_queries
    );
    out
}
