//! The `cartonfold` command line: presets, plans and the benchmark.

use std::collections::BTreeMap;
use std::process::ExitCode;

use cartonfold::cell::{paper_cell, CellSpec, CELL_FORMAT};
use cartonfold::dieline::{self, Format, ImportOptions};
use cartonfold::search::{PlanOptionsSpec, RankSpec};
use cartonfold::{preset, presets, Carton, Plan, PlanOptions, PresetParams};

mod bench;

const USAGE: &str = "\
usage:
  cartonfold presets
  cartonfold preset NAME [--L MM] [--W MM] [--H MM] [--t MM]
                  [--cf2 out.cf2] [--dxf out.dxf] [--fold out.fold]
  cartonfold import FILE.(fold|cf2|dxf) [IMPORT OPTIONS]
  cartonfold plan (FILE.json | FILE.(fold|cf2|dxf) | preset:NAME) [--L MM --W MM --H MM --t MM]
                  [IMPORT OPTIONS] [--fold out.fold]
                  [--rank aerial,maxDim,volume] [--top K] [--max-sequences N]
                  [--mode memo|tree] [--check continuous|sampled] [--tolerance-angle DEG]
                  [--contact-tolerance MM] [--max-states N] [--budget UNITS] [--no-relevance] [--no-count] [--table]
                  [--cell (paper | cell.json)] [--gofa out.json] [--rapid out.mod] [--pick RANK]
  cartonfold bench [--quick]

import options: [--base PANEL] [--angles angles.json] [--flip] [--thickness MM]
                [--unit mm|cm|m|in|ft|pt] [--scale MM_PER_UNIT] [--snap MM] [--crease-offset MM]
                [--snap-offset-creases] [--options import-options.json]
  (angles.json: {\"c3\": 180, ...}; the options file may also map CF2 lineTypes and DXF layers
   and colors to \"cut\", \"crease\" or \"ignore\"; --unit/--scale say what the drawing's
   coordinates are in, needed for a FOLD file without frame_unit; --crease-offset (default
   1.5 mm) is how far a crease may stop short of a line; --snap-offset-creases also moves creases
   drawn that far off the panel edge onto it).

import prints the carton JSON on stdout and its warnings on stderr; preset --cf2/--dxf/--fold
write the preset's blank as a dieline.
plan prints cartonfold/plan@1 JSON on stdout (--table: a ranked table instead); --fold writes
the sequence ranked --pick as a multi-frame FOLD animation.
--cell replaces the carton's cell (paper: the paper's cell placed for this blank);
--gofa/--rapid write the sequence ranked --pick (default 1) as a GoFa program.
--budget bounds a plan's work in counted units (default 300000000, about a second here; the
error says when a plan needs more). Lengths in mm, angles in degrees. Bad input exits with code 2.";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(out) => {
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("cartonfold: {message}");
            ExitCode::from(2)
        }
    }
}

/// Command-line flags as `--name value` pairs, plus the bare words.
struct Flags {
    words: Vec<String>,
    pairs: Vec<(String, String)>,
    switches: Vec<String>,
}

const SWITCHES: [&str; 6] =
    ["--table", "--quick", "--flip", "--snap-offset-creases", "--no-relevance", "--no-count"];

impl Flags {
    fn parse(args: &[String]) -> Result<Self, String> {
        let mut f = Flags { words: Vec::new(), pairs: Vec::new(), switches: Vec::new() };
        let mut it = args.iter();
        while let Some(a) = it.next() {
            if SWITCHES.contains(&a.as_str()) {
                f.switches.push(a.clone());
            } else if let Some(name) = a.strip_prefix("--") {
                let value = it.next().ok_or_else(|| format!("--{name} needs a value"))?;
                f.pairs.push((name.to_owned(), value.clone()));
            } else {
                f.words.push(a.clone());
            }
        }
        Ok(f)
    }

    fn take(&mut self, name: &str) -> Option<String> {
        let i = self.pairs.iter().position(|(n, _)| n == name)?;
        Some(self.pairs.remove(i).1)
    }

    fn number<T: std::str::FromStr>(&mut self, name: &str) -> Result<Option<T>, String> {
        self.take(name)
            .map(|v| v.parse::<T>().map_err(|_| format!("--{name}: \"{v}\" is not a valid number")))
            .transpose()
    }

    fn switch(&mut self, name: &str) -> bool {
        let had = self.switches.iter().any(|s| s == name);
        self.switches.retain(|s| s != name);
        had
    }

    fn done(self) -> Result<(), String> {
        if let Some((n, _)) = self.pairs.first() {
            return Err(format!("unknown option --{n}\n{USAGE}"));
        }
        if let Some(s) = self.switches.first() {
            return Err(format!("option {s} does not apply here\n{USAGE}"));
        }
        Ok(())
    }
}

