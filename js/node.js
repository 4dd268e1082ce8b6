// The Node entry: the planner is instantiated from the packaged file on import (no init call);
// the tools module on the first call that needs it.
import { readFileSync } from 'node:fs';
import { initSync } from './cartonfold.js';
import * as tools from './cartonfold_tools.js';
import { ready } from './api.js';

const file = (name) => readFileSync(new URL(name, import.meta.url));
initSync({ module: file('./cartonfold_bg.wasm') });
ready(async () => {
  tools.initSync({ module: file('./cartonfold_tools_bg.wasm') });
  return tools;
});

/** Present for code shared with browsers; the node entry is initialised on import. */
export default async function init() {}
export { Carton, CartonfoldError, importCarton, isCartonfoldError, preset, presets, robotVariants, version } from './api.js';
