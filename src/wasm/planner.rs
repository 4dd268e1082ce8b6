//! The planner module's bindings: the `Carton` class and the presets.

use js_sys::{Float32Array, Function};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::bridge::{carton_of, error, from_js, js_error, optional, text, to_js, type_name};
use crate::cell::{paper_cell, CellSpec};
use crate::collision::{CheckOptions, Checker};
use crate::decimal::Num;
use crate::error::ErrorCode;
use crate::json::Json;
use crate::kinematics::{centres, connectivity, dimensions, poses};
use crate::model;
use crate::plan::PlanOptionsSpec;
use crate::presets::{self, PresetParams};
use crate::work::Progress;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &'static str = r#"
/** A carton blank: `cartonfold/carton@1`. Lengths in mm, angles in degrees, positive = valley. */
export interface CartonSpec {
  format: "cartonfold/carton@1";
  name?: string;
  thickness: number;
  base: string;
  panels: PanelSpec[];
  creases: CreaseSpec[];
  cell?: CellSpec;
}
export interface PanelSpec { id: string; outline: [number, number][]; }
export interface CreaseSpec {
  id: string; parent: string; child: string;
  line: [[number, number], [number, number]];
  initial?: number; final: number;
}
/** The robot cell (`cell` in a carton, or a standalone `cartonfold/cell@1` with `format`). */
export interface CellSpec {
  format?: "cartonfold/cell@1";
  fixtures?: FixtureSpec[];
  robot?: { variant?: "CRB 15000-5/0.95" | "CRB 15000-10/1.52" | "CRB 15000-12/1.27"; position: [number, number, number]; yaw?: number; home?: [number, number, number, number, number, number] };
  tool?: { tcpLength: number; mass: number; cupRows: [[number, number][], [number, number][]]; cupDiameter?: number; bodySize: [number, number, number]; bodyStandoff: number; plateTilt?: number };
  workObject?: { datum: [number, number] };
  stabilizers?: { id: string; position: [number, number, number] }[];
  dispenser?: { position: [number, number, number] };
  motion?: Partial<{ approach: number; travelSpeed: number; foldSpeed: number; orientationSpeed: number; travelZone: string; foldZone: string; dwell: number; vacuumSignal: string; vacuumOkSignal: string; stabilizerSignal: string }>;
}
export interface FixtureSpec { id: string; min: [number, number, number]; max: [number, number, number]; }

/** Crease angles (degrees): one per crease in `carton.creaseIds` order, or by crease id. */
export type Angles = number[] | Float64Array | Record<string, number>;

/** `executable` runs the arm's motion check: the command line and the Rust library rank by it; this module
 *  refuses it (code `bad-option`, path `rank`). */
export type Criterion = "volume" | "maxDim" | "aerial" | "aerialFolds" | "outOfReach" | "executable";
/** Criteria as one string: up to three names joined by commas (longer lists as an array). */
export type CriteriaText = Criterion | `${Criterion},${Criterion}` | `${Criterion},${Criterion},${Criterion}`;
/** The presets (`presets()` lists the first six styles, `presets(true)` the bench's larger cartons). */
export type PresetName = "paper-tray" | "tray" | "lidded-tray" | "fefco-0201" | "fefco-0427" | "telescope-tray"
  | "twin-tray" | "mailer" | "square-box" | "pentagon-box" | "hex-box" | "octagon-box" | "header-display" | "shelf-display";
/** Every `code` an error of this package carries. */
export type ErrorCode =
  // a carton spec or cell
  | "syntax" | "format" | "not-finite" | "out-of-range" | "degenerate" | "self-crossing" | "bad-id"
  | "unknown-id" | "not-on-outline" | "not-a-tree" | "too-many"
  // a dieline file
  | "unknown-record" | "unit" | "open-outline" | "dangling-crease" | "closed-loop" | "bad-shape"
  | "disconnected" | "empty" | "unsupported"
  // arguments and options
  | "bad-argument" | "bad-option" | "bad-order"
  // a GoFa export: the order collides, the program is not verified safe (no draft), the cell
  | "collision" | "unsafe" | "bad-cell"
  // the package
  | "not-initialized" | "freed" | "trap" | "internal";
