// The replay page: reads the embedded run, builds the scene and the charts, and runs the clock
// (play/pause, speed, time slider). window.__replay is the page's state for tests and the
// console; window.__replayReady turns true once the first frame is drawn.
import { readData, floorIndex } from './data.js';
import { ReplayScene, ROLE_COLORS, TRAIL_SEGMENTS } from './scene.js';
import { Charts } from './charts.js';

const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4, 8, 16, 32, 64];
const TRAILS = [['2 s', 2], ['5 s', 5], ['10 s', 10], ['30 s', 30], ['all', Infinity]];
const SIZES = [['true size', 1], ['×2', 2], ['×5', 5], ['×10', 10], ['×25', 25]];

const $ = (id) => document.getElementById(id);

function fmt(x, digits = 3) {
  if (x === null || x === undefined) return 'n/a';
  return Number(x.toPrecision(digits)).toString();
}

function element(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'style') e.style.cssText = v;
    else if (k in e) e[k] = v;
    else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}

function select(options, value, onChange) {
  const s = element('select');
  options.forEach(([label, v], k) => s.append(element('option', { value: String(k), textContent: label, selected: v === value })));
  s.addEventListener('change', () => onChange(options[Number(s.value)][1]));
  return s;
}

function legend(data, scene) {
  const box = $('legend');
  const roles = new Set(data.agents.role.map((r) => data.roles[r]));
  for (const role of ['target', 'leader', 'follower']) {
    if (!roles.has(role)) continue;
    box.append(element('span', { className: 'key' },
      element('span', { className: 'swatch', style: `background:${ROLE_COLORS[role]}` }),
      role === 'target' ? `virtual target (${scene.shapeName('target')})` : role));
  }
  if (data.faults.length) {
    box.append(element('span', { className: 'key' }, element('span', { className: 'swatch', style: 'background:#9a9a9a' }), 'failed'));
  }
  for (const kind of scene.kindShape.keys()) {
    const name = data.kinds[kind] || 'no kind';
    box.append(element('span', { className: 'key' }, `${scene.shapeName(kind)}: ${name}`));
  }
  box.append(element('span', { className: 'key' }, element('span', { className: 'swatch line', style: 'background:#6b7a8f' }), 'link'));
  if (!scene.sprites) box.append(element('span', { className: 'key' }, element('span', { className: 'swatch line', style: 'background:#333' }), 'heading'));
  box.append(element('span', { className: 'key' }, element('span', { className: 'swatch line', style: 'background:#1f77b4' }), 'leaders\u2019 hull'));
}

// Agent ids over the scene, one label per agent (up to MAX_ID_LABELS agents), laid out after
// every render: in agent order, a label that would overlap one already shown, or lies outside
// the picture, is hidden instead, so crowded agents never merge into a blob of text.
const MAX_ID_LABELS = 400;
class IdLabels {
  constructor(box, data, scene) {
    this.box = box;
    this.scene = scene;
    this.show = data.agents.count <= MAX_ID_LABELS;
    this.enabled = this.show;
    this.els = [];
    if (!this.show) return;
    for (let i = 0; i < data.agents.count; i++) {
      const e = element('span', { className: 'id-label', textContent: data.agents.id[i] });
      e.style.color = ROLE_COLORS[data.roles[data.agents.role[i]]] || '#333';
      box.append(e);
      this.els.push(e);
    }
    this.width = this.els.map((e) => e.offsetWidth + 2); // measured once, while all are shown
    this.shown = 0;
  }

  update() {
    if (!this.show) return;
    const w = this.box.clientWidth;
    const h = this.box.clientHeight;
    const placed = [];
    const p = this.scene.current;
    const mpp = this.scene.metresPerPixel();
    this.shown = 0;
    this.els.forEach((e, i) => {
      if (!this.enabled) { e.hidden = true; return; }
      const [x, y, z] = this.scene.ndc(p[i * 3], p[i * 3 + 1], p[i * 3 + 2]);
      // Beside the body, past its radius on screen (at the orbit target's depth).
      const r = this.scene.sprites ? 3 : Math.min(40, this.scene.bodyRadius(i) / mpp);
      const px = ((x + 1) / 2) * w + r + 3;
      const py = ((1 - y) / 2) * h - 7;
      const bw = this.width[i];
      const bh = 13;
      const off = z > 1 || px < 0 || py < 0 || px + bw > w || py + bh > h;
      const hit = off || placed.some(([a, b, aw]) => px < a + aw && a < px + bw && py < b + bh && b < py + bh);
      e.hidden = hit;
      if (hit) return;
      placed.push([px, py, bw]);
      e.style.transform = `translate(${px.toFixed(1)}px, ${py.toFixed(1)}px)`;
      this.shown++;
    });
  }
}

// The time asked for by the page's address, e.g. replay.html#t=65 (s), or null.
function hashTime() {
  const m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash);
  const t = m ? Number(m[1]) : NaN;
  return Number.isFinite(t) ? t : null;
}

