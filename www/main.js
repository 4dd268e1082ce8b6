// The planner page: state, controls, the search in the package's worker, results, animation,
// downloads.
import init, { Carton, importCarton, preset, presets, robotVariants } from './pkg/index.js';
import { CartonfoldWorker } from './pkg/worker.js';
import { Viewer } from './viewer.js';

const $ = (id) => document.getElementById(id);
const CRITERIA = [['aerial', 'aerial folds'], ['maxDim', 'max dimension'], ['volume', 'volume'], ['outOfReach', 'out of reach']];
const METRICS = [['maxDim', 'Σ max side (mm)'], ['volume', 'volume (cm³)'], ['aerialFolds', 'aerial folds'], ['outOfReach', 'folds out of reach']];
const AERIAL_COLOURS = ['#1f9d55', '#d4a72c', '#e5484d', '#8e4ec6', '#444'];

const state = {
  spec: null, carton: null, planCarton: null, cell: null, variant: null,
  plan: null, rows: [], sort: { key: 'rank', dir: 1 }, selected: null, program: null,
  t: 0, playing: false, search: null, runStarted: 0, firstRowMs: null,
  // The robot base [x, y, yaw] as the page's fields set it (null: the paper cell's placement).
  base: null,
};
/** The fields of the robot base: x, y (mm) and yaw (degrees). */
const BASE_FIELDS = ['base-x', 'base-y', 'base-yaw'];

function setState(s) {
  document.body.dataset.state = s;
  $('run').disabled = s === 'planning';
  $('cancel').disabled = s !== 'planning';
}

function say(text, isError = false) {
  $('message').textContent = text;
  if (isError) setState('error');
}

await init();
const viewer = new Viewer($('view'));
const variants = robotVariants();

// ---- controls -------------------------------------------------------------------------------
// The styles, then the benchmark's larger cartons (16 to 32 creases).
const PRESETS = [...presets(), ...presets(true)];
for (const [label, list] of [['styles', presets()], ['larger cartons (bench)', presets(true)]]) {
  const group = document.createElement('optgroup');
  group.label = label;
  for (const p of list) group.append(new Option(`${p.name} (${p.creases} creases)`, p.name));
  $('preset').append(group);
}
const fillParams = () => {
  const info = PRESETS.find((p) => p.name === $('preset').value);
  ['L', 'W', 'H', 't'].forEach((k, i) => { $(`p-${k}`).value = info.defaults[i]; });
};
// Choosing a preset loads it at its default sizes; Load preset applies edited sizes.
$('preset').addEventListener('change', () => { fillParams(); loadPreset(); });
for (let i = 0; i < 3; i++) {
  const sel = $(`rank-${i}`);
  if (i > 0) sel.add(new Option('—', ''));
  for (const [v, label] of CRITERIA) sel.add(new Option(label, v));
}
$('rank-0').value = 'aerial';
$('rank-1').value = 'maxDim';
$('rank-2').value = '';
for (const axis of ['plot-x', 'plot-y']) for (const [v, label] of METRICS) $(axis).add(new Option(label, v));
$('plot-x').value = 'maxDim';
$('plot-y').value = 'volume';
$('check').addEventListener('change', () => { $('tol-angle').disabled = $('check').value !== 'sampled'; });

function loadSpec(spec, source, keepView = false) {
  let carton;
  try {
    carton = new Carton(spec);
  } catch (e) {
    stale(`${source}: ${e.message}`);
    return false;
  }
  state.carton?.free();
  state.spec = spec;
  state.carton = carton;
  // The validated spec (every field filled in), read once: the animation asks for it each frame.
  state.cartonSpec = carton.spec();
  document.body.classList.remove('stale');
  $('carton-name').textContent = `${carton.name || source} — ${carton.thickness} mm board`;
  document.body.dataset.source = source;
  const ids = carton.panelIds;
  const creases = state.cartonSpec.creases.map((c) => ({ id: c.id, child: ids.indexOf(c.child), line: c.line, final: c.final }));
  viewer.setCarton(carton.outlines(), creases, carton.thickness, keepView);
  fillCreaseEditor();
  // Another carton: the paper cell places its robot afresh (an edit of this one keeps the base).
  if (!keepView) state.base = null;
  applyCell(keepView);
  clearResults();
  showState(0);
  say('');
  setState('idle');
  return true;
}

// ---- the crease editor ----------------------------------------------------------------------
// Edits go to the carton spec, which is loaded again (validated by the core) like any other:
// a final angle, a mountain/valley flip, the base panel. For presets and imports alike.

function fillCreaseEditor() {
  const spec = state.cartonSpec;
  const base = $('base');
  base.replaceChildren(...spec.panels.map((p) => new Option(p.id, p.id)));
  base.value = spec.base;
  const list = $('crease');
  const keep = list.value;
  list.replaceChildren(...spec.creases.map((c) => new Option(`${c.id}: ${c.child} on ${c.parent}, ${c.final > 0 ? '+' : ''}${c.final}°`, c.id)));
  list.value = spec.creases.some((c) => c.id === keep) ? keep : spec.creases[0]?.id ?? '';
  showCrease();
}

/** The picked crease's figures in the editor, and marked in the view with its angle now. */
function showCrease() {
  const c = creaseOf($('crease').value);
  if (!c) return;
  $('crease-final').value = c.final;
  const kind = c.final > 0 ? 'valley' : c.final < 0 ? 'mountain' : 'flat';
  $('crease-info').textContent = `${c.child} turns about its edge with ${c.parent}: ${kind}, ${c.initial ?? 0}° → ${c.final}°`;
  viewer.pickCrease(c.id, state.angles?.[c.id] ?? c.initial ?? 0);
}

/** Loads the spec with `edit` applied to a copy, named as edited. */
function editSpec(edit, what) {
  const spec = structuredClone(state.cartonSpec);
  edit(spec);
  const source = document.body.dataset.source.replace(/ \(edited\)$/, '');
  const picked = $('crease').value;
  if (loadSpec(spec, `${source} (edited)`, true)) {
    $('crease').value = picked;
    showCrease();
    say(`${what}: plan again to see its sequences`);
  }
}