export interface PlanOptions {
  rank?: Criterion[] | CriteriaText;
  top?: number;
  maxSequences?: number;
  mode?: "memo" | "tree";
  check?: "continuous" | "sampled";
  toleranceAngle?: number;
  contactTolerance?: number;
  maxStates?: number;
  /** The most work units the plan may spend (default 3e8, about a second native, 1.4 s in wasm); over it, the plan
   *  throws with path `options.budget`. */
  budget?: number;
  /** Cache fold and pair verdicts on the creases they depend on (default true); the plan is the same either way. */
  relevance?: boolean;
  /** Count every valid sequence (default true). `false` finds the exact top K by a bounded best-first search
   *  without visiting every folded set, and leaves `count` null with `countUnknown` saying why; so does a carton
   *  whose live folded sets (see `live`) outnumber `maxStates`, unless it splits into independent groups. */
  count?: boolean;
  /** Count a carton that splits into independent groups of creases group by group (default true): the
   *  groups' counts and the multinomial of their sizes, so that, e.g., 64 separate flaps count 64! exactly.
   *  The plan is the same either way. */
  groups?: boolean;
  /** Count a carton with more than `maxStates` possible folded sets (2^n) over its live sets only, those that can
   *  still be completed as far as its subtrees and pairs of them planned alone tell (default true): the count and
   *  the sequences are the same, and the plan's `blocked` covers the live sets (`blockedSets: "live"`). */
  live?: boolean;
}
/** Called every few milliseconds of work (every 300,000 units), inside fold checks too. `statesBound`: the most
 *  folded sets the running search can visit (2^n counting n folded creases, the sum of the groups' 2^n counting
 *  independent groups), 0 where there is none (tree and best-first searches: their share is `work` of `budget`). */
export interface Progress { statesDone: number; statesTotal: number; statesBound: number; sequencesFound: number; work: number; budget: number; }
/** Return `false` to cancel the search. */
export type ProgressCallback = (progress: Progress) => boolean | void;

/** Each criterion's sum: mm³ and mm for the box figures, counts of folds for the others (`outOfReach` with a
 *  robot only, `executable`, the folds that do not run as motions, only when ranked by it); open to the criteria a
 *  later planner adds. */
