// The package README's examples and the worker client, type-checked for a browser project
// (lib es2022 + dom, bundler resolution): what must compile, and what must not.
import init, { Carton, CartonfoldError, importCarton, isCartonfoldError, preset, type ErrorCode, type Plan } from 'cartonfold';
import { CartonfoldWorker } from 'cartonfold/worker';

await init(); // browsers; the node entry initialises itself and this does nothing
const carton = new Carton(preset('paper-tray'));
const plan = carton.plan({ rank: ['aerial', 'maxDim'], top: 5 });
console.log(plan.count, plan.sequences[0].order);

const sized = new Carton(preset('tray', { L: 300, H: 80 }));
const text = await sized.dieline('cf2');
const imported: Carton = await importCarton(text, 'cf2', { thickness: 2 });
const warnings: string[] = imported.importWarnings;
const asPlanned = { check: plan.check, rank: 1, rankBy: plan.rankBy };
const program = await carton.gofaProgram(plan.sequences[0].order, { ...asPlanned, allowUnsafe: true });
const unsafe: string[] | undefined = program.primitives.find((p) => p.type === 'fold' && p.unsafe)?.type === 'fold' ? program.header.unverified : undefined;
const rapid: string = await carton.rapid(plan.sequences[0].order, asPlanned);
const verdicts = await carton.exportVerdicts(plan.sequences.map((s) => s.order), asPlanned);
const executable: boolean = verdicts[0].executable;
{
  using scoped = new Carton(preset('fefco-0201'));
  scoped.poses();
}
try {
  carton.plan({ top: -1 });
} catch (e) {
  if (isCartonfoldError(e)) {
    const code: ErrorCode = e.code;
    console.log(code, e.path, e instanceof CartonfoldError);
    // @ts-expect-error: not one of the documented codes
    if (e.code === 'no-such-code') console.log('never');
  }
}

const worker = new CartonfoldWorker();
const controller = new AbortController();
const planned: Plan = await worker.plan(preset('paper-tray'), {
  options: { top: 3, rank: 'aerial,maxDim' },
  signal: controller.signal,
  onProgress: (p) => console.log(p.statesDone, p.statesTotal),
});
controller.abort();
worker.terminate();

// @ts-expect-error: no such preset
preset('paper-trey');
// @ts-expect-error: an unknown criterion
carton.plan({ rank: ['speed'] });
// @ts-expect-error: an unknown criterion in the comma-separated form
carton.plan({ rank: 'speed,aerial' });
// @ts-expect-error: formats are fold, cf2 or dxf
void importCarton('', 'svg');
// @ts-expect-error: the exports answer promises
const notText: string = carton.rapid(plan.sequences[0].order);
// @ts-expect-error: a cell goes in the options' `cell`, not in their place
void carton.gofaProgram(plan.sequences[0].order, { fixtures: [] });

export { program, rapid, warnings, planned, notText, unsafe, executable };