$('crease').addEventListener('change', showCrease);
$('crease-final').addEventListener('change', () => {
  const id = $('crease').value;
  const v = Number($('crease-final').value);
  editSpec((spec) => { spec.creases.find((c) => c.id === id).final = v; }, `crease ${id} now folds to ${v}°`);
});
$('crease-flip').addEventListener('click', () => {
  const id = $('crease').value;
  editSpec((spec) => {
    const c = spec.creases.find((x) => x.id === id);
    c.final = -c.final;
    c.initial = -(c.initial ?? 0);
  }, `crease ${id} flipped between mountain and valley`);
});
$('base').addEventListener('change', () => {
  const base = $('base').value;
  editSpec((spec) => rebase(spec, base), `${base} is the base`);
});
$('show-crease-ids').addEventListener('change', () => { $('view').classList.toggle('no-crease-ids', !$('show-crease-ids').checked); });
// A click on a crease's id, or on a panel (the crease that turns it), picks that crease.
viewer.onPick = ({ crease, panel }) => {
  const spec = state.cartonSpec;
  const c = crease ? spec.creases.find((x) => x.id === crease) : spec.creases.find((x) => x.child === panel);
  if (!c) return;
  $('crease').value = c.id;
  showCrease();
};

/** Makes `base` the panel that stays on the bench: every crease's parent becomes the panel on
 *  the base's side of it (a valley stays a valley from either side). */
function rebase(spec, base) {
  const next = new Map(spec.panels.map((p) => [p.id, []]));
  for (const c of spec.creases) {
    next.get(c.parent).push(c);
    next.get(c.child).push(c);
  }
  const seen = new Set([base]);
  const queue = [base];
  while (queue.length) {
    const at = queue.shift();
    for (const c of next.get(at)) {
      const other = c.parent === at ? c.child : c.parent;
      if (seen.has(other)) continue;
      seen.add(other);
      [c.parent, c.child] = [at, other];
      queue.push(other);
    }
  }
  spec.base = base;
}

function applyCell(keepView = false) {
  state.planCarton?.free();
  state.planCarton = null;
  state.cell = null;
  const on = $('cell').checked;
  document.body.classList.toggle('with-cell', on);
  if (on) {
    state.cell = state.carton.paperCell();
    // The base the fields were set to, if they were; else the paper cell's, shown in them.
    const robot = state.cell.robot;
    if (state.base) {
      robot.position = [state.base[0], state.base[1], robot.position[2]];
      robot.yaw = state.base[2];
    } else {
      const shown = [robot.position[0], robot.position[1], robot.yaw].map((v) => Math.round(v * 10) / 10);
      BASE_FIELDS.forEach((id, k) => { $(id).value = String(shown[k]); });
    }
    try {
      state.planCarton = state.carton.withCell(state.cell);
    } catch (e) {
      // A base the cell refuses (inside the blank, say): said, and the cell stays off.
      say(`robot base: ${e.path}: ${e.message}`, true);
      state.cell = null;
      state.base = null;
      $('cell').checked = false;
      document.body.classList.remove('with-cell');
      viewer.setCell(null, null);
      return;
    }
    state.variant = variants.find((v) => v.name === state.cell.robot.variant);
  } else if (state.spec.cell) {
    state.cell = state.spec.cell;
    state.variant = state.cell.robot ? variants.find((v) => v.name === (state.cell.robot.variant ?? variants[0].name)) : null;
  }
  viewer.setCell(state.cell, state.variant);
  if (!keepView) viewer.frame();
}

function loadPreset() {
  const params = {};
  for (const k of ['L', 'W', 'H', 't']) {
    const v = Number($(`p-${k}`).value);
    if ($(`p-${k}`).value !== '') params[k] = v;
  }
  try {
    // A preset replaces the file: the import controls no longer re-read it.
    state.file = null;
    loadSpec(preset($('preset').value, params), $('preset').value);
  } catch (e) {
    say(`preset: ${e.message}`, true);
  }
}
$('load-preset').addEventListener('click', loadPreset);
$('cell').addEventListener('change', () => { applyCell(); clearResults(); });
for (const id of BASE_FIELDS) {
  $(id).addEventListener('change', () => {
    if (BASE_FIELDS.some((f) => $(f).value === '')) return;
    const v = BASE_FIELDS.map((f) => Number($(f).value));
    if (!v.every(Number.isFinite)) return;
    state.base = v;
    applyCell(true);
    clearResults();
  });
}

const DIELINE = /\.(fold|cf2|dxf)$/i;

function showImportWarnings(lines) {
  const list = $('import-warnings');
  list.replaceChildren(...lines.map((w) => Object.assign(document.createElement('li'), { textContent: w })));
}

/**
 * `name=role` pairs ("10=cut, 20=crease"): DXF layer names or CF2 line-type codes mapped to cut,
 * crease or ignore, for files whose names the rules do not know. Throws on a malformed pair.
 */
function roles(text) {
  const map = {};
  for (const pair of text.split(/[,;\s]+/).filter(Boolean)) {
    const m = pair.match(/^(.+)=(cut|crease|ignore)$/i);
    if (!m) throw new Error(`roles: "${pair}" is not name=cut, name=crease or name=ignore`);
    map[m[1]] = m[2].toLowerCase();
  }
  return map;
}

/** The import options the controls next to the file picker ask for, for a file of `format`. */
function importOptions(format) {
  const o = { flip: $('flip').checked };
  const map = roles($('import-roles').value);
  if (Object.keys(map).length && format === 'dxf') o.layers = map;
  if (Object.keys(map).length && format === 'cf2') o.lineTypes = map;
  const t = $('import-thickness').value;
  if (t !== '') o.thickness = Number(t);
  if ($('import-unit').value) o.unit = $('import-unit').value;
  const k = $('import-scale').value;
  if (k !== '') o.scale = Number(k);
  return o;
}

/** A failed import or load greys out the old carton and its results: they are not this file. */
function stale(message) {
  say(message, true);
  clearResults();
  document.body.classList.add('stale');
}

