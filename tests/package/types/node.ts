// The package README's example in a Node-only project (lib es2022, @types/node, nodenext
// resolution: the `node` condition's declarations, no DOM types).
import init, { Carton, importCarton, isCartonfoldError, preset } from 'cartonfold';

await init(); // does nothing under node
const carton = new Carton(preset('paper-tray'));
const plan = carton.plan({ rank: ['aerial', 'maxDim'], top: 5 });
console.log(plan.count, plan.sequences[0].order);
const imported = await importCarton(await carton.dieline('fold'), 'fold');
console.log(imported.creaseIds.length);
try {
  new Carton('{');
} catch (e) {
  if (isCartonfoldError(e)) console.log(e.code, e.path);
}
// @ts-expect-error: no such preset
preset('paper-trey');
