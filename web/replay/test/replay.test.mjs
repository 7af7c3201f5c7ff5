// Browser test of replay.html (ctest: replay.browser). Runs cohort on showcase.yaml, opens the
// run's replay.html from disk in Debian's headless Chromium driven by playwright-core (which never
// downloads a browser of its own), and checks: the scene comes up with no console error and no
// request but the file itself; the positions shown are trajectory.csv's at the slider's time
// (decimated as docs/replay.md says); stepping the slider moves the scene; the canvas is not blank.
//
//   COHORT=build/bin/cohort COHORT_TEST_OUT=/tmp/x node --test web/replay/test/replay.test.mjs
// Optional: CHROMIUM (default /usr/bin/chromium).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS } from './args.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const cohort = process.env.COHORT;
const work = process.env.COHORT_TEST_OUT || fs.mkdtempSync(path.join(os.tmpdir(), 'cohort-replay-'));
const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
const SAMPLES = 1000; // output.replay_samples for the run: forces a frame stride > 1

let browser; // persistent context
let userDataDir;
let page;
let run; // { dir, url, trajectory: Map t-text -> rows, times: [t-text...] }
const consoleErrors = [];
const requests = [];

function parseTrajectory(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  assert.equal(lines[0], 't,id,role,kind,x,y,z,vx,vy,vz,yaw');
  const groups = new Map();
  for (const line of lines.slice(1)) {
    const cells = line.split(',');
    if (!groups.has(cells[0])) groups.set(cells[0], []);
    groups.get(cells[0]).push({
      id: cells[1], role: cells[2], kind: cells[3], p: cells.slice(4, 7).map(Number), yaw: cells[10] === '' ? null : Number(cells[10]),
    });
  }
  return groups;
}

before(async () => {
  assert.ok(cohort, 'set COHORT to the cohort binary');
  assert.ok(fs.existsSync(executablePath), `no Chromium at ${executablePath}: scripts/bootstrap.sh installs it`);
  fs.rmSync(work, { recursive: true, force: true });
  fs.mkdirSync(work, { recursive: true });
  const dir = path.join(work, 'showcase');
  const r = spawnSync(cohort, ['run', path.join(here, 'showcase.yaml'), '--out', dir, '--quiet',
    '--set', `output.replay_samples=${SAMPLES}`], { encoding: 'utf8' });
  assert.equal(r.status, 0, `cohort run failed: ${r.stderr}`);
  const trajectory = parseTrajectory(path.join(dir, 'trajectory.csv'));
  run = { dir, url: pathToFileURL(path.join(dir, 'replay.html')).href, trajectory, times: [...trajectory.keys()] };

  userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'cohort-chromium-'));
  browser = await chromium.launchPersistentContext(userDataDir, {
    executablePath, headless: true, args: CHROMIUM_ARGS, viewport: { width: 1280, height: 800 },
  });
  // Anything but the page itself is refused (and counted by the request listener below).
  await browser.route('**/*', (route) => (route.request().url() === run.url ? route.continue() : route.abort()));
  page = browser.pages()[0] ?? await browser.newPage();
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`pageerror: ${e.message}`));
  page.on('request', (req) => { if (req.url() !== run.url) requests.push(req.url()); });
  const started = Date.now();
  await page.goto(run.url);
  await page.waitForFunction(() => window.__replayReady === true, null, { timeout: 60000 });
  run.loadMs = Date.now() - started;
});

after(async () => {
  await browser?.close();
  if (userDataDir) fs.rmSync(userDataDir, { recursive: true, force: true });
});

// What the page shows now: its time, frame, positions and slider value.
const state = () => page.evaluate(() => ({
  time: window.__replay.time,
  frame: window.__replay.frame,
  positions: Array.from(window.__replay.positions()),
  slider: Number(document.getElementById('slider').value),
}));

