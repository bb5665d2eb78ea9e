// Bundles the viewer and three.js into one self-contained HTML page (target/viewer/viewer.html)
// that works offline: no network, no server needed for a dropped file.
import { build } from 'esbuild';
import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const result = await build({ entryPoints: [join(here, 'src/main.js')], bundle: true, minify: true, format: 'iife', write: false, legalComments: 'inline' });
const script = result.outputFiles[0].text.replace(/<\/script/gi, '<\\/script');
const html = readFileSync(join(here, 'src/index.html'), 'utf8').replace('<!--BUNDLE-->', () => `<script>${script}</script>`);
const out = join(here, '..', 'target', 'viewer');
mkdirSync(out, { recursive: true });
writeFileSync(join(out, 'viewer.html'), html);
console.log(`${join(out, 'viewer.html')} (${Math.round(html.length / 1024)} kB)`);
