// The reproducers of ../shared/robustness/ in wasm: each ends in the package's Error (or a
// bounded result), and the instance plans afterwards. Times and memory are printed for the
// record, never asserted (the machine is shared).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { Carton, importCarton, preset, planner, tools, pkgDir } from './pkg.mjs';

const dir = new URL('../../../shared/robustness/', import.meta.url);
const present = existsSync(dir);
if (!present) console.log('# skipped: ../shared/robustness is absent');
const read = (name) => readFileSync(new URL(name, dir), 'utf8');
const TICK = 300000;

function stillPlans() {
  const c = new Carton(preset('paper-tray'));
  assert.equal(c.plan({ top: 1 }).count, '2352');
  c.free();
}

async function timed(what, f, memory = planner.memory) {
  const t0 = performance.now();
  let error = null;
  try { await f(); } catch (e) { error = e; }
  const ms = performance.now() - t0;
  console.log(`# ${what}: ${error ? `${error.code} at ${error.path || '-'}` : 'returned'} in ${ms.toFixed(0)} ms, module memory ${(memory.buffer.byteLength / 2 ** 20).toFixed(0)} MiB`);
  assert.ok(!(error instanceof WebAssembly.RuntimeError), `${what}: trap`);
  stillPlans();
  return error;
}

test('D1, D2: coincident and ignored lines end in an import error, without the memory they once took', { skip: !present }, async () => {
  const opts = { thickness: 1, unit: 'mm' };
  for (const [name, format, code] of [
    ['d1-coincident-lines-nested.cf2', 'cf2', 'open-outline'],
    ['d1-coincident-lines-flat-19990.cf2', 'cf2', 'open-outline'],
    ['d1-coincident-lines-19990.dxf', 'dxf', 'open-outline'],
    ['d1-coincident-edges-19990.fold', 'fold', 'open-outline'],
    ['d2-ignored-lines-x1000.cf2', 'cf2', 'too-many'],
    ['d2-ignored-entities-x1000.dxf', 'dxf', 'too-many'],
  ]) {
    const text = read(name);
    const e = await timed(name, () => importCarton(text, format, opts), tools.memory);
    assert.equal(e?.code, code, `${name}: ${e?.message}`);
  }
  assert.ok(tools.memory.buffer.byteLength < 256 * 2 ** 20, `${tools.memory.buffer.byteLength} bytes`);
});

test('D3: a 1,003-vertex flap stops at the budget, and a cancel is seen within a tick of work', { skip: !present }, async () => {
  const c = new Carton(read('d3-outline-1003-vertices.json'));
  const e = await timed('d3 plan (default budget)', () => c.plan());
  assert.equal(e?.path, 'options.budget');
  const works = [];
  const cancelled = c.plan({}, (p) => { works.push(p.work); return works.length < 3; });
  assert.equal(cancelled.cancelled, true);
  assert.ok(cancelled.stats.work < 4 * TICK, `cancelled after ${cancelled.stats.work} units`);
  c.free();
});

// The D4 and D5 reproducers were written for the one-module package (every call synchronous on
// `cartonfold.js`): they run against a folder that presents the two modules that way, so each
// hostile argument still reaches the module's own entry point.
function oneModuleView() {
  const view = mkdtempSync(join(tmpdir(), 'cartonfold-view-'));
  const at = (file) => JSON.stringify(new URL(file, pkgDir).href);
  writeFileSync(join(view, 'cartonfold_bg.wasm'), readFileSync(new URL('cartonfold_bg.wasm', pkgDir)));
  writeFileSync(join(view, 'cartonfold.js'), `
import { readFileSync } from 'node:fs';
import * as planner from ${at('cartonfold.js')};
import * as tools from ${at('cartonfold_tools.js')};
export function initSync(m) {
  tools.initSync({ module: readFileSync(new URL(${at('cartonfold_tools_bg.wasm')})) });
  return planner.initSync(m);
}
export const { Carton, preset, presets } = planner;
export function importCarton(text, format, options) {
  return new planner.Carton(tools.importSpec(text, format, options).spec);
}
Carton.prototype.dieline = function (format) { return tools.dieline(this.spec(), format); };
`);
  return view;
}

test('D4, D5: non-strings and throwing getters are refused; the instance lives on', { skip: !present }, async () => {
  const view = oneModuleView();
  try {
    for (const name of ['d4-wasm-nonstring-arg.mjs', 'd5-wasm-exception-through-wasm.mjs']) {
      const out = execFileSync(process.execPath, [fileURLToPath(new URL(name, dir)), view], { encoding: 'utf8' });
      console.log(out.trim().split('\n').map((l) => `# ${name}: ${l}`).join('\n'));
      assert.doesNotMatch(out, /TRAP|RuntimeError|fails|is not a function/);
      assert.match(out, /2352|instance still works/);
    }
  } finally {
    rmSync(view, { recursive: true, force: true });
  }
  // The same arguments through the package's API are CartonfoldErrors.
  for (const call of [() => importCarton(5, 'cf2'), () => importCarton('$BOF', 5), () => new Carton(preset('tray')).dieline(5)]) {
    await assert.rejects(call, (e) => e.code === 'bad-argument');
  }
  assert.throws(() => preset(5), (e) => e.code === 'bad-argument');
});

test('D6, D7: the tree search and the sampled check are bounded before the work', { skip: !present }, async () => {
  const comb = new Carton(read('d6-comb64.json'));
  const e6 = await timed('d6 tree, maxStates 1', () => comb.plan({ mode: 'tree', top: 1, maxSequences: 1, maxStates: 1 }));
  assert.equal(e6?.path, 'options.maxStates');
  const e6b = await timed('d6 tree, default budget', () => comb.plan({ mode: 'tree', top: 1, maxSequences: 1, maxStates: 4194304 }));
  assert.equal(e6b?.path, 'options.budget');
  comb.free();
  const tray = new Carton(preset('paper-tray'));
  const e7 = await timed('d7 sampled at 0.001°', () => tray.plan({ check: 'sampled', toleranceAngle: 0.001 }));
  assert.equal(e7?.path, 'options.toleranceAngle');
  tray.free();
});
