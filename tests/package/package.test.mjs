// The packed npm package installed into a scratch project, used as an embedder would: plain Node
// ESM with no init call, node:test, vitest, CommonJS require, and its declarations under `tsc --strict`
// (no skipLibCheck) for a browser project and for a Node-only one.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { repo, scratchProject } from './scratch.mjs';

let project;
before(() => { project = scratchProject(); });
after(() => rmSync(project.dir, { recursive: true, force: true }));

// Without NODE_TEST_CONTEXT, which would make a nested `node --test` report to this runner.
const { NODE_TEST_CONTEXT, ...env } = process.env;
const node = (file, ...flags) => execFileSync(process.execPath, [...flags, file], { cwd: project.dir, env, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
const write = (name, text) => { writeFileSync(join(project.dir, name), text); return name; };

test('the tarball holds the package: entries, both modules, declarations, licences', () => {
  const files = project.pack.files.map((f) => f.path).sort();
  for (const f of ['package.json', 'README.md', 'LICENSE-MIT', 'LICENSE-APACHE', 'index.js', 'node.js', 'worker.js', 'worker-thread.js',
    'index.d.ts', 'node.d.ts', 'worker.d.ts', 'types.d.ts', 'cartonfold_bg.wasm', 'cartonfold_tools_bg.wasm']) {
    assert.ok(files.includes(f), `${f} in ${files.join(', ')}`);
  }
  const pkg = JSON.parse(readFileSync(join(project.dir, 'node_modules/cartonfold/package.json'), 'utf8'));
  assert.equal(pkg.name, 'cartonfold');
  assert.equal(pkg.type, 'module');
  const size = (f) => statSync(join(project.dir, 'node_modules/cartonfold', f)).size;
  const gz = (f) => gzipSync(readFileSync(join(project.dir, 'node_modules/cartonfold', f)), { level: 9 }).length;
  const kib = (n) => `${(n / 1024).toFixed(0)} KiB`;
  console.log(`# tarball ${kib(statSync(project.tarball).size)} (unpacked ${kib(project.pack.unpackedSize)}); planner ${kib(size('cartonfold_bg.wasm'))} raw, ${kib(gz('cartonfold_bg.wasm'))} gzipped; tools ${kib(size('cartonfold_tools_bg.wasm'))} raw, ${kib(gz('cartonfold_tools_bg.wasm'))} gzipped`);
  // An embedder that only plans loads the planner module alone: it stays within 400 KiB.
  assert.ok(size('cartonfold_bg.wasm') <= 400 * 1024, `the planner module is ${kib(size('cartonfold_bg.wasm'))}`);
});

test('plain Node ESM: import and plan, no init call; the tools load on first use', () => {
  const out = node(write('plan.mjs', `
import { Carton, preset, importCarton } from 'cartonfold';
const carton = new Carton(preset('paper-tray'));
const plan = carton.plan({ rank: ['aerial', 'maxDim'], top: 5 });
const back = await importCarton(await carton.dieline('dxf'), 'dxf');
console.log(plan.count, plan.sequences[0].order.join(' '), back.creaseIds.length);
`));
  assert.equal(out.trim(), '2352 7 2 5 1 4 6 3 7');
});

test('node:test in the scratch project', () => {
  const out = node(write('plan.test.mjs', `
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Carton, preset, isCartonfoldError } from 'cartonfold';
test('plans', () => {
  assert.equal(new Carton(preset('tray')).plan({ top: 1 }).sequences.length, 1);
  assert.throws(() => new Carton('{'), (e) => isCartonfoldError(e) && e.code === 'syntax');
});
`), '--test');
  assert.match(out, /# pass 1/);
  assert.match(out, /# fail 0/);
});

test('vitest in the scratch project', () => {
  write('plan.vitest.test.mjs', `
import { test, expect } from 'vitest';
import { Carton, preset } from 'cartonfold';
test('plans without init', () => {
  expect(new Carton(preset('paper-tray')).plan({ top: 1 }).count).toBe('2352');
});
`);
  const out = execFileSync(process.execPath, [join(repo, 'node_modules/vitest/vitest.mjs'), 'run', '--root', project.dir, 'plan.vitest.test.mjs'], { cwd: project.dir, env, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  assert.match(out, /1 passed/);
});

test('CommonJS require', () => {
  const out = node(write('plan.cjs', `
const { Carton, preset } = require('cartonfold');
console.log(new Carton(preset('paper-tray')).plan({ top: 1 }).count);
`), '--no-warnings');
  assert.equal(out.trim(), '2352');
});

test('tsc --strict accepts the README examples and rejects wrong names, for a browser and a Node-only project', () => {
  const tsc = join(repo, 'node_modules/typescript/bin/tsc');
  const check = (name, file, options) => {
    write(name, JSON.stringify({ compilerOptions: { strict: true, noEmit: true, target: 'es2022', skipLibCheck: false, ...options }, files: [file] }));
    try {
      execFileSync(process.execPath, [tsc, '-p', name], { cwd: project.dir, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
    } catch (e) {
      assert.fail(`${name}:\n${e.stdout}${e.stderr}`);
    }
  };
  write('browser.ts', readFileSync(new URL('types/browser.ts', import.meta.url), 'utf8'));
  write('node.ts', readFileSync(new URL('types/node.ts', import.meta.url), 'utf8'));
  check('tsconfig.browser.json', 'browser.ts', { lib: ['es2022', 'dom'], module: 'esnext', moduleResolution: 'bundler', types: [] });
  check('tsconfig.node.json', 'node.ts', { lib: ['es2022'], module: 'nodenext', moduleResolution: 'nodenext', types: ['node'], typeRoots: [join(repo, 'node_modules/@types')] });
  // The @ts-expect-error lines are real errors: without them the browser file fails.
  const source = readFileSync(new URL('types/browser.ts', import.meta.url), 'utf8');
  const expected = source.match(/\/\/ @ts-expect-error/g).length;
  const stripped = source.replace(/\/\/ @ts-expect-error.*\n/g, '');
  write('browser.ts', stripped);
  assert.throws(() => execFileSync(process.execPath, [tsc, '-p', 'tsconfig.browser.json'], { cwd: project.dir, stdio: 'pipe' }), (e) => {
    const errors = String(e.stdout).match(/error TS\d+/g) ?? [];
    assert.equal(errors.length, expected, String(e.stdout));
    return true;
  });
});
