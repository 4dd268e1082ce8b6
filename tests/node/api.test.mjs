// The built WebAssembly package under node: the JS API a portal or script uses.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { Carton, CartonfoldError, isCartonfoldError, presets, preset, version, planner } from './pkg.mjs';
import { canonical, cli, rect, root, throwsWith, twoPanels } from './helpers.mjs';
test('a spec round-trips and matches the CLI presets', () => {
  assert.match(version(), /^\d+\.\d+\.\d+/);
  assert.deepEqual(presets().map((p) => p.name), ['paper-tray', 'tray', 'lidded-tray', 'fefco-0201', 'fefco-0427', 'telescope-tray']);
  for (const name of presets().map((p) => p.name)) {
    const spec = preset(name);
    assert.deepEqual(spec, JSON.parse(cli('preset', name)));
    const carton = new Carton(spec);
    assert.deepEqual(carton.spec(), spec);
    assert.deepEqual(carton.creaseIds, spec.creases.map((c) => c.id));
    assert.deepEqual(carton.panelIds, spec.panels.map((p) => p.id));
    const fromText = new Carton(JSON.stringify(spec));
    assert.deepEqual(fromText.spec(), spec);
    carton.free();
    fromText.free();
  }
  const small = preset('tray', { L: 200, W: 150, H: 60, t: 1.5 });
  assert.equal(small.thickness, 1.5);
  throwsWith(() => preset('tray', { L: -5 }), 'params.L', 'out-of-range');
  throwsWith(() => preset('box'), 'name', 'unknown-id');
});

test('the paper matrices and outlines', () => {
  const c = new Carton(preset('paper-tray'));
  const ids = c.panelIds;
  const C = c.connectivity();
  assert.equal(C[ids.indexOf('back')][ids.indexOf('back-left')], 1);
  assert.equal(C[ids.indexOf('back-left')][ids.indexOf('back')], 0);
  assert.deepEqual(c.dimensions()[ids.indexOf('base')], [240, 330, 2]);
  assert.deepEqual(c.centres()[ids.indexOf('base')], [165, 120, 1]);
  const outlines = c.outlines();
  assert.equal(outlines.length, ids.length);
  assert.deepEqual(outlines[0], { id: 'base', outline: [[0, 0], [330, 0], [330, 240], [0, 240]] });
  c.free();
});