async function openFile(file) {
  state.file = file;
  // Only the newest read lands: a re-read for a changed option must not overwrite a newer file.
  const seq = (state.importSeq = (state.importSeq ?? 0) + 1);
  const text = await file.text();
  if (seq !== state.importSeq) return;
  const dieline = file.name.match(DIELINE);
  showImportWarnings([]);
  if (dieline) {
    // Dielines become cartons in Rust: panels from the faces of the cut and crease lines.
    let imported;
    try {
      const format = dieline[1].toLowerCase();
      imported = await importCarton(text, format, importOptions(format));
      if (seq !== state.importSeq) {
        imported.free();
        return;
      }
    } catch (e) {
      // A FOLD file without a unit: ask for one, next to the file picker.
      const ask = e.code === 'unit' ? ' — choose its Unit, or mm/unit, beside the file picker' : '';
      if (ask) $('import-unit').focus();
      stale(`${file.name}: ${e.message}${ask}`);
      return;
    }
    const warnings = imported.importWarnings;
    const spec = imported.spec();
    imported.free();
    if (loadSpec(spec, file.name)) {
      $('import-thickness').value = String(spec.thickness);
      showImportWarnings(warnings);
      if (warnings.length) say(`${file.name}: ${warnings.length} assumption(s) or left-out detail(s), listed under the file picker`);
    }
    return;
  }
  let spec;
  try {
    spec = JSON.parse(text);
  } catch (e) {
    stale(`${file.name}: not JSON (${e.message})`);
    return;
  }
  loadSpec(spec, file.name);
}
// Changing how the file is read re-reads it.
for (const id of ['flip', 'import-thickness', 'import-unit', 'import-scale', 'import-roles']) {
  $(id).addEventListener('change', () => { if (state.file && DIELINE.test(state.file.name)) openFile(state.file); });
}
$('file').addEventListener('change', (e) => {
  if (e.target.files[0]) openFile(e.target.files[0]);
  // Cleared, so that choosing the same file again re-imports it.
  e.target.value = '';
});
const view = $('view');
view.addEventListener('dragover', (e) => { e.preventDefault(); view.classList.add('drop'); });
view.addEventListener('dragleave', () => view.classList.remove('drop'));
view.addEventListener('drop', (e) => {
  e.preventDefault();
  view.classList.remove('drop');
  if (e.dataTransfer.files[0]) openFile(e.dataTransfer.files[0]);
});

// ---- search in the worker -------------------------------------------------------------------
// The package's worker client: each run is one request with its own AbortController, so a
// cancel can only ever stop the run it was pressed for.
const planner = new CartonfoldWorker();
// The export verdicts of a plan's rows run in a worker of their own: a cancelled run restarts
// the planner's worker, and a long table must not hold up the next run.
const checker = new CartonfoldWorker();

// The page's worker plans with a budget far above the library's default (about a second of
// work): here a plan shows its progress and can be cancelled, so the budget only stops a runaway
// (about two minutes of work in wasm).
const PAGE_BUDGET = 80 * 3e8;
function options() {
  const rank = [0, 1, 2].map((i) => $(`rank-${i}`).value).filter((v, i, a) => v && a.indexOf(v) === i);
  const o = {
    rank, top: Number($('top').value) || 100, mode: $('mode').value, check: $('check').value,
    relevance: $('relevance').checked, budget: PAGE_BUDGET,
  };
  if (o.check === 'sampled') o.toleranceAngle = Number($('tol-angle').value);
  return o;
}

async function run() {
  if (document.body.dataset.state === 'planning' || !state.carton || document.body.classList.contains('stale')) return;
  clearResults();
  state.runStarted = performance.now();
  state.firstRowMs = null;
  setState('planning');
  say('');
  $('progress').removeAttribute('value');
  $('progress-text').textContent = 'starting…';
  state.runMode = options().mode;
  const search = (state.search = new AbortController());
  try {
    const plan = await planner.plan(state.spec, {
      cell: $('cell').checked ? state.cell : undefined,
      options: options(),
      signal: search.signal,
      onProgress: showProgress,
      progressInterval: 40,
    });
    if (state.search !== search) return;
    state.search = null;
    if (plan.cancelled) cancelled();
    else showPlan(plan);
  } catch (e) {
    if (search.signal.aborted || state.search !== search) return;
    state.search = null;
    // A trap kills the worker's instance; the client has started a fresh one.
    if (e.code === 'trap') say(`the planner stopped (${e.message}); it was restarted: try again or report the carton`, true);
    else say(`${e.path ? '' : 'search: '}${e.message}`, true);
    // The bar stops: this run is over.
    $('progress').value = 0;
    $('progress-text').textContent = 'not planned (see the message above)';
    setState('idle');
  }
}

function cancel() {
  if (document.body.dataset.state !== 'planning') return;
  state.search?.abort();
  state.search = null;
  cancelled();
}

function cancelled() {
  setState('idle');
  $('progress').value = 0;
  $('progress-text').textContent = 'cancelled';
}

/** A run's progress as a gauge that means what it says. The counting search visits each folded
 *  set once, and a carton of n folded creases has at most 2^n of them (a carton of independent
 *  groups: the sum of the groups' 2^n): the bar is the sets done of the planner's bound. Once
 *  every known set is done the search is counting and listing, so the bar waits instead of
 *  showing done = total. The best-first search (a carton too large to count) has no such bound:
 *  the bar is its work of the budget. The tree search visits orders, not sets: it shows its
 *  nodes and no total. */
function showProgress(p) {
  const bar = $('progress');
  const n = (x) => x.toLocaleString('en-US');
  if (state.runMode === 'tree') {
    bar.removeAttribute('value');
    $('progress-text').textContent = `${n(p.statesDone)} tree nodes, ${n(p.sequencesFound)} sequences`;
  } else if (!p.statesBound) {
    bar.max = p.budget;
    bar.value = Math.min(p.work, p.budget);
    const share = Math.floor((100 * p.work) / p.budget);
    $('progress-text').textContent = `best-first search: ${n(p.statesDone)} folded sets, ${share} % of the work budget`;
  } else if (p.statesDone < p.statesTotal) {
    bar.max = p.statesBound;
    bar.value = p.statesDone;
    $('progress-text').textContent = `${n(p.statesDone)} of at most ${n(p.statesBound)} folded sets`;
  } else {
    bar.removeAttribute('value');
    $('progress-text').textContent = `${n(p.statesDone)} folded sets explored; counting and ranking`;
  }
}

