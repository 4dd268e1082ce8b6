// The packed package in apps built by Vite and by esbuild (no configuration beyond what the
// package README says), and the planner page, each served by a plain static server (no COOP/COEP,
// no node_modules mapping) and run in Debian's Chromium.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { copyFileSync, cpSync, readdirSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { repo, scratchProject } from '../package/scratch.mjs';
import { serveStatic } from './static.mjs';

const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking'];
let project, browser;
before(async () => {
  project = scratchProject();
  cpSync(fileURLToPath(new URL('../package/app/', import.meta.url)), join(project.dir, 'app'), { recursive: true });
  browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: FLAGS });
});
after(async () => {
  await browser?.close();
  rmSync(project.dir, { recursive: true, force: true });
});

const run = (cmd, args) => execFileSync(cmd, args, { cwd: project.dir, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });

/** Opens `dir` served statically; the app's report. */
async function report(dir) {
  const server = await serveStatic(dir);
  const context = await browser.newContext();
  try {
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForSelector('body[data-result]', { state: 'attached', timeout: 60000 });
    assert.deepEqual(errors, []);
    return JSON.parse(await page.evaluate(() => document.body.dataset.result));
  } finally {
    await context.close();
    server.close();
  }
}

function checkReport(r, bundler) {
  assert.equal(r.failed, undefined, r.failed);
  assert.equal(r.shared, false, 'served without COOP/COEP: no shared flag');
  assert.equal(r.count, '2352');
  assert.equal(r.first, '7 2 5 1 4 6 3');
  assert.ok(r.progress > 0);
  assert.equal(r.cancel, 'AbortError');
  assert.ok(r.cancelMs < 2000, `${r.cancelMs} ms`);
  assert.equal(r.again, '2352');
  assert.equal(r.spawned, 2, 'the cancel replaced the worker, and only that one did');
  assert.match(r.queued[0], /^[1-9][0-9]*$/);
  assert.equal(r.queued[1], 'AbortError');
  assert.deepEqual(r.error, [true, 'syntax', 'options.top']);
  assert.match(r.exported, /^ {2}! cartonfold /, 'no warning block: every fold runs as a motion');
  assert.equal(r.refused, 'unsafe');
  assert.match(r.rapid, /^MODULE CartonFold\n {2}! WARNING: NOT VERIFIED SAFE/);
  console.log(`# ${bundler}: cancel answered ${r.cancelMs - 500} ms after the abort; the next plan, on a new worker (one more instantiation), took ${r.againMs} ms`);
}

test('Vite builds an app that plans through cartonfold/worker and cancels', async () => {
  run(process.execPath, [join(repo, 'node_modules/vite/bin/vite.js'), 'build', 'app', '--outDir', '../vite-dist', '--emptyOutDir', '--logLevel', 'error']);
  checkReport(await report(join(project.dir, 'vite-dist')), 'vite');
});

test('esbuild, as the package README says, builds the same app', async () => {
  const out = join(project.dir, 'esbuild-dist');
  run(join(repo, 'node_modules/esbuild/bin/esbuild'), ['app/app.js', 'node_modules/cartonfold/worker-thread.js', '--bundle', '--format=esm', `--outdir=${out}`, '--entry-names=[name]', '--log-level=error']);
  const pkg = join(project.dir, 'node_modules/cartonfold');
  for (const f of readdirSync(pkg).filter((f) => f.endsWith('.wasm'))) copyFileSync(join(pkg, f), join(out, f));
  copyFileSync(join(project.dir, 'app/index.html'), join(out, 'index.html'));
  checkReport(await report(out), 'esbuild');
});

test('the planner page served by a plain static server plans paper-tray', async () => {
  const server = await serveStatic(join(repo, 'www'));
  const context = await browser.newContext();
  try {
    const page = await context.newPage();
    const errors = [];
    const requests = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('request', (r) => requests.push(new URL(r.url()).pathname));
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
    assert.equal(await page.evaluate(() => crossOriginIsolated), false);
    // The tools module waits for a call that needs it: loading the page does not fetch it.
    assert.ok(!requests.some((p) => p.includes('cartonfold_tools')), requests.join('\n'));
    await page.click('#run');
    await page.waitForSelector('body[data-state="done"]', { timeout: 60000 });
    assert.match(await page.textContent('#count'), /^2352 valid/);
    assert.deepEqual(errors, []);
    assert.ok(!requests.some((p) => p.includes('node_modules')), requests.join('\n'));
  } finally {
    await context.close();
    server.close();
  }
});