export interface SequenceMetrics { volume: number; maxDim: number; aerialFolds: number; outOfReach?: number; executable?: number; [criterion: string]: number | undefined; }
export interface RankedSequence { rank: number; order: string[]; metrics: SequenceMetrics; }
export interface BlockedFold {
  crease: string; states: number; folded: string[];
  moving: string; other: string; angle: number;
}
export interface PlanStats {
  statesExpanded: number; transitionsChecked: number;
  foldCacheHits: number; pairVerdicts: number; pairCacheHits: number;
  collisionQueries: number; subtreeSets: number; work: number;
}
/** `cartonfold/plan@1`, equal to the CLI's JSON. */
export interface Plan {
  format: "cartonfold/plan@1";
  carton: string;
  creases: string[];
  /** The exact number of valid sequences, as decimal digits; null when cancelled. */
  count: string | null;
  complete: boolean;
  cancelled: boolean;
  /** Why `count` is null in a plan that was not cancelled; the sequences are still the exact top K. */
  countUnknown?: string;
  /** Which folded sets `blocked` covers when not every reachable one. */
  blockedSets?: "live" | "visited";
  rankBy: string[];
  mode: "memo" | "tree";
  check: { mode: "continuous" | "sampled"; toleranceAngle?: number; contactTolerance: number };
  sequences: RankedSequence[];
  blocked: BlockedFold[];
  /** Bodies inside each other in the folded carton (every crease final); when any, count is "0". */
  finalOverlaps: { a: string; b: string; depth: number }[];
  stats: PlanStats;
}
export interface PanelOutline { id: string; outline: [number, number][]; }
export interface PresetInfo { name: string; description: string; creases: number; defaults: [number, number, number, number]; }
export interface PresetParams { L?: number; W?: number; H?: number; t?: number; }
/** Methods whose arguments are optional (merged into the class declaration). */
export interface Carton {
  /** Each panel's centre (mm) at `angles` (omitted: the flat blank). */
  centres(angles?: Angles): [number, number, number][];
  /** 16 numbers per panel, column-major: `Matrix4.fromArray(poses, 16 * i)`. */
  poses(angles?: Angles): Float32Array;
  /** Pairs of body ids that penetrate deeper than the contact tolerance at `angles`. */
  collisions(angles?: Angles, contactTolerance?: number): [string, string][];
  /** Plans the carton; `onProgress` returning `false` cancels (the plan says `cancelled: true`). */
  plan(options?: PlanOptions, onProgress?: ProgressCallback): Plan;
  /** The `cartonfold/gofa-program@1` for `order`, made as `options` say. A program that is not
   *  verified safe (a tool that hits, a target out of reach or below the bench) is refused with
   *  code `unsafe`, naming the fold, unless `allowUnsafe` asks for a marked draft. The first call
   *  loads the tools module. */
  gofaProgram(order: string[], options?: ExportOptions): Promise<GofaProgram>;
  /** The same program as a RAPID module (a draft's opens with its warning block). */
  rapid(order: string[], options?: ExportOptions): Promise<string>;
  /** For each order, whether its program is executable as far as the export verifies (made as
   *  `options` say, as a draft): its unsafe points, or why it cannot be exported at all. */
  exportVerdicts(orders: string[][], options?: ExportOptions): Promise<ExportVerdict[]>;
  /** The blank as a dieline file: a FOLD crease pattern, CF2 or DXF. */
  dieline(format: DielineFormat): Promise<string>;
  /** `order` as a multi-frame FOLD animation (JSON text): the crease pattern, then one 3D frame
   *  per state S0 … Sk. */
  foldFrames(order: string[]): Promise<string>;
}
/** How `gofaProgram` and `rapid` make a program; every field optional. */
export interface ExportOptions {
  /** In place of the carton's cell (omitted: the carton's own, completed by the paper's cell placed
   *  for this blank where it has no robot; the carton's fixtures are kept). */
  cell?: CellSpec;
  /** The check each fold is checked again with: the plan's `check` (default continuous). */
  check?: Partial<Plan["check"]>;
  /** The sequence's rank in its plan, and the plan's `rankBy` (provenance). */
  rank?: number;
  rankBy?: string[];
  /** Export a program that is not verified safe, each unsafe primitive marked (`unsafe`). */
  allowUnsafe?: boolean;
  /** Leave out the motion check (a fast draft: every fold is then marked as not run as a motion). */
  skipMotion?: boolean;
}
export interface ExportVerdict {
  executable: boolean;
  /** The program's `header.unverified` lines. */
  unsafe: string[];
  /** Why the order cannot be exported at all (a collision under this check, a bad order). */
  error?: { code: ErrorCode; path: string; message: string };
}
export interface GofaPose { position: [number, number, number]; orientation: [number, number, number, number]; reachable: boolean; joints?: [number, number, number, number, number, number]; }
export interface GofaPlacement { position: [number, number, number]; orientation: [number, number, number, number]; }
export type GofaPrimitive =
  | { type: "home"; joints: number[] }
  | { type: "stabilizer"; on: boolean; cups: string[] }
  | { type: "approach" | "retreat"; crease: string; pose: GofaPose; unsafe?: string[] }
  | { type: "grasp"; crease: string; panel: string; face: "inside" | "outside"; pose: GofaPose; cupRows: number[]; dwell: number; unsafe?: string[] }
  | { type: "fold"; crease: string; panel: string; axis: { origin: [number, number, number]; direction: [number, number, number] }; angle: number; fromAngle: number;
      segments: { toAngle: number; sweep: number; circlePoint: GofaPose; end: GofaPose }[]; toolClear: boolean; toolHit?: string; unsafe?: string[] }
  | { type: "release"; crease: string; dwell: number }
  | { type: "place_support"; crease: string; pickApproach: GofaPose; pick: GofaPose; placeVia?: [number, number, number, number, number, number][];
      placeApproach: GofaPose; place: GofaPose; cup: [number, number]; unsafe?: string[] }
  | { type: "wait"; seconds: number }
  /** A joint move (J1..J6, degrees) through a raised position or home, on the way to the crease's next target. */
  | { type: "via"; crease: string; joints: [number, number, number, number, number, number] };