$('run').addEventListener('click', run);
$('cancel').addEventListener('click', cancel);
document.addEventListener('keydown', (e) => {
  if (e.target.matches('input, select, textarea')) return;
  if (e.key === 'Escape') cancel();
  if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) run();
  if (e.key === ' ' && !e.target.matches('button')) { e.preventDefault(); togglePlay(); }
});

// ---- results --------------------------------------------------------------------------------
function clearResults() {
  state.verdicts?.abort();
  state.verdicts = null;
  delete document.body.dataset.verdicts;
  state.plan = null;
  state.rows = [];
  state.selected = null;
  state.program = null;
  $('count').textContent = '';
  $('table').tBodies[0].replaceChildren();
  $('blocked').replaceChildren();
  for (const id of ['dl-gofa', 'dl-rapid', 'dl-plan', 'dl-fold', 'play', 'step-back', 'step-fwd', 'scrub']) $(id).disabled = true;
  $('progress').value = 0;
  $('progress-text').textContent = '';
  viewer.setTool(null);
  viewer.highlight([]);
  $('steps').replaceChildren();
  showVerdict();
  drawPlot();
}

function showPlan(plan) {
  state.plan = plan;
  state.rows = plan.sequences.map((s) => ({ ...s.metrics, rank: s.rank, order: s.order }));
  const listed = plan.complete ? 'all listed' : `best ${plan.sequences.length} listed`;
  // No order can help a box whose folded state has panels inside each other: say which.
  const inside = plan.finalOverlaps.map((o) => `${o.a} and ${o.b} (${o.depth} mm)`).join(', ');
  $('count').textContent = `${plan.count} valid (${listed})${inside ? ` — folded, these are inside each other: ${inside}` : ''}`;
  $('progress').max = 1;
  $('progress').value = 1;
  $('progress-text').textContent = `${plan.stats.statesExpanded} states, ${plan.stats.transitionsChecked} folds checked in ${Math.round(performance.now() - state.runStarted)} ms`;
  renderTable();
  state.firstRowMs = performance.now() - state.runStarted;
  const blocked = $('blocked');
  for (const b of plan.blocked) {
    const li = document.createElement('li');
    li.tabIndex = 0;
    li.textContent = `${b.crease}: ${b.moving} hits ${b.other} at ${b.angle}° after [${b.folded.join(', ')}] (${b.states} sets)`;
    const show = () => showBlocked(b);
    li.addEventListener('click', show);
    li.addEventListener('keydown', (e) => { if (e.key === 'Enter') show(); });
    blocked.appendChild(li);
  }
  $('dl-plan').disabled = false;
  drawPlot();
  setState('done');
  if (state.rows.length) select(state.rows[0]);
  checkRows();
}

// ---- export verdicts ------------------------------------------------------------------------
/** The export options of a plan's row: the plan's own check, rank and criteria. */
function exportOptions(row) {
  return { check: state.plan.check, rank: row.rank, rankBy: state.plan.rankBy };
}
/** The carton the robot program is made for: with the page's cell when it is on. */
const exportCarton = () => state.planCarton ?? state.carton;

/** How many of the best ranks get their robot program checked on their own (each fold run as a
 *  motion: about half a second a row for paper-tray); any other row is checked when it is selected. */
const VERDICT_ROWS = 10;

/** Checks the best rows' robot programs (the export's own checks: each fold run as a motion,
 *  one joint branch, the arm and the tool clear), best ranks first, a few rows per request so
 *  the table fills in as it goes. */
async function checkRows() {
  const run = (state.verdicts = new AbortController());
  const plan = state.plan;
  const spec = exportCarton().spec();
  const rows = [...state.rows].sort((a, b) => a.rank - b.rank).slice(0, VERDICT_ROWS);
  document.body.dataset.verdicts = 'checking';
  for (let i = 0; i < rows.length; i += 5) {
    const chunk = rows.slice(i, i + 5).filter((r) => r.executable === undefined);
    if (!chunk.length) continue;
    let verdicts;
    try {
      verdicts = await checker.exportVerdicts(spec, chunk.map((r) => r.order), { check: plan.check, rankBy: plan.rankBy, signal: run.signal });
    } catch (e) {
      if (run.signal.aborted) return;
      say(`export check: ${e.message}`, true);
      return;
    }
    if (run.signal.aborted || state.plan !== plan) return;
    chunk.forEach((r, k) => setVerdict(r, verdicts[k]));
    if ($('only-executable').checked) renderTable();
  }
  state.verdicts = null;
  document.body.dataset.verdicts = 'done';
  if ($('only-executable').checked) renderTable();
  drawPlot();
}

function setVerdict(row, v) {
  row.executable = v.executable;
  row.unsafe = v.error ? [`${v.error.path}: ${v.error.message}`] : v.unsafe;
  if (row.td) fillVerdict(row.td, row);
}

function fillVerdict(td, row) {
  td.classList.toggle('ok', row.executable === true);
  td.classList.toggle('bad', row.executable === false);
  if (row.executable === undefined) {
    td.textContent = row.rank <= VERDICT_ROWS ? '…' : '–';
    td.title = row.rank <= VERDICT_ROWS ? 'checking the robot program' : `not checked yet: the ${VERDICT_ROWS} best ranks are checked, any other row when it is selected`;
  } else if (row.executable) {
    td.textContent = 'yes';
    td.title = 'every check the export makes passes';
  } else {
    td.textContent = `no (${row.unsafe.length})`;
    td.title = row.unsafe.slice(0, 12).join('\n') + (row.unsafe.length > 12 ? `\n… ${row.unsafe.length - 12} more` : '');
  }
}

