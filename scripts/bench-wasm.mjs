// Times the WebAssembly planner under node for `cartonfold bench`, which prints it beside the
// native times it measures in the same run. Takes one JSON argument, { reps, cases? }: without
// cases it plans the presets paper-tray, tray and lidded-tray; each case is { name, spec,
// options } (a carton spec and JS plan options), and `memory` is the instance's linear memory
// after its plans (it only grows: with one case per process, that plan's peak). Prints one JSON
// object on stdout, with the version of the node that ran it (`node`). `warm: false` skips the
// warm-up plan (for plans timed once).
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { initSync, Carton, preset } from '../www/pkg/cartonfold.js';

const request = JSON.parse(process.argv[2] ?? '{}');
const reps = Number(request.reps ?? 5);
const bytes = readFileSync(new URL('../www/pkg/cartonfold_bg.wasm', import.meta.url));

const median = (xs) => xs.sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const warm = request.warm ?? true;
const time = (carton, options, short = 0) => {
  // Warm up: V8 runs a module's functions in its baseline tier first and optimises the hot ones
  // as they run, so a short plan needs several runs before it runs optimised code throughout
  // (measured: a 15 ms plan takes 20-24 ms for its first three runs, a 0.25 ms plan 1 ms for
  // its first 200 ms of runs). Three plans at least, and at least 300 ms of them; then memory
  // has grown too.
  if (warm) {
    const start = performance.now();
    for (let i = 0; i < 3 || performance.now() - start < 300; i++) carton.plan(options);
  }
  // A plan shorter than `short` ms runs again until that much time has passed, timed per plan
  // (the scale table's native side does the same): one sub-millisecond run is mostly noise.
  const runs = [];
  for (let i = 0; i < reps; i++) {
    const start = performance.now();
    let n = 0;
    do {
      carton.plan(options);
      n++;
    } while (performance.now() - start < short);
    runs.push((performance.now() - start) / n);
  }
  return median(runs);
};

if (!request.cases) {
  initSync({ module: bytes });
  const plans = [];
  for (const name of ['paper-tray', 'tray', 'lidded-tray']) {
    const carton = new Carton(preset(name));
    plans.push({ name, ms: time(carton, undefined) });
    carton.free();
  }
  console.log(JSON.stringify({ node: process.version, wasmBytes: bytes.length, gzipBytes: gzipSync(bytes, { level: 9 }).length, plans }));
} else {
  const wasm = initSync({ module: bytes });
  const cases = [];
  for (const { name, spec, options } of request.cases) {
    const carton = new Carton(spec);
    try {
      cases.push({ name, ms: time(carton, options, 20), memory: wasm.memory.buffer.byteLength });
    } catch (e) {
      cases.push({ name, error: `(${e.path ?? e.message})` });
    }
    carton.free();
  }
  console.log(JSON.stringify({ node: process.version, cases }));
}