test('each bad-input class throws an Error naming the field', () => {
  const good = twoPanels();
  const mutate = (f) => { const s = structuredClone(good); f(s); return s; };
  const cases = [
    [mutate((s) => { s.format = 'cartonfold/carton@2'; }), 'format', 'format'],
    [mutate((s) => { s.thickness = NaN; }), 'thickness', 'not-finite'],
    [mutate((s) => { s.thickness = Infinity; }), 'thickness', 'not-finite'],
    [mutate((s) => { s.thickness = -2; }), 'thickness', 'out-of-range'],
    [mutate((s) => { s.thickness = '2'; }), 'thickness', 'syntax'],
    [mutate((s) => { delete s.thickness; }), 'thickness', 'syntax'],
    [mutate((s) => { s.colour = 'brown'; }), 'colour', 'syntax'],
    [mutate((s) => { s.panels[1].outline[2][0] = 1e300; }), 'panels[1].outline[2][0]', 'out-of-range'],
    [mutate((s) => { s.panels[1].outline[0][1] = NaN; }), 'panels[1].outline[0][1]', 'not-finite'],
    [mutate((s) => { s.base = 'lid'; }), 'base', 'unknown-id'],
    [mutate((s) => { s.creases[0].parent = 'lid'; }), 'creases[0].parent', 'unknown-id'],
    [mutate((s) => { s.panels[1].id = 'B'; }), 'panels[1].id', 'bad-id'],
    [mutate((s) => { s.creases[0].line = [[0, 50], [300, 50]]; }), 'creases[0].line', 'not-on-outline'],
    [mutate((s) => { s.creases[0].final = 181; }), 'creases[0].final', 'out-of-range'],
    [mutate((s) => { s.creases[0].final = NaN; }), 'creases[0].final', 'not-finite'],
    [mutate((s) => { s.panels[1].outline = [[0, -80], [300, -80], [0, 0], [200, 30]]; }), 'panels[1].outline', 'self-crossing'],
    [mutate((s) => { s.creases = []; }), 'panels[1].id', 'not-a-tree'],
    [mutate((s) => { s.creases[0].child = 'B'; }), 'creases[0].child', 'not-a-tree'],
  ];
  // A cycle: A and C hang from each other.
  cases.push([{
    format: 'cartonfold/carton@1', thickness: 1, base: 'B',
    panels: [{ id: 'B', outline: rect(0, 0, 10, 10) }, { id: 'A', outline: rect(10, 0, 20, 10) }, { id: 'C', outline: rect(20, 0, 30, 10) }],
    creases: [
      { id: '1', parent: 'C', child: 'A', line: [[20, 0], [20, 10]], final: 90 },
      { id: '2', parent: 'A', child: 'C', line: [[20, 0], [20, 10]], final: 90 },
    ],
  }, 'creases[0]', 'not-a-tree']);
  // Too many creases: a strip of 66 panels.
  const strip = { format: 'cartonfold/carton@1', thickness: 1, base: 'p0', panels: [], creases: [] };
  for (let k = 0; k < 66; k++) {
    strip.panels.push({ id: `p${k}`, outline: rect(10 * k, 0, 10 * k + 10, 10) });
    if (k > 0) strip.creases.push({ id: `c${k}`, parent: `p${k - 1}`, child: `p${k}`, line: [[10 * k, 0], [10 * k, 10]], final: 10 });
  }
  cases.push([strip, 'panels', 'too-many']);
  for (const [spec, path, code] of cases) throwsWith(() => new Carton(spec), path, code);
  throwsWith(() => new Carton('{ not json'), '', 'syntax');
  const c = new Carton(good);
  throwsWith(() => c.plan({ mode: 'fast' }), 'options.mode', 'bad-option');
  throwsWith(() => c.plan({ rank: ['speed'] }), 'options.rank', 'bad-option');
  throwsWith(() => c.plan({ top: -1 }), 'options.top', 'syntax');
  throwsWith(() => c.plan({ colour: 1 }), 'options.colour', 'syntax');
  throwsWith(() => c.plan({ check: 'sampled', toleranceAngle: 0 }), 'options.toleranceAngle', 'out-of-range');
  throwsWith(() => c.poses([1, 2]), 'angles', 'out-of-range');
  throwsWith(() => c.poses([NaN]), 'angles[0]', 'not-finite');
  throwsWith(() => c.poses({ lid: 3 }), 'angles.lid', 'unknown-id');
  c.free();
});

test('plan equals the native CLI JSON', () => {
  for (const [name, options, args] of [
    ['paper-tray', { top: 10000 }, ['--top', '10000']],
    ['tray', { top: 10000, rank: 'volume,aerial' }, ['--top', '10000', '--rank', 'volume,aerial']],
    ['paper-tray', { mode: 'tree', top: 50 }, ['--mode', 'tree', '--top', '50']],
    ['tray', { check: 'sampled', toleranceAngle: 2, top: 20 }, ['--check', 'sampled', '--tolerance-angle', '2', '--top', '20']],
    ['lidded-tray', {}, []],
    // The bounded best-first search (count unknown), the relevance caches off, a bench carton.
    ['lidded-tray', { count: false, rank: 'aerial,volume', top: 30 }, ['--no-count', '--rank', 'aerial,volume', '--top', '30']],
    ['tray', { relevance: false, top: 40 }, ['--no-relevance', '--top', '40']],
    ['square-box', { top: 10 }, ['--top', '10']],
    // More possible sets (2^n) than maxStates: counted over the live sets, and with live: false over every set.
    ['pentagon-box', { top: 10 }, ['--top', '10']],
    ['lidded-tray', { maxStates: 4000, top: 5 }, ['--max-states', '4000', '--top', '5']],
    ['lidded-tray', { maxStates: 4000, live: false, top: 5, budget: 3e9 }, ['--max-states', '4000', '--no-live', '--top', '5', '--budget', '3000000000']],
    // Independent groups and the bound's covers; every box, extent and box test of these runs
    // in the wasm32 SIMD lanes.
    ['shelf-display', { top: 10 }, ['--top', '10']],
    ['header-display', { top: 10, rank: 'maxDim,aerial' }, ['--top', '10', '--rank', 'maxDim,aerial']],
  ]) {
    const c = new Carton(preset(name));
    const plan = c.plan(options);
    const native = JSON.parse(cli('plan', `preset:${name}`, ...args));
    assert.equal(canonical(plan), canonical(native), `${name} ${JSON.stringify(options)}`);
    c.free();
  }
});

