// Reads the run the C++ side embedded (src/io/replay.cpp; the format is docs/replay.md's) and
// decodes its binary arrays: base64 of little-endian float32 (positions, yaw) and uint32 (links).

export const FORMAT = 'cohort-replay/1';

function bytes(base64) {
  const text = atob(base64);
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
  return out;
}

function float32(base64, length, what) {
  const b = bytes(base64);
  if (b.length !== length * 4) throw new Error(`${what}: ${b.length} bytes, expected ${length * 4}`);
  return new Float32Array(b.buffer);
}

function uint32(base64, what) {
  const b = bytes(base64);
  if (b.length % 8 !== 0) throw new Error(`${what}: ${b.length} bytes is not a list of pairs`);
  return new Uint32Array(b.buffer);
}

export function readData(element) {
  let d;
  try {
    d = JSON.parse(element.textContent);
  } catch (e) {
    throw new Error(`this page holds no run data (${e.message}); cohort run writes replay.html with it`);
  }
  if (d.format !== FORMAT) throw new Error(`replay data format ${d.format}, this page reads ${FORMAT}`);
  const n = d.agents.count;
  const f = d.frames.t.length;
  d.frames.position = float32(d.frames.position, f * n * 3, 'frames.position');
  if (d.frames.yaw != null) d.frames.yaw = float32(d.frames.yaw, f * n, 'frames.yaw');
  if (d.frames.obstacle_center != null) {
    d.frames.obstacle_center = float32(d.frames.obstacle_center, f * d.obstacles.length * 3,
      'frames.obstacle_center');
  }
  d.links.edges = d.links.edges.map((e, k) => uint32(e, `links.edges[${k}]`));
  return d;
}

// Index of the last entry of the ascending `values` that is <= x (0 when x is before them all).
export function floorIndex(values, x) {
  let lo = 0;
  let hi = values.length - 1;
  if (hi < 0 || x <= values[0]) return 0;
  if (x >= values[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (values[mid] <= x) lo = mid;
    else hi = mid;
  }
  return lo;
}
