// The browser entry.
export * from './common.js';

/** Where a module comes from: its URL (default: beside this file), bytes, or a compiled module. */
export type WasmSource = RequestInfo | URL | Response | BufferSource | WebAssembly.Module;
export interface InitOptions {
  /** The planner module, cartonfold_bg.wasm. */
  planner?: WasmSource | Promise<WasmSource>;
  /** The tools module, cartonfold_tools_bg.wasm, fetched on the first call that needs it. */
  tools?: WasmSource | Promise<WasmSource>;
}
/** Instantiates the planner; call (and await) once before anything else. Later calls return
 *  the same promise. */
export default function init(options?: InitOptions): Promise<void>;