/** `cartonfold/gofa-program@1` (schema/gofa-program.schema.json). */
export interface GofaProgram {
  format: "cartonfold/gofa-program@1";
  header: {
    units: { length: "mm"; angle: "deg"; time: "s" };
    quaternionOrder: "w,x,y,z";
    robot: { variant: string; armModel: boolean; base: GofaPlacement; home: number[] };
    workObject: { name: string; userFrame: GofaPlacement; objectFrame: GofaPlacement };
    tool: { name: string; tcp: GofaPlacement; mass: number; cupRows: [number, number][][]; cupDiameter: number; bodySize: [number, number, number]; bodyStandoff: number };
    /** The fixtures every fold was checked against. */
    fixtures: { id: string; min: [number, number, number]; max: [number, number, number] }[];
    signals: { vacuum: string; vacuumOk: string; stabilizers: string };
    speeds: { travel: { tcp: number; orientation: number }; fold: { tcp: number; orientation: number } };
    zones: { travel: string; fold: string };
    provenance: { carton: string; sequence: string[]; rank: number | null; rankBy: string[]; check: Plan["check"]; metrics: SequenceMetrics; planner: string;
      cell: "carton" | "carton with the paper's robot" | "paper default" };
    /** What could not be verified safe (the RAPID warning block's lines); absent when all was. */
    unverified?: string[];
  };
  primitives: GofaPrimitive[];
}
export interface RobotVariant { name: string; payloadKg: number; wristReach: number; shoulder: number; deadZone: number; }
export type DielineFormat = "fold" | "cf2" | "dxf";
export type LineRole = "cut" | "crease" | "ignore";
/** How `importCarton` reads a dieline; every field optional. */
export interface ImportOptions {
  /** The panel that stays on the bench (default: the largest). */
  base?: string;
  /** Final angles (degrees, inside-up) by crease id, over the file's (CF2/DXF: +90 each). */
  angles?: Record<string, number>;
  /** The drawing shows the outside: turn the blank over. */
  flip?: boolean;
  /** Board thickness (mm); default the FOLD file's `cartonfold:thickness`, else 2 (with a warning). */
  thickness?: number;
  /** Line ends closer than this (mm) meet; default 0.1 (a 2000th of the blank's size when smaller). */
  snap?: number;
  name?: string;
  /** CF2 line type code → role (defaults 1 cut, 2 crease). */
  lineTypes?: Record<string, LineRole>;
  /** DXF layer name → role (over the whole-word rules: CUT, CREASE, SCORE, HALFCUT, BEND, PERF, DIM ...). */
  layers?: Record<string, LineRole>;
  /** DXF colour index → role, for layers the names do not settle. */
  colors?: Record<string, LineRole>;
  /** The length unit of the drawing's coordinates, over the file's; needed for FOLD without frame_unit. */
  unit?: 'mm' | 'cm' | 'm' | 'in' | 'ft' | 'pt';
  /** Millimetres per drawing unit, instead of `unit` (a unit-square pattern 300 mm wide: 300). */
  scale?: number;
  /** How far (mm) a crease may stop short of a line and be extended to it; default 1.5. */
  creaseOffset?: number;
  /** Move creases drawn up to creaseOffset off the panel edge onto it (off: they are the board's allowance). */
  snapOffsetCreases?: boolean;
}
"#;

/// A validated carton, kept on the Rust side so the page can scrub angles cheaply.
#[wasm_bindgen(js_name = Carton)]
pub struct JsCarton {
    carton: model::Carton,
    warnings: Vec<String>,
}

