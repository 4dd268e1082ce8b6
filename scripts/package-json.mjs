// Prints the npm package's package.json (scripts/build-wasm): name, version, description and
// licence from Cargo.toml, so the two never disagree.
import { readFileSync } from 'node:fs';

const cargo = readFileSync(new URL('../Cargo.toml', import.meta.url), 'utf8');
const field = (name) => cargo.match(new RegExp(`^${name} = "(.*)"$`, 'm'))[1];
const entry = (types, file) => ({ types, default: file });

const pkg = {
  name: 'cartonfold',
  version: field('version'),
  description: field('description'),
  license: field('license'),
  keywords: ['carton', 'dieline', 'folding', 'robot', 'packaging', 'webassembly'],
  type: 'module',
  // api.js adds the tools' methods to Carton when imported; node.js instantiates the planner.
  sideEffects: ['./api.js', './node.js'],
  types: './index.d.ts',
  exports: {
    '.': {
      node: entry('./node.d.ts', './node.js'),
      default: entry('./index.d.ts', './index.js'),
    },
    './worker': entry('./worker.d.ts', './worker.js'),
    './cartonfold_bg.wasm': './cartonfold_bg.wasm',
    './cartonfold_tools_bg.wasm': './cartonfold_tools_bg.wasm',
    './package.json': './package.json',
  },
  engines: { node: '>=20' },
};
console.log(JSON.stringify(pkg, null, 2));
