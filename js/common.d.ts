// What both entries export. types.d.ts is the planner module's declarations (generated from the
// Rust bindings by wasm-bindgen, without its instantiation functions).
/// <reference lib="esnext.disposable" />
import type { Carton, DielineFormat, ErrorCode, ImportOptions } from './types.js';

export * from './types.js';

/** Every error cartonfold throws; an argument of the wrong type (a number for a string, a
 *  value whose getter throws) is `code: "bad-argument"`. */
export declare class CartonfoldError extends Error {
  private constructor();
  readonly code: ErrorCode;
  /** The argument or field at fault (`options.top`, `creases[2].line`), or `""`. */
  readonly path: string;
}
export declare function isCartonfoldError(value: unknown): value is CartonfoldError;

/** Reads a FOLD, CF2 or DXF text into a validated carton; `carton.importWarnings` lists what the
 *  reader skipped or guessed. The first call loads the tools module (the dieline readers). */
export declare function importCarton(text: string, format: DielineFormat, options?: ImportOptions): Promise<Carton>;