#[wasm_bindgen(js_class = Carton)]
impl JsCarton {
    /// Validates a `cartonfold/carton@1` object (or its JSON text).
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "CartonSpec | string")] spec: JsValue,
    ) -> Result<JsCarton, JsValue> {
        Ok(JsCarton { carton: carton_of(&spec)?, warnings: Vec::new() })
    }

    /// What `importCarton` skipped or guessed reading this carton's file (empty otherwise).
    #[wasm_bindgen(getter, js_name = importWarnings)]
    pub fn import_warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Set by the package's `importCarton`, which reads the file in the tools module.
    #[wasm_bindgen(setter, js_name = importWarnings, skip_typescript)]
    pub fn set_import_warnings(&mut self, warnings: Vec<String>) {
        self.warnings = warnings;
    }

    /// The carton's name.
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.carton.name.clone()
    }

    /// Board thickness (mm).
    #[wasm_bindgen(getter)]
    pub fn thickness(&self) -> f64 {
        self.carton.thickness
    }

    /// Panel ids, in spec order (the order of poses, centres, dimensions).
    #[wasm_bindgen(getter, js_name = panelIds)]
    pub fn panel_ids(&self) -> Vec<String> {
        self.carton.panels.iter().map(|p| p.id.clone()).collect()
    }

    /// The ids of the creases that take part in the sequence (initial ≠ final), in spec order.
    #[wasm_bindgen(getter, js_name = foldedCreaseIds)]
    pub fn folded_crease_ids(&self) -> Vec<String> {
        self.carton.folded_creases().map(|c| self.carton.creases[c.index()].id.clone()).collect()
    }

    /// Crease ids, in spec order (the order of an angle array).
    #[wasm_bindgen(getter, js_name = creaseIds)]
    pub fn crease_ids(&self) -> Vec<String> {
        self.carton.creases.iter().map(|c| c.id.clone()).collect()
    }

    /// The validated spec (outlines as given).
    #[wasm_bindgen(unchecked_return_type = "CartonSpec")]
    pub fn spec(&self) -> Result<JsValue, JsValue> {
        to_js(&self.carton.spec)
    }

    /// The validated spec as JSON text, for the tools module: every number exact, `-0` kept
    /// (`JSON.stringify` would write it `0`).
    #[wasm_bindgen(js_name = specJson, skip_typescript)]
    pub fn spec_json(&self) -> String {
        serde_json::to_string(&self.carton.spec).unwrap_or_default()
    }

    /// Each panel's normalised outline (counter-clockwise, mm), for meshing.
    #[wasm_bindgen(unchecked_return_type = "PanelOutline[]")]
    pub fn outlines(&self) -> Result<JsValue, JsValue> {
        #[derive(Serialize)]
        struct Outline<'a> {
            id: &'a str,
            outline: Vec<[f64; 2]>,
        }
        let list: Vec<Outline> = self
            .carton
            .panels
            .iter()
            .map(|p| Outline { id: &p.id, outline: p.outline.iter().map(|v| [v.x, v.y]).collect() })
            .collect();
        to_js(&list)
    }

    /// The paper's connectivity matrix C: `c[i][j]` is 1 when panel i's motion moves panel j.
    #[wasm_bindgen(unchecked_return_type = "number[][]")]
    pub fn connectivity(&self) -> Result<JsValue, JsValue> {
        to_js(&connectivity(&self.carton))
    }

    /// The paper's D: `[h, w, t]` per panel (mm).
    #[wasm_bindgen(unchecked_return_type = "[number, number, number][]")]
    pub fn dimensions(&self) -> Result<JsValue, JsValue> {
        to_js(&dimensions(&self.carton))
    }

    /// The paper's P: each panel's centre in the workbench frame (mm) at `angles`.
    #[wasm_bindgen(skip_typescript)]
    pub fn centres(&self, angles: JsValue) -> Result<JsValue, JsValue> {
        to_js(&centres(&self.carton, &self.angles(angles)?))
    }

    /// Every panel's pose at `angles` (omitted: the flat blank): 16 numbers per panel,
    /// column-major, for three.js `Matrix4.fromArray(poses, 16 * i)`.
    #[wasm_bindgen(skip_typescript)]
    pub fn poses(&self, angles: JsValue) -> Result<Float32Array, JsValue> {
        let frames = poses(&self.carton, &self.angles(angles)?);
        let flat: Vec<f32> = frames.iter().flat_map(|f| f.to_cols_array().map(|x| x as f32)).collect();
        Ok(Float32Array::from(&flat[..]))
    }

    /// The pairs of bodies (panel, fixture or `table` ids) that penetrate deeper than the contact
    /// tolerance at `angles`.
    #[wasm_bindgen(skip_typescript)]
    pub fn collisions(&self, angles: JsValue, contact_tolerance: JsValue) -> Result<JsValue, JsValue> {
        let angles = self.angles(angles)?;
        let contact_tolerance = if contact_tolerance.is_undefined() || contact_tolerance.is_null() {
            None
        } else {
            Some(contact_tolerance.as_f64().ok_or_else(|| {
                error(
                    ErrorCode::BadArgument,
                    "contactTolerance",
                    &format!("expected a number, got {}", type_name(&contact_tolerance)),
                )
            })?)
        };
        let options = CheckOptions {
            contact_tolerance: contact_tolerance.unwrap_or(CheckOptions::default().contact_tolerance),
            ..CheckOptions::default()
        };
        let mut checker = Checker::new(&self.carton, options).map_err(|e| js_error(&e))?;
        let pairs: Vec<[String; 2]> = checker
            .collisions(&angles)
            .into_iter()
            .map(|(a, b)| [a.name(&self.carton), b.name(&self.carton)])
            .collect();
        to_js(&pairs)
    }

    /// Plans the carton: the same `cartonfold/plan@1` content as the CLI. `onProgress` is called
    /// regularly; returning `false` cancels and the plan comes back with `cancelled: true`.
    #[wasm_bindgen(skip_typescript)]
    pub fn plan(&self, options: JsValue, on_progress: JsValue) -> Result<JsValue, JsValue> {
        let spec: PlanOptionsSpec = optional(&options, "options")?.unwrap_or_default();
        // `typeof` alone decides (an `instanceof` would run a Proxy's trap).
        let on_progress: Option<Function> = if on_progress.is_undefined() || on_progress.is_null() {
            None
        } else if on_progress.is_function() {
            Some(on_progress.unchecked_into())
        } else {
            return Err(error(
                ErrorCode::BadArgument,
                "onProgress",
                &format!("expected a function, got {}", type_name(&on_progress)),
            ));
        };
        let options = spec.to_options().map_err(|e| js_error(&e))?;
        let mut thrown: Option<JsValue> = None;
        let mut progress = |p: Progress| -> bool {
            let Some(f) = &on_progress else { return true };
            let Ok(arg) = to_js(&p) else { return true };
            match f.call1(&JsValue::NULL, &arg) {
                Ok(v) => v.as_bool() != Some(false),
                Err(e) => {
                    thrown = Some(e);
                    false
                }
            }
        };
        let plan = crate::search::plan(
            &self.carton,
            &options,
            &crate::cell::reach::CellReach { carton: &self.carton },
            &mut progress,
        )
        .map_err(|e| js_error(&e))?;
        if let Some(e) = thrown {
            return Err(e);
        }
        to_js(&plan)
    }

    /// The paper's cell placed for this blank (see the README).
    #[wasm_bindgen(js_name = paperCell, unchecked_return_type = "CellSpec")]
    pub fn paper_cell(&self) -> Result<JsValue, JsValue> {
        to_js(&paper_cell(&self.carton))
    }

    /// This carton with `cell` as its cell: plans then rank by `outOfReach`.
    #[wasm_bindgen(js_name = withCell)]
    pub fn with_cell(
        &self,
        #[wasm_bindgen(unchecked_param_type = "CellSpec")] cell: JsValue,
    ) -> Result<JsCarton, JsValue> {
        let spec: CellSpec = from_js(&cell, "cell")?;
        let carton = self.carton.with_cell(spec).map_err(|e| js_error(&e))?;
        Ok(JsCarton { carton, warnings: self.warnings.clone() })
    }

    /// Reads an angle argument: undefined or null (the flat blank), an array or typed array in
    /// crease order, or an object keyed by crease id (missing creases stay at their initial angle).
    fn angles(&self, value: JsValue) -> Result<Vec<f64>, JsValue> {
        let creases = &self.carton.creases;
        let mut out: Vec<f64> = creases.iter().map(|c| c.initial).collect();
        if value.is_undefined() || value.is_null() {
            return Ok(out);
        }
        // A typed array's JSON is an object keyed "0", "1", …: read it as the list it is
        // (`ArrayBuffer.isView` reads an internal slot and runs no trap).
        let view = js_sys::ArrayBuffer::is_view(&value);
        let parsed: Json = from_js(&value, "angles")?;
        let number = |v: &Json, at: &str| -> Result<f64, JsValue> {
            match v {
                Json::Number(x) if !x.is_finite() => {
                    Err(error(ErrorCode::NotFinite, at, &format!("{} is not a finite number", Num(*x))))
                }
                Json::Number(x) => Ok(*x),
                _ => Err(error(ErrorCode::OutOfRange, at, "not an angle in [-180, 180]")),
            }
        };
        let count_error = |n: usize| {
            error(ErrorCode::OutOfRange, "angles", &format!("{n} angles for {} creases", creases.len()))
        };
        let mut given = Vec::new();
        match &parsed {
            Json::Array(items) => {
                if items.len() != creases.len() {
                    return Err(count_error(items.len()));
                }
                for (i, v) in items.iter().enumerate() {
                    given.push((i, number(v, &format!("angles[{i}]"))?));
                }
            }
            Json::Object(entries) if view => {
                if entries.len() != creases.len() {
                    return Err(count_error(entries.len()));
                }
                for i in 0..creases.len() {
                    let key = i.to_string();
                    let v = entries.iter().find(|(k, _)| *k == key).map_or(&Json::Null, |(_, v)| v);
                    given.push((i, number(v, &format!("angles[{i}]"))?));
                }
            }
            Json::Object(entries) => {
                for (id, v) in entries {
                    let i = self.carton.crease_by_id(id).ok_or_else(|| {
                        error(
                            ErrorCode::UnknownId,
                            &format!("angles.{id}"),
                            &format!("unknown crease \"{id}\""),
                        )
                    })?;
                    given.push((i.index(), number(v, &format!("angles.{id}"))?));
                }
            }
            _ => {
                return Err(error(
                    ErrorCode::Syntax,
                    "angles",
                    "expected an array of angles or an object keyed by crease id",
                ))
            }
        }
        for (i, a) in given {
            if !a.is_finite() || a.abs() > 180.0 {
                let path = format!("angles[{i}]");
                return Err(error(
                    ErrorCode::OutOfRange,
                    &path,
                    &format!("{} is not an angle in [-180, 180]", Num(a)),
                ));
            }
            out[i] = a;
        }
        Ok(out)
    }
}

