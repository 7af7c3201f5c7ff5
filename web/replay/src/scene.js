// The 3D view: obstacles, agents (instanced, one mesh per kind), trails, communication links, the
// leaders' hulls, goals and the mission's areas, all moved to the replay time by setTime().
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { floorIndex } from './data.js';

THREE.Object3D.DEFAULT_UP.set(0, 0, 1); // the simulator's z is up

export const ROLE_COLORS = { target: '#d62728', leader: '#1f77b4', follower: '#2ca02c' };
const FAILED_COLOR = '#9a9a9a';
const BACKGROUND = '#f4f5f7';
const LINK_COLOR = '#6b7a8f';
const HULL_COLOR = '#1f77b4';
const OBSTACLE_COLOR = '#8d939b';

// Largest number of trail segments drawn (all agents together): long runs of many agents get
// shorter trails, never a slower page.
export const TRAIL_SEGMENTS = 100000;

// Body shapes by kind, in the order kinds first appear among the agents; targets are octahedra.
export const KIND_SHAPES = ['sphere', 'cube', 'cone', 'cylinder', 'tetrahedron', 'dodecahedron'];
// Above this many agents the bodies are point sprites of the body's size, one flat shape per kind
// (the same order), instead of instanced meshes: one vertex per agent instead of dozens, which
// is what keeps software WebGL playing (docs/replay.md has the numbers).
export const SPRITES_ABOVE = 2000;
export const SPRITE_SHAPES = ['disc', 'square', 'triangle', 'ring', 'inverted triangle', 'hexagon'];
const SPRITE_TARGET = 6; // diamond
const MIN_BODY_PIXELS = 6; // meshes: the smallest a body is drawn, in screen pixels across

const SPRITE_VERTEX = `
attribute vec3 bodyColor;
attribute float bodySize;
attribute float bodyShape;
uniform float pixelsPerMetre;
uniform float orthographic;
varying vec3 vColor;
varying float vShape;
void main() {
  vec4 mv = modelViewMatrix * vec4(position, 1.0);
  gl_Position = projectionMatrix * mv;
  // Perspective: the size shrinks with depth; orthographic: pixelsPerMetre is the screen scale.
  gl_PointSize = max(4.0, bodySize * pixelsPerMetre / (orthographic > 0.5 ? 1.0 : -mv.z));
  vColor = bodyColor;
  vShape = bodyShape;
}`;
const SPRITE_FRAGMENT = `
varying vec3 vColor;
varying float vShape;
void main() {
  vec2 p = gl_PointCoord * 2.0 - 1.0;
  p.y = -p.y;
  int s = int(vShape + 0.5);
  float r = length(p);
  bool inside;
  if (s == 0) inside = r <= 1.0;
  else if (s == 1) inside = max(abs(p.x), abs(p.y)) <= 0.85;
  else if (s == 2) inside = p.y >= -0.75 && p.y <= 0.95 - 1.9 * abs(p.x);
  else if (s == 3) inside = r <= 1.0 && r >= 0.55;
  else if (s == 4) inside = -p.y >= -0.75 && -p.y <= 0.95 - 1.9 * abs(p.x);
  else if (s == 5) inside = max(abs(p.x) * 0.866 + abs(p.y) * 0.5, abs(p.y)) <= 0.9;
  else inside = abs(p.x) + abs(p.y) <= 1.0;
  if (!inside) discard;
  gl_FragColor = vec4(vColor * (1.0 - 0.25 * r * r), 1.0);
}`;
function kindGeometry(shape) {
  switch (shape) {
    case 'cube': return new THREE.BoxGeometry(1.5, 1.5, 1.5);
    case 'cone': return new THREE.ConeGeometry(1, 2, 18).rotateX(Math.PI / 2);
    case 'cylinder': return new THREE.CylinderGeometry(1, 1, 1.4, 18).rotateX(Math.PI / 2);
    case 'tetrahedron': return new THREE.TetrahedronGeometry(1.4);
    case 'dodecahedron': return new THREE.DodecahedronGeometry(1.1);
    default: return new THREE.SphereGeometry(1, 20, 14);
  }
}

function niceStep(x) {
  const p = 10 ** Math.floor(Math.log10(x));
  const m = x / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

// Convex hull of points (x, y) by Andrew's monotone chain: indices into `xs`/`ys`, counter-
// clockwise, collinear points dropped.
function hull2d(ids, xs, ys) {
  const pts = ids.slice().sort((a, b) => xs[a] - xs[b] || ys[a] - ys[b]);
  if (pts.length < 3) return pts;
  const cross = (o, a, b) => (xs[a] - xs[o]) * (ys[b] - ys[o]) - (ys[a] - ys[o]) * (xs[b] - xs[o]);
  const lower = [];
  for (const p of pts) {
    while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], p) <= 0) lower.pop();
    lower.push(p);
  }
  const upper = [];
  for (let i = pts.length - 1; i >= 0; i--) {
    const p = pts[i];
    while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], p) <= 0) upper.pop();
    upper.push(p);
  }
  lower.pop();
  upper.pop();
  return lower.concat(upper);
}

