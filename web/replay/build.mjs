// Bundles the replay page into one HTML template: src/main.js with three.js and uPlot (esbuild,
// minified, one IIFE) and the styles inlined into src/index.html. The template keeps one
// placeholder, __COHORT_REPLAY_DATA__, inside <script id="cohort-replay-data">, which the run
// writer replaces with the run's JSON (src/io/replay.cpp).
//   node build.mjs OUT.html          the template (what the CMake build embeds)
//   node build.mjs OUT.html DATA.json   a page with DATA.json embedded (for working on the page)
import { build } from 'esbuild';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const placeholder = '__COHORT_REPLAY_DATA__';
const [out, dataFile] = process.argv.slice(2);
if (!out) {
  console.error('usage: node build.mjs OUT.html [DATA.json]');
  process.exit(2);
}

const result = await build({
  entryPoints: [path.join(here, 'src/main.js')],
  bundle: true,
  format: 'iife',
  minify: true,
  target: 'es2020',
  legalComments: 'none',
  write: false,
  logLevel: 'warning',
});
const js = result.outputFiles[0].text;
const css = [path.join(here, 'node_modules/uplot/dist/uPlot.min.css'), path.join(here, 'src/style.css')]
  .map((f) => fs.readFileSync(f, 'utf8'))
  .join('\n');
// Non-ASCII characters of the page as character references: the template is plain ASCII (esbuild
// writes the script's as \u escapes), so it embeds into C++ source byte for byte.
const html = fs.readFileSync(path.join(here, 'src/index.html'), 'utf8')
  .replace(/[^\x00-\x7f]/gu, (c) => `&#${c.codePointAt(0)};`);

const fail = (what) => {
  console.error(`build.mjs: ${what}`);
  process.exit(1);
};
// Inlined code must not end its own <script> or <style> early, nor carry the placeholder.
if (/<\/script/i.test(js)) fail('the bundle contains "</script"');
if (/<\/style/i.test(css)) fail('the styles contain "</style"');
if (js.includes(placeholder) || css.includes(placeholder)) fail('the bundle contains the placeholder');
if (html.split(placeholder).length !== 2) fail('src/index.html must hold the placeholder exactly once');
for (const marker of ['/*__STYLE__*/', '/*__SCRIPT__*/']) {
  if (html.split(marker).length !== 2) fail(`src/index.html must hold ${marker} exactly once`);
}

// Function replacements: the inlined text is taken as is ($ sequences included).
let page = html.replace('/*__STYLE__*/', () => css).replace('/*__SCRIPT__*/', () => js);
if (/[^\x00-\x7f]/.test(page)) fail('the bundled page is not plain ASCII');
if (dataFile) {
  const data = fs.readFileSync(dataFile, 'utf8').replace(/</g, '\\u003c');
  page = page.replace(placeholder, () => data);
}
fs.mkdirSync(path.dirname(path.resolve(out)), { recursive: true });
const tmp = `${out}.tmp`;
fs.writeFileSync(tmp, page);
fs.renameSync(tmp, out);
