// Dielines through the built WebAssembly package: importCarton, carton.dieline, carton.foldFrames,
// each equal to the native CLI's output, and bad or mangled files never trapping the module.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync, writeFileSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Carton, importCarton, preset, presets } from './pkg.mjs';
import { cli, fixture, root } from './helpers.mjs';

const dir = mkdtempSync(join(tmpdir(), 'cartonfold-'));

test('fixtures import to the same carton as the CLI, with warnings kept', async () => {
  for (const [name, format] of [['two-flaps.cf2', 'cf2'], ['two-flaps.dxf', 'dxf'], ['square-tray.fold', 'fold']]) {
    const carton = await importCarton(readFileSync(fixture(name), 'utf8'), format);
    assert.deepEqual(carton.spec(), JSON.parse(cli('import', fixture(name))), name);
    assert.ok(Array.isArray(carton.importWarnings));
    carton.free();
  }
  const flipped = await importCarton(readFileSync(fixture('square-tray.fold'), 'utf8'), 'fold', { flip: true, base: 'base' });
  assert.deepEqual(flipped.spec(), JSON.parse(cli('import', fixture('square-tray.fold'), '--flip', '--base', 'base')));
  flipped.free();
});

test('files other tools wrote import in wasm exactly as natively, warnings included', async (t) => {
  const corpus = new URL('../shared/real-dielines/corpus/', root);
  if (!existsSync(corpus)) {
    t.skip('../shared/real-dielines is absent');
    return;
  }
  const cases = [
    ['cf2/treeDiM_sample.cf2', { thickness: 3 }, ['--thickness', '3']],
    ['dxf/pinits_becf-11d01.dxf', { thickness: 0.5 }, ['--thickness', '0.5']],
    ['dxf/opendieline_rte-default.dxf', {}, []],
    ['dxf/treeDiM_2429.dxf', { thickness: 3, layers: { 10: 'cut', 20: 'crease' } }, ['--thickness', '3', '--options', join(dir, 'layers.json')]],
    ['fold/edemaine_cube-cp.fold', { scale: 200 }, ['--scale', '200']],
  ];
  writeFileSync(join(dir, 'layers.json'), JSON.stringify({ layers: { 10: 'cut', 20: 'crease' } }));
  for (const [file, options, args] of cases) {
    const path = fileURLToPath(new URL(file, corpus));
    const carton = await importCarton(readFileSync(path, 'utf8'), file.split('.').pop(), options);
    const native = cli('import', path, ...args);
    assert.deepEqual(carton.spec(), JSON.parse(native), file);
    assert.ok(carton.importWarnings.length > 0, file);
    carton.free();
  }
  // A file whose folded state overlaps plans the same too: its overlaps and their depths (the
  // separating-axis extents, in SIMD lanes on wasm32) to the last bit.
  const hex = fileURLToPath(new URL('fold/rabbitear_hex-box-new.fold', corpus));
  const box = await importCarton(readFileSync(hex, 'utf8'), 'fold', { scale: 0.5, thickness: 0.5 });
  const planned = box.plan({ top: 10 });
  assert.equal(planned.finalOverlaps.length, 24);
  const cliPlan = JSON.parse(cli('plan', hex, '--scale', '0.5', '--thickness', '0.5', '--top', '10'));
  // (The command line names the carton after its file; an imported text has no file name.)
  assert.equal(JSON.stringify({ ...planned, carton: 'hex' }), JSON.stringify({ ...cliPlan, carton: 'hex' }));
  box.free();
  // Without a unit, a unitless FOLD file is refused with the code the page asks on.
  await assert.rejects(() => importCarton(readFileSync(new URL('fold/edemaine_cube-cp.fold', corpus), 'utf8'), 'fold'), (e) => e.code === 'unit');
});

test('every style writes CF2, DXF and FOLD equal to the CLI, and they import back', async () => {
  for (const { name } of presets()) {
    const carton = new Carton(preset(name));
    const files = { cf2: join(dir, `${name}.cf2`), dxf: join(dir, `${name}.dxf`), fold: join(dir, `${name}.fold`) };
    cli('preset', name, '--cf2', files.cf2, '--dxf', files.dxf, '--fold', files.fold);
    for (const format of ['cf2', 'dxf', 'fold']) {
      const text = await carton.dieline(format);
      assert.equal(text.trimEnd(), readFileSync(files[format], 'utf8').trimEnd(), `${name} ${format}`);
      const back = await importCarton(text, format);
      assert.deepEqual(back.spec(), JSON.parse(cli('import', files[format])), `${name} ${format}`);
      assert.equal(back.panelIds.length, carton.panelIds.length);
      assert.equal(back.creaseIds.length, carton.creaseIds.length);
      back.free();
    }
    carton.free();
  }
});

