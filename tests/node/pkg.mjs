// The built package as the node tests use it: its node entry (initialised on import), and the
// memories of its two WebAssembly instances (wasm-bindgen's initSync returns the instance the
// entry already made), for the tests that watch memory.
import { readFileSync } from 'node:fs';
import { initSync as plannerInstance } from '../../www/pkg/cartonfold.js';
import { initSync as toolsInstance } from '../../www/pkg/cartonfold_tools.js';

export * from '../../www/pkg/node.js';

export const pkgDir = new URL('../../www/pkg/', import.meta.url);
const instance = (init, file) => init({ module: readFileSync(new URL(file, pkgDir)) });
/** The planner instance's exports (`.memory`). */
export const planner = instance(plannerInstance, 'cartonfold_bg.wasm');
/** The tools instance's exports. */
export const tools = instance(toolsInstance, 'cartonfold_tools_bg.wasm');