/** The selected row's verdict beside the downloads, and the downloads it allows. */
function showVerdict() {
  const row = state.selected;
  const p = state.program;
  const list = $('export-unsafe');
  list.replaceChildren();
  const draft = $('draft').checked;
  if (!row || !p) {
    $('export-verdict').textContent = row ? 'no robot program for this sequence (see the message above)' : '';
    $('export-verdict').className = 'small';
    $('dl-gofa').disabled = $('dl-rapid').disabled = true;
    return;
  }
  const unsafe = p.header.unverified ?? [];
  if (!unsafe.length) {
    $('export-verdict').textContent = `#${row.rank}: every fold runs as a motion (one joint branch along each primitive, the arm and the tool clear of the bench, the carton and the fixtures), ${p.header.robot.variant}, ${p.header.provenance.cell} cell`;
    $('export-verdict').className = 'small ok';
  } else {
    $('export-verdict').textContent = `#${row.rank}: NOT verified safe, ${unsafe.length} point(s)${draft ? ' — a draft: each is marked in the JSON and heads the RAPID module' : ' — the robot program cannot be downloaded unless Draft is ticked'}`;
    $('export-verdict').className = 'small bad';
    for (const line of unsafe.slice(0, 12)) list.append(Object.assign(document.createElement('li'), { textContent: line }));
    if (unsafe.length > 12) list.append(Object.assign(document.createElement('li'), { textContent: `… ${unsafe.length - 12} more` }));
  }
  $('dl-gofa').disabled = $('dl-rapid').disabled = unsafe.length > 0 && !draft;
}
$('draft').addEventListener('change', showVerdict);
for (const id of ['only-executable', 'only-ground']) $(id).addEventListener('change', () => { renderTable(); drawPlot(); });

/** Arrow keys, Page keys, Home and End move the selection within the table (one Tab stop). */
function tableKey(e) {
  const rows = [...e.currentTarget.rows];
  const at = rows.indexOf(e.target.closest('tr'));
  if (at < 0) return;
  const page = Math.max(1, Math.floor($('table-wrap').clientHeight / (rows[0].offsetHeight || 20)) - 1);
  const to = { ArrowDown: at + 1, ArrowUp: at - 1, PageDown: at + page, PageUp: at - page, Home: 0, End: rows.length - 1 }[e.key];
  if (e.key === 'Enter') { select(state.rows.find((r) => r.rank === Number(rows[at].dataset.rank))); return; }
  if (to === undefined) return;
  e.preventDefault();
  const tr = rows[Math.max(0, Math.min(rows.length - 1, to))];
  for (const x of rows) x.tabIndex = -1;
  tr.tabIndex = 0;
  tr.focus();
  select(state.rows.find((r) => r.rank === Number(tr.dataset.rank)));
}

/** The rows the filters let through. */
function shownRows() {
  return state.rows.filter((r) => (!$('only-executable').checked || r.executable === true) && (!$('only-ground').checked || r.aerialFolds === 0));
}

function renderTable() {
  const { key, dir } = state.sort;
  const value = (r) => (key === 'order' ? r.order.join(' ') : key === 'executable' ? (r.executable === undefined ? 0.5 : Number(!r.executable)) : r[key] ?? 0);
  const rows = shownRows().sort((a, b) => {
    const [x, y] = [value(a), value(b)];
    return (x < y ? -1 : x > y ? 1 : a.rank - b.rank) * dir;
  });
  const body = document.createElement('tbody');
  for (const r of rows) {
    const tr = document.createElement('tr');
    tr.dataset.rank = r.rank;
    // One Tab stop for the whole table (the selected row); arrows move within it.
    tr.tabIndex = -1;
    if (state.selected === r) tr.classList.add('selected');
    const cells = [r.rank, r.order.join(' '), Math.round(r.volume / 1000).toLocaleString('en'), r.maxDim.toLocaleString('en', { minimumFractionDigits: 1, maximumFractionDigits: 1 }), r.aerialFolds, r.outOfReach ?? ''];
    cells.forEach((v, i) => {
      const td = document.createElement('td');
      td.textContent = v;
      if (i === 5) td.className = 'reach';
      tr.appendChild(td);
    });
    r.td = document.createElement('td');
    r.td.className = 'verdict';
    fillVerdict(r.td, r);
    tr.appendChild(r.td);
    tr.addEventListener('click', () => select(r));
    body.appendChild(tr);
  }
  (body.querySelector('tr.selected') ?? body.rows[0])?.setAttribute('tabindex', '0');
  $('table-empty').textContent = state.rows.length && !rows.length
    ? `none of the ${state.rows.length.toLocaleString('en')} listed sequences passes the filters${state.verdicts ? ' (the robot programs are still being checked)' : ''}`
    : '';
  body.addEventListener('keydown', tableKey);
  $('table').tBodies[0].replaceWith(body);
  for (const th of $('table').tHead.rows[0].cells) th.removeAttribute('aria-sort');
  $('table').querySelector(`th[data-key="${key}"]`).setAttribute('aria-sort', dir > 0 ? 'ascending' : 'descending');
}

for (const th of $('table').tHead.rows[0].cells) {
  const sortBy = () => {
    const key = th.dataset.key;
    state.sort = { key, dir: state.sort.key === key ? -state.sort.dir : 1 };
    renderTable();
  };
  th.addEventListener('click', sortBy);
  th.addEventListener('keydown', (e) => { if (e.key === 'Enter') sortBy(); });
}

// ---- the scatter plot -----------------------------------------------------------------------
// Every metric is a cost (lower is better). Rows with the same two figures share one point,
// drawn once with a count badge; the Pareto front of the two metrics is drawn as a staircase
// and its points listed under the plot.
const plot = $('plot');
let plotPoints = [];
const compact = new Intl.NumberFormat('en', { notation: 'compact', maximumFractionDigits: 3 });
const METRIC_UNIT = { maxDim: 'mm', volume: 'cm³', aerialFolds: '', outOfReach: '' };
/** A row's figure as the page shows it: volumes in cm³ (the plan's are mm³). */
const shownValue = (r, k) => (k === 'volume' ? r.volume / 1000 : r[k] ?? 0);
const metricLabel = (k) => METRICS.find(([v]) => v === k)[1];
const figure = (k, v) => `${v.toLocaleString('en', { maximumFractionDigits: 1 })}${METRIC_UNIT[k] ? ` ${METRIC_UNIT[k]}` : ''}`;
const tick = (v) => (Math.abs(v) >= 1e5 ? compact.format(v) : v.toLocaleString('en', { maximumFractionDigits: 1 }));

/** About `n` round tick values (1, 2 or 5 × 10^k apart) covering lo..hi. */
function ticks(lo, hi, n = 5) {
  const raw = (hi - lo) / n;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) ?? 10 * mag;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

/** The distinct (x, y) points of `rows` that no other point beats on both (lower is better). */
function paretoFront(points) {
  const sorted = [...points].sort((a, b) => a.x - b.x || a.y - b.y);
  const front = [];
  let best = Infinity;
  for (const p of sorted) {
    if (p.y < best) {
      front.push(p);
      best = p.y;
    }
  }
  return front;
}