fn run(args: &[String]) -> Result<String, String> {
    let mut flags = Flags::parse(args)?;
    if flags.words.is_empty() {
        return Err(USAGE.to_owned());
    }
    let command = flags.words.remove(0);
    match command.as_str() {
        "presets" => {
            flags.done()?;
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
        "preset" => {
            let name = flags.words.first().cloned().ok_or("preset needs a NAME")?;
            let params = preset_params(&mut flags)?;
            let files = [
                (flags.take("cf2"), Format::Cf2),
                (flags.take("dxf"), Format::Dxf),
                (flags.take("fold"), Format::Fold),
            ];
            flags.done()?;
            let spec = preset(&name, &params).map_err(|e| e.to_string())?;
            write_dielines(&spec, &files)?;
            Ok(serde_json::to_string_pretty(&spec).map_err(|e| e.to_string())? + "\n")
        }
        "import" => {
            let source =
                flags.words.first().cloned().ok_or("import needs FILE.fold, FILE.cf2 or FILE.dxf")?;
            let options = import_options(&mut flags)?;
            flags.done()?;
            let carton = import_file(&source, &options)?;
            Ok(serde_json::to_string_pretty(&carton.spec).map_err(|e| e.to_string())? + "\n")
        }
        "plan" => {
            let source = flags.words.first().cloned().ok_or("plan needs FILE.json or preset:NAME")?;
            let mut carton = load(&source, &mut flags)?;
            if let Some(cell) = flags.take("cell") {
                carton = with_cell(&carton, &cell)?;
            }
            let table = flags.switch("--table");
            let gofa = flags.take("gofa");
            let rapid = flags.take("rapid");
            let fold = flags.take("fold");
            let pick: usize = flags.number("pick")?.unwrap_or(1);
            let options = plan_options(&mut flags)?;
            flags.done()?;
            let plan = cartonfold::plan(&carton, &options).map_err(|e| e.to_string())?;
            if gofa.is_some() || rapid.is_some() {
                export(&carton, &plan, pick, gofa.as_deref(), rapid.as_deref())?;
            }
            if let Some(path) = fold {
                let chosen = picked(&plan, pick)?;
                let text = dieline::fold::frames(&carton, &chosen.order).map_err(|e| e.to_string())?;
                std::fs::write(&path, text + "\n").map_err(|e| format!("{path}: {e}"))?;
            }
            Ok(if table { render_table(&plan) } else { plan.to_json() + "\n" })
        }
        "bench" => {
            let quick = flags.switch("--quick");
            flags.done()?;
            bench::run(quick)
        }
        other => Err(format!("unknown command \"{other}\"\n{USAGE}")),
    }
}

fn preset_params(flags: &mut Flags) -> Result<PresetParams, String> {
    Ok(PresetParams {
        l: flags.number("L")?,
        w: flags.number("W")?,
        h: flags.number("H")?,
        t: flags.number("t")?,
    })
}

fn load(source: &str, flags: &mut Flags) -> Result<Carton, String> {
    if let Some(name) = source.strip_prefix("preset:") {
        let params = preset_params(flags)?;
        let spec = preset(name, &params).map_err(|e| e.to_string())?;
        return Carton::from_spec(spec).map_err(|e| e.to_string());
    }
    if Format::from_path(source).is_some() {
        let options = import_options(flags)?;
        let mut carton = import_file(source, &options)?;
        if carton.name.is_empty() {
            // DXF has no title: the plan names the file.
            let file = std::path::Path::new(source).file_name().map(|n| n.to_string_lossy().into_owned());
            carton.name = file.unwrap_or_default();
            carton.spec.name.clone_from(&carton.name);
        }
        return Ok(carton);
    }
    let text = std::fs::read_to_string(source).map_err(|e| format!("{source}: {e}"))?;
    Carton::from_json(&text).map_err(|e| format!("{source}: {e}"))
}

/// Reads a JSON file into `T`, naming the field at fault.
fn read_json<T: serde::de::DeserializeOwned>(path: &str) -> Result<T, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    cartonfold::json::from_str(&text).map_err(|e| format!("{path}: {e}"))
}

fn import_options(flags: &mut Flags) -> Result<ImportOptions, String> {
    let mut options: ImportOptions = match flags.take("options") {
        Some(path) => read_json(&path)?,
        None => ImportOptions::default(),
    };
    if let Some(path) = flags.take("angles") {
        let angles: BTreeMap<String, f64> = read_json(&path)?;
        options.angles.extend(angles);
    }
    // A flag overrides the options file.
    options.base = flags.take("base").or(options.base);
    options.unit = flags.take("unit").or(options.unit);
    options.thickness = flags.number("thickness")?.or(options.thickness);
    options.snap = flags.number("snap")?.or(options.snap);
    options.scale = flags.number("scale")?.or(options.scale);
    options.crease_offset = flags.number("crease-offset")?.or(options.crease_offset);
    options.flip |= flags.switch("--flip");
    options.snap_offset_creases |= flags.switch("--snap-offset-creases");
    Ok(options)
}

