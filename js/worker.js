// `cartonfold/worker`: runs plans, imports and exports in a module worker this client owns, so
// the page stays responsive. Requests carry ids and run one after another; progress events are
// throttled in the worker; errors arrive as CartonfoldErrors with `code` and `path`.
//
// The worker answers one request at a time; the others wait here. Cancel (an AbortSignal per
// request) rejects the request with `signal.reason`: a waiting one just leaves the queue; the
// running one, when the page is cross-origin isolated, has a shared flag its plan reads, and the
// worker lives on; otherwise the worker is terminated, and the next request starts a new one
// (one more instantiation of the planner, about 40 ms).
import { CartonfoldError } from './error.js';

export { CartonfoldError, isCartonfoldError } from './error.js';

export class CartonfoldWorker {
  #url;
  #worker = null;
  #next = 0;
  /** The request the worker is answering, and those waiting their turn (in the client, so that
   *  cancelling one that waits never disturbs the one that runs). */
  #running = null;
  #queue = [];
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

  gofaProgram(spec, order, { signal, ...options } = {}) {
    return this.#request('gofaProgram', { spec, order, options }, signal);
  }

  rapid(spec, order, { signal, ...options } = {}) {
    return this.#request('rapid', { spec, order, options }, signal);
  }

  exportVerdicts(spec, orders, { signal, ...options } = {}) {
    return this.#request('exportVerdicts', { spec, orders, options }, signal);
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

  /** Stops the worker; the running and waiting requests are rejected. */
  terminate() {
    this.#worker?.terminate();
    this.#worker = null;
    const error = new CartonfoldError('internal', '', 'the worker was terminated');
    for (const request of [this.#running, ...this.#queue]) if (request) this.#finish(request).reject(error);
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
      const request = { id, message, resolve, reject, onProgress, signal, flag, onAbort: null };
      if (signal) {
        request.onAbort = () => this.#abort(request);
        signal.addEventListener('abort', request.onAbort, { once: true });
      }
      this.#queue.push(request);
      this.#pump();
    });
  }

  /** Sends the next waiting request when none is running. */
  #pump() {
    if (this.#running || this.#queue.length === 0) return;
    this.#running = this.#queue.shift();
    (this.#worker ?? this.#spawn()).postMessage(this.#running.message);
  }

  /** Takes `request` off the books (running or waiting); returns it. */
  #finish(request) {
    if (this.#running === request) this.#running = null;
    else this.#queue = this.#queue.filter((r) => r !== request);
    request.signal?.removeEventListener('abort', request.onAbort);
    return request;
  }

  #abort(request) {
    const running = this.#running === request;
    this.#finish(request).reject(request.signal.reason);
    if (running) {
      if (request.flag) {
        // The plan stops at its next progress call; its late answer, not the running
        // request's, is ignored, and the next request waits in the worker meanwhile.
        Atomics.store(request.flag, 0, 1);
      } else {
        this.#worker?.terminate();
        this.#worker = null;
      }
    }
    this.#pump();
  }

  #receive(worker, data) {
    if (worker !== this.#worker) return;
    const request = this.#running;
    if (!request || request.id !== data.id) return;
    if (data.type === 'progress') {
      request.onProgress?.(data.progress);
      return;
    }
    this.#finish(request);
    if (data.type === 'done') {
      request.resolve(data.result);
    } else {
      const { code, path, message } = data.error;
      request.reject(new CartonfoldError(code, path, message));
      // A trap leaves the instance unusable: the next request gets a new worker.
      if (data.type === 'trap') {
        this.#worker.terminate();
        this.#worker = null;
      }
    }
    this.#pump();
  }

  #fail(worker, error) {
    if (worker !== this.#worker) return;
    this.#worker = null;
    for (const request of [this.#running, ...this.#queue]) if (request) this.#finish(request).reject(error);
  }
}
