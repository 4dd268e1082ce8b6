// `cartonfold/worker`: the package's planner in a module worker this client owns.
import type { CartonSpec, CellSpec, DielineFormat, ExportOptions, ExportVerdict, ImportOptions, Plan, PlanOptions, PresetInfo, PresetName, PresetParams, Progress, GofaProgram } from './types.js';
export { CartonfoldError, isCartonfoldError } from './common.js';

export interface WorkerOptions {
  /** Where worker-thread.js is served (default: beside worker.js). */
  url?: string | URL;
}
export interface RequestOptions {
  /** Aborting rejects the request with `signal.reason`. */
  signal?: AbortSignal;
}
export interface PlanRequest extends RequestOptions {
  options?: PlanOptions;
  /** Plan with this cell in place of the carton's own. */
  cell?: CellSpec;
  /** Called with the search's progress at most every `progressInterval` ms (default 100). */
  onProgress?: (progress: Progress) => void;
  progressInterval?: number;
}

export declare class CartonfoldWorker {
  constructor(options?: WorkerOptions);
  /** Workers started so far: each cancel of a running request without a shared flag, and each
   *  trap, adds one. */
  readonly spawned: number;
  /** Whether a cancel stops a plan in place (the page is cross-origin isolated); otherwise it
   *  terminates the worker and starts another. */
  readonly sharedCancel: boolean;
  plan(spec: CartonSpec, request?: PlanRequest): Promise<Plan>;
  importCarton(text: string, format: DielineFormat, options?: ImportOptions, request?: RequestOptions): Promise<{ spec: CartonSpec; warnings: string[] }>;
  /** `request` carries the export options (`cell`, `check`, `rank`, `rankBy`, `allowUnsafe`). */
  gofaProgram(spec: CartonSpec, order: string[], request?: RequestOptions & ExportOptions): Promise<GofaProgram>;
  rapid(spec: CartonSpec, order: string[], request?: RequestOptions & ExportOptions): Promise<string>;
  /** Each order's export verdict (see `Carton.exportVerdicts`). */
  exportVerdicts(spec: CartonSpec, orders: string[][], request?: RequestOptions & ExportOptions): Promise<ExportVerdict[]>;
  dieline(spec: CartonSpec, format: DielineFormat, request?: RequestOptions): Promise<string>;
  foldFrames(spec: CartonSpec, order: string[], request?: RequestOptions): Promise<string>;
  preset(name: PresetName, params?: PresetParams): Promise<CartonSpec>;
  presets(): Promise<PresetInfo[]>;
  /** Stops the worker; waiting requests are rejected. */
  terminate(): void;
}