test('progress is reported and returning false cancels', () => {
  const c = new Carton(preset('lidded-tray'));
  const seen = [];
  const done = c.plan({}, (p) => { seen.push(p); });
  assert.equal(done.cancelled, false);
  assert.ok(seen.length > 10, `${seen.length} progress calls`);
  for (const p of seen) {
    assert.deepEqual(Object.keys(p), ['statesDone', 'statesTotal', 'statesBound', 'sequencesFound', 'work', 'budget']);
    assert.ok(p.statesDone <= p.statesTotal && p.work <= p.budget + 300_000);
    // lidded-tray's 12 folded creases: at most 2^12 folded sets.
    assert.ok(p.statesBound === 4096 && p.statesTotal <= p.statesBound, JSON.stringify(p));
  }
  let calls = 0;
  const cancelled = c.plan({}, () => ++calls < 5);
  assert.equal(calls, 5);
  assert.equal(cancelled.cancelled, true);
  assert.equal(cancelled.count, null);
  // An exception in the callback cancels the search and reaches the caller.
  assert.throws(() => c.plan({}, () => { throw new Error('stop'); }), /stop/);
  const tree = c.plan({ mode: 'tree' }, () => false);
  assert.equal(tree.cancelled, true);
  c.free();
});

test('poses agree with the core: a wall at +90 stands along +z', () => {
  const c = new Carton(twoPanels());
  const apply = (m, o, [x, y, z]) => [
    m[o] * x + m[o + 4] * y + m[o + 8] * z + m[o + 12],
    m[o + 1] * x + m[o + 5] * y + m[o + 9] * z + m[o + 13],
    m[o + 2] * x + m[o + 6] * y + m[o + 10] * z + m[o + 14],
  ];
  const flat = c.poses();
  assert.ok(flat instanceof Float32Array);
  assert.equal(flat.length, 32);
  assert.deepEqual(Array.from(flat.slice(16)), [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
  for (const angles of [[90], new Float64Array([90]), { 1: 90 }]) {
    const m = c.poses(angles);
    const far = apply(m, 16, [150, -80, 0]);
    [150, -2, 82].forEach((v, i) => assert.ok(Math.abs(far[i] - v) < 1e-3, `far edge ${far}`));
  }
  // The centres the core computes are the poses applied to the panel's centroid.
  const centre = c.centres([90])[1];
  const viaPose = apply(c.poses([90]), 16, [150, -40, 1]);
  centre.forEach((v, i) => assert.ok(Math.abs(v - viaPose[i]) < 1e-3));
  assert.deepEqual(c.collisions([90]), []);
  c.free();
  const wf = new Carton({
    format: 'cartonfold/carton@1', thickness: 2, base: 'B',
    panels: [{ id: 'B', outline: rect(0, 0, 200, 100) }, { id: 'E', outline: rect(200, 0, 300, 100) }, { id: 'W', outline: rect(-250, 0, 0, 100) }],
    creases: [
      { id: 'e', parent: 'B', child: 'E', line: [[200, 0], [200, 100]], final: 90 },
      { id: 'w', parent: 'B', child: 'W', line: [[0, 0], [0, 100]], final: 180 },
    ],
  });
  assert.deepEqual(wf.collisions({ e: 90, w: 180 }), [['E', 'W']]);
  wf.free();
});

test('planning 1,000 times does not grow wasm memory', () => {
  const c = new Carton(twoPanels());
  const tray = new Carton(preset('tray'));
  for (let i = 0; i < 20; i++) { c.plan(); tray.plan({ top: 200 }); }
  const before = planner.memory.buffer.byteLength;
  for (let i = 0; i < 1000; i++) {
    const p = c.plan();
    assert.equal(p.count, '1');
    if (i % 50 === 0) tray.plan({ top: 200 });
    const x = new Carton(twoPanels());
    x.poses([45]);
    x.free();
  }
  assert.equal(planner.memory.buffer.byteLength, before);
  c.free();
  tray.free();
});

test('1,000 random mutations of a valid spec return or throw cleanly, never trap', () => {
  let seed = 0x2545f491;
  const rnd = (n) => { seed ^= seed << 13; seed ^= seed >>> 17; seed ^= seed << 5; return (seed >>> 0) % n; };
  const weird = [NaN, Infinity, -Infinity, -1, 0, 1e308, -1e308, 1e-300, 2 ** 53, '12', '', null, undefined, true, [], {}, [1], [[0, 0]], 'B', 'F', 180, -180, 181];
  const base = preset('tray');
  const paths = [];
  const walk = (v, path) => {
    paths.push(path);
    if (v && typeof v === 'object') for (const k of Object.keys(v)) walk(v[k], [...path, Array.isArray(v) ? Number(k) : k]);
  };
  walk(base, []);
  let threw = 0, built = 0, planned = 0;
  for (let i = 0; i < 1000; i++) {
    const spec = structuredClone(base);
    for (let m = 0; m < 1 + rnd(3); m++) {
      const path = paths[1 + rnd(paths.length - 1)];
      let parent = spec;
      for (const k of path.slice(0, -1)) { parent = parent?.[k]; }
      if (!parent || typeof parent !== 'object') continue;
      const key = path[path.length - 1];
      switch (rnd(5)) {
        case 0: delete parent[key]; break;
        case 1: parent[key] = weird[rnd(weird.length)]; break;
        case 2: if (typeof parent[key] === 'number') parent[key] *= [-1, 1e6, 1e-6, 1.5][rnd(4)]; break;
        case 3: parent[`x${rnd(3)}`] = 1; break;
        default: if (Array.isArray(parent)) parent.push(structuredClone(parent[0])); break;
      }
    }
    let carton;
    try {
      carton = new Carton(spec);
      built++;
    } catch (e) {
      assert.ok(e instanceof Error && !(e instanceof WebAssembly.RuntimeError), `clean error: ${e}`);
      assert.equal(typeof e.code, 'string');
      assert.equal(typeof e.path, 'string');
      threw++;
      continue;
    }
    try {
      carton.poses();
      carton.collisions();
      if (i % 5 === 0) { carton.plan({ top: 3, maxStates: 300 }); planned++; }
    } catch (e) {
      assert.ok(e instanceof Error && !(e instanceof WebAssembly.RuntimeError), `clean error: ${e}`);
    }
    carton.free();
  }
  assert.ok(threw > 300 && built > 50, `${threw} refused, ${built} built, ${planned} planned`);
  // The instance is still alive.
  const c = new Carton(preset('tray'));
  assert.equal(c.plan().count, '9408');
  c.free();
});

test('errors are CartonfoldErrors; a freed carton and an uninitialised module say so', async () => {
  const c = new Carton(preset('paper-tray'));
  assert.throws(() => c.plan({ top: -1 }), (e) => isCartonfoldError(e) && e instanceof CartonfoldError && e.name === 'CartonfoldError' && e.code === 'syntax');
  c.free();
  assert.throws(() => c.plan(), (e) => isCartonfoldError(e) && e.code === 'freed');
  assert.throws(() => c.creaseIds, (e) => e.code === 'freed');
  await assert.rejects(() => c.rapid(['1']), (e) => e.code === 'freed');
  // The browser entry before `await init()` (a process of its own: here the node entry has run).
  const out = execFileSync(process.execPath, ['--input-type=module', '-e', `
const m = await import(${JSON.stringify(new URL('www/pkg/index.js', root).href)});
for (const f of [() => new m.Carton({}), () => m.preset('tray'), () => m.importCarton('', 'cf2')]) {
  try { await f(); console.log('returned'); } catch (e) { console.log(e.code, m.isCartonfoldError(e)); }
}`], { encoding: 'utf8' });
  assert.deepEqual(out.trim().split('\n'), ['not-initialized true', 'not-initialized true', 'not-initialized true']);
});
