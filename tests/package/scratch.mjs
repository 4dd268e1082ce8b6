// A scratch project with the packed package installed, as an embedder would have it: `npm pack`
// of www/pkg, then `npm install` of the tarball into an empty project in the temp folder.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const repo = fileURLToPath(new URL('../../', import.meta.url));

/** `{ dir, tarball, pack }`: the project folder, the tarball's path, `npm pack --json`'s entry. */
export function scratchProject() {
  const dir = mkdtempSync(join(tmpdir(), 'cartonfold-scratch-'));
  const npm = (...args) => execFileSync('npm', args, { cwd: dir, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  const [pack] = JSON.parse(npm('pack', join(repo, 'www/pkg'), '--json', '--pack-destination', dir));
  const tarball = join(dir, pack.filename);
  writeFileSync(join(dir, 'package.json'), JSON.stringify({ name: 'scratch', private: true, type: 'module' }));
  npm('install', '--no-audit', '--no-fund', '--offline', '--loglevel=error', tarball);
  return { dir, tarball, pack };
}
