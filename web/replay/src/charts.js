// The error curves of metrics.csv beside the scene (uPlot), each with a cursor line at the replay
// time and the run's events (faults, mission phases) marked; a click on a chart seeks there.
import uPlot from 'uplot';
import { floorIndex } from './data.js';

// Charts and their metrics.csv columns; a chart whose columns are all empty is left out.
export const CHARTS = [
  {
    title: 'Tracking errors', unit: 'm',
    series: [
      ['formation_error', 'formation (2)-(3)', '#1f77b4'],
      ['containment_error', 'containment (4)', '#ff7f0e'],
    ],
  },
  {
    title: 'Safety margins (5), (6)', unit: 'm', zero: true,
    series: [
      ['min_obstacle_margin', 'obstacle (5)', '#8c564b'],
      ['min_agent_margin', 'agent (6)', '#e377c2'],
    ],
  },
  {
    title: 'Distributed errors', unit: 'm',
    series: [
      ['xi_norm', '|ξ| (7)/(15)', '#17becf'],
      ['zeta_norm', '|ζ| (13)/(16)', '#bcbd22'],
    ],
  },
  {
    title: 'Formation scaling factor', unit: '', onlyIfVaries: true,
    series: [['scale', 'smallest factor (10)-(11)', '#9467bd']],
  },
  {
    title: 'Followers inside their leaders\u2019 hull', unit: '', onlyIfFollowers: true,
    series: [['followers_inside', 'inside', '#2ca02c']],
  },
];

function hasValues(column) {
  return Array.isArray(column) && column.some((v) => v !== null);
}

function varies(column) {
  const first = column.find((v) => v !== null);
  return column.some((v) => v !== null && v !== first);
}

export class Charts {
  constructor(container, data, onSeek) {
    this.metrics = data.metrics.columns;
    this.t = this.metrics.t;
    this.events = data.events;
    this.onSeek = onSeek;
    this.plots = [];
    const width = Math.max(200, container.clientWidth - 4);
    const followers = data.summary.containment_followers > 0;
    for (const def of CHARTS) {
      const cols = def.series.filter(([key]) => hasValues(this.metrics[key]));
      if (!cols.length) continue;
      if (def.onlyIfVaries && !cols.some(([key]) => varies(this.metrics[key]))) continue;
      if (def.onlyIfFollowers && !followers) continue;
      const box = document.createElement('div');
      box.className = 'chart';
      const title = document.createElement('h2');
      title.textContent = def.unit ? `${def.title}, ${def.unit}` : def.title;
      box.append(title);
      container.append(box);
      const opts = {
        width,
        height: 150,
        cursor: { drag: { x: true, y: false } },
        scales: { x: { time: false } },
        axes: [
          { label: 't, s', labelSize: 18, size: 32 },
          { size: 56 },
        ],
        series: [{ label: 't' }, ...cols.map(([, label, stroke]) => ({ label, stroke, width: 1.5 }))],
        hooks: { draw: [(u) => this.drawMarks(u, def.zero)] },
      };
      const plot = new uPlot(opts, [this.t, ...cols.map(([key]) => this.metrics[key])], box);
      plot.columns = cols.map(([key]) => key);
      const line = document.createElement('div');
      line.className = 'cursor-line';
      plot.over.append(line);
      plot.cursorLine = line;
      plot.hovered = false;
      plot.over.addEventListener('mouseenter', () => { plot.hovered = true; });
      plot.over.addEventListener('mouseleave', () => { plot.hovered = false; this.setTime(this.time ?? this.t[0], true); });
      let down = null;
      plot.over.addEventListener('mousedown', (e) => { down = [e.clientX, e.clientY]; });
      plot.over.addEventListener('mouseup', (e) => {
        if (down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) < 4) {
          this.onSeek(plot.posToVal(e.offsetX, 'x'));
        }
        down = null;
      });
      this.plots.push(plot);
    }
  }

  // Zero line of the safety margins and the event markers.
  drawMarks(u, zero) {
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    if (zero) {
      const y = u.valToPos(0, 'y', true);
      ctx.strokeStyle = '#d62728';
      ctx.lineWidth = 1;
      ctx.setLineDash([4, 3]);
      ctx.beginPath();
      ctx.moveTo(left, y);
      ctx.lineTo(left + width, y);
      ctx.stroke();
    }
    ctx.font = `${10 * (window.devicePixelRatio || 1)}px sans-serif`;
    ctx.textAlign = 'left'; // uPlot leaves its axes' alignment on the context
    ctx.textBaseline = 'alphabetic';
    ctx.fillStyle = '#555';
    ctx.strokeStyle = '#999';
    ctx.setLineDash([2, 3]);
    for (const e of this.events) {
      const x = u.valToPos(e.t, 'x', true);
      if (x < left || x > left + width) continue;
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, top + height);
      ctx.stroke();
      ctx.fillText(e.label, x + 3, top + 10 * (window.devicePixelRatio || 1));
    }
    ctx.restore();
  }

  setTime(t, force = false) {
    this.time = t;
    const idx = floorIndex(this.t, t);
    for (const plot of this.plots) {
      const x = plot.valToPos(t, 'x');
      const inside = x >= 0 && x <= plot.over.clientWidth;
      plot.cursorLine.style.display = inside ? '' : 'none';
      plot.cursorLine.style.left = `${x}px`;
      if (!plot.hovered && (force || plot.legendIdx !== idx)) {
        plot.setLegend({ idx });
        plot.legendIdx = idx;
      }
    }
  }

  resize(width) {
    for (const plot of this.plots) plot.setSize({ width: Math.max(200, width - 4), height: 150 });
    if (this.time !== undefined) this.setTime(this.time, true);
  }
}