// Pixels of the WebGL canvas, read in the same task as a render (no preserveDrawingBuffer needed),
// against a blank canvas of the same size: how many differ, and how many distinct colours.
const pixels = () => page.evaluate(() => {
  const r = window.__replay;
  r.render();
  const src = r.canvas;
  const copy = document.createElement('canvas');
  copy.width = src.width;
  copy.height = src.height;
  const ctx = copy.getContext('2d');
  ctx.drawImage(src, 0, 0);
  const drawn = ctx.getImageData(0, 0, copy.width, copy.height).data;
  const blank = document.createElement('canvas').getContext('2d').createImageData(copy.width, copy.height).data;
  let differ = 0;
  let notBackground = 0; // the scene's background is #f4f5f7
  const colours = new Set();
  let sum = 0;
  for (let i = 0; i < drawn.length; i += 4) {
    if (drawn[i] !== blank[i] || drawn[i + 1] !== blank[i + 1] || drawn[i + 2] !== blank[i + 2] || drawn[i + 3] !== blank[i + 3]) differ++;
    if (Math.abs(drawn[i] - 244) + Math.abs(drawn[i + 1] - 245) + Math.abs(drawn[i + 2] - 247) > 6) notBackground++;
    colours.add((drawn[i] << 16) | (drawn[i + 1] << 8) | drawn[i + 2]);
    sum = (sum * 31 + drawn[i] + drawn[i + 1] * 7 + drawn[i + 2] * 13) % 1000000007;
  }
  return { total: drawn.length / 4, differ, notBackground, colours: colours.size, hash: sum };
});

// The page's positions must be trajectory.csv's rows at time `t` as float32 (the replay keeps
// positions as float32; docs/replay.md).
function assertPositionsAt(t, positions, ids) {
  const rows = run.trajectory.get(String(t));
  assert.ok(rows, `trajectory.csv has rows at t = ${t}`);
  assert.equal(rows.length * 3, positions.length);
  rows.forEach((row, i) => {
    assert.equal(row.id, ids[i]);
    for (let c = 0; c < 3; c++) {
      assert.equal(positions[i * 3 + c], Math.fround(row.p[c]), `${row.id} coordinate ${c} at t = ${t}`);
    }
  });
}

test('the page loads with no console error and no network request', async () => {
  assert.deepEqual(consoleErrors, []);
  assert.deepEqual(requests, []);
  assert.match(await page.title(), /^replay_showcase/);
  console.log(`# replay.html ${fs.statSync(path.join(run.dir, 'replay.html')).size} bytes, ready in ${run.loadMs} ms`);
});

test('the first view holds the whole run: every agent at every frame is in the picture', async () => {
  const worst = await page.evaluate(() => {
    const r = window.__replay;
    const p = r.data.frames.position;
    let most = 0;
    for (let k = 0; k < p.length; k += 3) {
      const [x, y] = r.ndc(p[k], p[k + 1], p[k + 2]);
      most = Math.max(most, Math.abs(x), Math.abs(y));
    }
    return most;
  });
  assert.ok(worst <= 0.95, `an agent reaches ${worst} of the half-width (1 = the edge)`);
  assert.ok(worst > 0.3, `the scene fills the view (${worst})`);
});

test('agent ids are shown and none overlaps another', async () => {
  const boxes = await page.evaluate(() => {
    window.__replay.render();
    return Array.from(document.querySelectorAll('#labels .id-label'))
      .filter((e) => !e.hidden).map((e) => { const r = e.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom, e.textContent]; });
  });
  assert.ok(boxes.length >= 3, `${boxes.length} ids shown`);
  for (let a = 0; a < boxes.length; a++) {
    for (let b = a + 1; b < boxes.length; b++) {
      const [l1, t1, r1, b1, n1] = boxes[a];
      const [l2, t2, r2, b2, n2] = boxes[b];
      assert.ok(r1 <= l2 || r2 <= l1 || b1 <= t2 || b2 <= t1, `ids ${n1} and ${n2} overlap`);
    }
  }
});