function main() {
  const t0 = performance.now();
  const data = readData($('cohort-replay-data'));
  const decodeMs = performance.now() - t0;
  const s = data.scenario;
  document.title = `${s.name} \u2014 cohort replay`;
  $('title').textContent = s.name;
  $('subtitle').textContent = s.description || '';

  const scene = new ReplayScene($('scene'), data);
  const ids = new IdLabels($('labels'), data, scene);
  scene.onRender = () => ids.update();
  const T = data.frames.t;
  const tEnd = T[T.length - 1];
  const state = { playing: false, speed: 1 };
  legend(data, scene);

  // Toggles and view options.
  const toggles = $('toggles');
  for (const [key, label] of [['trails', 'trails'], ['links', 'links'], ['hull', 'hull'], ['obstacles', 'obstacles'], ['goals', 'goals / zones']]) {
    if (key === 'obstacles' && !data.obstacles.length) continue;
    if (key === 'goals' && !data.goals.length && !data.mission) continue;
    const box = element('input', { type: 'checkbox', checked: scene.show[key] });
    box.addEventListener('change', () => { scene.show[key] = box.checked; scene.setTime(scene.time); });
    toggles.append(element('label', {}, box, ` ${label}`));
  }
  if (ids.show) {
    const box = element('input', { type: 'checkbox', checked: ids.enabled });
    box.addEventListener('change', () => { ids.enabled = box.checked; scene.dirty = true; });
    toggles.append(element('label', { title: 'agent ids (a label that would overlap another is left out)' }, box, ' ids'));
  }
  const trailDefault = scene.trailCap >= scene.frames ? Infinity : 10;
  scene.trailSeconds = trailDefault;
  toggles.append(element('label', {}, 'trail ', select(TRAILS, trailDefault, (v) => {
    scene.trailSeconds = v;
    scene.setTime(scene.time);
  })));
  // Tiny bodies in a large field are sub-pixel: start larger than true size there.
  const fieldPerBody = scene.size / (scene.medianRadius || 0.2);
  // (Sprites are never drawn smaller than a few pixels anyway.)
  const sizeDefault = scene.sprites ? 1 : SIZES.reduce((best, [, v]) => (fieldPerBody / v >= 400 ? v : best), 1);
  scene.setSizeScale(sizeDefault);
  toggles.append(element('label', {}, 'bodies ', select(SIZES, sizeDefault, (v) => scene.setSizeScale(v))));

  // Clock.
  const slider = $('slider');
  slider.max = String(T.length - 1);
  const speed = $('speed');
  const span = tEnd - T[0];
  const speedDefault = SPEEDS.find((v) => v >= 1 && span / v <= 40) ?? SPEEDS[SPEEDS.length - 1];
  SPEEDS.forEach((v) => speed.append(element('option', { value: String(v), textContent: `${v}×`, selected: v === speedDefault })));
  state.speed = speedDefault;
  speed.addEventListener('change', () => { state.speed = Number(speed.value); });
  const play = $('play');
  const clock = $('clock');

  const charts = new Charts($('charts'), data, (t) => setTime(t));
  const setPlaying = (on) => {
    state.playing = on;
    play.textContent = on ? '❚❚ Pause' : '▶ Play';
  };
  function setTime(t, fromSlider = false) {
    scene.setTime(t);
    if (!fromSlider) slider.value = String(scene.frame);
    clock.value = `t = ${scene.time.toFixed(2)} s / ${fmt(tEnd, 4)} s`;
    charts.setTime(scene.time);
  }
  slider.addEventListener('input', () => { setPlaying(false); setTime(T[Number(slider.value)], true); });
  play.addEventListener('click', () => {
    if (!state.playing && scene.time >= tEnd) setTime(T[0]);
    setPlaying(!state.playing);
  });
  document.addEventListener('keydown', (e) => {
    // Controls keep their own keys (space presses a focused button, arrows move the slider).
    const t = e.target;
    if (t instanceof HTMLSelectElement || t instanceof HTMLInputElement || t instanceof HTMLButtonElement) return;
    if (e.key === ' ') { e.preventDefault(); play.click(); }
    if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      setPlaying(false);
      const f = Math.min(Math.max(scene.frame + (e.key === 'ArrowRight' ? 1 : (scene.time > T[scene.frame] ? 0 : -1)), 0), T.length - 1);
      setTime(T[f]);
    }
  });
  $('view-fit').addEventListener('click', () => scene.view('fit'));
  $('view-top').addEventListener('click', () => scene.view('top'));
  $('view-side').addEventListener('click', () => scene.view('side'));

  // Notes: what the page holds of the run.
  const fr = data.frames;
  const notes = [
    `${data.agents.count} agents, ${data.obstacles.length} obstacles, ${fmt(data.run.sim_time, 4)} s simulated in ${data.run.steps} steps of ${s.dt} s.`,
    `Scene: ${T.length} frames, every ${fr.stride === 1 ? '' : `${fr.stride}th `}row group of trajectory.csv` +
      `${fr.stride === 1 ? '' : ` (of ${fr.trajectory_frames})`}, linearly interpolated between frames.`,
  ];
  if (scene.trailCap < scene.frames) notes.push(`Trails capped at ${scene.trailCap} frames (${fmt(scene.trailCapSeconds(), 3)} s; ${TRAIL_SEGMENTS} segments in all).`);
  if (data.links.stride > 1) notes.push(`Links sampled every ${data.links.stride} frames.`);
  if (data.metrics.stride > 1) notes.push(`Curves: every ${data.metrics.stride}th row of metrics.csv.`);
  const sum = data.summary;
  const containment = sum.containment_followers > 0
    ? `, ${sum.containment_inside}/${sum.containment_followers} followers inside their hull` : '';
  notes.push(`Final formation error ${fmt(sum.formation_final_error)} m${containment}; ` +
    `min margins obstacle ${fmt(sum.min_obstacle_margin)} m, agent ${fmt(sum.min_agent_margin)} m; ${sum.collisions} collisions.`);
  $('notes').textContent = notes.join(' ');

  // Hover: which agent is under the pointer.
  const canvas = $('scene');
  const tooltip = $('tooltip');
  let hover = null;
  let dragging = false;
  canvas.addEventListener('pointerdown', () => { dragging = true; tooltip.hidden = true; });
  window.addEventListener('pointerup', () => { dragging = false; });
  canvas.addEventListener('pointermove', (e) => { if (!dragging) hover = [e.offsetX, e.offsetY]; });
  canvas.addEventListener('pointerleave', () => { hover = null; tooltip.hidden = true; });
  function showHover() {
    const [x, y] = hover;
    hover = null;
    const i = scene.pick(x, y);
    if (i < 0) { tooltip.hidden = true; return; }
    const a = data.agents;
    const p = scene.current;
    tooltip.textContent = `${a.id[i]}  ${data.roles[a.role[i]]}${a.kind[i] ? ` (${data.kinds[a.kind[i]]})` : ''}\n` +
      `(${fmt(p[i * 3], 4)}, ${fmt(p[i * 3 + 1], 4)}, ${fmt(p[i * 3 + 2], 4)}) m${scene.failed[i] ? '\nfailed' : ''}`;
    tooltip.style.left = `${x + 14}px`;
    tooltip.style.top = `${y + 10}px`;
    tooltip.hidden = false;
  }

  const resize = () => { scene.resize(); charts.resize($('charts').clientWidth); };
  window.addEventListener('resize', resize);
  resize();
  // Open at the address' time (replay.html#t=65), else at the start; follow later changes.
  const start = hashTime();
  setTime(start === null ? T[0] : start);
  window.addEventListener('hashchange', () => {
    const t = hashTime();
    if (t !== null) { setPlaying(false); setTime(t); }
  });

  let last = performance.now();
  function tick(now) {
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    if (state.playing) {
      const t = Math.min(scene.time + dt * state.speed, tEnd);
      setTime(t);
      if (t >= tEnd) setPlaying(false);
    }
    if (hover) showHover();
    if (scene.dirty) scene.render();
    requestAnimationFrame(tick);
  }

  window.__replay = {
    data,
    get time() { return scene.time; },
    get frame() { return scene.frame; },
    get playing() { return state.playing; },
    setTime: (t) => { setPlaying(false); setTime(t); scene.render(); },
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    positions: () => Float32Array.from(scene.current),
    obstacleCenters: () => Float32Array.from(scene.currentObstacle),
    linkCount: () => scene.links.geometry.drawRange.count / 2,
    hullCount: () => (scene.hullSets[scene.linkKey] || []).length,
    charts: () => charts.plots.map((p) => p.columns),
    chartInfo: () => charts.plots.map((p) => ({ title: p.titleText, labels: p.series.slice(1).map((x) => x.label), log: p.log })),
    setLog: (on) => charts.setLog(on),
    ndc: (x, y, z) => scene.ndc(x, y, z),
    view: (which) => scene.view(which),
    camera: () => ({ orthographic: !!scene.camera.isOrthographicCamera, metresPerPixel: scene.metresPerPixel() }),
    idLabels: () => ids.shown,
    render: () => scene.render(),
    canvas,
    scene, // the ReplayScene, for the console
    timing: { decodeMs, buildMs: 0, readyMs: 0 },
  };
  scene.render();
  window.__replay.timing.buildMs = performance.now() - t0;
  window.__replay.timing.readyMs = performance.now();
  window.__replayReady = true;
  requestAnimationFrame(tick);
}

try {
  main();
} catch (e) {
  const box = $('error');
  box.textContent = `The replay could not be shown:\n${e.message}`;
  box.hidden = false;
  console.error(e);
}
