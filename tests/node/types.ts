// Compiled with `tsc --noEmit --strict` by the node test step: the package's declarations must
// type real uses of the API, and reject wrong ones (the @ts-expect-error lines).
import init, { Carton, importCarton, preset, presets, version, type CartonSpec, type ImportOptions, type Plan, type Progress, type CartonfoldError } from '../../www/pkg/index.js';

export async function demo(): Promise<string> {
  await init();
  const spec: CartonSpec = preset('paper-tray', { L: 330, t: 2 });
  const carton = new Carton(spec);
  const plan: Plan = carton.plan({ rank: ['aerial', 'maxDim'], top: 10 }, (p: Progress) => p.statesDone < 1e6);
  const first: string[] = plan.sequences[0].order;
  const count: string | null = plan.count;
  const poses: Float32Array = carton.poses({ '1': 90 });
  const flat: Float32Array = carton.poses();
  const pairs: [string, string][] = carton.collisions([0, 0, 0, 0, 0, 0, 0]);
  const options: ImportOptions = { base: 'p1', angles: { c1: 180 }, flip: false, layers: { CUT: 'cut' } };
  const imported: Carton = await importCarton(await carton.dieline('cf2'), 'cf2', options);
  const warnings: string[] = imported.importWarnings;
  const frames: string = await carton.foldFrames(first);
  // @ts-expect-error: formats are fold, cf2 or dxf
  void importCarton('', 'svg');
  // @ts-expect-error: a line role is cut, crease or ignore
  void importCarton('', 'dxf', { layers: { CUT: 'knife' } });
  // @ts-expect-error: a crease angle list is numbers
  carton.poses(['90']);
  // @ts-expect-error: unknown search mode
  carton.plan({ mode: 'fast' });
  try {
    new Carton({ ...spec, thickness: -1 });
  } catch (e) {
    const err = e as CartonfoldError;
    return `${err.code} ${err.path}`;
  }
  return `${version()} ${presets().length} ${first.join(' ')} ${count} ${poses.length} ${flat.length} ${pairs.length} ${warnings.length} ${frames.length}`;
}
