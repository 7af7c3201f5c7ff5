// The error curves of metrics.csv beside the scene (uPlot), each with a cursor line at the replay
// time and the run's events (faults, mission phases) marked; a click on a chart seeks there.
import uPlot from 'uplot';
import { floorIndex } from './data.js';

// Charts and their metrics.csv columns; a chart whose columns are all empty is left out. Titles
// and series say what is measured in words; the report's equation numbers are only a hint.
// `log`: the chart offers a logarithmic y axis (errors that fall by decades).
export const CHARTS = [
  {
    title: 'Tracking errors: group norms over the agents', unit: 'm', log: true,
    series: [
      ['formation_error', 'formation: distance from slot, √Σ|pᵢ−pₖ−hᵢ|² (eq. 2–3)', '#1f77b4'],
      ['containment_error', 'containment: followers\u2019 distance to leaders\u2019 hull (eq. 4)', '#ff7f0e'],
    ],
  },
  {
    title: 'Safety margins: smallest clearance, below 0 too close', unit: 'm', zero: true,
    series: [
      ['min_obstacle_margin', 'agent–obstacle, |pᵢ−pₒ|−rᵢ−rₒ−d_safe (eq. 5)', '#8c564b'],
      ['min_agent_margin', 'agent–agent, |pᵢ−pⱼ|−rᵢ−rⱼ−2d_safe (eq. 6)', '#e377c2'],
    ],
  },
  {
    title: 'Distributed errors: what each agent sees of its neighbours', unit: 'm', log: true,
    series: [
      ['xi_norm', 'formation |ξ| (eq. 7 / 15)', '#17becf'],
      ['zeta_norm', 'containment |ζ| (eq. 13 / 16)', '#bcbd22'],
    ],
  },
  {
    title: 'Formation scaling factor (1 = full size)', unit: '', onlyIfVaries: true,
    series: [['scale', 'smallest factor in use (eq. 10–11)', '#9467bd']],
  },
  {
    title: 'Followers inside their leaders\u2019 hull', unit: 'count', onlyIfFollowers: true,
    series: [['followers_inside', 'followers inside', '#2ca02c']],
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
    this.width = width;
    this.logOn = false;
    for (const def of CHARTS) {
      const cols = def.series.filter(([key]) => hasValues(this.metrics[key]));
      if (!cols.length) continue;
      if (def.onlyIfVaries && !cols.some(([key]) => varies(this.metrics[key]))) continue;
      if (def.onlyIfFollowers && !followers) continue;
      const box = document.createElement('div');
      box.className = 'chart';
      const title = document.createElement('h2');
      title.textContent = def.unit ? `${def.title} (${def.unit})` : def.title;
      box.append(title);
      if (def.log) {
        const label = document.createElement('label');
        label.className = 'log';
        label.title = 'logarithmic y axis (zeros are left out)';
        const check = document.createElement('input');
        check.type = 'checkbox';
        label.append(check, ' log');
        check.addEventListener('change', () => this.rebuild(box, check.checked));
        title.append(label);
        box.logBox = check;
      }
      container.append(box);
      box.def = def;
      box.cols = cols;
      this.boxes = this.boxes || [];
      this.boxes.push(box);
      this.plots.push(this.makePlot(box, false));
    }
  }

  // The uPlot of one chart; with `log` a logarithmic y axis over the positive values (uPlot's
  // log scale cannot show 0, so zeros become gaps).
  makePlot(box, log) {
    const { def, cols } = box;
    const opts = {
      width: this.width,
      height: 150,
      cursor: { drag: { x: true, y: false } },
      scales: { x: { time: false }, y: log ? { distr: 3, log: 10 } : {} },
      axes: [
        { label: 'time t (s)', labelSize: 18, size: 32 },
        { size: 56, label: def.unit ? `${def.unit}${log ? ', log' : ''}` : '', labelSize: 14 },
      ],
      series: [{ label: 't (s)' }, ...cols.map(([, label, stroke]) => ({ label, stroke, width: 1.5 }))],
      hooks: {
        draw: [(u) => this.drawMarks(u, def.zero && !log)],
        // uPlot commits a new plot's layout after its constructor: the cursor line and the
        // legend's values follow the replay time only from then on.
        ready: [() => { if (this.time !== undefined) this.setTime(this.time, true); }],
      },
    };
    const columns = cols.map(([key]) => {
      const c = this.metrics[key];
      return log ? c.map((v) => (v !== null && v > 0 ? v : null)) : c;
    });
    const plot = new uPlot(opts, [this.t, ...columns], box);
    plot.columns = cols.map(([key]) => key);
    plot.titleText = box.querySelector('h2').firstChild.textContent;
    plot.log = log;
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
    return plot;
  }

  rebuild(box, log) {
    const k = this.boxes.indexOf(box);
    this.plots[k].destroy();
    this.plots[k] = this.makePlot(box, log);
    if (box.logBox) box.logBox.checked = log;
    if (this.time !== undefined) this.setTime(this.time, true);
  }

  // Every chart that offers it to a log axis (true) or back to linear.
  setLog(on) {
    this.boxes.forEach((box) => { if (box.def.log && this.plots[this.boxes.indexOf(box)].log !== on) this.rebuild(box, on); });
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
    // Event names in up to three rows: each goes in the first row where it does not run into
    // the previous name; where none is free it is left out (the line stays, the slider's
    // position in the chart and the legend name the time).
    const dpr = window.devicePixelRatio || 1;
    const rowEnd = [-Infinity, -Infinity, -Infinity];
    for (const e of [...this.events].sort((a, b) => a.t - b.t)) {
      const x = u.valToPos(e.t, 'x', true);
      if (x < left || x > left + width) continue;
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, top + height);
      ctx.stroke();
      const w = ctx.measureText(e.label).width;
      const row = rowEnd.findIndex((end) => x + 3 > end + 4 * dpr);
      if (row < 0) continue;
      const tx = Math.min(x + 3, left + width - w - 2);
      if (tx < rowEnd[row] + 4 * dpr) continue;
      ctx.fillText(e.label, tx, top + (10 + 11 * row) * dpr);
      rowEnd[row] = tx + w;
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
    this.width = Math.max(200, width - 4);
    for (const plot of this.plots) plot.setSize({ width: this.width, height: 150 });
    if (this.time !== undefined) this.setTime(this.time, true);
  }
}