function drawPlot() {
  const dpr = window.devicePixelRatio || 1;
  const w = plot.clientWidth || 420, h = plot.clientHeight || 220;
  plot.width = w * dpr;
  plot.height = h * dpr;
  const g = plot.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);
  plotPoints = [];
  const rows = shownRows();
  $('pareto').replaceChildren();
  $('pareto-title').textContent = 'Pareto front';
  if (!rows.length) return;
  const [kx, ky] = [$('plot-x').value, $('plot-y').value];
  // One point per distinct pair of figures, holding its rows best rank first.
  const byPair = new Map();
  for (const r of [...rows].sort((a, b) => a.rank - b.rank)) {
    const [x, y] = [shownValue(r, kx), shownValue(r, ky)];
    const key = `${x}|${y}`;
    if (!byPair.has(key)) byPair.set(key, { x, y, rows: [] });
    byPair.get(key).rows.push(r);
  }
  const points = [...byPair.values()];
  const span = (v) => { const lo = Math.min(...v), hi = Math.max(...v); return hi > lo ? [lo - (hi - lo) * 0.04, hi + (hi - lo) * 0.04] : [lo - 1, lo + 1]; };
  const [[x0, x1], [y0, y1]] = [span(points.map((p) => p.x)), span(points.map((p) => p.y))];
  const m = { l: 52, r: 12, t: 10, b: 34 };
  const px = (x) => m.l + ((x - x0) / (x1 - x0)) * (w - m.l - m.r);
  const py = (y) => h - m.b - ((y - y0) / (y1 - y0)) * (h - m.t - m.b);
  g.strokeStyle = '#aab2bd';
  g.strokeRect(m.l, m.t, w - m.l - m.r, h - m.t - m.b);
  g.fillStyle = '#56606c';
  g.font = '10px system-ui';
  const integer = (k) => k === 'aerialFolds' || k === 'outOfReach';
  g.textAlign = 'center';
  for (const v of ticks(x0, x1).filter((v) => !integer(kx) || Number.isInteger(v))) {
    g.fillRect(px(v), h - m.b, 1, 4);
    g.fillText(tick(v), px(v), h - m.b + 14);
  }
  g.fillText(`${metricLabel(kx)}`, m.l + (w - m.l - m.r) / 2, h - 3);
  g.textAlign = 'right';
  for (const v of ticks(y0, y1, 4).filter((v) => !integer(ky) || Number.isInteger(v))) {
    g.fillRect(m.l - 4, py(v), 4, 1);
    g.fillText(tick(v), m.l - 6, py(v) + 3);
  }
  g.save(); g.translate(10, m.t + (h - m.t - m.b) / 2); g.rotate(-Math.PI / 2); g.textAlign = 'center'; g.fillText(metricLabel(ky), 0, 0); g.restore();
  g.textAlign = 'left';
  // The Pareto front: a staircase through its points.
  const front = paretoFront(points);
  g.strokeStyle = '#1f6feb';
  g.lineWidth = 1.5;
  g.beginPath();
  front.forEach((p, k) => {
    if (k === 0) g.moveTo(px(p.x), py(p.y));
    else { g.lineTo(px(p.x), py(front[k - 1].y)); g.lineTo(px(p.x), py(p.y)); }
  });
  g.stroke();
  g.lineWidth = 1;
  // A point's area grows with the sequences it holds; the largest stacks get a count badge, as
  // many as fit without overlapping another badge.
  const radius = (n) => Math.min(8, 2.5 + 1.3 * Math.sqrt(n - 1));
  for (const p of points) {
    const q = { x: px(p.x), y: py(p.y), point: p, row: p.rows[0] };
    plotPoints.push(q);
    g.fillStyle = AERIAL_COLOURS[Math.min(q.row.aerialFolds, AERIAL_COLOURS.length - 1)];
    g.globalAlpha = 0.75;
    g.beginPath(); g.arc(q.x, q.y, radius(p.rows.length), 0, 2 * Math.PI); g.fill();
    g.globalAlpha = 1;
  }
  const placed = [];
  for (const q of [...plotPoints].filter((q) => q.point.rows.length > 1).sort((a, b) => b.point.rows.length - a.point.rows.length)) {
    const text = String(q.point.rows.length);
    const box = { x: q.x + radius(q.point.rows.length), y: q.y - 12, w: g.measureText(text).width + 4, h: 11 };
    if (box.x + box.w > w - m.r || placed.some((b) => b.x < box.x + box.w && box.x < b.x + b.w && b.y < box.y + box.h && box.y < b.y + b.h)) continue;
    placed.push(box);
    g.fillStyle = 'rgba(255,255,255,.85)';
    g.fillRect(box.x, box.y, box.w, box.h);
    g.fillStyle = '#1d232b';
    g.fillText(text, box.x + 2, box.y + 9);
  }
  for (const p of front) {
    g.strokeStyle = '#1f6feb';
    g.beginPath(); g.arc(px(p.x), py(p.y), 5, 0, 2 * Math.PI); g.stroke();
  }
  if (state.selected) {
    const p = plotPoints.find((q) => q.point.rows.includes(state.selected));
    if (p) { g.strokeStyle = '#000'; g.lineWidth = 2; g.beginPath(); g.arc(p.x, p.y, 7, 0, 2 * Math.PI); g.stroke(); g.lineWidth = 1; }
  }
  const list = $('pareto');
  for (const p of front) {
    const li = document.createElement('li');
    li.dataset.ranks = p.rows.map((r) => r.rank).join(' ');
    const ranks = p.rows.length > 3 ? `${p.rows.slice(0, 3).map((r) => `#${r.rank}`).join(', ')} +${p.rows.length - 3}` : p.rows.map((r) => `#${r.rank}`).join(', ');
    li.textContent = `${ranks}: ${figure(kx, p.x)}, ${figure(ky, p.y)}`;
    li.tabIndex = 0;
    const go = () => select(p.rows[0]);
    li.addEventListener('click', go);
    li.addEventListener('keydown', (e) => { if (e.key === 'Enter') go(); });
    list.append(li);
  }
  $('pareto-title').textContent = `Pareto front of ${metricLabel(kx)} and ${metricLabel(ky)}: ${front.length} point(s), ${front.reduce((n, p) => n + p.rows.length, 0)} sequence(s)`;
}