test('#t= in the address opens the page at that time', async () => {
  const frameT = await page.evaluate(() => window.__replay.data.frames.t);
  const t = frameT[7];
  const other = await browser.newPage();
  await other.goto(`${run.url}#t=${t}`);
  await other.waitForFunction(() => window.__replayReady === true, null, { timeout: 60000 });
  const s = await other.evaluate(() => ({
    time: window.__replay.time, positions: Array.from(window.__replay.positions()), ids: window.__replay.data.agents.id,
    slider: Number(document.getElementById('slider').value),
  }));
  assert.equal(s.time, t);
  assert.equal(s.slider, 7);
  assertPositionsAt(String(t), s.positions, s.ids);
  await other.evaluate(() => { window.location.hash = '#t=1.5'; });
  await other.waitForFunction(() => window.__replay.time === 1.5, null, { timeout: 10000 });
  await other.close();
});

test('a unicycle is turned to its yaw; other agents to their motion', async () => {
  const frameT = await page.evaluate(() => window.__replay.data.frames.t);
  const k = 10;
  const s = await page.evaluate((t) => {
    const r = window.__replay;
    r.setTime(t);
    return { ids: r.data.agents.id, heading: Array.from(r.scene.heading), p: Array.from(r.data.frames.position) };
  }, frameT[k]);
  const rows = run.trajectory.get(String(frameT[k]));
  const car = s.ids.indexOf('C');
  assert.ok(car >= 0);
  assert.ok(rows[car].yaw !== null && Math.abs(rows[car].yaw - 2.5) > 0.1, 'the car turned');
  assert.equal(s.heading[car], Math.fround(rows[car].yaw));
  for (const [i, row] of rows.entries()) if (i !== car) assert.equal(row.yaw, null, `${row.id} has no yaw`);
  // L1 (a single integrator) faces the way it moves to the next frame.
  const n = s.ids.length;
  const l1 = s.ids.indexOf('L1');
  const dx = s.p[((k + 1) * n + l1) * 3] - s.p[(k * n + l1) * 3];
  const dy = s.p[((k + 1) * n + l1) * 3 + 1] - s.p[(k * n + l1) * 3 + 1];
  assert.ok(Math.abs(s.heading[l1] - Math.fround(Math.atan2(dy, dx))) < 1e-6);
  await page.evaluate((t) => window.__replay.setTime(t), frameT[0]);
});

test('the top view is orthographic and bodies stay at least 6 pixels across when zoomed out', async () => {
  const s = await page.evaluate(() => {
    const r = window.__replay;
    document.getElementById('view-top').click();
    const top = r.camera();
    r.scene.orthographic.zoom = 0.02; // far out: true-size bodies would be under a pixel
    r.scene.orthographic.updateProjectionMatrix();
    r.render();
    const mpp = r.camera().metresPerPixel;
    let smallest = Infinity;
    for (let i = 0; i < r.data.agents.count; i++) smallest = Math.min(smallest, (2 * r.scene.bodyRadius(i)) / mpp);
    const trueSize = Math.min(...r.data.agents.radius.filter((x) => x > 0)) * 2 / mpp;
    document.getElementById('view-fit').click();
    return { top, smallest, trueSize, after: r.camera() };
  });
  assert.equal(s.top.orthographic, true);
  assert.equal(s.after.orthographic, false);
  assert.ok(s.trueSize < 1, `true size would be ${s.trueSize} px`);
  assert.ok(s.smallest >= 6 - 1e-6, `smallest body ${s.smallest} px across`);
});

test('charts say what they show and offer a log axis', async () => {
  const info = await page.evaluate(() => window.__replay.chartInfo());
  assert.match(info[0].title, /Tracking errors/);
  assert.match(info[0].labels[0], /formation: distance from slot.*eq\. 2/);
  assert.match(info[1].labels[0], /agent–obstacle.*eq\. 5/);
  assert.equal(info[0].log, false);
  const logged = await page.evaluate(() => { window.__replay.setLog(true); return window.__replay.chartInfo(); });
  assert.equal(logged[0].log, true);
  assert.equal(logged[1].log, false, 'the margins (negative when broken) stay linear');
  await page.evaluate(() => window.__replay.setLog(false));
});