function dynamicLines(maxVertices, material, withColors) {
  const geometry = new THREE.BufferGeometry();
  const position = new THREE.BufferAttribute(new Float32Array(Math.max(1, maxVertices) * 3), 3);
  position.setUsage(THREE.DynamicDrawUsage);
  geometry.setAttribute('position', position);
  if (withColors) {
    const color = new THREE.BufferAttribute(new Float32Array(Math.max(1, maxVertices) * 3), 3);
    color.setUsage(THREE.DynamicDrawUsage);
    geometry.setAttribute('color', color);
  }
  geometry.setDrawRange(0, 0);
  const lines = new THREE.LineSegments(geometry, material);
  lines.frustumCulled = false; // the geometry changes every frame
  return lines;
}

export class ReplayScene {
  constructor(canvas, data) {
    this.d = data;
    this.n = data.agents.count;
    this.frameT = data.frames.t;
    this.frames = this.frameT.length;
    this.position = data.frames.position;
    this.current = new Float32Array(this.n * 3);
    this.time = this.frameT[0];
    this.frame = 0;
    this.dirty = true;
    this.show = { trails: true, links: true, hull: true, obstacles: true, goals: true };
    this.trailSeconds = Infinity;
    this.sizeScale = 1;

    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: this.n <= 5000 });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(BACKGROUND);
    this.scene.add(new THREE.AmbientLight(0xffffff, 1.1));

    this.computeBounds();
    const light = new THREE.DirectionalLight(0xffffff, 2.2);
    light.position.set(0.4, -0.7, 1.0).multiplyScalar(this.size).add(this.center);
    light.target.position.copy(this.center);
    this.scene.add(light, light.target);

    this.buildGround();
    this.buildObstacles();
    this.buildAgents();
    this.buildTrails();
    this.buildLinks();
    this.buildHulls();
    this.buildGoals();

    // Perspective for the 3D views, orthographic for the top view (a map: equal scale
    // everywhere); each has its own orbit controls, only the one in use enabled.
    this.perspective = new THREE.PerspectiveCamera(45, 1, this.size / 2000, this.size * 40);
    this.orthographic = new THREE.OrthographicCamera(-1, 1, 1, -1, -this.size * 40, this.size * 40);
    this.perspectiveControls = new OrbitControls(this.perspective, canvas);
    this.orthographicControls = new OrbitControls(this.orthographic, canvas);
    for (const c of [this.perspectiveControls, this.orthographicControls]) {
      c.screenSpacePanning = true;
      c.addEventListener('change', () => { this.dirty = true; });
      c.addEventListener('start', () => { this.userMoved = true; });
    }
    this.camera = this.perspective;
    this.controls = this.perspectiveControls;
    this.orthographicControls.enabled = false;
    this.aspect = 1;
    this.userMoved = false;
    this.view('fit');
    this.raycaster = new THREE.Raycaster();
    this.setTime(this.time);
  }

  computeBounds() {
    const min = [Infinity, Infinity, Infinity];
    const max = [-Infinity, -Infinity, -Infinity];
    const p = this.position;
    for (let i = 0; i < p.length; i += 3) {
      for (let c = 0; c < 3; c++) {
        if (p[i + c] < min[c]) min[c] = p[i + c];
        if (p[i + c] > max[c]) max[c] = p[i + c];
      }
    }
    this.agentZ = [min[2], max[2]];
    for (const o of this.d.obstacles) {
      const r = o.shape === 'box' ? Math.hypot(o.half_extents[0], o.half_extents[1]) : o.radius;
      for (let c = 0; c < 2; c++) {
        min[c] = Math.min(min[c], o.center[c] - r);
        max[c] = Math.max(max[c], o.center[c] + r);
      }
    }
    const m = this.d.mission;
    if (m) {
      for (let c = 0; c < 2; c++) {
        min[c] = Math.min(min[c], m.area.min[c], m.safe_zone[c] - m.safe_radius);
        max[c] = Math.max(max[c], m.area.max[c], m.safe_zone[c] + m.safe_radius);
      }
    }
    for (const g of this.d.goals) {
      for (let c = 0; c < 3; c++) {
        min[c] = Math.min(min[c], g.position[c] - (c < 2 ? g.tolerance : 0));
        max[c] = Math.max(max[c], g.position[c] + (c < 2 ? g.tolerance : 0));
      }
    }
    this.min = new THREE.Vector3(...min);
    this.max = new THREE.Vector3(...max);
    this.center = this.min.clone().add(this.max).multiplyScalar(0.5);
    this.size = Math.max(1, this.max.clone().sub(this.min).length());
    this.medianRadius = 0.2;
    const radii = this.d.agents.radius.filter((r) => r > 0).sort((a, b) => a - b);
    if (radii.length) this.medianRadius = radii[radii.length >> 1];
  }

  buildGround() {
    const span = Math.max(this.max.x - this.min.x, this.max.y - this.min.y) * 1.2 + 2;
    const step = niceStep(span / 24);
    const cells = Math.ceil(span / step / 2) * 2;
    const grid = new THREE.GridHelper(cells * step, cells, '#c3c7cd', '#dfe2e6');
    grid.rotateX(Math.PI / 2);
    const cx = Math.round(this.center.x / step) * step;
    const cy = Math.round(this.center.y / step) * step;
    this.groundZ = this.agentZ[0] - 0.01;
    grid.position.set(cx, cy, this.groundZ);
    this.gridStep = step;
    this.scene.add(grid);
    const axes = new THREE.AxesHelper(step);
    axes.position.set(0, 0, this.groundZ + 0.005);
    this.scene.add(axes);
  }

  buildObstacles() {
    const obstacles = this.d.obstacles;
    this.obstacleCenter = this.d.frames.obstacle_center;
    this.currentObstacle = new Float32Array(obstacles.length * 3);
    obstacles.forEach((o, k) => this.currentObstacle.set(o.center, k * 3));
    const material = new THREE.MeshStandardMaterial({ color: OBSTACLE_COLOR, roughness: 0.85 });
    const top = this.agentZ[1] + Math.max(1.0, 5 * this.medianRadius);
    const fine = obstacles.length <= 200; // many obstacles: fewer facets each
    const geometries = {
      sphere: fine ? new THREE.SphereGeometry(1, 28, 18) : new THREE.SphereGeometry(1, 12, 8),
      cylinder: new THREE.CylinderGeometry(1, 1, 1, fine ? 32 : 12).rotateX(Math.PI / 2),
      box: new THREE.BoxGeometry(1, 1, 1),
    };
    this.obstacleMeshes = [];
    for (const shape of Object.keys(geometries)) {
      const members = [];
      obstacles.forEach((o, k) => { if (o.shape === shape) members.push(k); });
      if (!members.length) continue;
      const mesh = new THREE.InstancedMesh(geometries[shape], material, members.length);
      mesh.frustumCulled = false;
      mesh.userData = { members, shape };
      this.obstacleMeshes.push(mesh);
      this.scene.add(mesh);
    }
    // Fixed parts of each obstacle's pose: scale, rotation and, for unbounded cylinders, the
    // drawn height (from the ground to above the highest agent).
    this.obstaclePose = obstacles.map((o) => {
      const q = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 0, 1), o.yaw || 0);
      if (o.shape === 'sphere') return { q, s: new THREE.Vector3(o.radius, o.radius, o.radius) };
      if (o.shape === 'cylinder') {
        if (o.half_height > 0) return { q, s: new THREE.Vector3(o.radius, o.radius, 2 * o.half_height) };
        const bottom = this.groundZ;
        return { q, s: new THREE.Vector3(o.radius, o.radius, top - bottom), z: (top + bottom) / 2 };
      }
      const h = o.half_extents;
      return { q, s: new THREE.Vector3(2 * h[0], 2 * h[1], 2 * h[2]) };
    });
    this.placeObstacles();
  }

  placeObstacles() {
    const m = new THREE.Matrix4();
    const p = new THREE.Vector3();
    for (const mesh of this.obstacleMeshes) {
      mesh.userData.members.forEach((k, slot) => {
        const pose = this.obstaclePose[k];
        const c = this.currentObstacle;
        p.set(c[k * 3], c[k * 3 + 1], pose.z !== undefined ? pose.z : c[k * 3 + 2]);
        mesh.setMatrixAt(slot, m.compose(p, pose.q, pose.s));
      });
      mesh.instanceMatrix.needsUpdate = true;
    }
  }

  buildAgents() {
    const a = this.d.agents;
    const roles = this.d.roles;
    this.roleOf = (i) => roles[a.role[i]];
    // Kinds in the order they first appear among bodies get the shapes in KIND_SHAPES order.
    this.kindShape = new Map();
    for (let i = 0; i < this.n; i++) {
      if (this.roleOf(i) === 'target') continue;
      const k = a.kind[i];
      if (!this.kindShape.has(k)) this.kindShape.set(k, KIND_SHAPES[this.kindShape.size % KIND_SHAPES.length]);
    }
    this.targetSize = Math.max(0.12, 0.8 * this.medianRadius);
    this.failed = new Uint8Array(this.n);
    this.faultAt = new Float64Array(this.n).fill(Infinity);
    for (const f of this.d.faults) this.faultAt[f.agent] = Math.min(this.faultAt[f.agent], f.at);
    this.hasFaults = this.d.faults.length > 0;
    this.heading = new Float32Array(this.n); // rad about z: a unicycle's yaw, else its motion's
    this.yaw = this.d.frames.yaw || null;
    this.unicycle = a.unicycle || [];
    this.sprites = this.n > SPRITES_ABOVE;
    if (this.sprites) this.buildSprites();
    else this.buildMeshes();
    this.colorAgents();
    this.buildNoses();
    this.scaleAgents();
  }

  // What a kind (or 'target') looks like, for the legend.
  shapeName(kind) {
    if (kind === 'target') return this.sprites ? 'diamond' : 'octahedron';
    const shape = this.kindShape.get(kind);
    return this.sprites ? SPRITE_SHAPES[KIND_SHAPES.indexOf(shape)] : shape;
  }

  buildSprites() {
    const n = this.n;
    const geometry = new THREE.BufferGeometry();
    this.spritePosition = new THREE.BufferAttribute(this.current, 3).setUsage(THREE.DynamicDrawUsage);
    this.spriteColor = new THREE.BufferAttribute(new Float32Array(n * 3), 3);
    this.spriteSize = new THREE.BufferAttribute(new Float32Array(n), 1);
    const shape = new Float32Array(n);
    for (let i = 0; i < n; i++) {
      shape[i] = this.roleOf(i) === 'target' ? SPRITE_TARGET : KIND_SHAPES.indexOf(this.kindShape.get(this.d.agents.kind[i]));
    }
    geometry.setAttribute('position', this.spritePosition);
    geometry.setAttribute('bodyColor', this.spriteColor);
    geometry.setAttribute('bodySize', this.spriteSize);
    geometry.setAttribute('bodyShape', new THREE.BufferAttribute(shape, 1));
    this.spriteMaterial = new THREE.ShaderMaterial({
      uniforms: { pixelsPerMetre: { value: 1 }, orthographic: { value: 0 } }, vertexShader: SPRITE_VERTEX, fragmentShader: SPRITE_FRAGMENT,
    });
    const points = new THREE.Points(geometry, this.spriteMaterial);
    points.frustumCulled = false;
    this.agentMeshes = [points];
    this.scene.add(points);
  }

  buildMeshes() {
    const a = this.d.agents;
    const groups = new Map(); // 'target' or kind index -> agent indices
    for (let i = 0; i < this.n; i++) {
      const key = this.roleOf(i) === 'target' ? 'target' : a.kind[i];
      if (!groups.has(key)) groups.set(key, []);
      groups.get(key).push(i);
    }
    const material = new THREE.MeshLambertMaterial({ color: 0xffffff });
    this.agentMeshes = [];
    this.slotOf = new Int32Array(this.n); // agent -> instance slot in its mesh
    this.meshOf = new Array(this.n);
    for (const [key, members] of groups) {
      const geometry = key === 'target' ? new THREE.OctahedronGeometry(1)
        : kindGeometry(this.kindShape.get(key));
      const mesh = new THREE.InstancedMesh(geometry, material, members.length);
      mesh.frustumCulled = false;
      mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      mesh.userData = { members };
      members.forEach((i, slot) => { this.slotOf[i] = slot; this.meshOf[i] = mesh; });
      this.agentMeshes.push(mesh);
      this.scene.add(mesh);
    }
  }

  agentColor(i) {
    return this.failed[i] ? FAILED_COLOR : ROLE_COLORS[this.roleOf(i)] || '#444444';
  }

  colorAgents() {
    const c = new THREE.Color();
    if (this.sprites) {
      const col = this.spriteColor.array;
      for (let i = 0; i < this.n; i++) {
        c.set(this.agentColor(i));
        col[i * 3] = c.r; col[i * 3 + 1] = c.g; col[i * 3 + 2] = c.b;
      }
      this.spriteColor.needsUpdate = true;
      return;
    }
    for (let i = 0; i < this.n; i++) this.meshOf[i].setColorAt(this.slotOf[i], c.set(this.agentColor(i)));
    for (const mesh of this.agentMeshes) mesh.instanceColor.needsUpdate = true;
  }

  // Body size in metres: the radius (targets a fixed size) times the chosen enlargement, and
  // never under minPixels on screen, so small agents stay visible at any zoom.
  bodyRadius(i) {
    const r = this.d.agents.radius[i];
    return Math.max((r > 0 ? r : this.targetSize) * this.sizeScale, this.minBody || 0);
  }

  scaleAgents() {
    if (this.sprites) {
      const r = this.d.agents.radius;
      const size = this.spriteSize.array;
      for (let i = 0; i < this.n; i++) size[i] = 2 * (r[i] > 0 ? r[i] : this.targetSize) * this.sizeScale;
      this.spriteSize.needsUpdate = true;
      this.placeAgents();
      return;
    }
    this.placeAgents();
  }

  // Each agent's heading now: a unicycle's yaw (frames.yaw, interpolated), for the others the
  // direction they move in between the frames around t (kept while they stand still).
  updateHeadings(f, alpha) {
    const n = this.n;
    const p = this.position;
    for (let i = 0; i < n; i++) {
      if (this.yaw && this.unicycle[i]) {
        const a = this.yaw[f * n + i];
        const b = f + 1 < this.frames ? this.yaw[(f + 1) * n + i] : a;
        this.heading[i] = a + alpha * (b - a);
        continue;
      }
      const g = f + 1 < this.frames ? f : f - 1;
      if (g < 0) continue;
      const dx = p[((g + 1) * n + i) * 3] - p[(g * n + i) * 3];
      const dy = p[((g + 1) * n + i) * 3 + 1] - p[(g * n + i) * 3 + 1];
      if (Math.hypot(dx, dy) > 1e-6) this.heading[i] = Math.atan2(dy, dx);
    }
  }

  placeAgents() {
    if (this.sprites) {
      this.spritePosition.needsUpdate = true; // it is this.current itself
      return;
    }
    const p = this.current;
    for (let i = 0; i < this.n; i++) {
      const e = this.meshOf[i].instanceMatrix.array;
      const o = this.slotOf[i] * 16;
      const s = this.bodyRadius(i);
      const c = Math.cos(this.heading[i]) * s;
      const sn = Math.sin(this.heading[i]) * s;
      // Column-major: rotation about z by the heading, uniform scale, then the position.
      e[o] = c; e[o + 1] = sn; e[o + 2] = 0; e[o + 3] = 0;
      e[o + 4] = -sn; e[o + 5] = c; e[o + 6] = 0; e[o + 7] = 0;
      e[o + 8] = 0; e[o + 9] = 0; e[o + 10] = s; e[o + 11] = 0;
      e[o + 12] = p[i * 3]; e[o + 13] = p[i * 3 + 1]; e[o + 14] = p[i * 3 + 2]; e[o + 15] = 1;
    }
    for (const mesh of this.agentMeshes) mesh.instanceMatrix.needsUpdate = true;
    if (this.noses) this.updateNoses();
  }

  // A short line from each body along its heading, so the way an agent faces reads even for
  // round bodies.
  buildNoses() {
    if (this.sprites) return;
    this.noses = dynamicLines(this.n * 2, new THREE.LineBasicMaterial({ color: '#333333' }), false);
    this.scene.add(this.noses);
  }

  updateNoses() {
    const pos = this.noses.geometry.attributes.position.array;
    const p = this.current;
    let v = 0;
    for (let i = 0; i < this.n; i++) {
      if (this.roleOf(i) === 'target') continue;
      const s = 1.9 * this.bodyRadius(i);
      pos[v] = p[i * 3]; pos[v + 1] = p[i * 3 + 1]; pos[v + 2] = p[i * 3 + 2];
      pos[v + 3] = p[i * 3] + s * Math.cos(this.heading[i]);
      pos[v + 4] = p[i * 3 + 1] + s * Math.sin(this.heading[i]);
      pos[v + 5] = p[i * 3 + 2];
      v += 6;
    }
    this.noses.geometry.attributes.position.needsUpdate = true;
    this.noses.geometry.setDrawRange(0, v / 3);
  }

  buildTrails() {
    this.trailCap = Math.max(1, Math.min(this.frames, Math.floor(TRAIL_SEGMENTS / this.n)));
    const material = new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.75 });
    this.trails = dynamicLines(this.n * this.trailCap * 2, material, true);
    this.trailLayout = -1; // segments per agent the colours were written for
    this.scene.add(this.trails);
  }

  // How many frames back a trail reaches at most (the cap), in seconds of the run: for the notes.
  trailCapSeconds() {
    if (this.trailCap >= this.frames) return Infinity;
    const span = this.frameT[this.frames - 1] - this.frameT[0];
    return (span * (this.trailCap - 1)) / (this.frames - 1);
  }

  updateTrails(frame) {
    const n = this.n;
    const first = Math.max(frame - this.trailCap + 1, floorIndex(this.frameT, this.time - this.trailSeconds));
    const start = Math.min(first, frame);
    const segments = frame - start + 1; // frame to frame, then the last frame to now
    const pos = this.trails.geometry.attributes.position.array;
    const p = this.position;
    const cur = this.current;
    let v = 0;
    for (let i = 0; i < n; i++) {
      for (let f = start; f < frame; f++) {
        const a = (f * n + i) * 3;
        const b = a + n * 3;
        pos[v] = p[a]; pos[v + 1] = p[a + 1]; pos[v + 2] = p[a + 2];
        pos[v + 3] = p[b]; pos[v + 4] = p[b + 1]; pos[v + 5] = p[b + 2];
        v += 6;
      }
      const a = (frame * n + i) * 3;
      pos[v] = p[a]; pos[v + 1] = p[a + 1]; pos[v + 2] = p[a + 2];
      pos[v + 3] = cur[i * 3]; pos[v + 4] = cur[i * 3 + 1]; pos[v + 5] = cur[i * 3 + 2];
      v += 6;
    }
    if (segments !== this.trailLayout || this.colorsChanged) {
      const col = this.trails.geometry.attributes.color.array;
      const bg = new THREE.Color(BACKGROUND);
      const c = new THREE.Color();
      let w = 0;
      for (let i = 0; i < n; i++) {
        c.set(this.agentColor(i)).lerp(bg, 0.3);
        for (let s = 0; s < segments * 2; s++) {
          col[w] = c.r; col[w + 1] = c.g; col[w + 2] = c.b;
          w += 3;
        }
      }
      this.trails.geometry.attributes.color.needsUpdate = true;
      this.trailLayout = segments;
    }
    this.trails.geometry.attributes.position.needsUpdate = true;
    this.trails.geometry.setDrawRange(0, n * segments * 2);
  }

  buildLinks() {
    const links = this.d.links;
    // Per keyframe: the undirected pairs to draw and, for each, its directed edges (sender,
    // receiver), so a pair shows while either direction is up.
    this.linkSets = links.edges.map((edges) => {
      const pairs = new Map();
      for (let k = 0; k < edges.length; k += 2) {
        const s = edges[k];
        const r = edges[k + 1];
        const key = s < r ? s * this.n + r : r * this.n + s;
        if (!pairs.has(key)) pairs.set(key, []);
        pairs.get(key).push(s, r);
      }
      return [...pairs.values()];
    });
    let most = 0;
    for (const set of this.linkSets) most = Math.max(most, set.length);
    const material = new THREE.LineBasicMaterial({ color: LINK_COLOR, transparent: true, opacity: 0.45 });
    this.links = dynamicLines(most * 2, material, false);
    this.scene.add(this.links);
    this.outages = this.d.outages;
  }

  directedUp(sender, receiver) {
    if (this.failed[sender] || this.failed[receiver]) return false; // a failed agent neither talks nor listens
    for (const o of this.outages) {
      if (o.from === sender && o.to === receiver && this.time >= o.start && this.time < o.end) return false;
    }
    return true;
  }

  updateLinks(frame) {
    const key = floorIndex(this.d.links.frame, frame);
    this.linkKey = key;
    const set = this.linkSets[key] || [];
    const pos = this.links.geometry.attributes.position.array;
    const cur = this.current;
    const check = this.hasFaults || this.outages.length > 0;
    let v = 0;
    for (const dirs of set) {
      if (check) {
        let up = false;
        for (let k = 0; k < dirs.length && !up; k += 2) up = this.directedUp(dirs[k], dirs[k + 1]);
        if (!up) continue;
      }
      const a = dirs[0] * 3;
      const b = dirs[1] * 3;
      pos[v] = cur[a]; pos[v + 1] = cur[a + 1]; pos[v + 2] = cur[a + 2];
      pos[v + 3] = cur[b]; pos[v + 4] = cur[b + 1]; pos[v + 5] = cur[b + 2];
      v += 6;
    }
    this.links.geometry.attributes.position.needsUpdate = true;
    this.links.geometry.setDrawRange(0, v / 3);
  }

  buildHulls() {
    const a = this.d.agents;
    const laws = this.d.laws;
    const isContainment = (i) => laws[a.control[i]] === 'containment';
    // For each links keyframe: the distinct leader sets that reach a containment follower through
    // followers (what the containment metric (4) measures against; targets do not count).
    this.hullSets = this.d.links.edges.map((edges) => {
      const inbound = Array.from({ length: this.n }, () => []);
      for (let k = 0; k < edges.length; k += 2) inbound[edges[k + 1]].push(edges[k]);
      const seen = new Int32Array(this.n).fill(-1);
      const sets = new Map();
      for (let f = 0; f < this.n; f++) {
        if (!isContainment(f)) continue;
        const leaders = [];
        const queue = [f];
        seen[f] = f;
        for (let h = 0; h < queue.length; h++) {
          for (const j of inbound[queue[h]]) {
            if (seen[j] === f) continue;
            seen[j] = f;
            if (this.roleOf(j) === 'target') continue;
            if (isContainment(j)) queue.push(j);
            else leaders.push(j);
          }
        }
        if (!leaders.length) continue;
        leaders.sort((x, y) => x - y);
        sets.set(leaders.join(','), leaders);
      }
      return [...sets.values()];
    });
    let outline = 0;
    let fill = 0;
    for (const sets of this.hullSets) {
      let o = 0;
      let t = 0;
      for (const s of sets) { o += s.length * 2; t += Math.max(0, s.length - 2) * 3; }
      outline = Math.max(outline, o);
      fill = Math.max(fill, t);
    }
    this.hullLines = dynamicLines(outline, new THREE.LineBasicMaterial({ color: HULL_COLOR }), false);
    const geometry = new THREE.BufferGeometry();
    const position = new THREE.BufferAttribute(new Float32Array(Math.max(1, fill) * 3), 3);
    position.setUsage(THREE.DynamicDrawUsage);
    geometry.setAttribute('position', position);
    geometry.setDrawRange(0, 0);
    this.hullFill = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({
      color: HULL_COLOR, transparent: true, opacity: 0.1, side: THREE.DoubleSide, depthWrite: false,
    }));
    this.hullFill.frustumCulled = false;
    this.scene.add(this.hullLines, this.hullFill);
    this.hullX = new Float64Array(this.n);
    this.hullY = new Float64Array(this.n);
  }

  updateHulls() {
    const sets = this.hullSets[this.linkKey] || [];
    const cur = this.current;
    const xs = this.hullX;
    const ys = this.hullY;
    const line = this.hullLines.geometry.attributes.position.array;
    const fill = this.hullFill.geometry.attributes.position.array;
    let v = 0;
    let w = 0;
    const put = (arr, at, i) => { arr[at] = cur[i * 3]; arr[at + 1] = cur[i * 3 + 1]; arr[at + 2] = cur[i * 3 + 2]; };
    for (const leaders of sets) {
      const live = this.hasFaults ? leaders.filter((i) => !this.failed[i]) : leaders;
      for (const i of live) { xs[i] = cur[i * 3]; ys[i] = cur[i * 3 + 1]; }
      const h = hull2d(live, xs, ys);
      if (h.length < 2) continue;
      const closed = h.length > 2 ? h.length : 1;
      for (let k = 0; k < closed; k++) {
        put(line, v, h[k]);
        put(line, v + 3, h[(k + 1) % h.length]);
        v += 6;
      }
      for (let k = 1; k + 1 < h.length; k++) {
        put(fill, w, h[0]);
        put(fill, w + 3, h[k]);
        put(fill, w + 6, h[k + 1]);
        w += 9;
      }
    }
    this.hullLines.geometry.attributes.position.needsUpdate = true;
    this.hullLines.geometry.setDrawRange(0, v / 3);
    this.hullFill.geometry.attributes.position.needsUpdate = true;
    this.hullFill.geometry.setDrawRange(0, w / 3);
  }

  buildGoals() {
    const verts = [];
    const ring = (cx, cy, cz, r, segments = 48) => {
      for (let k = 0; k < segments; k++) {
        const a0 = (2 * Math.PI * k) / segments;
        const a1 = (2 * Math.PI * (k + 1)) / segments;
        verts.push(cx + r * Math.cos(a0), cy + r * Math.sin(a0), cz, cx + r * Math.cos(a1), cy + r * Math.sin(a1), cz);
      }
    };
    for (const g of this.d.goals) {
      const [x, y, z] = g.position;
      const r = Math.max(g.tolerance, this.medianRadius);
      ring(x, y, z, r);
      verts.push(x - r, y, z, x + r, y, z, x, y - r, z, x, y + r, z);
    }
    this.goals = new THREE.Group();
    if (verts.length) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(verts, 3));
      this.goals.add(new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: '#9467bd' })));
    }
    const m = this.d.mission;
    if (m) {
      const zone = [];
      verts.length = 0;
      ring(m.safe_zone[0], m.safe_zone[1], this.groundZ + 0.01, m.safe_radius, 96);
      zone.push(...verts);
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(zone, 3));
      this.goals.add(new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: '#2ca02c' })));
      const [x0, y0] = m.area.min;
      const [x1, y1] = m.area.max;
      const z = this.groundZ + 0.01;
      const rect = new THREE.BufferGeometry().setFromPoints(
        [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]].map(([x, y]) => new THREE.Vector3(x, y, z)));
      const area = new THREE.Line(rect, new THREE.LineDashedMaterial({
        color: '#7f7f7f', dashSize: this.gridStep / 2, gapSize: this.gridStep / 3,
      }));
      area.computeLineDistances();
      this.goals.add(area);
    }
    this.scene.add(this.goals);
  }

  // Moves everything to time t: positions interpolated linearly between the two frames around t
  // (exactly a frame's values at its own time).
  setTime(t) {
    const T = this.frameT;
    t = Math.min(Math.max(t, T[0]), T[this.frames - 1]);
    this.time = t;
    const f = floorIndex(T, t);
    this.frame = f;
    const n3 = this.n * 3;
    const p = this.position;
    const cur = this.current;
    const a = f * n3;
    let alpha = 0;
    if (f + 1 < this.frames && t > T[f]) {
      alpha = (t - T[f]) / (T[f + 1] - T[f]);
      const b = a + n3;
      for (let k = 0; k < n3; k++) cur[k] = p[a + k] + alpha * (p[b + k] - p[a + k]);
    } else {
      cur.set(p.subarray(a, a + n3));
    }
    if (!this.sprites) this.updateHeadings(f, alpha);
    if (this.obstacleCenter) {
      const o3 = this.d.obstacles.length * 3;
      const c = this.obstacleCenter;
      const oa = f * o3;
      if (f + 1 < this.frames && t > T[f]) {
        const alpha = (t - T[f]) / (T[f + 1] - T[f]);
        for (let k = 0; k < o3; k++) this.currentObstacle[k] = c[oa + k] + alpha * (c[oa + o3 + k] - c[oa + k]);
      } else {
        this.currentObstacle.set(c.subarray(oa, oa + o3));
      }
      this.placeObstacles();
    }
    this.colorsChanged = false;
    if (this.hasFaults) {
      for (const fault of this.d.faults) {
        const failed = t >= this.faultAt[fault.agent] ? 1 : 0;
        if (failed !== this.failed[fault.agent]) { this.failed[fault.agent] = failed; this.colorsChanged = true; }
      }
      if (this.colorsChanged) this.colorAgents();
    }
    this.placeAgents();
    this.trails.visible = this.show.trails;
    if (this.show.trails) this.updateTrails(f);
    this.links.visible = this.show.links;
    this.linkKey = floorIndex(this.d.links.frame, f);
    if (this.show.links) this.updateLinks(f);
    this.hullLines.visible = this.hullFill.visible = this.show.hull;
    if (this.show.hull) this.updateHulls();
    for (const mesh of this.obstacleMeshes) mesh.visible = this.show.obstacles;
    this.goals.visible = this.show.goals;
    this.dirty = true;
  }

  setSizeScale(s) {
    this.sizeScale = s;
    this.scaleAgents();
    this.dirty = true;
  }

  // The eight corners of everything drawn (agents over the whole run, obstacles, zones).
  corners() {
    const out = [];
    for (const x of [this.min.x, this.max.x]) {
      for (const y of [this.min.y, this.max.y]) {
        for (const z of [this.min.z, this.max.z]) out.push(new THREE.Vector3(x, y, z));
      }
    }
    return out;
  }

  // Fit: the camera looks at the scene's centre from `dir`, as close as it can while every
  // corner of the scene's box stays inside the view (10 % margin), for the canvas' aspect.
  view(which) {
    this.viewName = which;
    const c = this.center;
    if (which === 'top') {
      this.useCamera(this.orthographic, this.orthographicControls);
      const cam = this.orthographic;
      const w = (this.max.x - this.min.x) * 1.1 + 1e-3;
      const h = (this.max.y - this.min.y) * 1.1 + 1e-3;
      const halfH = Math.max(h, w / this.aspect) / 2;
      cam.left = -halfH * this.aspect; cam.right = halfH * this.aspect;
      cam.top = halfH; cam.bottom = -halfH;
      cam.zoom = 1;
      cam.position.set(c.x, c.y, this.max.z + this.size);
      cam.up.set(0, 1, 0);
      cam.updateProjectionMatrix();
      this.controls.target.set(c.x, c.y, c.z);
      this.controls.update();
      this.dirty = true;
      return;
    }
    this.useCamera(this.perspective, this.perspectiveControls);
    const cam = this.perspective;
    cam.up.set(0, 0, 1);
    const dir = which === 'side' ? new THREE.Vector3(0, -1, 0.08) : new THREE.Vector3(-0.25, -0.85, 0.75);
    dir.normalize();
    // Distance so that each corner's offset from the centre, seen along dir, fits the half
    // angles of the view (vertical and horizontal).
    const forward = dir.clone().negate();
    const right = new THREE.Vector3().crossVectors(forward, cam.up).normalize();
    const up = new THREE.Vector3().crossVectors(right, forward);
    const tanV = Math.tan(THREE.MathUtils.degToRad(cam.fov) / 2) / 1.1;
    const tanH = tanV * this.aspect;
    let distance = 1e-3;
    for (const p of this.corners()) {
      const d = p.clone().sub(c);
      const along = d.dot(forward); // towards the far side: more distance to spare
      distance = Math.max(distance, Math.abs(d.dot(right)) / tanH - along, Math.abs(d.dot(up)) / tanV - along);
    }
    cam.position.copy(c).addScaledVector(dir, distance);
    cam.near = Math.max(distance / 1000, this.size / 5000);
    cam.far = distance + this.size * 40;
    cam.updateProjectionMatrix();
    this.controls.target.copy(c);
    this.controls.update();
    this.dirty = true;
  }

  useCamera(camera, controls) {
    this.camera = camera;
    this.controls.enabled = false;
    this.controls = controls;
    controls.enabled = true;
  }

  // Normalised device coordinates of a point (x, y, z) in the current view: inside the
  // picture when x and y lie in [-1, 1] (for the tests).
  ndc(x, y, z) {
    const v = new THREE.Vector3(x, y, z).project(this.camera);
    return [v.x, v.y, v.z];
  }

  resize() {
    const canvas = this.renderer.domElement;
    const w = Math.max(1, canvas.clientWidth);
    const h = Math.max(1, canvas.clientHeight);
    this.renderer.setSize(w, h, false);
    this.aspect = w / h;
    this.perspective.aspect = this.aspect;
    this.perspective.updateProjectionMatrix();
    const o = this.orthographic;
    const halfH = (o.top - o.bottom) / 2;
    o.left = -halfH * this.aspect; o.right = halfH * this.aspect;
    o.updateProjectionMatrix();
    if (!this.userMoved) this.view(this.viewName); // until the user moves it: the whole scene
    this.dirty = true;
  }

  // Metres per screen pixel at the orbit target (for the minimum body size and the sprites).
  metresPerPixel() {
    const h = Math.max(1, this.renderer.domElement.clientHeight);
    if (this.camera.isOrthographicCamera) {
      const o = this.camera;
      return (o.top - o.bottom) / o.zoom / h;
    }
    const d = this.camera.position.distanceTo(this.controls.target);
    return (2 * d * Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2)) / h;
  }

  render() {
    const h = this.renderer.getDrawingBufferSize(new THREE.Vector2()).y;
    if (this.sprites) {
      const u = this.spriteMaterial.uniforms;
      const ortho = this.camera.isOrthographicCamera;
      u.orthographic.value = ortho ? 1 : 0;
      u.pixelsPerMetre.value = ortho
        ? h * this.camera.zoom / (this.camera.top - this.camera.bottom)
        : h / (2 * Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2));
    } else {
      // Bodies never shrink below MIN_BODY_PIXELS across at the orbit target, however far the
      // view is zoomed out.
      const minBody = (MIN_BODY_PIXELS / 2) * this.metresPerPixel();
      if (Math.abs(minBody - (this.minBody || 0)) > 1e-3 * minBody) {
        this.minBody = minBody;
        this.placeAgents();
      }
    }
    this.renderer.render(this.scene, this.camera);
    if (this.onRender) this.onRender();
    this.dirty = false;
  }

  // The agent under the canvas point (x, y) in CSS pixels, or -1.
  pick(x, y) {
    const canvas = this.renderer.domElement;
    const ndc = new THREE.Vector2((x / canvas.clientWidth) * 2 - 1, -(y / canvas.clientHeight) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    if (this.sprites) {
      const points = this.agentMeshes[0];
      points.geometry.boundingSphere = null; // the agents moved
      this.raycaster.params.Points.threshold = Math.max(this.medianRadius * this.sizeScale, this.size / 2000);
      const hit = this.raycaster.intersectObject(points, false)[0];
      return hit ? hit.index : -1;
    }
    for (const mesh of this.agentMeshes) mesh.boundingSphere = null; // instances moved
    const hit = this.raycaster.intersectObjects(this.agentMeshes, false)[0];
    return hit && hit.instanceId !== undefined ? hit.object.userData.members[hit.instanceId] : -1;
  }
}