function nearest(e) {
  const r = plot.getBoundingClientRect();
  const [x, y] = [e.clientX - r.left, e.clientY - r.top];
  let best = null, d = 64;
  for (const p of plotPoints) {
    const dd = (p.x - x) ** 2 + (p.y - y) ** 2;
    if (dd < d) { d = dd; best = p; }
  }
  return best;
}
plot.addEventListener('click', (e) => {
  const best = nearest(e);
  if (best) select(best.row);
});
plot.addEventListener('mousemove', (e) => {
  const best = nearest(e);
  const tip = $('plot-tip');
  if (!best) { tip.hidden = true; return; }
  const [kx, ky] = [$('plot-x').value, $('plot-y').value];
  const p = best.point;
  const ranks = p.rows.slice(0, 6).map((r) => `#${r.rank}`).join(', ') + (p.rows.length > 6 ? ` … (${p.rows.length})` : '');
  tip.textContent = `${ranks} — ${metricLabel(kx)} ${figure(kx, p.x)}, ${metricLabel(ky)} ${figure(ky, p.y)}, ${best.row.aerialFolds} aerial; order ${best.row.order.join(' ')}`;
  tip.style.left = `${Math.min(best.x + 10, plot.clientWidth - 200)}px`;
  tip.style.top = `${best.y + 10}px`;
  tip.hidden = false;
});
plot.addEventListener('mouseleave', () => { $('plot-tip').hidden = true; });
for (const id of ['plot-x', 'plot-y']) $(id).addEventListener('change', drawPlot);
new ResizeObserver(drawPlot).observe(plot);

// ---- the selected sequence ------------------------------------------------------------------
async function select(row) {
  state.selected = row;
  state.playing = false;
  state.program = null;
  let program = null;
  try {
    // The view shows the program whatever its verdict (as a draft); the downloads ask again.
    program = await exportCarton().gofaProgram(row.order, { ...exportOptions(row), allowUnsafe: true });
  } catch (e) {
    say(`export: ${e.message}`);
  }
  // A newer selection (or carton) wins over this one's late answer.
  if (state.selected !== row) return;
  state.program = program;
  if (program && row.executable === undefined) setVerdict(row, { executable: !program.header.unverified, unsafe: program.header.unverified ?? [] });
  for (const tr of $('table').tBodies[0].rows) {
    tr.classList.toggle('selected', Number(tr.dataset.rank) === row.rank);
    tr.tabIndex = Number(tr.dataset.rank) === row.rank ? 0 : -1;
  }
  $('table').tBodies[0].querySelector('tr.selected')?.scrollIntoView({ block: 'nearest' });
  for (const id of ['play', 'step-back', 'step-fwd', 'scrub']) $(id).disabled = false;
  $('dl-fold').disabled = false;
  showVerdict();
  $('scrub').max = row.order.length;
  showSteps(row.order);
  showState(0);
  drawPlot();
}

/** The crease angles at time t (fold k runs from t = k to k + 1). */
function anglesAt(t) {
  const spec = state.cartonSpec;
  const order = state.selected?.order ?? [];
  const angles = Object.fromEntries(spec.creases.map((c) => [c.id, c.initial ?? 0]));
  order.forEach((id, k) => {
    const c = spec.creases.find((x) => x.id === id);
    const f = Math.min(1, Math.max(0, t - k));
    angles[id] = (c.initial ?? 0) + f * (c.final - (c.initial ?? 0));
  });
  return angles;
}

function showState(t) {
  if (!state.carton) return;
  state.t = t;
  state.angles = anglesAt(t);
  viewer.setPoses(state.carton.poses(state.angles));
  viewer.highlight([]);
  $('scrub').value = t;
  const order = state.selected?.order ?? [];
  const n = order.length;
  // Fold k + 1 is in progress for t in (k, k + 1); at a whole t, t folds are done.
  let label = '';
  if (n && t > 0 && t < n && !Number.isInteger(t)) {
    const k = Math.floor(t);
    const c = creaseOf(order[k]);
    const now = state.angles[c.id];
    label = `fold ${k + 1}/${n} in progress: crease ${c.id} at ${now.toFixed(0)}° of ${c.final}°`;
  } else if (n) {
    const k = Math.round(t);
    label = k === 0 ? `flat blank; first: crease ${order[0]}` : k === n ? `all ${n} folds done` : `${k}/${n} folds done; next: crease ${order[k]}`;
  }
  $('fold-label').textContent = label;
  const current = n && t > 0 ? Math.min(n, Math.ceil(t)) - 1 : -1;
  for (const li of $('steps').children) {
    if (Number(li.dataset.step) === current) li.setAttribute('aria-current', 'step');
    else li.removeAttribute('aria-current');
  }
  viewer.setTool(toolAt(t), state.program?.header.tool.bodySize, state.program?.header.tool.bodyStandoff);
  const picked = $('crease').value;
  if (picked && state.angles[picked] !== undefined) viewer.pickCrease(picked, state.angles[picked]);
}

/** The spec's crease `id`, with its panels and angles. */
function creaseOf(id) {
  return state.cartonSpec.creases.find((c) => c.id === id);
}

/** "3. crease liner: +180° valley, flat onto front", one per fold of the selected sequence; a
 *  click goes to the state after that fold. */
function showSteps(order) {
  const list = $('steps');
  list.replaceChildren();
  order.forEach((id, k) => {
    const c = creaseOf(id);
    const turn = c.final - (c.initial ?? 0);
    const valley = c.final > 0 || (c.final === 0 && turn < 0);
    const where = Math.abs(c.final) >= 150 ? (valley ? 'flat onto' : 'flat under') : valley ? 'up from' : 'down from';
    const li = document.createElement('li');
    li.dataset.step = k;
    li.tabIndex = 0;
    li.append(`${k + 1}. crease `, Object.assign(document.createElement('code'), { textContent: id }), `: ${c.child} ${turn > 0 ? '+' : ''}${turn}° ${valley ? 'valley' : 'mountain'}, ${where} ${c.parent}`);
    const go = () => { state.playing = false; $('play').textContent = 'Play'; showState(k + 1); };
    li.addEventListener('click', go);
    li.addEventListener('keydown', (e) => { if (e.key === 'Enter') go(); });
    list.append(li);
  });
}