test('the data decimates trajectory.csv as documented', async () => {
  const d = await page.evaluate(() => {
    const x = window.__replay.data;
    return { t: x.frames.t, stride: x.frames.stride, rows: x.frames.trajectory_frames, n: x.agents.count, ids: x.agents.id };
  });
  const expected = Math.ceil((run.times.length * d.n) / SAMPLES);
  assert.ok(expected > 1, 'the test run is decimated');
  assert.equal(d.stride, expected);
  assert.equal(d.rows, run.times.length);
  const kept = run.times.filter((_, k) => k % d.stride === 0 || k === run.times.length - 1).map(Number);
  assert.deepEqual(d.t, kept);
});

test('the first frame shows the first trajectory rows', async () => {
  const s = await state();
  const ids = await page.evaluate(() => window.__replay.data.agents.id);
  assert.equal(s.frame, 0);
  assert.equal(s.time, Number(run.times[0]));
  assertPositionsAt(run.times[0], s.positions, ids);
});

test('stepping the slider moves the scene to that frame', async () => {
  const ids = await page.evaluate(() => window.__replay.data.agents.id);
  const frameT = await page.evaluate(() => window.__replay.data.frames.t);
  const before = await pixels();
  const start = await state();
  await page.focus('#slider');
  for (let k = 0; k < 20; k++) await page.keyboard.press('ArrowRight');
  const s = await state();
  assert.equal(s.slider, 20);
  assert.equal(s.frame, 20);
  assert.equal(s.time, frameT[20]);
  assertPositionsAt(String(frameT[20]), s.positions, ids);
  assert.notDeepEqual(s.positions, start.positions);
  const afterStep = await pixels();
  assert.notEqual(afterStep.hash, before.hash, 'the picture changed with the slider');
  await page.keyboard.press('End');
  const end = await state();
  assert.equal(end.frame, frameT.length - 1);
  assert.equal(end.time, frameT[frameT.length - 1]);
  assertPositionsAt(String(end.time), end.positions, ids);
});

test('moving obstacles move, the failed agent greys, links and hulls are drawn', async () => {
  const at = async (t) => page.evaluate((t) => {
    window.__replay.setTime(t);
    return { obstacles: Array.from(window.__replay.obstacleCenters()), links: window.__replay.linkCount(), hulls: window.__replay.hullCount() };
  }, t);
  const a = await at(1);
  const b = await at(5);
  // drone_cage (obstacle 1) moves at [0.5, 0, 0] m/s from [-4, 6, 1]; the others stand still.
  assert.ok(Math.abs(a.obstacles[3] - (-4 + 0.5 * 1)) < 1e-5);
  assert.ok(Math.abs(b.obstacles[3] - (-4 + 0.5 * 5)) < 1e-5);
  assert.deepEqual(a.obstacles.slice(0, 3), b.obstacles.slice(0, 3));
  assert.ok(a.links > 0);
  assert.equal(a.hulls, 1);
  const failed = await page.evaluate(() => {
    const r = window.__replay;
    r.setTime(7);
    return Array.from(document.querySelectorAll('#legend .key')).map((e) => e.textContent);
  });
  assert.ok(failed.includes('failed'));
  // F1 fails at 6 s: from then on no link to or from it is drawn (each pair drawn once).
  const links = await page.evaluate(() => {
    const r = window.__replay;
    const f1 = r.data.agents.id.indexOf('F1');
    const n = r.data.agents.count;
    const pairs = new Set();
    const live = new Set();
    const e = r.data.links.edges[0];
    for (let k = 0; k < e.length; k += 2) {
      const key = Math.min(e[k], e[k + 1]) * n + Math.max(e[k], e[k + 1]);
      pairs.add(key);
      if (e[k] !== f1 && e[k + 1] !== f1) live.add(key);
    }
    r.setTime(5.9);
    const before = r.linkCount();
    r.setTime(7);
    return { pairs: pairs.size, live: live.size, before, after: r.linkCount() };
  });
  assert.equal(links.before, links.pairs);
  assert.equal(links.after, links.live);
  assert.ok(links.live < links.pairs);
  const charts = await page.evaluate(() => window.__replay.charts());
  assert.deepEqual(charts[0], ['formation_error', 'containment_error']);
  assert.deepEqual(charts[1], ['min_obstacle_margin', 'min_agent_margin']);
});