test('foldFrames equals the CLI plan --fold export, one frame per state', async () => {
  const carton = new Carton(preset('paper-tray'));
  const order = carton.plan({ top: 1 }).sequences[0].order;
  const path = join(dir, 'paper.fold');
  cli('plan', 'preset:paper-tray', '--top', '1', '--fold', path);
  const text = await carton.foldFrames(order);
  assert.equal(text.trimEnd(), readFileSync(path, 'utf8').trimEnd());
  const fold = JSON.parse(text);
  assert.deepEqual(fold.file_classes, ['animation']);
  assert.equal(fold.file_frames.length, order.length + 1);
  assert.deepEqual(fold['cartonfold:order'], order);
  await assert.rejects(() => carton.foldFrames(['1']), (e) => e.path === 'order' && e.code === 'bad-order');
  carton.free();
});

test('bad files and options throw Errors naming the line, entity, panel or option', async () => {
  const cases = [
    // An unknown record is skipped with a warning; with nothing else drawn, the refusal names it.
    ['$BOF\nMAIN,x\nUM\nQ,1\nEND\n', 'cf2', '', 'empty'],
    ['{"vertices_coords": [[0,0]], "edges_vertices": [[0,5]], "edges_assignment": ["B"]}', 'fold', 'edges_vertices[0]', 'syntax'],
    ['0\nSECTION\n2\nENTITIES\n0\nSPLINE\n8\nCUT\n0\nENDSEC\n0\nEOF\n', 'dxf', 'SPLINE #1 (line 5)', 'unsupported'],
    ['not json', 'fold', '', 'syntax'],
  ];
  for (const [text, format, path, code] of cases) {
    await assert.rejects(() => importCarton(text, format), (e) => {
      if (code === 'empty') assert.match(e.message, /line 4 \("Q"\)/);
      assert.ok(e instanceof Error && !(e instanceof WebAssembly.RuntimeError), String(e));
      assert.equal(e.path, path, e.message);
      assert.equal(e.code, code, e.message);
      return true;
    });
  }
  const cf2 = readFileSync(fixture('two-flaps.cf2'), 'utf8');
  await assert.rejects(() => importCarton(cf2, 'svg'), (e) => e.path === 'format');
  await assert.rejects(() => importCarton(cf2, 'cf2', { base: 'nope' }), (e) => e.path === 'options.base');
  await assert.rejects(() => importCarton(cf2, 'cf2', { snap: NaN }), (e) => e.path === 'options.snap' && e.code === 'not-finite');
  await assert.rejects(() => importCarton(cf2, 'cf2', { lineTypes: { 3: 'knife' } }), (e) => e.path.startsWith('options.lineTypes'));
  await assert.rejects(() => importCarton(cf2, 'cf2', { colour: 1 }), (e) => e.code === 'syntax');
});

test('1,000 random mutations of dieline files return or throw cleanly, never trap', async () => {
  let seed = 0x1b873593;
  const rnd = (n) => { seed ^= seed << 13; seed ^= seed >>> 17; seed ^= seed << 5; return (seed >>> 0) % n; };
  const sources = [
    [readFileSync(fixture('two-flaps.cf2'), 'utf8'), 'cf2'],
    [readFileSync(fixture('two-flaps.dxf'), 'utf8'), 'dxf'],
    [readFileSync(fixture('square-tray.fold'), 'utf8'), 'fold'],
    [await new Carton(preset('fefco-0427')).dieline('cf2'), 'cf2'],
    [await new Carton(preset('telescope-tray')).dieline('fold'), 'fold'],
  ];
  const weird = ['0', '-1', '1e308', 'NaN', 'x', '', '"', '[', '}', '180', 'B', 'M', 'SUB,a', 'C,a,0,0'];
  let imported = 0, refused = 0;
  for (let i = 0; i < 1000; i++) {
    const [text, format] = sources[i % sources.length];
    const lines = text.split('\n');
    for (let m = 0; m <= rnd(3); m++) {
      const k = rnd(lines.length);
      switch (rnd(4)) {
        case 0: lines.splice(k, 1); break;
        case 1: lines.splice(k, 0, lines[rnd(lines.length)]); break;
        case 2: lines[k] = lines[k].slice(0, rnd(lines[k].length + 1)); break;
        default: {
          const parts = lines[k].split(',');
          parts[rnd(parts.length)] = weird[rnd(weird.length)];
          lines[k] = parts.join(',');
        }
      }
    }
    try {
      const c = await importCarton(lines.join('\n'), format, { flip: i % 2 === 1 });
      c.poses();
      c.free();
      imported++;
    } catch (e) {
      assert.ok(e instanceof Error && !(e instanceof WebAssembly.RuntimeError), `clean error: ${e}`);
      assert.equal(typeof e.code, 'string');
      assert.equal(typeof e.path, 'string');
      refused++;
    }
  }
  assert.ok(imported > 30 && refused > 100, `${imported} imported, ${refused} refused`);
  const c = new Carton(preset('tray'));
  assert.equal(c.plan().count, '9408');
  c.free();
});
