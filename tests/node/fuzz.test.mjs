// A smoke run of the wasm fuzzer (scripts/fuzz-wasm.mjs) under a fixed seed: hostile and mutated
// arguments to every export never trap the module nor escape as anything but the package's Error.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as api from './pkg.mjs';
import { fuzz } from '../../scripts/fuzz-wasm.mjs';

test('2,000 fuzzed calls: no trap, no glue error, and the instance still plans', async () => {
  const f = await fuzz(api, api.planner.memory, { count: 2000, seed: 1 });
  console.log(`# ${f.inputs} inputs: ${f.ok} returned, ${f.refused} refused; slowest ${f.slowest.toFixed(0)} ms (${f.slowestWhat}); memory ${(f.memoryAfter / 2 ** 20).toFixed(1)} MiB`);
  assert.equal(f.traps, 0, f.firstGlue.join('\n'));
  assert.equal(f.glue, 0, f.firstGlue.join('\n'));
  assert.ok(f.refused > 1000 && f.ok > 100, `${f.refused} refused, ${f.ok} returned`);
  assert.ok(f.stillPlans);
});
