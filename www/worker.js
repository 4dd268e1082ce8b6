// The only place the search runs: a module worker with its own instance of the planner.
// Cancel: the page sets a shared flag the progress callback reads (the worker's event loop is
// blocked while the plan runs, so a posted message would wait until the end).
import init, { Carton } from './pkg/cartonfold.js';

const ready = init({ module_or_path: new URL('./pkg/cartonfold_bg.wasm', import.meta.url) });

self.onmessage = async ({ data }) => {
  await ready;
  const { spec, cell, options, flag } = data;
  const stop = flag ? new Int32Array(flag) : null;
  let carton = null;
  try {
    carton = new Carton(spec);
    if (cell) {
      const withCell = carton.withCell(cell);
      carton.free();
      carton = withCell;
    }
    let last = 0;
    const plan = carton.plan(options, (p) => {
      const now = performance.now();
      if (now - last > 40) {
        last = now;
        self.postMessage({ type: 'progress', ...p });
      }
      return !(stop && Atomics.load(stop, 0) === 1);
    });
    self.postMessage({ type: 'done', plan });
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      // A trap leaves the instance unusable: say so, and let the page start a new worker.
      self.postMessage({ type: 'trap', message: e.message });
      return;
    }
    self.postMessage({ type: 'error', message: e.message, path: e.path ?? '', code: e.code ?? 'error' });
  } finally {
    try { carton?.free(); } catch { /* a trapped instance cannot free */ }
  }
};
