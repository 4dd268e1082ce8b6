// Times the WebAssembly planner under node for `cartonfold bench`, which prints it beside the
// native times it measures in the same run. Prints one JSON object on stdout.
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import { initSync, Carton, preset } from '../www/pkg/cartonfold.js';

const reps = Number(process.argv[2] ?? 5);
const bytes = readFileSync(new URL('../www/pkg/cartonfold_bg.wasm', import.meta.url));
initSync({ module: bytes });

const median = (xs) => xs.sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const plans = [];
for (const name of ['paper-tray', 'tray', 'lidded-tray']) {
  const carton = new Carton(preset(name));
  carton.plan(); // warm up: compile tiers, grow memory
  const runs = [];
  for (let i = 0; i < reps; i++) {
    const start = performance.now();
    carton.plan();
    runs.push(performance.now() - start);
  }
  plans.push({ name, ms: median(runs) });
  carton.free();
}
console.log(JSON.stringify({ wasmBytes: bytes.length, gzipBytes: gzipSync(bytes, { level: 9 }).length, plans }));
