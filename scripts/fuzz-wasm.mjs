// The fuzzer's counterpart against the built WebAssembly module, under node: every exported
// function and method called with mutated valid arguments and with hostile JS values (wrong
// types, throwing getters, Proxies with throwing traps, revoked Proxies, cycles, BigInt, deep
// nesting, huge array-likes, typed arrays), and progress callbacks that throw, cancel or call
// back into the carton.
//
//   node scripts/fuzz-wasm.mjs [--count N] [--seed S]
//
// Counts traps (WebAssembly.RuntimeError: the instance would be dead), glue errors (a thrown
// value that is not the package's Error with .code and .path, nor the callback's own), and the
// slowest call; the module's memory before and after. Exits 1 on a trap or a glue error, or when
// the instance no longer plans paper-tray to 2352 sequences at the end.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const pkgUrl = new URL('../www/pkg/', import.meta.url);

/** xorshift32: seeded, the same sequence on every run. */
function rng(seed) {
  let x = (seed * 2654435761) >>> 0 || 1;
  const next = () => { x ^= x << 13; x >>>= 0; x ^= x >>> 17; x ^= x << 5; x >>>= 0; return x / 4294967296; };
  return {
    next,
    below: (n) => Math.floor(next() * n),
    pick: (a) => a[Math.floor(next() * a.length)],
    chance: (p) => next() < p,
  };
}

class CallbackError extends Error {}

function hostile(r, depth = 0) {
  const getterThrows = {};
  Object.defineProperty(getterThrows, 'top', { enumerable: true, get() { throw new Error('getter'); } });
  const revocable = Proxy.revocable({}, {});
  revocable.revoke();
  const cyclic = { a: 1 };
  cyclic.self = cyclic;
  let deep = [];
  for (let i = 0; i < 20000; i++) deep = [deep];
  const trapAll = new Proxy({}, {
    get() { throw new Error('get trap'); },
    ownKeys() { throw new Error('ownKeys trap'); },
    getPrototypeOf() { throw new Error('getPrototypeOf trap'); },
    has() { throw new Error('has trap'); },
    getOwnPropertyDescriptor() { throw new Error('descriptor trap'); },
  });
  const choices = [
    () => 5, () => -1, () => NaN, () => Infinity, () => 2 ** 53, () => true, () => null, () => undefined,
    () => '', () => 'x'.repeat(r.pick([1, 100, 100000])), () => Symbol('s'), () => 10n, () => () => 1,
    () => getterThrows, () => revocable.proxy, () => cyclic, () => deep, () => trapAll,
    () => ({ length: 2 ** 31 }), () => ({ length: -1 }), () => new Float64Array(r.below(20)),
    () => new Float32Array([NaN, 1]), () => new Uint8Array(3), () => new DataView(new ArrayBuffer(8)),
    () => [1, , 3], () => new Array(5), () => ({ toJSON() { throw new Error('toJSON'); } }),
    () => new Date(0), () => new Map([[1, 2]]), () => Object.create(null), () => [hostile(r, depth + 1)],
    () => ({ top: hostile(r, depth + 1) }), () => new String('cf2'), () => 'cf2', () => 'fold', () => 'dxf',
  ];
  if (depth > 2) return 0;
  return r.pick(choices)();
}

function mutate(r, v) {
  if (Array.isArray(v)) {
    const a = v.slice();
    if (a.length && r.chance(0.5)) {
      const k = r.below(a.length);
      const op = r.below(5);
      if (op === 0) a.splice(k, 1);
      else if (op === 1) a.splice(k, 0, a[k]);
      else if (op === 2) a[k] = mutate(r, a[k]);
      else if (op === 3) a[k] = hostile(r);
      else a.push(...new Array(r.pick([10, 1000])).fill(a[k]));
    } else if (a.length) {
      const k = r.below(a.length);
      a[k] = mutate(r, a[k]);
    }
    return a;
  }
  if (v && typeof v === 'object') {
    const o = { ...v };
    const keys = Object.keys(o);
    if (!keys.length) return o;
    const k = r.pick(keys);
    const op = r.below(4);
    if (op === 0) delete o[k];
    else if (op === 1) o[k] = hostile(r);
    else if (op === 2) o[`${k}x`] = 1;
    else o[k] = mutate(r, o[k]);
    return o;
  }
  if (typeof v === 'number') return r.pick([0, -v, v * 1e6, NaN, Infinity, 1e-300, v + 1e-9, -1, 2 ** 53]);
  if (typeof v === 'string') return r.pick(['', v + v, 'base', 'c1', 5, null]);
  return hostile(r);
}

