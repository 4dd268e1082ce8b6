// The Node entry: initialised on import.
export * from './common.js';

/** Does nothing: the node entry is initialised on import (present for code shared with browsers). */
export default function init(): Promise<void>;
