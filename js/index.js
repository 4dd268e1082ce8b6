// The browser entry: `await init()` instantiates the planner (cartonfold_bg.wasm, next to this
// file unless `options.planner` says where); the tools module (dieline readers and writers, the
// GoFa export) is fetched on the first call that needs it, from `options.tools` if given.
import { initialiser } from './browser.js';

export default initialiser(() => import('./cartonfold_tools.js'));
export { Carton, CartonfoldError, importCarton, isCartonfoldError, preset, presets, robotVariants, version } from './api.js';
