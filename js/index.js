// The browser entry: `await init()` instantiates the planner (cartonfold_bg.wasm, next to this
// file unless `options.planner` says where); the tools module (dieline readers and writers, the
// GoFa export) is fetched on the first call that needs it, from `options.tools` if given.
import initPlanner from './cartonfold.js';
import { ready } from './api.js';

let started = null;

export default function init(options = {}) {
  started ??= (async () => {
    await initPlanner({ module_or_path: options.planner ?? new URL('./cartonfold_bg.wasm', import.meta.url) });
    ready(async () => {
      const tools = await import('./cartonfold_tools.js');
      await tools.default({ module_or_path: options.tools ?? new URL('./cartonfold_tools_bg.wasm', import.meta.url) });
      return tools;
    });
  })().catch((e) => {
    started = null;
    throw e;
  });
  return started;
}
export { Carton, CartonfoldError, importCarton, isCartonfoldError, preset, presets, robotVariants, version } from './api.js';
