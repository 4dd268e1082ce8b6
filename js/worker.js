// `cartonfold/worker`: runs plans, imports and exports in a module worker this client owns, so
// the page stays responsive. Requests carry ids and run one after another; progress events are
// throttled in the worker; errors arrive as CartonfoldErrors with `code` and `path`.
//
// Cancel (an AbortSignal per request) rejects the request with `signal.reason`. When the page
// is cross-origin isolated, the request has a shared flag the plan reads, and the worker lives
// on; otherwise the worker is terminated, and a new one (one more instantiation of the planner,
// tens of milliseconds) takes over the requests that were still waiting.
import { CartonfoldError } from './error.js';

export { CartonfoldError, isCartonfoldError } from './error.js';

export class CartonfoldWorker {
  #url;
  #worker = null;
  #next = 0;
  #pending = new Map();
  /** Workers started so far (the first included): each cancel without a shared flag adds one. */
  spawned = 0;

  /** `url`: where worker-thread.js is (default: beside this file). */
  constructor({ url } = {}) {
    this.#url = url ?? null;
  }

  /** Whether a cancel can stop a plan in place (the page is cross-origin isolated). */
  get sharedCancel() {
    return globalThis.crossOriginIsolated === true && typeof SharedArrayBuffer === 'function';
  }

  /** Plans `spec` (with `cell`, if given) in the worker: the `cartonfold/plan@1` object. */
  plan(spec, { options, cell, signal, onProgress, progressInterval = 100 } = {}) {
    return this.#request('plan', { spec, cell, options, progressInterval }, signal, onProgress);
  }

  /** Reads a dieline: `{ spec, warnings }`. */
  importCarton(text, format, options, { signal } = {}) {
    return this.#request('importCarton', { text, format, options }, signal);
  }

  gofaProgram(spec, order, { cell, signal } = {}) {
    return this.#request('gofaProgram', { spec, order, cell }, signal);
  }

  rapid(spec, order, { cell, signal } = {}) {
    return this.#request('rapid', { spec, order, cell }, signal);
  }

  dieline(spec, format, { signal } = {}) {
    return this.#request('dieline', { spec, format }, signal);
  }

  foldFrames(spec, order, { signal } = {}) {
    return this.#request('foldFrames', { spec, order }, signal);
  }

  preset(name, params) {
    return this.#request('preset', { name, params });
  }

  presets() {
    return this.#request('presets', {});
  }

  /** Stops the worker; waiting requests are rejected. */
  terminate() {
    this.#worker?.terminate();
    this.#worker = null;
    for (const [id, request] of this.#pending) {
      this.#pending.delete(id);
      request.reject(new CartonfoldError('internal', '', 'the worker was terminated'));
    }
  }

  #spawn() {
    // The literal `new Worker(new URL(…, import.meta.url))` is what Vite and webpack look for
    // to bundle the worker.
    const worker = this.#url
      ? new Worker(this.#url, { type: 'module' })
      : new Worker(new URL('./worker-thread.js', import.meta.url), { type: 'module' });
    this.spawned += 1;
    worker.onmessage = ({ data }) => this.#receive(worker, data);
    worker.onerror = (event) => {
      event.preventDefault();
      this.#fail(worker, new CartonfoldError('internal', '', `the worker failed: ${event.message ?? 'it could not load'}`));
    };
    this.#worker = worker;
    return worker;
  }

  #request(method, args, signal, onProgress) {
    if (signal?.aborted) return Promise.reject(signal.reason);
    const id = ++this.#next;
    const flag = method === 'plan' && this.sharedCancel ? new Int32Array(new SharedArrayBuffer(4)) : null;
    return new Promise((resolve, reject) => {
      const message = { id, method, args, flag: flag?.buffer };
      const request = { message, resolve, reject, onProgress, signal, flag, onAbort: null };
      if (signal) {
        request.onAbort = () => this.#abort(id);
        signal.addEventListener('abort', request.onAbort, { once: true });
      }
      this.#pending.set(id, request);
      (this.#worker ?? this.#spawn()).postMessage(message);
    });
  }

  #settle(id) {
    const request = this.#pending.get(id);
    if (!request) return null;
    this.#pending.delete(id);
    request.signal?.removeEventListener('abort', request.onAbort);
    return request;
  }

  #abort(id) {
    const request = this.#pending.get(id);
    if (!request) return;
    if (request.flag) {
      // The plan stops at its next progress call and answers `cancelled`; reject now.
      Atomics.store(request.flag, 0, 1);
      this.#settle(id);
      request.reject(request.signal.reason);
      return;
    }
    this.#settle(id);
    request.reject(request.signal.reason);
    this.#restart();
  }

  /** A new worker for the requests the old one had not answered. */
  #restart() {
    this.#worker?.terminate();
    this.#worker = null;
    if (this.#pending.size === 0) return;
    const worker = this.#spawn();
    for (const request of this.#pending.values()) worker.postMessage(request.message);
  }

  #receive(worker, data) {
    if (worker !== this.#worker) return;
    if (data.type === 'progress') {
      this.#pending.get(data.id)?.onProgress?.(data.progress);
      return;
    }
    const request = this.#settle(data.id);
    if (data.type === 'done') {
      request?.resolve(data.result);
      return;
    }
    const { code, path, message } = data.error;
    request?.reject(new CartonfoldError(code, path, message));
    if (data.type === 'trap') this.#restart();
  }

  #fail(worker, error) {
    if (worker !== this.#worker) return;
    this.#worker = null;
    for (const id of [...this.#pending.keys()]) this.#settle(id).reject(error);
  }
}
