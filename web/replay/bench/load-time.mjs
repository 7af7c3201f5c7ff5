// How long a replay.html takes to open, and how fast it then plays, in headless Chromium
// (Debian's, software WebGL: a machine with a GPU is faster). docs/replay.md has the numbers.
//   node web/replay/bench/load-time.mjs RUN_DIR/replay.html [REPEATS]
// Prints one JSON object: the file's size, then per load the wall time from navigation to
// window.__replayReady, the page's own time at ready (performance.now(), since navigation), and
// the frames drawn per second while playing.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS } from '../test/args.mjs';

const [file, repeatsText] = process.argv.slice(2);
if (!file) {
  console.error('usage: node load-time.mjs REPLAY_HTML [REPEATS]');
  process.exit(2);
}
const repeats = Number(repeatsText || 3);
const url = pathToFileURL(path.resolve(file)).href;
const loads = [];
for (let k = 0; k < repeats; k++) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cohort-chromium-'));
  const context = await chromium.launchPersistentContext(dir, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, args: CHROMIUM_ARGS,
    viewport: { width: 1280, height: 800 },
  });
  try {
    const page = context.pages()[0] ?? await context.newPage();
    const started = Date.now();
    await page.goto(url);
    await page.waitForFunction(() => window.__replayReady === true, null, { timeout: 120000, polling: 20 });
    const wallMs = Date.now() - started;
    const timing = await page.evaluate(() => window.__replay.timing);
    // Frames drawn per second while playing (each one moves every agent, trail and link).
    const fps = await page.evaluate(() => new Promise((resolve) => {
      window.__replay.setTime(window.__replay.data.frames.t[0]);
      window.__replay.play();
      let frames = 0;
      const t0 = performance.now();
      const count = () => {
        frames++;
        if (performance.now() - t0 < 3000) requestAnimationFrame(count);
        else { window.__replay.pause(); resolve(frames / ((performance.now() - t0) / 1000)); }
      };
      requestAnimationFrame(count);
    }));
    loads.push({ wall_ms: wallMs, ready_ms: Math.round(timing.readyMs), decode_ms: Math.round(timing.decodeMs),
      build_ms: Math.round(timing.buildMs), playing_fps: Math.round(fps * 10) / 10 });
  } finally {
    await context.close();
    fs.rmSync(dir, { recursive: true, force: true });
  }
}
console.log(JSON.stringify({ file, bytes: fs.statSync(file).size, loads }, null, 1));
