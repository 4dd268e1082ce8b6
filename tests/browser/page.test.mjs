// The planner page in a real Chromium (Debian's, driven by playwright-core). Screenshots go to
// artifacts/ (not committed).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { chromium } from 'playwright-core';
import Ajv2020 from 'ajv/dist/2020.js';
import { start } from '../../scripts/serve.mjs';
import { Carton, preset } from '../node/pkg.mjs';

const root = new URL('../../', import.meta.url);
const artifacts = new URL('artifacts/', root);
mkdirSync(artifacts, { recursive: true });
const validate = new Ajv2020({ allErrors: true, strict: true }).compile(JSON.parse(readFileSync(new URL('schema/gofa-program.schema.json', root))));

const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];
let server, browser, origin;
const requests = [];

before(async () => {
  server = await start(0);
  origin = `http://127.0.0.1:${server.address().port}`;
  browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: FLAGS });
});
after(async () => {
  await browser?.close();
  server?.close();
});

async function open(viewport = { width: 1280, height: 800 }) {
  const context = await browser.newContext({ viewport, acceptDownloads: true });
  const page = await context.newPage();
  const errors = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${origin}/`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  return { page, errors, context };
}

const shot = (page, name) => page.screenshot({ path: new URL(`${name}.png`, artifacts).pathname });

async function run(page) {
  await page.click('#run');
  await page.waitForSelector('body[data-state="done"]', { timeout: 60000 });
}

test('the default carton renders, plans with more than 100 rows, plays and exports', async () => {
  const { page, errors, context } = await open();
  assert.equal(await page.evaluate(() => document.body.dataset.state), 'idle');
  const painted = await page.evaluate(() => {
    const c = document.querySelector('#view canvas');
    const g = Object.assign(document.createElement('canvas'), { width: c.width, height: c.height }).getContext('2d');
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 0xe9) + Math.abs(d[i + 1] - 0xed) + Math.abs(d[i + 2] - 0xf2) > 24) n++;
    return n / (d.length / 4);
  });
  assert.ok(painted > 0.1, `${(painted * 100).toFixed(1)} % of the canvas is drawn`);
  await shot(page, 'default');

  await run(page);
  const rows = await page.locator('#table tbody tr').count();
  assert.ok(rows > 100, `${rows} rows`);
  const ms = await page.evaluate(() => window.cartonfold.firstRowMs());
  console.log(`# Run to first result row (paper-tray, Chromium): ${ms.toFixed(0)} ms`);
  assert.match(await page.textContent('#count'), /^2352 valid/);

  // The 6th ranked sequence, played to the end, is the folded box the core computes.
  await page.click('#table tbody tr:nth-child(6)');
  const order = await page.evaluate(() => document.querySelector('#table tbody tr.selected td:nth-child(2)').textContent.split(' '));
  await page.click('#play');
  await page.waitForSelector('body[data-played="true"]', { timeout: 30000 });
  const shown = await page.evaluate(() => window.cartonfold.poses());
  const core = new Carton(preset('paper-tray'));
  const finals = Object.fromEntries(core.spec().creases.map((c) => [c.id, c.final]));
  const expected = Array.from(core.poses(finals));
  assert.equal(order.length, 7);
  expected.forEach((v, i) => assert.ok(Math.abs(v - shown[i]) < 1e-3, `pose number ${i}: ${shown[i]} vs ${v}`));
  assert.deepEqual(core.collisions(finals), []);
  core.free();
  await shot(page, 'folded');

  // The ten best rows get their export verdicts, the others when selected. Without a cell of its
  // own paper-tray exports with the paper's cell, where its best rows run as motions: the
  // robot program downloads without a draft, nothing unverified.
  await page.waitForSelector('body[data-verdicts="done"]', { timeout: 120000 });
  const verdicts = await page.$$eval('#table tbody td.verdict', (tds) => tds.map((td) => td.textContent));
  assert.equal(verdicts.length, rows);
  const ranks = await page.$$eval('#table tbody tr td:first-child', (tds) => tds.map((td) => Number(td.textContent)));
  verdicts.forEach((v, i) => assert.match(v, ranks[i] <= 10 ? /^(yes|no \(\d+\))$/ : /^–$/, `rank ${ranks[i]}`));
  assert.equal(await page.textContent('#table tbody tr.selected td.verdict'), 'yes');
  assert.match(await page.textContent('#export-verdict'), /every fold runs as a motion/);
  assert.ok(!(await page.isDisabled('#dl-gofa')) && !(await page.isDisabled('#dl-rapid')), 'a verified row downloads');
  await shot(page, 'verified-row');
  // Downloads: the GoFa program validates against the schema and carries the plan's rank,
  // criteria and check; its RAPID module has no warning block; the plan comes too.
  const [gofa] = await Promise.all([page.waitForEvent('download'), page.click('#dl-gofa')]);
  const program = JSON.parse(readFileSync(await gofa.path(), 'utf8'));
  assert.ok(validate(program), JSON.stringify(validate.errors?.slice(0, 3)));
  assert.deepEqual(program.header.provenance.sequence, order);
  assert.equal(program.header.provenance.rank, 6);
  assert.deepEqual(program.header.provenance.rankBy, ['aerialFolds', 'maxDim']);
  assert.equal(program.header.provenance.check.mode, 'continuous');
  assert.equal(program.header.unverified, undefined);
  assert.ok(!program.primitives.some((p) => p.unsafe), 'nothing is marked');
  const [mod] = await Promise.all([page.waitForEvent('download'), page.click('#dl-rapid')]);
  const rapidText = readFileSync(await mod.path(), 'utf8');
  assert.match(rapidText, /^MODULE CartonFold\n {2}! cartonfold /);
  assert.match(rapidText, /\n {4}ConfL \\On;\n/);
  await shot(page, 'exported');
  const [planFile] = await Promise.all([page.waitForEvent('download'), page.click('#dl-plan')]);
  assert.equal(JSON.parse(readFileSync(await planFile.path(), 'utf8')).count, '2352');

  // A blocked fold is shown at its colliding angle with both bodies highlighted.
  await page.click('#blocked li:first-child');
  assert.match(await page.textContent('#fold-label'), /blocked: back-left hits left/);
  await shot(page, 'blocked');
  assert.deepEqual(errors, []);
  await context.close();
});

