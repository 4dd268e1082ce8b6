// GoFa exports: every preset's program validates against the committed JSON Schema (ajv), from
// the CLI and from the JS API, and the JS API gives the CLI's results.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import Ajv2020 from 'ajv/dist/2020.js';
import { Carton, isCartonfoldError, preset } from './pkg.mjs';
import { canonical, cli, root } from './helpers.mjs';

const schema = JSON.parse(readFileSync(new URL('schema/gofa-program.schema.json', root)));
const validate = new Ajv2020({ allErrors: true, strict: true }).compile(schema);
const presets = ['paper-tray', 'tray', 'lidded-tray'];
// The lidded tray ranked by reach spends about 3.5e8 work units, past the default budget.
const BUDGET = 1.2e9;

function assertValid(program, what) {
  const ok = validate(program);
  assert.ok(ok, `${what}: ${JSON.stringify(validate.errors?.slice(0, 3))}`);
}

test('every CLI export of every preset validates against the schema', () => {
  const dir = mkdtempSync(join(tmpdir(), 'cartonfold-'));
  try {
    for (const name of presets) {
      for (const [rank, pick] of [['aerial,maxDim', '1'], ['outOfReach,aerial,maxDim', '1'], ['volume', '3']]) {
        const out = join(dir, `${name}.json`);
        const mod = join(dir, `${name}.mod`);
        cli('plan', `preset:${name}`, '--cell', 'paper', '--rank', rank, '--top', '3', '--pick', pick, '--budget', String(BUDGET), '--gofa', out, '--rapid', mod, '--draft');
        const program = JSON.parse(readFileSync(out, 'utf8'));
        assertValid(program, `${name} ${rank}`);
        assert.equal(program.header.provenance.rank, Number(pick));
        const text = readFileSync(mod, 'utf8');
        assert.match(text, /^MODULE CartonFold\n[\s\S]*\n {2}PROC main\(\)\n[\s\S]*\n {2}ENDPROC\nENDMODULE\n$/);
      }
    }
    // A broken program is refused by the schema: the validator is real.
    const program = JSON.parse(readFileSync(join(dir, 'tray.json'), 'utf8'));
    program.primitives.find((p) => p.type === 'fold').segments[0].sweep = 120;
    assert.equal(validate(program), false);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('the JS API exports the same programs and plans by reach like the CLI', async () => {
  for (const name of presets) {
    const plain = new Carton(preset(name));
    const carton = plain.withCell(plain.paperCell());
    const plan = carton.plan({ rank: ['outOfReach', 'aerial', 'maxDim'], top: 5, budget: BUDGET });
    const native = JSON.parse(cli('plan', `preset:${name}`, '--cell', 'paper', '--rank', 'outOfReach,aerial,maxDim', '--top', '5', '--budget', String(BUDGET)));
    assert.equal(canonical(plan), canonical(native), name);
    const order = plan.sequences[0].order;
    // As the plan checked it; a draft, since the reach-first row may still hit with the tool.
    const asPlanned = { check: plan.check, rank: 1, rankBy: plan.rankBy, allowUnsafe: true };
    const program = await carton.gofaProgram(order, asPlanned);
    assertValid(program, `${name} via JS`);
    assert.deepEqual(program.header.provenance.rankBy, ['outOfReach', 'aerialFolds', 'maxDim']);
    assert.equal(program.header.provenance.rank, 1);
    // Native and wasm give the same program, joint solutions included.
    const dir = mkdtempSync(join(tmpdir(), 'cartonfold-'));
    try {
      const out = join(dir, 'p.json');
      cli('plan', `preset:${name}`, '--cell', 'paper', '--rank', 'outOfReach,aerial,maxDim', '--top', '1', '--budget', String(BUDGET), '--gofa', out, '--draft');
      const native = JSON.parse(readFileSync(out, 'utf8'));
      assert.equal(canonical(program.primitives), canonical(native.primitives), `${name}: primitives`);
      assert.equal(canonical(program.header), canonical(native.header));
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
    assert.deepEqual(program.header.provenance.sequence, order);
    assert.equal(program.header.provenance.metrics.outOfReach, plan.sequences[0].metrics.outOfReach);
    // Without a robot of its own the carton exports with the paper's cell and says so.
    const fallback = await plain.gofaProgram(order, { allowUnsafe: true });
    assertValid(fallback, `${name} default cell`);
    assert.equal(fallback.header.provenance.cell, 'paper default');
    // With an explicit cell argument.
    const explicit = await plain.gofaProgram(order, { cell: plain.paperCell(), allowUnsafe: true });
    assert.deepEqual(explicit.primitives, program.primitives);
    const text = await carton.rapid(order, { allowUnsafe: true });
    assert.ok(text.startsWith('MODULE CartonFold'));
    assert.equal(text.match(/MoveC /g).length, program.primitives.filter((p) => p.type === 'fold').reduce((n, f) => n + f.segments.length, 0));
    plain.free();
    carton.free();
  }
});

test('bad orders and cells throw Errors naming the field', async () => {
  const c = new Carton(preset('paper-tray'));
  const cases = [
    [() => c.gofaProgram(['1', '2']), 'order'],
    [() => c.gofaProgram(['1', '1', '2', '3', '4', '5', '6']), 'order[1]'],
    [() => c.gofaProgram(['x', '2', '3', '4', '5', '6', '7']), 'order[0]'],
    [() => c.gofaProgram('1234567'), 'order'],
    [() => c.gofaProgram(['1', '2', '5', '4', '6', '3', '7'], { cell: { robot: { variant: 'CRB 15000-3/0.5', position: [0, 800, 0] } } }), 'cell.robot.variant'],
    [() => c.gofaProgram(['1', '2', '5', '4', '6', '3', '7'], { cell: { robot: { position: [NaN, 800, 0] } } }), 'options.cell.robot.position[0]'],
    [() => c.gofaProgram(['1', '2', '5', '4', '6', '3', '7'], { check: { mode: 'exact' } }), 'options.check.mode'],
    [() => c.gofaProgram(['1', '2', '5', '4', '6', '3', '7'], { check: { toleranceAngle: 5 } }), 'options.check.toleranceAngle'],
    [() => c.gofaProgram(['1', '2', '5', '4', '6', '3', '7'], { rankBy: ['speed'] }), 'options.rankBy'],
    [() => c.gofaProgram(['1', '2', '5', '4', '6', '3', '7'], { allowUnsafe: 'yes' }), 'options.allowUnsafe'],
    [() => c.gofaProgram(['1', '2', '5', '4', '6', '3', '7'], { robot: {} }), 'options.robot'],
    [() => c.withCell({ robot: { position: [100, 100, 0] } }), 'cell.robot.position'],
    [() => c.withCell({ robots: [] }), 'cell.robots'],
    [() => c.plan({ rank: 'outOfReach' }), 'options.rank'],
  ];
  for (const [fn, path] of cases) {
    // The exports answer promises (the tools module), the planner throws at once.
    await assert.rejects(async () => fn(), (e) => {
      assert.ok(isCartonfoldError(e), String(e));
      assert.equal(e.path, path, e.message);
      return true;
    });
  }
  c.free();
});

test('300 random mutations of a cell return or throw cleanly, never trap', async () => {
  let seed = 0x1234567;
  const rnd = (n) => { seed ^= seed << 13; seed ^= seed >>> 17; seed ^= seed << 5; return (seed >>> 0) % n; };
  const weird = [NaN, Infinity, -1, 0, 1e308, -1e308, '12', '', null, true, [], {}, [1, 2], 'CRB 15000-10/1.52', 'z999', 'fine'];
  const carton = new Carton(preset('paper-tray'));
  const base = carton.paperCell();
  const order = ['1', '2', '5', '4', '6', '3', '7'];
  const paths = [];
  const walk = (v, path) => {
    paths.push(path);
    if (v && typeof v === 'object') for (const k of Object.keys(v)) walk(v[k], [...path, Array.isArray(v) ? Number(k) : k]);
  };
  walk(base, []);
  let threw = 0, built = 0;
  for (let i = 0; i < 300; i++) {
    const cell = structuredClone(base);
    const path = paths[1 + rnd(paths.length - 1)];
    let parent = cell;
    for (const k of path.slice(0, -1)) parent = parent?.[k];
    if (!parent || typeof parent !== 'object') continue;
    const key = path[path.length - 1];
    if (rnd(3) === 0) delete parent[key]; else parent[key] = weird[rnd(weird.length)];
    try {
      const withCell = carton.withCell(cell);
      built++;
      try {
        if (i % 10 === 0) await withCell.gofaProgram(order, { allowUnsafe: true });
      } finally {
        withCell.free();
      }
    } catch (e) {
      assert.ok(e instanceof Error && !(e instanceof WebAssembly.RuntimeError), `clean error: ${e}`);
      assert.equal(typeof e.path, 'string');
      threw++;
    }
  }
  assert.ok(threw > 50 && built > 20, `${threw} refused, ${built} built`);
  assert.equal((await carton.withCell(base).gofaProgram(order, { allowUnsafe: true })).format, 'cartonfold/gofa-program@1');
  carton.free();
});

test('an unsafe program is refused naming the fold, and a draft marks every unsafe primitive', async () => {
  // The tray's best-ranked sequence has folds that do not run as motions with the paper's cell.
  const c = new Carton(preset('tray'));
  const plan = c.plan({ top: 1 });
  const order = plan.sequences[0].order;
  const asPlanned = { check: plan.check, rank: 1, rankBy: plan.rankBy };
  await assert.rejects(() => c.gofaProgram(order, asPlanned), (e) => {
    assert.ok(isCartonfoldError(e), String(e));
    assert.equal(e.code, 'unsafe');
    assert.match(e.path, /^order\[\d\]$/);
    assert.match(e.message, /is not verified safe/);
    return true;
  });
  await assert.rejects(() => c.rapid(order, asPlanned), (e) => e.code === 'unsafe');
  const draft = await c.gofaProgram(order, { ...asPlanned, allowUnsafe: true });
  assertValid(draft, 'draft');
  const marked = draft.primitives.filter((p) => p.unsafe);
  assert.ok(marked.length > 0);
  // The refusal names the first marked step's fold.
  const at = Number((await c.gofaProgram(order, asPlanned).catch((e) => e)).path.match(/\d+/)[0]);
  assert.equal(order[at], marked[0].crease);
  // The header: each marked step's lines, in program order (the modelled arm adds none).
  assert.deepEqual([...new Set(marked.flatMap((p) => p.unsafe.map((r) => `crease ${p.crease}: ${r}`)))], [...new Set(draft.header.unverified)]);
  assert.deepEqual(draft.header.provenance.check, plan.check);
  const text = await c.rapid(order, { ...asPlanned, allowUnsafe: true });
  assert.match(text.split('\n')[1], /WARNING: NOT VERIFIED SAFE/);
  c.free();
});

test('paper-tray rank 1 exports strictly from JS as from the CLI, and the planner module refuses to rank by executable', async () => {
  const c = new Carton(preset('paper-tray'));
  const plan = c.plan({ top: 1 });
  const order = plan.sequences[0].order;
  // Every fold runs as a motion with the paper's cell: no draft needed, nothing unverified.
  const program = await c.gofaProgram(order, { check: plan.check, rank: 1, rankBy: plan.rankBy });
  assertValid(program, 'paper-tray rank 1');
  assert.equal(program.header.unverified, undefined);
  assert.ok(program.primitives.some((p) => p.type === 'via'));
  const dir = mkdtempSync(join(tmpdir(), 'cartonfold-'));
  try {
    const out = join(dir, 'p.json');
    cli('plan', 'preset:paper-tray', '--top', '1', '--gofa', out);
    assert.equal(canonical(program), canonical(JSON.parse(readFileSync(out, 'utf8'))));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  assert.throws(() => c.plan({ rank: ['executable', 'aerial'] }), (e) => {
    assert.ok(isCartonfoldError(e), String(e));
    assert.equal(e.code, 'bad-option');
    assert.equal(e.path, 'rank');
    assert.match(e.message, /motion check/);
    return true;
  });
  c.free();
});
