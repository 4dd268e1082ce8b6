// The package's one API over its two WebAssembly modules (src/wasm/mod.rs): the planner's
// `Carton` with the tools' methods added, every error a `CartonfoldError`, and a clear error
// before initialisation and after `free()`. The entries (index.js for browsers, node.js for
// Node) instantiate the planner, then call `ready` with a loader for the tools module.
import * as planner from './cartonfold.js';
import { CartonfoldError } from './error.js';

export { CartonfoldError, isCartonfoldError } from './error.js';

/** The module's own errors (an `Error` with string `code` and `path`) become CartonfoldErrors. */
export function adopt(e) {
  if (e instanceof Error && !(e instanceof CartonfoldError) && typeof e.code === 'string' && typeof e.path === 'string') {
    Object.setPrototypeOf(e, CartonfoldError.prototype);
  }
  return e;
}

let loadTools = null;
let tools = null;

/** Called by an entry once the planner module is instantiated. */
export function ready(toolsLoader) {
  loadTools = toolsLoader;
}

function initialised() {
  if (!loadTools) {
    throw new CartonfoldError('not-initialized', '', 'cartonfold is not initialised yet: `await init()` first (the node entry initialises itself)');
  }
}

async function toolsModule() {
  initialised();
  tools ??= loadTools().catch((e) => {
    tools = null; // a failed fetch may be retried
    throw new CartonfoldError('internal', '', `the tools module (dieline import and export, GoFa export) could not be loaded: ${e?.message ?? e}`);
  });
  return tools;
}

const guarded = (f) => function (...args) {
  initialised();
  try {
    return f.apply(this, args);
  } catch (e) {
    throw adopt(e);
  }
};

const proto = planner.Carton.prototype;
function live(carton) {
  if (!(carton instanceof planner.Carton)) {
    throw new CartonfoldError('bad-argument', '', 'a Carton method was called on something else');
  }
  // wasm-bindgen zeroes the pointer in free(); a call after it would reach Rust with null.
  if (carton.__wbg_ptr === 0) {
    throw new CartonfoldError('freed', '', 'this Carton was freed (free() or a `using` block ended): make a new one');
  }
}
for (const name of Object.getOwnPropertyNames(proto)) {
  if (name === 'constructor' || name === 'free' || name === '__destroy_into_raw') continue;
  const d = Object.getOwnPropertyDescriptor(proto, name);
  const wrap = (f) => f && guarded(function (...args) {
    live(this);
    return f.apply(this, args);
  });
  if (typeof d.value === 'function') d.value = wrap(d.value);
  d.get = wrap(d.get);
  d.set = wrap(d.set);
  if (!d.get) delete d.get;
  if (!d.set) delete d.set;
  Object.defineProperty(proto, name, d);
}

// The tools' methods: the carton goes to the tools module as its spec.
const tool = (name, call) => {
  Object.defineProperty(proto, name, {
    configurable: true,
    writable: true,
    value: async function (...args) {
      live(this);
      const spec = guarded(() => this.specJson())();
      const t = await toolsModule();
      return guarded(() => call(t, spec, ...args))();
    },
  });
};
tool('dieline', (t, spec, format) => t.dieline(spec, format));
tool('foldFrames', (t, spec, order) => t.foldFrames(spec, order));
tool('gofaProgram', (t, spec, order, options) => t.gofaProgram(spec, order, options));
tool('rapid', (t, spec, order, options) => t.rapid(spec, order, options));
tool('exportVerdicts', (t, spec, orders, options) => t.exportVerdicts(spec, orders, options));

/** The planner's `Carton`, refusing construction before initialisation. */
export const Carton = new Proxy(planner.Carton, {
  construct(target, args, newTarget) {
    initialised();
    try {
      return Reflect.construct(target, args, newTarget);
    } catch (e) {
      throw adopt(e);
    }
  },
});

/** Reads a FOLD, CF2 or DXF text into a validated carton (`carton.importWarnings` lists what was
 *  skipped or guessed). The first call loads the dieline readers. */
export async function importCarton(text, format, options) {
  const t = await toolsModule();
  const { spec, warnings } = guarded(() => t.importSpec(text, format, options))();
  const carton = new Carton(spec);
  carton.importWarnings = warnings;
  return carton;
}

export const preset = guarded((name, params) => planner.preset(name, params));
export const presets = guarded((bench) => planner.presets(bench));
export const robotVariants = guarded(() => planner.robotVariants());
export const version = guarded(() => planner.version());
