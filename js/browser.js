// The browser entries' initialisation: index.js loads the tools' glue with a dynamic import (a
// page that only plans never fetches it); worker-thread.js imports it statically (one worker
// bundle, for bundlers that build workers as a single file).
import initPlanner from './cartonfold.js';
import { ready } from './api.js';

export function initialiser(toolsGlue) {
  let started = null;
  return function init(options = {}) {
    started ??= (async () => {
      await initPlanner({ module_or_path: options.planner ?? new URL('./cartonfold_bg.wasm', import.meta.url) });
      ready(async () => {
        const tools = await toolsGlue();
        await tools.default({ module_or_path: options.tools ?? new URL('./cartonfold_tools_bg.wasm', import.meta.url) });
        return tools;
      });
    })().catch((e) => {
      started = null;
      throw e;
    });
    return started;
  };
}