/// Imports a FOLD, CF2 or DXF file (by its extension), printing its warnings on stderr.
fn import_file(path: &str, options: &ImportOptions) -> Result<Carton, String> {
    let format = Format::from_path(path).ok_or_else(|| format!("{path}: not a .fold, .cf2 or .dxf file"))?;
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let imported = dieline::import(&text, format, options).map_err(|e| format!("{path}: {e}"))?;
    for w in &imported.warnings {
        eprintln!("cartonfold: {path}: warning: {w}");
    }
    Ok(imported.carton)
}

/// Writes the blank of `spec` to each `(path, format)` given.
fn write_dielines(spec: &cartonfold::CartonSpec, files: &[(Option<String>, Format)]) -> Result<(), String> {
    if files.iter().all(|(path, _)| path.is_none()) {
        return Ok(());
    }
    let carton = Carton::from_spec(spec.clone()).map_err(|e| e.to_string())?;
    for (path, format) in files {
        if let Some(path) = path {
            let mut text = dieline::write(&carton, *format);
            if !text.ends_with('\n') {
                text.push('\n');
            }
            std::fs::write(path, text).map_err(|e| format!("{path}: {e}"))?;
        }
    }
    Ok(())
}

fn picked(plan: &Plan, pick: usize) -> Result<&cartonfold::search::RankedSequence, String> {
    plan.sequences.iter().find(|s| s.rank == pick).ok_or_else(|| {
        format!("--pick: rank {pick} is not among the {} listed sequences", plan.sequences.len())
    })
}

/// Writes the program for the sequence ranked `pick` as JSON and/or RAPID.
fn export(
    carton: &Carton,
    plan: &Plan,
    pick: usize,
    gofa: Option<&str>,
    rapid: Option<&str>,
) -> Result<(), String> {
    let chosen = picked(plan, pick)?;
    let rank_by: Vec<String> = plan.rank_by.iter().map(|s| (*s).to_owned()).collect();
    let program = cartonfold::export::gofa_program(carton, &chosen.order, Some(pick), &rank_by)
        .map_err(|e| e.to_string())?;
    for line in program.unverified() {
        eprintln!("cartonfold: warning: the exported program is not verified safe: {line}");
    }
    if let Some(path) = gofa {
        let text = serde_json::to_string_pretty(&program).map_err(|e| e.to_string())? + "\n";
        std::fs::write(path, text).map_err(|e| format!("{path}: {e}"))?;
    }
    if let Some(path) = rapid {
        std::fs::write(path, cartonfold::export::rapid(&program)).map_err(|e| format!("{path}: {e}"))?;
    }
    Ok(())
}

/// `--cell paper` (the paper's cell, placed for this blank) or a `cartonfold/cell@1` file.
fn with_cell(carton: &Carton, source: &str) -> Result<Carton, String> {
    let spec = if source == "paper" {
        paper_cell(carton)
    } else {
        let text = std::fs::read_to_string(source).map_err(|e| format!("{source}: {e}"))?;
        let spec: CellSpec = cartonfold::json::from_str(&text).map_err(|e| format!("{source}: {e}"))?;
        if spec.format.as_deref() != Some(CELL_FORMAT) {
            return Err(format!("{source}: format: expected \"{CELL_FORMAT}\""));
        }
        spec
    };
    carton.with_cell(spec).map_err(|e| format!("{source}: {e}"))
}

fn plan_options(flags: &mut Flags) -> Result<PlanOptions, String> {
    let spec = PlanOptionsSpec {
        rank: flags.take("rank").map(RankSpec::Text),
        top: flags.number("top")?,
        max_sequences: flags.number("max-sequences")?,
        mode: flags.take("mode"),
        check: flags.take("check"),
        tolerance_angle: flags.number("tolerance-angle")?,
        contact_tolerance: flags.number("contact-tolerance")?,
        max_states: flags.number("max-states")?,
        budget: flags.number("budget")?,
        relevance: flags.switch("--no-relevance").then_some(false),
        count: flags.switch("--no-count").then_some(false),
    };
    spec.to_options().map_err(|e| e.to_string())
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
    out += &format!(
        "{:>5}  {:<40} {:>8} {:>10} {:>16} {:>10}\n",
        "rank", "order", "aerial", "maxDim", "volume", "outOfReach"
    );
    for s in &plan.sequences {
        let reach = s.metrics.out_of_reach.map_or("-".to_owned(), |n| n.to_string());
        out += &format!(
            "{:>5}  {:<40} {:>8} {:>10.1} {:>16.0} {:>10}\n",
            s.rank,
            s.order.join(" "),
            s.metrics.aerial_folds,
            s.metrics.max_dim,
            s.metrics.volume,
            reach
        );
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