test('the data survives a description that closes <script>', async () => {
  const d = await page.evaluate(() => window.__replay.data.scenario.description);
  assert.ok(d.includes('</script><!-- & more'));
  const html = fs.readFileSync(path.join(run.dir, 'replay.html'), 'utf8');
  const open = html.indexOf('<script id="cohort-replay-data"');
  const start = html.indexOf('>', open) + 1;
  const text = html.slice(start, html.indexOf('</script>', start));
  assert.ok(!text.includes('<'), 'no < inside the data element');
  assert.equal(JSON.parse(text).scenario.description, d);
});

test('play advances the time', async () => {
  await page.evaluate(() => window.__replay.setTime(0));
  await page.click('#play');
  await page.waitForFunction(() => window.__replay.time > 0.2, null, { timeout: 20000 });
  await page.click('#play');
  assert.equal(await page.evaluate(() => window.__replay.playing), false);
});

test('a run of more than 2000 agents draws sprites and keeps its data', async () => {
  const dir = path.join(work, 'large');
  const r = spawnSync(cohort, ['run', 'scale_swarms', '--out', dir, '--quiet', '--set', 'generate.swarms=250',
    '--set', 'duration=4', '--set', 'output.trajectory_every=4'], { encoding: 'utf8' });
  assert.equal(r.status, 0, `cohort run failed: ${r.stderr}`);
  const url = pathToFileURL(path.join(dir, 'replay.html')).href;
  const trajectory = parseTrajectory(path.join(dir, 'trajectory.csv'));
  const large = await browser.newPage();
  const errors = [];
  const others = [];
  large.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  large.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  large.on('request', (req) => { if (req.url() !== url) others.push(req.url()); });
  await browser.unroute('**/*');
  await browser.route('**/*', (route) => ([run.url, url].includes(route.request().url()) ? route.continue() : route.abort()));
  await large.goto(url);
  await large.waitForFunction(() => window.__replayReady === true, null, { timeout: 60000 });
  const s = await large.evaluate(() => {
    const x = window.__replay;
    x.setTime(x.data.frames.t[5]);
    return { sprites: x.scene.sprites, n: x.data.agents.count, t: x.time, ids: x.data.agents.id, positions: Array.from(x.positions()) };
  });
  assert.equal(s.sprites, true);
  assert.equal(s.n, 2500);
  const rows = trajectory.get(String(s.t));
  rows.forEach((row, i) => {
    assert.equal(row.id, s.ids[i]);
    for (let c = 0; c < 3; c++) assert.equal(s.positions[i * 3 + c], Math.fround(row.p[c]));
  });
  const legend = await large.evaluate(() => document.getElementById('legend').textContent);
  assert.match(legend, /disc: ugv/);
  assert.deepEqual(errors, []);
  assert.deepEqual(others, []);
  await large.close();
});

test('the canvas is not blank', async () => {
  const p = await pixels();
  assert.ok(p.differ > p.total * 0.5, `${p.differ} of ${p.total} pixels differ from a blank canvas`);
  assert.ok(p.notBackground > p.total * 0.01, `${p.notBackground} of ${p.total} pixels show something`);
  assert.ok(p.colours > 50, `${p.colours} distinct colours`);
  await page.screenshot({ path: path.join(work, 'replay.png') });
  assert.deepEqual(consoleErrors, []);
  assert.deepEqual(requests, []);
});
