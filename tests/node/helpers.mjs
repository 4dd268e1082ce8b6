// What the node tests share: the native CLI beside the package, small cartons, and the error
// assertions.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

export const root = new URL('../../', import.meta.url);
const cliPath = fileURLToPath(new URL('target/release/cartonfold', root));
/** Runs the native CLI and returns its stdout (stderr is kept for the error of a failed run). */
export const cli = (...args) =>
  execFileSync(cliPath, args, { encoding: 'utf8', maxBuffer: 1 << 28, stdio: ['ignore', 'pipe', 'pipe'] });
/** A value as the JSON text `JSON.stringify` gives after a round trip (plain data, key order kept). */
export const canonical = (v) => JSON.stringify(JSON.parse(JSON.stringify(v)));
/** A test fixture's path. */
export const fixture = (name) => fileURLToPath(new URL(`tests/fixtures/dieline/${name}`, root));

/** An axis-aligned rectangle's outline, counter-clockwise. */
export const rect = (x0, y0, x1, y1) => [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
/** A base and one flap on crease `1`, folded to `final` degrees. */
export const twoPanels = (final = 90) => ({
  format: 'cartonfold/carton@1', name: 'two panels', thickness: 2, base: 'B',
  panels: [{ id: 'B', outline: rect(0, 0, 300, 200) }, { id: 'F', outline: rect(0, -80, 300, 0) }],
  creases: [{ id: '1', parent: 'B', child: 'F', line: [[300, 0], [0, 0]], final }],
});

/** Checks that `e` is a real cartonfold error at `path` (with `code`, when given). */
export function isError(e, path, code) {
  assert.ok(e instanceof Error, `a real Error, got ${e}`);
  assert.ok(!(e instanceof WebAssembly.RuntimeError), `not a trap: ${e}`);
  assert.equal(e.path, path, e.message);
  if (code) assert.equal(e.code, code, e.message);
  assert.ok(e.message.startsWith(path), `the message names the field: ${e.message}`);
  return true;
}

/** `fn()` throws the error `isError` expects. */
export function throwsWith(fn, path, code) {
  assert.throws(fn, (e) => isError(e, path, code));
}

/** `fn()` throws or rejects with the error `isError` expects. */
export async function failsWith(fn, path, code) {
  await assert.rejects(async () => fn(), (e) => isError(e, path, code));
}