test('with the robot cell the table ranks by reach and shows the envelope', async () => {
  const { page, errors, context } = await open();
  await page.check('#cell');
  await page.selectOption('#rank-0', 'outOfReach');
  await page.selectOption('#rank-1', 'aerial');
  await page.selectOption('#rank-2', 'maxDim');
  await run(page);
  const first = await page.evaluate(() => document.querySelector('#table tbody tr:first-child td.reach').textContent);
  assert.equal(first, '0', 'an executable sequence comes first');
  await page.click('#table tbody tr:first-child');
  // Every target is reachable, but with the tool level and low on the walls the arm's wrist goes
  // below the bench: the row is not executable, and its program downloads only as a draft.
  await page.waitForFunction(() => /^no \(\d+\)$/.test(document.querySelector('#table tbody tr:first-child td.verdict').textContent));
  assert.match(await page.getAttribute('#table tbody tr:first-child td.verdict', 'title'), /the arm's link_\d is [\d.]+ mm below the bench surface/);
  assert.match(await page.textContent('#export-unsafe'), /the arm's link_/);
  assert.ok(await page.isDisabled('#dl-gofa'));
  await page.check('#draft');
  await page.waitForFunction(() => !document.getElementById('dl-gofa').disabled);
  const [gofa] = await Promise.all([page.waitForEvent('download'), page.click('#dl-gofa')]);
  const program = JSON.parse(readFileSync(await gofa.path(), 'utf8'));
  assert.ok(validate(program), JSON.stringify(validate.errors?.slice(0, 3)));
  assert.ok(program.header.unverified.some((l) => l.includes("the arm's")));
  assert.deepEqual(program.header.provenance.rankBy, ['outOfReach', 'aerialFolds', 'maxDim']);
  assert.equal(program.header.provenance.cell, 'carton');
  // "executable only" keeps exactly the rows whose verdict is yes.
  await page.waitForSelector('body[data-verdicts="done"]', { timeout: 60000 });
  const yes = await page.$$eval('#table tbody td.verdict', (tds) => tds.filter((td) => td.textContent === 'yes').length);
  await page.check('#only-executable');
  assert.equal(await page.locator('#table tbody tr').count(), yes);
  if (!yes) assert.match(await page.textContent('#table-empty'), /^none of the 1,000 listed sequences passes the filters$/);
  await page.fill('#scrub', '3.5');
  await shot(page, 'cell');
  assert.deepEqual(errors, []);
  await context.close();
});

test('the robot base can be moved: its fields show the paper placement, an edit reaches the program, a bad one is refused', async () => {
  const { page, errors, context } = await open();
  await page.check('#cell');
  // paper-tray's paper cell: 100 mm off the blank's high-x edge (470), a quarter of its y extent
  // (-279 to 380) below its middle, facing -x.
  assert.deepEqual(await Promise.all(['#base-x', '#base-y', '#base-yaw'].map((s) => page.inputValue(s))), ['570', '-114.2', '-180']);
  await page.fill('#base-y', '50');
  await page.dispatchEvent('#base-y', 'change');
  await run(page);
  await page.check('#draft');
  await page.waitForFunction(() => !document.getElementById('dl-gofa').disabled);
  const [gofa] = await Promise.all([page.waitForEvent('download'), page.click('#dl-gofa')]);
  const program = JSON.parse(readFileSync(await gofa.path(), 'utf8'));
  assert.deepEqual(program.header.robot.base.position, [570, 50, 0]);
  // Inside the blank: refused, said, and the cell goes off.
  await page.evaluate(() => {
    document.getElementById('base-x').value = '100';
    document.getElementById('base-y').value = '100';
    document.getElementById('base-y').dispatchEvent(new Event('change'));
  });
  await page.waitForFunction(() => !document.getElementById('cell').checked);
  assert.match(await page.textContent('#message'), /^robot base: cell\.robot\.position: /);
  // Back on, the paper placement again.
  await page.check('#cell');
  assert.equal(await page.inputValue('#base-x'), '570');
  assert.deepEqual(errors, []);
  await context.close();
});

test('a carton with fixtures of its own and no robot exports with its fixtures', async () => {
  const { page, errors, context } = await open();
  const spec = preset('paper-tray');
  spec.name = 'fenced tray';
  spec.cell = { fixtures: [{ id: 'fence', min: [-400, -400, 0], max: [-380, 400, 30] }] };
  await page.setInputFiles('#file', { name: 'fenced.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(spec)) });
  await page.waitForFunction(() => document.body.dataset.source === 'fenced.json');
  await run(page);
  await page.check('#draft');
  await page.waitForFunction(() => !document.getElementById('dl-gofa').disabled);
  const [gofa] = await Promise.all([page.waitForEvent('download'), page.click('#dl-gofa')]);
  const program = JSON.parse(readFileSync(await gofa.path(), 'utf8'));
  assert.ok(validate(program), JSON.stringify(validate.errors?.slice(0, 3)));
  assert.deepEqual(program.header.fixtures.map((f) => f.id), ['fence']);
  assert.equal(program.header.provenance.cell, "carton with the paper's robot");
  assert.deepEqual(errors, []);
  await context.close();
});

test('the plot draws the Pareto front (exactly the non-dominated rows), the table moves by arrows, the steps by click', async () => {
  const { page, errors, context } = await open();
  await run(page);
  const plan = await page.evaluate(() => window.cartonfold.plan());
  const front = async () => (await page.$$eval('#pareto li', (lis) => lis.flatMap((li) => li.dataset.ranks.split(' ').map(Number)))).sort((a, b) => a - b);
  const nonDominated = (kx, ky) => plan.sequences.filter((r) => !plan.sequences.some((s) =>
    s.metrics[kx] <= r.metrics[kx] && s.metrics[ky] <= r.metrics[ky] && (s.metrics[kx] < r.metrics[kx] || s.metrics[ky] < r.metrics[ky]))).map((r) => r.rank).sort((a, b) => a - b);
  const expected = nonDominated('maxDim', 'volume');
  assert.ok(expected.length > 1 && expected.length < plan.sequences.length / 2, `${expected.length} non-dominated`);
  assert.deepEqual(await front(), expected);
  await page.selectOption('#plot-x', 'aerialFolds');
  assert.deepEqual(await front(), nonDominated('aerialFolds', 'volume'));
  await page.click('#pareto-title');
  await shot(page, 'pareto');
  // One Tab stop in the table; arrows move the selection.
  assert.equal(await page.locator('#table tbody tr[tabindex="0"]').count(), 1);
  await page.focus('#table tbody tr[tabindex="0"]');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowDown');
  await page.waitForFunction(() => document.querySelector('#table tbody tr.selected')?.dataset.rank === '3');
  assert.equal(await page.evaluate(() => document.activeElement.dataset.rank), '3');
  await page.keyboard.press('End');
  await page.waitForFunction((n) => document.querySelector('#table tbody tr.selected')?.dataset.rank === String(n), plan.sequences.length);
  assert.equal(await page.locator('#table tbody tr[tabindex="0"]').count(), 1);
  // The step list: a click goes to the state after that fold; the label names what is done and next.
  await page.click('#table tbody tr:first-child');
  await page.waitForFunction(() => document.querySelectorAll('#steps li').length === 7);
  const order = plan.sequences[0].order;
  assert.match(await page.textContent('#steps li:nth-child(3)'), new RegExp(`^3\\. crease ${order[2]}: \\S+ [+-]\\d+° (valley|mountain), `));
  await page.click('#steps li:nth-child(3)');
  assert.equal(await page.inputValue('#scrub'), '3');
  assert.equal(await page.textContent('#fold-label'), `3/7 folds done; next: crease ${order[3]}`);
  assert.equal(await page.getAttribute('#steps li:nth-child(3)', 'aria-current'), 'step');
  await page.fill('#scrub', '3.5');
  assert.match(await page.textContent('#fold-label'), new RegExp(`^fold 4/7 in progress: crease ${order[3]} at -?\\d+° of -?\\d+°$`));
  await shot(page, 'steps');
  assert.deepEqual(errors, []);
  await context.close();
});

test('creases are labelled and coloured by kind, and an edited angle, flip or base feeds the plan', async () => {
  const { page, errors, context } = await open();
  // Every crease id is drawn at its line, valley or mountain, with the legend beside.
  const spec = preset('paper-tray');
  const labels = await page.$$eval('.label3d.crease', (tags) => tags.map((t) => [t.dataset.crease, t.classList.contains('valley') ? 'valley' : 'mountain']));
  assert.deepEqual(labels.map(([id]) => id).sort(), spec.creases.map((c) => c.id).sort());
  assert.ok(labels.every(([, kind]) => kind === 'valley'), 'paper-tray folds up everywhere');
  assert.match(await page.textContent('#view-legend'), /valley crease \(\+\)[\s\S]*mountain crease \(−\)/);
  await run(page);
  assert.match(await page.textContent('#count'), /^2352 valid/);
  // Picking a crease by its label shows its angle; editing its final angle plans another carton.
  await page.click('.label3d.crease[data-crease="7"]');
  assert.equal(await page.inputValue('#crease'), '7');
  assert.equal(await page.inputValue('#crease-final'), '180');
  assert.equal(await page.textContent('.label3d.crease.picked'), '7: 0°');
  // The liner left flat: its crease no longer takes part.
  await page.fill('#crease-final', '0');
  await page.press('#crease-final', 'Enter');
  await page.waitForFunction(() => document.body.dataset.source === 'paper-tray (edited)');
  assert.equal(await page.textContent('#count'), '', 'the old results are gone');
  await run(page);
  const edited = await page.textContent('#count');
  assert.match(edited, /^\d+ valid/);
  assert.notEqual(edited.split(' ')[0], '2352', 'the edited carton has another count');
  const plan = await page.evaluate(() => window.cartonfold.plan());
  const core = new Carton({ ...spec, creases: spec.creases.map((c) => (c.id === '7' ? { ...c, final: 0 } : c)) });
  assert.equal(plan.count, core.plan({ top: 1 }).count, 'the page planned the edited spec');
  core.free();
  await shot(page, 'crease-edited');
  // A flip makes a crease a mountain one (drawn so); a new base re-roots the tree.
  await page.selectOption('#crease', '5');
  await page.click('#crease-flip');
  await page.waitForFunction(() => document.querySelector('.label3d.crease[data-crease="5"]')?.classList.contains('mountain'));
  assert.equal(await page.inputValue('#crease-final'), '-90');
  await page.selectOption('#base', 'front');
  await page.waitForFunction(() => document.getElementById('base').value === 'front');
  await run(page);
  assert.match(await page.textContent('#count'), /^\d+ valid/);
  // Unchecking the toggle hides the ids.
  await page.uncheck('#show-crease-ids');
  assert.equal(await page.locator('.label3d.crease:visible').count(), 0);
  assert.deepEqual(errors, []);
  await context.close();
});

test('a bad file shows a readable error in the page', async () => {
  const { page, context } = await open();
  await page.setInputFiles('#file', { name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"format": "cartonfold/carton@1", "thickness": -1}') });
  await page.waitForSelector('body[data-state="error"]');
  assert.match(await page.textContent('#message'), /broken\.json: .*(thickness|base)/);
  await page.setInputFiles('#file', { name: 'garbage.json', mimeType: 'application/json', buffer: Buffer.from('not json at all') });
  await page.waitForFunction(() => document.getElementById('message').textContent.startsWith('garbage.json'));
  assert.match(await page.textContent('#message'), /garbage\.json: not JSON/);
  await shot(page, 'error');
  // A good file after a bad one works.
  await page.setInputFiles('#file', { name: 'tray.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(preset('tray'))) });
  await page.waitForSelector('body[data-state="idle"]');
  await context.close();
});

test('dielines open through the file picker, plan, and export as FOLD frames', async () => {
  const { page, errors, context } = await open();
  // A CF2 with a SUB call: three panels, two creases, two sequences.
  const cf2 = readFileSync(new URL('tests/fixtures/dieline/two-flaps.cf2', root));
  await page.setInputFiles('#file', { name: 'two-flaps.cf2', mimeType: 'text/plain', buffer: cf2 });
  await page.waitForFunction(() => document.getElementById('carton-name').textContent.startsWith('two-flaps —'));
  await run(page);
  assert.equal(await page.textContent('#count'), '2 valid (all listed)');
  // A generated DXF of the telescope tray plans like the preset.
  const tray = new Carton(preset('telescope-tray'));
  await page.setInputFiles('#file', { name: 'tray.dxf', mimeType: 'application/dxf', buffer: Buffer.from(await tray.dieline('dxf')) });
  await page.waitForFunction(() => document.getElementById('carton-name').textContent.startsWith('tray.dxf —'));
  await run(page);
  assert.match(await page.textContent('#count'), /^9408 valid/);
  await page.click('#table tbody tr:first-child');
  await page.fill('#scrub', '8');
  await page.dispatchEvent('#scrub', 'input');
  await shot(page, 'dieline-folded');
  // Only this carton's labels are on the page (none left from the cartons before).
  const labels = await page.$$eval('.label3d:not(.crease)', (ls) => ls.map((l) => l.textContent).sort());
  assert.deepEqual(labels, ['p1', 'p2', 'p3', 'p4', 'p5', 'p6', 'p7', 'p8', 'p9']);
  const creases = await page.$$eval('.label3d.crease', (ls) => ls.map((l) => l.dataset.crease).sort());
  assert.deepEqual(creases, ['c1', 'c2', 'c3', 'c4', 'c5', 'c6', 'c7', 'c8']);
  const [file] = await Promise.all([page.waitForEvent('download'), page.click('#dl-fold')]);
  const fold = JSON.parse(readFileSync(await file.path(), 'utf8'));
  assert.deepEqual(fold.file_classes, ['animation']);
  assert.equal(fold.file_frames.length, 9);
  assert.equal(fold['cartonfold:order'].length, 8);
  tray.free();
  // A broken dieline names the line at fault in the page.
  await page.setInputFiles('#file', { name: 'open.cf2', mimeType: 'text/plain', buffer: Buffer.from('MAIN,x\nUM\nL,1,1,0,0,0,100,0\nL,1,1,0,100,0,100,50\nEND\n') });
  await page.waitForSelector('body[data-state="error"]');
  assert.match(await page.textContent('#message'), /^open\.cf2: line [34]: no closed cut contour: every cut ends free/);
  assert.deepEqual(errors, []);
  await context.close();
});

test('cancel stops a long search within a second and the page stays usable', async () => {
  const { page, context } = await open();
  await page.selectOption('#preset', 'lidded-tray');
  await page.click('#load-preset');
  // Long enough to cancel: the tree search with every fold swept (the caches off) takes seconds
  // to reach maxStates; with them it can end within the wait below.
  await page.selectOption('#mode', 'tree');
  await page.uncheck('#relevance');
  await page.focus('#run');
  await page.keyboard.press('Enter');
  await page.waitForSelector('body[data-state="planning"]');
  await page.waitForTimeout(400);
  const { elapsed, state } = await page.evaluate(() => new Promise((ok) => {
    const t0 = performance.now();
    const seen = () => document.body.dataset.state !== 'planning';
    new MutationObserver(() => { if (seen()) ok({ elapsed: performance.now() - t0, state: document.body.dataset.state }); })
      .observe(document.body, { attributes: true, attributeFilter: ['data-state'] });
    if (seen()) ok({ elapsed: 0, state: document.body.dataset.state });
    document.getElementById('cancel').click();
  }));
  console.log(`# Cancel answered in ${elapsed.toFixed(0)} ms`);
  assert.equal(state, 'idle', 'the search was still running when cancelled');
  assert.ok(elapsed < 1000, `${elapsed} ms`);
  await page.check('#relevance');
  assert.equal(await page.textContent('#progress-text'), 'cancelled');
  // Usable: a memo search on the same carton completes.
  await page.selectOption('#mode', 'memo');
  await page.fill('#top', '50');
  await run(page);
  assert.equal(await page.locator('#table tbody tr').count(), 50);
  // Cancel then Run at once: the cancel belongs to the first run only, the second finishes. The
  // first is the long tree search without the caches again (with them it may end before the
  // cancel), the second a memo search with them.
  await page.selectOption('#mode', 'tree');
  await page.uncheck('#relevance');
  await page.click('#run');
  await page.waitForSelector('body[data-state="planning"]');
  await page.waitForTimeout(200);
  await page.selectOption('#mode', 'memo');
  await page.check('#relevance');
  await page.evaluate(() => { document.getElementById('cancel').click(); document.getElementById('run').click(); });
  await page.waitForSelector('body[data-state="done"]', { timeout: 120000 });
  assert.notEqual(await page.textContent('#progress-text'), 'cancelled');
  assert.equal(await page.locator('#table tbody tr').count(), 50);
  await context.close();
});

test('progress is a gauge: never done = total while a search runs', async () => {
  const { page, errors, context } = await open();
  // Every progress text and bar value while planning, for a counting and a tree search.
  const sample = async (mode) => {
    await page.selectOption('#mode', mode);
    await page.evaluate(() => {
      window.seen = [];
      const record = () => {
        if (document.body.dataset.state !== 'planning') return;
        const bar = document.getElementById('progress');
        window.seen.push([document.getElementById('progress-text').textContent, bar.hasAttribute('value') ? bar.value : null, bar.max]);
      };
      new MutationObserver(record).observe(document.getElementById('progress-text'), { childList: true, characterData: true, subtree: true });
    });
    await page.click('#run');
    await page.waitForTimeout(1500);
    await page.click('#cancel');
    return page.evaluate(() => window.seen);
  };
  await page.selectOption('#preset', 'fefco-0427');
  await page.uncheck('#relevance'); // slower, so that the search is sampled while it runs
  const memo = await sample('memo');
  const tree = await sample('tree');
  assert.ok(memo.some(([t]) => / of at most 16,384 folded sets$/.test(t)), memo.join('\n'));
  assert.ok(tree.some(([t]) => /^[\d,]+ tree nodes, /.test(t)), tree.join('\n'));
  for (const [text, value, max] of [...memo, ...tree]) {
    assert.doesNotMatch(text, /\d+ \/ \d+/, 'no done / total');
    const m = text.match(/^([\d,]+) of at most ([\d,]+)/);
    if (m) assert.ok(Number(m[1].replaceAll(',', '')) < Number(m[2].replaceAll(',', '')), text);
    if (value !== null) assert.ok(value < max, `${text}: bar ${value} of ${max}`);
  }
  console.log(`# progress while running: ${memo.length} memo and ${tree.length} tree samples, e.g. "${memo[Math.floor(memo.length / 2)]?.[0]}", "${tree[0]?.[0]}"`);
  assert.deepEqual(errors, []);
  await context.close();
});

test('the 20-crease bench carton plans with a progress bar that reaches its end', async () => {
  const { page, errors, context } = await open();
  await page.selectOption('#preset', 'header-display');
  await page.waitForFunction(() => document.body.dataset.source === 'header-display');
  await page.evaluate(() => {
    window.seen = [];
    const bar = document.getElementById('progress');
    new MutationObserver(() => {
      window.seen.push([document.body.dataset.state, document.getElementById('progress-text').textContent, bar.hasAttribute('value') ? bar.value : null, bar.max]);
    }).observe(document.getElementById('progress-text'), { childList: true, characterData: true, subtree: true });
  });
  const t0 = Date.now();
  await page.fill('#top', '10');
  await run(page);
  const ms = Date.now() - t0;
  const seen = await page.evaluate(() => window.seen);
  // Counted exactly (three independent groups), the best 10 listed.
  assert.match(await page.textContent('#count'), /^152056375511040000 valid \(best 10 listed\)/);
  assert.equal(await page.locator('#table tbody tr').count(), 10);
  const [value, max] = await page.evaluate(() => [document.getElementById('progress').value, document.getElementById('progress').max]);
  assert.equal(value, max, 'the bar ends full');
  for (const [state, text, v, m] of seen) {
    if (state === 'planning' && v !== null) assert.ok(v < m, `${text}: bar ${v} of ${m} while planning`);
  }
  console.log(`# header-display (20 creases) planned in ${ms} ms in the page; ${seen.length} progress texts, the last "${seen.at(-1)?.[1]}"`);
  await shot(page, 'header-display');
  assert.deepEqual(errors, []);
  await context.close();
});

test('a plan that cannot start says why and its progress bar stops', async () => {
  const { page, context } = await open();
  await page.selectOption('#rank-0', 'outOfReach');
  await page.click('#run');
  await page.waitForFunction(() => document.getElementById('message').textContent.includes('options.rank'));
  await page.waitForFunction(() => document.getElementById('run').disabled === false);
  assert.equal(await page.getAttribute('#progress', 'value'), '0');
  assert.match(await page.textContent('#progress-text'), /^not planned/);
  await context.close();
});

test('choosing a preset loads it', async () => {
  const { page, errors, context } = await open();
  await page.selectOption('#preset', 'tray');
  await page.waitForFunction(() => document.body.dataset.source === 'tray');
  assert.match(await page.textContent('#carton-name'), /^tray /);
  await run(page);
  assert.match(await page.textContent('#count'), /^\d[\d,]* valid/);
  assert.deepEqual(errors, []);
  await context.close();
});

test('the layout works in a narrow window', async () => {
  const { page, context } = await open({ width: 420, height: 900 });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 1, `${overflow} px of horizontal overflow`);
  // The view is on the first screen, above the controls.
  const view = await page.evaluate(() => document.getElementById('view').getBoundingClientRect().toJSON());
  assert.ok(view.top < 100 && view.bottom <= 900, JSON.stringify(view));
  await shot(page, 'narrow');
  await context.close();
});

const d3 = new URL('../shared/robustness/d3-outline-1003-vertices.json', root);
test('a plan of the 1,003-vertex flap (robustness D3) is cancelled within 100 ms at any point', { skip: !existsSync(d3) && '../shared/robustness is absent' }, async () => {
  const { page, errors, context } = await open();
  await page.setInputFiles('#file', { name: 'd3.json', mimeType: 'application/json', buffer: readFileSync(d3) });
  await page.waitForFunction(() => document.body.dataset.source === 'd3.json');
  // Reusing verdicts plans D3 in about a second: sweep every fold, as before the caches, so the
  // plan is still running at each cancel.
  await page.uncheck('#relevance');
  const answers = [];
  // Early (the folded box's overlaps, the first separation tests), then deep in the search.
  for (const wait of [5, 60, 400, 1500]) {
    await page.click('#run');
    await page.waitForSelector('body[data-state="planning"]');
    await page.waitForTimeout(wait);
    const elapsed = await page.evaluate(() => new Promise((ok) => {
      // A plan that has already ended fails the test instead of waiting for ever.
      if (document.body.dataset.state !== 'planning') ok(Infinity);
      const t0 = performance.now();
      new MutationObserver(() => { if (document.body.dataset.state === 'idle') ok(performance.now() - t0); })
        .observe(document.body, { attributes: true, attributeFilter: ['data-state'] });
      document.getElementById('cancel').click();
    }));
    answers.push(elapsed);
    assert.equal(await page.textContent('#progress-text'), 'cancelled');
  }
  console.log(`# D3 cancel answered in ${answers.map((a) => a.toFixed(0)).join(', ')} ms (after 5, 60, 400, 1500 ms of planning)`);
  for (const a of answers) assert.ok(a < 100, `${answers.join(', ')} ms`);
  assert.deepEqual(errors, []);
  await context.close();
});

test('no request leaves the page origin', () => {
  assert.ok(requests.length > 5);
  const foreign = requests.filter((u) => !u.startsWith(origin) && !u.startsWith('blob:') && !u.startsWith('data:'));
  assert.deepEqual(foreign, []);
});

const corpus = new URL('../shared/real-dielines/corpus/dxf/', root);
test('a real dieline: the board thickness is asked for, the assumptions listed, the folded box shown', { skip: !existsSync(corpus) && '../shared/real-dielines is absent' }, async () => {
  const { page, errors, context } = await open();
  const name = 'pinits_becf-12001.dxf';
  const buffer = readFileSync(new URL(name, corpus));
  await page.setInputFiles('#file', { name, mimeType: 'application/dxf', buffer });
  // (The default carton is 2 mm board too: wait for this file's.)
  await page.waitForFunction((f) => document.body.dataset.source === f
    && document.getElementById('carton-name').textContent.includes('2 mm board'), name);
  const warnings = await page.$$eval('#import-warnings li', (ls) => ls.map((l) => l.textContent));
  assert.ok(warnings.some((w) => w.includes('no board thickness: planned with 2 mm')), warnings.join('\n'));
  assert.ok(warnings.some((w) => w.includes('a slit, relief cut or notch')), warnings.join('\n'));
  assert.equal(await page.inputValue('#import-thickness'), '2');
  // The real board: changing the thickness re-imports the file.
  await page.fill('#import-thickness', '0.5');
  await page.dispatchEvent('#import-thickness', 'change');
  await page.waitForFunction(() => document.getElementById('carton-name').textContent.includes('0.5 mm board'));
  assert.ok(!(await page.$$eval('#import-warnings li', (ls) => ls.map((l) => l.textContent))).some((w) => w.includes('no board thickness')));
  // Flipping re-imports (the carton is rebuilt: its panel labels come back).
  await page.evaluate(() => { document.getElementById('carton-name').textContent = ''; });
  await page.check('#flip');
  await page.waitForFunction(() => document.getElementById('carton-name').textContent.includes('0.5 mm board'));
  await page.uncheck('#flip');
  // The same file chosen again is read again.
  await page.evaluate(() => { document.getElementById('carton-name').textContent = ''; });
  await page.setInputFiles('#file', { name, mimeType: 'application/dxf', buffer });
  await page.waitForFunction(() => document.getElementById('carton-name').textContent.includes('0.5 mm board'));
  // No order is valid; the folded box shows why: the corner flaps overlap the side walls.
  await run(page);
  assert.match(await page.textContent('#count'), /^0 valid .* — folded, these are inside each other: p\d+ and p\d+ \(0\.5 mm\)/);
  // The corpus's other blanks that count 0 (board as the corpus test gives it): each folded box.
  for (const [file, board] of [
    ['pinits_becf-12001.dxf', '0.5'], ['pinits_becf-11d01.dxf', '0.5'], ['pinits_becf-1010a.dxf', '0.5'],
    ['opendieline_rte-default.dxf', '0.5'], ['../cf2/treeDiM_sample.cf2', '3'],
  ]) {
    // The board first (leaving the field re-reads the file open now), then the next file.
    await page.fill('#import-thickness', board);
    await page.locator('#import-thickness').blur();
    await page.waitForFunction((t) => document.getElementById('carton-name').textContent.includes(`${t} mm board`), board);
    const name = file.split('/').pop();
    await page.evaluate(() => { document.getElementById('carton-name').textContent = ''; });
    await page.setInputFiles('#file', { name, mimeType: 'text/plain', buffer: readFileSync(new URL(file, corpus)) });
    await page.waitForFunction(([f, t]) => document.body.dataset.source === f
      && document.getElementById('carton-name').textContent.includes(`${t} mm board`), [name, board]);
    await page.click('#show-final');
    assert.match(await page.textContent('#fold-label'), /^folded box: .* overlaps /);
    await shot(page, `folded-${name.replace(/\.(dxf|cf2)$/, '')}`);
  }
  // DXF2Diecut's numeric layers are mapped in the page: refused without, read with the map.
  const tray = readFileSync(new URL('treeDiM_2429.dxf', corpus));
  await page.setInputFiles('#file', { name: 'treeDiM_2429.dxf', mimeType: 'application/dxf', buffer: tray });
  await page.waitForSelector('body[data-state="error"]');
  assert.match(await page.textContent('#message'), /layers 10, 20 were not recognised/);
  await page.fill('#import-roles', '10=cut, 20=crease');
  await page.locator('#import-roles').blur();
  await page.waitForFunction(() => document.body.dataset.source === 'treeDiM_2429.dxf' && !document.body.classList.contains('stale'));
  await page.click('#show-final');
  assert.match(await page.textContent('#fold-label'), /^folded box: .* overlaps /);
  await shot(page, 'folded-treeDiM_2429');
  await page.fill('#import-roles', '');
  await page.locator('#import-roles').blur();
  // A FOLD file without a unit is refused until a unit or scale is given.
  const fold = readFileSync(new URL('../fold/rabbitear_panels-zig-zag.fold', corpus));
  await page.setInputFiles('#file', { name: 'zig-zag.fold', mimeType: 'application/json', buffer: fold });
  await page.waitForSelector('body[data-state="error"]');
  assert.match(await page.textContent('#message'), /no length unit.*choose its Unit, or mm\/unit, beside the file picker/);
  await page.evaluate(() => { document.getElementById('carton-name').textContent = ''; });
  await page.fill('#import-scale', '100');
  await page.dispatchEvent('#import-scale', 'change');
  await page.waitForFunction(() => document.getElementById('carton-name').textContent.includes('mm board'));
  await page.waitForSelector('body:not(.stale)');
  assert.deepEqual(errors, []);
  await context.close();
});
