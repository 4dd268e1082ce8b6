// The module worker behind `cartonfold/worker` (worker.js): its own instance of the package, one
// request at a time. A plan blocks this worker's event loop, so a cancel cannot arrive as a
// message: the client either sets the request's shared flag, read by the progress callback, or
// terminates the worker.
import * as toolsGlue from './cartonfold_tools.js';
import { initialiser } from './browser.js';
import { Carton, importCarton, preset, presets } from './api.js';

const ready = initialiser(async () => toolsGlue)();

/** A carton for the request, freed when `use` returns. */
async function withCarton(spec, use) {
  const carton = new Carton(spec);
  try {
    return await use(carton);
  } finally {
    carton.free();
  }
}

const methods = {
  plan({ spec, cell, options, progressInterval }, id, flag) {
    return withCarton(spec, (base) => {
      const carton = cell ? base.withCell(cell) : base;
      try {
        let last = -Infinity;
        return carton.plan(options, (progress) => {
          const now = performance.now();
          if (now - last >= progressInterval) {
            last = now;
            self.postMessage({ id, type: 'progress', progress });
          }
          return !(flag && Atomics.load(flag, 0) === 1);
        });
      } finally {
        if (carton !== base) carton.free();
      }
    });
  },
  async importCarton({ text, format, options }) {
    const carton = await importCarton(text, format, options);
    try {
      return { spec: carton.spec(), warnings: carton.importWarnings };
    } finally {
      carton.free();
    }
  },
  gofaProgram: ({ spec, order, options }) => withCarton(spec, (c) => c.gofaProgram(order, options)),
  rapid: ({ spec, order, options }) => withCarton(spec, (c) => c.rapid(order, options)),
  exportVerdicts: ({ spec, orders, options }) => withCarton(spec, (c) => c.exportVerdicts(orders, options)),
  dieline: ({ spec, format }) => withCarton(spec, (c) => c.dieline(format)),
  foldFrames: ({ spec, order }) => withCarton(spec, (c) => c.foldFrames(order)),
  preset: ({ name, params }) => preset(name, params),
  presets: () => presets(),
};

self.onmessage = async ({ data }) => {
  const { id, method, args, flag } = data;
  try {
    await ready;
    const result = await methods[method](args, id, flag ? new Int32Array(flag) : null);
    self.postMessage({ id, type: 'done', result });
  } catch (e) {
    // A trap leaves the instance unusable: the client starts a new worker.
    const trap = e instanceof WebAssembly.RuntimeError;
    const error = {
      code: trap ? 'trap' : typeof e?.code === 'string' ? e.code : 'internal',
      path: typeof e?.path === 'string' ? e.path : '',
      message: String(e?.message ?? e),
    };
    self.postMessage({ id, type: trap ? 'trap' : 'error', error });
  }
};
