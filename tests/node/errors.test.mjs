// The same mistake gets the same error code from every JS method: the code is the core's
// (src/error.rs), never chosen by the method that met the mistake.
import { test } from 'node:test';
import { Carton, importCarton, preset } from './pkg.mjs';
import { failsWith, twoPanels } from './helpers.mjs';

// A FOLD text of the two-panel carton, for the import's options.
const foldText = JSON.stringify({
  file_spec: 1.2, frame_unit: 'mm',
  vertices_coords: [[0, -80], [300, -80], [300, 0], [0, 0], [300, 200], [0, 200]],
  edges_vertices: [[0, 1], [1, 2], [2, 3], [3, 0], [2, 4], [4, 5], [5, 3]],
  edges_assignment: ['B', 'B', 'V', 'B', 'B', 'B', 'B'],
  edges_foldAngle: [0, 0, 90, 0, 0, 0, 0],
});

// Each mistake, made through every method that can meet it: [what, call, path, code].
const mistakes = (c) => [
  // An order that lists a crease twice.
  ...[
    ['gofaProgram', () => c.gofaProgram(['1', '1'])],
    ['rapid', () => c.rapid(['1', '1'])],
    ['foldFrames', () => c.foldFrames(['1', '1'])],
  ].map(([m, f]) => [`repeated crease: ${m}`, f, 'order[1]', 'bad-order']),
  // An order that names no crease of the carton.
  ...[
    ['gofaProgram', () => c.gofaProgram(['nope'])],
    ['rapid', () => c.rapid(['nope'])],
    ['foldFrames', () => c.foldFrames(['nope'])],
  ].map(([m, f]) => [`unknown crease: ${m}`, f, 'order[0]', 'bad-order']),
  // A contact tolerance too large for the 2 mm board.
  ['tolerance 500: plan', () => c.plan({ contactTolerance: 500 }), 'options.contactTolerance', 'out-of-range'],
  ['tolerance 500: collisions', () => c.collisions(undefined, 500), 'contactTolerance', 'out-of-range'],
  ['tolerance 500: gofaProgram', () => c.gofaProgram(['1'], { check: { contactTolerance: 500 } }), 'options.check.contactTolerance', 'out-of-range'],
  ['tolerance 500: rapid', () => c.rapid(['1'], { check: { contactTolerance: 500 } }), 'options.check.contactTolerance', 'out-of-range'],
  // A contact tolerance below the smallest accepted.
  ['tolerance 0: plan', () => c.plan({ contactTolerance: 0 }), 'options.contactTolerance', 'out-of-range'],
  ['tolerance 0: collisions', () => c.collisions(undefined, 0), 'contactTolerance', 'out-of-range'],
  ['tolerance 0: gofaProgram', () => c.gofaProgram(['1'], { check: { contactTolerance: 0 } }), 'options.check.contactTolerance', 'out-of-range'],
  // A number that is not a number.
  ['NaN tolerance: plan', () => c.plan({ contactTolerance: NaN }), 'options.contactTolerance', 'not-finite'],
  ['NaN tolerance: collisions', () => c.collisions(undefined, NaN), 'contactTolerance', 'not-finite'],
  ['NaN tolerance: gofaProgram', () => c.gofaProgram(['1'], { check: { contactTolerance: NaN } }), 'options.check.contactTolerance', 'not-finite'],
  ['NaN size: preset', () => preset('tray', { L: NaN }), 'params.L', 'not-finite'],
  ['NaN thickness: importCarton', () => importCarton(foldText, 'fold', { thickness: NaN }), 'options.thickness', 'not-finite'],
  ['NaN thickness: Carton', () => new Carton({ ...twoPanels(), thickness: NaN }), 'thickness', 'not-finite'],
  ['NaN angle: poses', () => c.poses([NaN]), 'angles[0]', 'not-finite'],
  // A negative size.
  ['negative size: preset', () => preset('tray', { W: -5 }), 'params.W', 'out-of-range'],
  ['negative thickness: importCarton', () => importCarton(foldText, 'fold', { thickness: -2 }), 'options.thickness', 'out-of-range'],
  ['negative thickness: Carton', () => new Carton({ ...twoPanels(), thickness: -2 }), 'thickness', 'out-of-range'],
  // The sampled check's step out of range.
  ['step 0: plan', () => c.plan({ check: 'sampled', toleranceAngle: 0 }), 'options.toleranceAngle', 'out-of-range'],
  ['step 0: gofaProgram', () => c.gofaProgram(['1'], { check: { mode: 'sampled', toleranceAngle: 0 } }), 'options.check.toleranceAngle', 'out-of-range'],
  // A check mode that does not exist.
  ['mode fast: plan', () => c.plan({ check: 'fast' }), 'options.check', 'bad-option'],
  ['mode fast: gofaProgram', () => c.gofaProgram(['1'], { check: { mode: 'fast' } }), 'options.check.mode', 'bad-option'],
  // A criterion that does not exist.
  ['criterion speed: plan', () => c.plan({ rank: ['speed'] }), 'options.rank', 'bad-option'],
  ['criterion speed: gofaProgram', () => c.gofaProgram(['1'], { rankBy: ['speed'] }), 'options.rankBy', 'bad-option'],
  // A field no reader knows.
  ['unknown field: plan', () => c.plan({ nope: 1 }), 'options.nope', 'syntax'],
  ['unknown field: gofaProgram', () => c.gofaProgram(['1'], { nope: 1 }), 'options.nope', 'syntax'],
  ['unknown field: importCarton', () => importCarton(foldText, 'fold', { nope: 1 }), 'options.nope', 'syntax'],
  ['unknown field: preset', () => preset('tray', { nope: 1 }), 'params.nope', 'syntax'],
  ['unknown field: Carton', () => new Carton({ ...twoPanels(), nope: 1 }), 'nope', 'syntax'],
  // An id that names nothing.
  ['unknown id: preset', () => preset('box'), 'name', 'unknown-id'],
  ['unknown id: Carton base', () => new Carton({ ...twoPanels(), base: 'X' }), 'base', 'unknown-id'],
  ['unknown id: importCarton base', () => importCarton(foldText, 'fold', { base: 'X' }), 'options.base', 'unknown-id'],
  ['unknown id: importCarton angles', () => importCarton(foldText, 'fold', { angles: { X: 90 } }), 'options.angles.X', 'unknown-id'],
  ['unknown id: poses', () => c.poses({ X: 90 }), 'angles.X', 'unknown-id'],
  // A number where a string belongs.
  ['number for a string: preset', () => preset(5), 'name', 'bad-argument'],
  ['number for a string: importCarton', () => importCarton(5, 'fold'), 'text', 'bad-argument'],
  ['number for a string: dieline', () => c.dieline(5), 'format', 'bad-argument'],
];

test('the same mistake gets the same code from every method', async () => {
  const c = new Carton(twoPanels());
  for (const [what, call, path, code] of mistakes(c)) {
    await failsWith(call, path, code).catch((e) => {
      e.message = `${what}: ${e.message}`;
      throw e;
    });
  }
  c.free();
});