function mutateText(r, text) {
  const lines = text.split('\n');
  for (let n = 1 + r.below(3); n > 0; n--) {
    const k = r.below(lines.length);
    const op = r.below(5);
    if (op === 0) lines.splice(k, 1);
    else if (op === 1) lines.splice(k, 0, ...new Array(r.pick([1, 100, 5000])).fill(lines[k]));
    else if (op === 2) lines[k] = (lines[k] ?? '').replace(/[0-9.]+/g, () => r.pick(['0', '-1', '1e308', 'NaN', '']));
    else if (op === 3) lines.length = Math.max(1, k);
    else lines.splice(k, 0, r.pick(['END', 'SUB,x', '0', '{', 'C,x,0,0']));
  }
  return lines.join('\n');
}

/**
 * Runs `count` inputs from `seed`; returns the figures (and never throws for an input).
 * `api` is the package module, `memory` its WebAssembly.Memory.
 */
export async function fuzz(api, memory, { count = 2000, seed = 1 } = {}) {
  const { Carton, importCarton, preset, presets } = api;
  const r = rng(seed);
  const names = presets().map((p) => p.name);
  const specs = names.map((n) => preset(n));
  const texts = [];
  for (const n of ['paper-tray', 'tray', 'telescope-tray']) {
    const c = new Carton(preset(n));
    for (const f of ['cf2', 'dxf', 'fold']) texts.push([f, await c.dieline(f)]);
    c.free();
  }
  const figures = { inputs: 0, traps: 0, glue: 0, ok: 0, refused: 0, harness: 0, slowest: 0, slowestWhat: '', memoryBefore: memory.buffer.byteLength, firstGlue: [] };
  const small = (o) => {
    if (!o || typeof o !== 'object' || Array.isArray(o)) return o;
    const budget = typeof o.budget === 'number' && o.budget > 0 ? Math.min(o.budget, 2e6) : 2e6;
    return { ...o, budget };
  };
  const callback = () => {
    const kind = r.below(6);
    let calls = 0;
    return (p, carton) => {
      calls++;
      if (kind === 0) throw new CallbackError('stop');
      if (kind === 1) return calls < 3;
      if (kind === 2 && carton) { try { carton.free(); } catch { /* re-entrant free is refused */ } }
      if (kind === 3 && carton && calls <= 3) { try { carton.plan({ top: 1, budget: 1e5 }); } catch { /* re-entrant plan */ } }
      return true;
    };
  };
  const inputs = [
    // Each input makes its arguments (harness code, whose own throws are not counted), then
    // returns the library call.
    ['importCarton', () => {
      const [f, t] = r.pick(texts);
      const text = r.chance(0.8) ? mutateText(r, t) : hostile(r);
      const format = r.chance(0.9) ? f : hostile(r);
      const options = r.chance(0.5) ? { thickness: 1, unit: 'mm' } : mutate(r, { thickness: 1, snap: 0.1 });
      return async () => (await importCarton(text, format, options)).free();
    }],
    ['preset', () => {
      const name = r.chance(0.5) ? r.pick(names) : hostile(r);
      const params = r.chance(0.5) ? mutate(r, { L: 300, W: 200 }) : hostile(r);
      return () => preset(name, params);
    }],
    ['Carton', () => {
      const spec = r.chance(0.7) ? mutate(r, r.pick(specs)) : hostile(r);
      const arg = r.chance(0.1) ? JSON.stringify(spec) : spec;
      return () => new Carton(arg).free();
    }],
    ['plan', () => {
      const options = r.chance(0.6) ? small(mutate(r, { top: 3, budget: 2e6 })) : hostile(r);
      const cb = r.chance(0.5) ? callback() : hostile(r);
      const spec = r.pick(specs.slice(0, 3));
      return () => {
        const c = new Carton(spec);
        try {
          c.plan(options, typeof cb === 'function' ? (p) => cb(p, c) : cb);
        } finally { try { c.free(); } catch { /* freed by the callback */ } }
      };
    }],
    ['methods', async () => {
      const spec = r.pick(specs);
      const c0 = new Carton(spec);
      const ids = c0.creaseIds;
      const cell = c0.paperCell();
      c0.free();
      const angles = r.chance(0.5) ? mutate(r, ids.map(() => 90)) : hostile(r);
      const m = r.below(9);
      const order = r.chance(0.5) ? mutate(r, ids) : hostile(r);
      const other = r.chance(0.5) ? mutate(r, cell) : hostile(r);
      const tol = r.chance(0.5) ? 0.05 : hostile(r);
      const format = r.chance(0.5) ? r.pick(['cf2', 'dxf', 'fold']) : hostile(r);
      return async () => {
        const c = new Carton(spec);
        try {
          if (m === 0) c.poses(angles);
          else if (m === 1) c.centres(angles);
          else if (m === 2) c.collisions(angles, tol);
          else if (m === 3) await c.gofaProgram(order, r.chance(0.5) ? undefined : { cell: other, allowUnsafe: r.chance(0.5) });
          else if (m === 4) await c.rapid(order);
          else if (m === 5) await c.foldFrames(order);
          else if (m === 6) await c.dieline(format);
          else if (m === 7) c.withCell(other).free();
          else { c.spec(); c.outlines(); c.connectivity(); c.dimensions(); }
        } finally { c.free(); }
      };
    }],
  ];
  for (let i = 0; i < count; i++) {
    const [what, make] = r.pick(inputs);
    let run;
    try { run = await make(); } catch { figures.harness++; continue; }
    const t0 = performance.now();
    try {
      await run();
      figures.ok++;
    } catch (e) {
      if (e instanceof WebAssembly.RuntimeError) {
        figures.traps++;
        figures.firstGlue.push(`${what}: TRAP ${e.message}`);
        break; // the instance is dead: nothing after this would mean anything
      }
      const ours = e instanceof Error && typeof e.code === 'string' && typeof e.path === 'string';
      if (ours || e instanceof CallbackError) figures.refused++;
      else {
        figures.glue++;
        if (figures.firstGlue.length < 5) figures.firstGlue.push(`${what}: ${e?.constructor?.name}: ${e?.message}`);
      }
    }
    const ms = performance.now() - t0;
    if (ms > figures.slowest) { figures.slowest = ms; figures.slowestWhat = what; }
    figures.inputs++;
  }
  figures.memoryAfter = memory.buffer.byteLength;
  const check = new Carton(preset('paper-tray'));
  figures.stillPlans = check.plan({ top: 1 }).count === '2352';
  check.free();
  return figures;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const arg = (name, d) => { const i = process.argv.indexOf(name); return i > 0 ? Number(process.argv[i + 1]) : d; };
  const api = await import(new URL('node.js', pkgUrl));
  // The planner instance the node entry made (initSync returns it).
  const { initSync } = await import(new URL('cartonfold.js', pkgUrl));
  const wasm = initSync({ module: readFileSync(new URL('cartonfold_bg.wasm', pkgUrl)) });
  const t0 = performance.now();
  const f = await fuzz(api, wasm.memory, { count: arg('--count', 2000), seed: arg('--seed', 1) });
  const s = (performance.now() - t0) / 1000;
  console.log(`fuzz-wasm: seed ${arg('--seed', 1)}, ${f.inputs} inputs in ${s.toFixed(1)} s (${(f.inputs / s).toFixed(0)}/s)`);
  console.log(`  returned ${f.ok}, refused with the package's Error ${f.refused}`);
  console.log(`traps: ${f.traps}`);
  console.log(`glue errors: ${f.glue}${f.firstGlue.length ? `\n  ${f.firstGlue.join('\n  ')}` : ''}`);
  console.log(`slowest input: ${f.slowest.toFixed(1)} ms (${f.slowestWhat})`);
  console.log(`module memory: ${(f.memoryBefore / 2 ** 20).toFixed(1)} MiB before, ${(f.memoryAfter / 2 ** 20).toFixed(1)} MiB after`);
  console.log(`the instance still plans paper-tray: ${f.stillPlans}`);
  if (f.traps || f.glue || !f.stillPlans || f.slowest > 2000) process.exit(1);
}