/// Every style preset: name, description, crease count, default L, W, H, t; with `bench` true,
/// the benchmark's larger cartons instead.
#[wasm_bindgen(unchecked_return_type = "PresetInfo[]")]
pub fn presets(
    #[wasm_bindgen(unchecked_optional_param_type = "boolean")] bench: JsValue,
) -> Result<JsValue, JsValue> {
    if bench.is_truthy() {
        to_js(&presets::BENCH_CARTONS.to_vec())
    } else {
        to_js(&presets::presets())
    }
}

/// Builds preset `name` (see `presets()`) with optional sizes.
#[wasm_bindgen(unchecked_return_type = "CartonSpec")]
pub fn preset(
    #[wasm_bindgen(unchecked_param_type = "PresetName")] name: JsValue,
    #[wasm_bindgen(unchecked_optional_param_type = "PresetParams")] params: JsValue,
) -> Result<JsValue, JsValue> {
    let name = text(&name, "name", 64)?;
    let params: PresetParams = optional(&params, "params")?.unwrap_or_default();
    let spec = presets::preset(&name, &params).map_err(|e| js_error(&e))?;
    to_js(&spec)
}

/// The GoFa variants and their wrist-centre envelopes (mm).
#[wasm_bindgen(js_name = robotVariants, unchecked_return_type = "RobotVariant[]")]
pub fn robot_variants() -> Result<JsValue, JsValue> {
    to_js(&crate::cell::VARIANTS)
}
