// The package's error type, on its own so that the worker client can use it without the
// WebAssembly glue.

/** An error from cartonfold: `code` (what went wrong) and `path` (the argument or field). */
export class CartonfoldError extends Error {
  constructor(code, path, message) {
    super(message);
    this.code = code;
    this.path = path;
  }
}
Object.defineProperty(CartonfoldError.prototype, 'name', { value: 'CartonfoldError' });

/** True for the errors cartonfold throws (in this realm, or re-created by `cartonfold/worker`). */
export function isCartonfoldError(value) {
  return value instanceof CartonfoldError;
}