/** The TCP during fold ⌊t⌋, turned about the fold's axis from its grasp pose. */
function toolAt(t) {
  const p = state.program;
  const order = state.selected?.order;
  if (!p || !order || t <= 0 || t >= order.length) return null;
  const k = Math.floor(t);
  const folds = p.primitives.filter((x) => x.type === 'fold');
  const grasps = p.primitives.filter((x) => x.type === 'grasp');
  const fold = folds[k], grasp = grasps[k];
  if (!fold || !grasp) return null;
  const turn = ((t - k) * fold.angle * Math.PI) / 180;
  const [ax, ay, az] = fold.axis.direction;
  const s = Math.sin(turn / 2), c = Math.cos(turn / 2);
  const qr = [c, ax * s, ay * s, az * s];
  const mul = (a, b) => [
    a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
    a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
    a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
    a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
  ];
  const rotate = (q, v) => mul(mul(q, [0, ...v]), [q[0], -q[1], -q[2], -q[3]]).slice(1);
  const rel = grasp.pose.position.map((v, i) => v - fold.axis.origin[i]);
  const position = rotate(qr, rel).map((v, i) => v + fold.axis.origin[i]);
  return { position, orientation: mul(qr, grasp.pose.orientation) };
}

function showBlocked(b) {
  const spec = state.cartonSpec;
  const angles = Object.fromEntries(spec.creases.map((c) => [c.id, b.folded.includes(c.id) ? c.final : c.initial ?? 0]));
  angles[b.crease] = b.angle;
  state.playing = false;
  viewer.setTool(null);
  viewer.setPoses(state.carton.poses(angles));
  viewer.highlight([b.moving, b.other]);
  $('fold-label').textContent = `blocked: ${b.moving} hits ${b.other} at ${b.angle}°`;
}

/** Plays the selected sequence at the chosen speed (one fold per 0.7 s at 1×); with Loop, it
 *  rests a moment on the folded box and starts again. */
function togglePlay() {
  if (!state.selected) return;
  const n = state.selected.order.length;
  if (state.t >= n) showState(0);
  state.playing = !state.playing;
  $('play').textContent = state.playing ? 'Pause' : 'Play';
  const token = (state.playToken = (state.playToken ?? 0) + 1);
  let last = performance.now();
  let rest = 0;
  const tick = (now) => {
    if (!state.playing || token !== state.playToken || !state.selected) return;
    const dt = now - last;
    last = now;
    if (rest > 0) {
      rest -= dt;
      if (rest <= 0) showState(0);
      requestAnimationFrame(tick);
      return;
    }
    const t = Math.min(n, state.t + (dt / 700) * Number($('speed').value));
    showState(t);
    if (t >= n) {
      document.body.dataset.played = 'true';
      if ($('loop').checked) {
        rest = 800;
      } else {
        state.playing = false;
        $('play').textContent = 'Play';
        return;
      }
    }
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}
$('fit').addEventListener('click', () => viewer.fit());
$('reset-view').addEventListener('click', () => viewer.frame());
$('play').addEventListener('click', togglePlay);
$('step-fwd').addEventListener('click', () => state.selected && showState(Math.min(state.selected.order.length, Math.floor(state.t) + 1)));
$('step-back').addEventListener('click', () => state.selected && showState(Math.max(0, Math.ceil(state.t) - 1)));
$('scrub').addEventListener('input', (e) => { state.playing = false; showState(Number(e.target.value)); });

// ---- downloads ------------------------------------------------------------------------------
function download(name, text, type) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
const baseName = () => (state.carton?.name || 'carton').replace(/[^A-Za-z0-9_-]+/g, '-');
// The robot program is made again for the download, by the one export path: it refuses an
// unsafe program unless Draft is ticked, whatever the buttons' state.
async function downloadProgram(kind) {
  const row = state.selected;
  if (!row || !state.plan) return;
  const options = { ...exportOptions(row), allowUnsafe: $('draft').checked };
  try {
    if (kind === 'gofa') download(`${baseName()}.gofa.json`, JSON.stringify(await exportCarton().gofaProgram(row.order, options), null, 2), 'application/json');
    else download(`${baseName()}.mod`, await exportCarton().rapid(row.order, options), 'text/plain');
  } catch (e) {
    say(`export: ${e.message}`, true);
  }
}
$('dl-gofa').addEventListener('click', () => downloadProgram('gofa'));
$('dl-rapid').addEventListener('click', () => downloadProgram('rapid'));
$('dl-plan').addEventListener('click', () => state.plan && download(`${baseName()}.plan.json`, JSON.stringify(state.plan, null, 2), 'application/json'));
$('dl-fold').addEventListener('click', async () => {
  if (!state.selected) return;
  try {
    download(`${baseName()}.fold`, await state.carton.foldFrames(state.selected.order), 'application/json');
  } catch (e) {
    say(`export: ${e.message}`, true);
  }
});

// ---- start ----------------------------------------------------------------------------------
$('preset').value = 'paper-tray';
fillParams();
loadSpec(preset('paper-tray'), 'paper-tray');

// Test hooks: what the page shows, as data.
window.cartonfold = {
  angles: () => state.angles,
  poses: () => Array.from(state.carton.poses(state.angles)),
  firstRowMs: () => state.firstRowMs,
  rows: () => state.rows.length,
  plan: () => state.plan,
};
document.body.dataset.ready = 'true';

// The designed box: every crease at its final angle, whatever the order. When no order is valid
// the reason is often here: panels that overlap in the folded box itself.
$('show-final').addEventListener('click', () => {
  if (!state.carton) return;
  const angles = state.spec.creases.map((c) => c.final);
  viewer.setPoses(state.carton.poses(angles));
  const pairs = state.carton.collisions(angles).filter(([, b]) => b !== 'table');
  viewer.highlight([...new Set(pairs.flat())]);
  $('fold-label').textContent = pairs.length
    ? `folded box: ${pairs.map(([a, b]) => `${a} overlaps ${b}`).join(', ')}`
    : 'folded box: no panels overlap';
});
