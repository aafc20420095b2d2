// Small time plots under the scene, on 2D canvases: joint velocity and torque as fractions of
// their limits, clearance to the obstacles, orientation-window angles. Each plot draws its
// curves once into an off-screen canvas and, per frame, only copies it and adds the cursor at
// the current time. Clicking or dragging on a plot moves the time there.

/** A categorical palette for joints and obstacles (Tableau 10). */
const PALETTE = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];

const MARGIN = { left: 46, right: 10, top: 8, bottom: 20 };

/** Tick values from lo to hi, about `count` of them, at a 1-2-5 step. */
function ticks(lo, hi, count) {
  const step = niceStep((hi - lo) / count);
  const out = [];
  if (!(hi - lo < 1000 * step)) return { values: out, step };
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return { values: out, step };
}

function formatTick(v, step) {
  const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return v.toFixed(Math.min(digits, 6));
}

class Plot {
  /**
   * spec: {title, unit, times (sample times), series: [{name, color, value(i), dash}],
   * guides: [{value, color, dash}], range: [lo, hi], spans: [{from, to, color}],
   * marks: [{time, label}], readout(t, at) → text, keys}
   */
  constructor(parent, spec, onSeek) {
    this.spec = spec;
    const box = document.createElement('div');
    box.className = 'plot';
    const title = document.createElement('h2');
    title.textContent = spec.title;
    this.readout = document.createElement('span');
    this.readout.className = 'readout';
    title.appendChild(this.readout);
    this.canvas = document.createElement('canvas');
    box.append(title, this.canvas);
    if (spec.keys !== false) {
      const keys = document.createElement('div');
      keys.className = 'keys';
      for (const s of spec.series) {
        const key = document.createElement('span');
        const swatch = document.createElement('i');
        swatch.style.background = s.color;
        key.append(swatch, s.name);
        keys.appendChild(key);
      }
      box.appendChild(keys);
    }
    parent.appendChild(box);
    this.layer = document.createElement('canvas');
    const t = spec.times;
    this.t0 = t[0];
    this.t1 = t.length > 1 ? t[t.length - 1] : t[0] + 1;
    let dragging = false;
    const seek = (e) => {
      const rect = this.canvas.getBoundingClientRect();
      const f = (e.clientX - rect.left - MARGIN.left) / (rect.width - MARGIN.left - MARGIN.right);
      onSeek(this.t0 + Math.max(0, Math.min(1, f)) * (this.t1 - this.t0));
    };
    this.canvas.addEventListener('pointerdown', (e) => {
      dragging = true;
      this.canvas.setPointerCapture(e.pointerId);
      seek(e);
    });
    this.canvas.addEventListener('pointermove', (e) => dragging && seek(e));
    this.canvas.addEventListener('pointerup', () => (dragging = false));
  }

  x(t) {
    return MARGIN.left + ((t - this.t0) / (this.t1 - this.t0)) * (this.w - MARGIN.left - MARGIN.right);
  }

  y(v) {
    const [lo, hi] = this.spec.range;
    return MARGIN.top + (1 - (v - lo) / (hi - lo)) * (this.h - MARGIN.top - MARGIN.bottom);
  }

  /** Sizes the canvases to the page and draws the static layer. */
  layout() {
    const ratio = Math.min(window.devicePixelRatio || 1, 2);
    this.w = this.canvas.clientWidth;
    this.h = this.canvas.clientHeight;
    for (const c of [this.canvas, this.layer]) {
      c.width = Math.max(1, Math.round(this.w * ratio));
      c.height = Math.max(1, Math.round(this.h * ratio));
    }
    const g = this.layer.getContext('2d');
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    this.drawStatic(g);
  }

  drawStatic(g) {
    const s = this.spec;
    const [lo, hi] = s.range;
    const [left, right, top, bottom] = [MARGIN.left, this.w - MARGIN.right, MARGIN.top, this.h - MARGIN.bottom];
    g.clearRect(0, 0, this.w, this.h);
    g.font = '10px system-ui, sans-serif';
    g.lineWidth = 1;
    for (const span of s.spans || []) {
      g.fillStyle = span.color;
      g.fillRect(this.x(span.from), top, this.x(span.to) - this.x(span.from), bottom - top);
    }
    // Grid and ticks.
    const yt = ticks(lo, hi, 4);
    g.strokeStyle = '#e6e9ed';
    g.fillStyle = '#5d6875';
    g.textAlign = 'right';
    g.textBaseline = 'middle';
    for (const v of yt.values) {
      g.beginPath();
      g.moveTo(left, this.y(v));
      g.lineTo(right, this.y(v));
      g.stroke();
      g.fillText(formatTick(v, yt.step), left - 4, this.y(v));
    }
    const xt = ticks(this.t0, this.t1, 6);
    g.textAlign = 'center';
    g.textBaseline = 'top';
    for (const v of xt.values) g.fillText(formatTick(v, xt.step) + (v === xt.values[xt.values.length - 1] ? ' s' : ''), this.x(v), bottom + 4);
    // Waypoint times.
    g.strokeStyle = 'rgba(31, 122, 61, 0.35)';
    g.fillStyle = 'rgba(31, 122, 61, 0.9)';
    g.textBaseline = 'top';
    for (const m of s.marks || []) {
      g.beginPath();
      g.moveTo(this.x(m.time), top);
      g.lineTo(this.x(m.time), bottom);
      g.stroke();
      g.fillText(m.label, this.x(m.time) + 6, top);
    }
    g.save();
    g.beginPath();
    g.rect(left, top, right - left, bottom - top);
    g.clip();
    for (const guide of s.guides || []) {
      g.strokeStyle = guide.color;
      g.setLineDash(guide.dash ? [5, 4] : []);
      g.beginPath();
      g.moveTo(left, this.y(guide.value));
      g.lineTo(right, this.y(guide.value));
      g.stroke();
    }
    g.lineWidth = 1.4;
    for (const series of s.series) {
      g.strokeStyle = series.color;
      g.setLineDash(series.dash ? [4, 3] : []);
      g.beginPath();
      let pen = false;
      for (let i = 0; i < s.times.length; i++) {
        const v = series.value(i);
        if (!Number.isFinite(v)) {
          pen = false;
          continue;
        }
        if (pen) g.lineTo(this.x(s.times[i]), this.y(v));
        else g.moveTo(this.x(s.times[i]), this.y(v));
        pen = true;
      }
      g.stroke();
    }
    g.restore();
    g.strokeStyle = '#aab3bd';
    g.setLineDash([]);
    g.strokeRect(left, top, right - left, bottom - top);
  }

  /** The static layer and a cursor at time t. */
  draw(t, at) {
    const ratio = this.canvas.width / Math.max(this.w, 1);
    const g = this.canvas.getContext('2d');
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.clearRect(0, 0, this.canvas.width, this.canvas.height);
    g.drawImage(this.layer, 0, 0);
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    const x = this.x(t);
    g.strokeStyle = '#1d232b';
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(x, MARGIN.top);
    g.lineTo(x, this.h - MARGIN.bottom);
    g.stroke();
    this.readout.textContent = this.spec.readout ? this.spec.readout(t, at) : '';
  }
}

/** The value of series `value(i)` interpolated at sample interval at = {i, a}. */
function valueAt(value, at) {
  const x = value(at.i);
  return at.a === 0 ? x : x + (value(at.i + 1) - x) * at.a;
}

/** Range of the finite values of every series, widened to hold `must`. */
function rangeOf(series, n, must) {
  let lo = Infinity, hi = -Infinity;
  for (const s of series) {
    for (let i = 0; i < n; i++) {
      const v = s.value(i);
      if (Number.isFinite(v)) {
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
    }
  }
  for (const v of must) {
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  if (!(hi > lo)) [lo, hi] = [lo - 1, lo + 1];
  const pad = 0.05 * (hi - lo);
  return [lo - pad, hi + pad];
}

/** The plots of the page, in `parent`; `onSeek(t)` when one is clicked. */
function buildPlots(parent, data, frames, onSeek) {
  const n = frames.count;
  const times = frames.time;
  const nq = data.joints.length;
  const marks = data.waypoints.map((w, k) => ({ time: w.time, label: String(k) })).filter((m) => Number.isFinite(m.time));
  const plots = [];
  const jointSeries = (array) =>
    data.joints.map((j, k) => ({ name: j.name, color: PALETTE[k % PALETTE.length], value: (i) => array[i * nq + k] }));
  const largest = (series, at) => {
    let best = null;
    for (const s of series) {
      const v = Math.abs(valueAt(s.value, at));
      if (Number.isFinite(v) && (best === null || v > best.v)) best = { v, name: s.name };
    }
    return best;
  };
  const limitGuides = [
    { value: 1, color: '#b3261e', dash: true },
    { value: -1, color: '#b3261e', dash: true },
    { value: 0, color: '#c9ced4' },
  ];
  for (const [title, array, symbol] of [
    ['joint velocity / limit', frames.qd_fraction, '|q̇|/q̇max'],
    ['joint torque / limit', frames.tau_fraction, '|τ|/τmax'],
  ]) {
    const series = jointSeries(array);
    plots.push(new Plot(parent, {
      title, times, series, marks, guides: limitGuides,
      range: rangeOf(series, n, [-1, 1]),
      readout: (t, at) => {
        const b = largest(series, at);
        return b ? `largest ${symbol} ${b.v.toFixed(3)} (${b.name})` : '';
      },
    }, onSeek));
  }

  // Clearance: per obstacle, and the self-collision gap; framed on the nearest.
  const no = data.obstacles.length;
  const clearance = data.obstacles.map((o, k) => ({ name: o.name, color: PALETTE[(k + 3) % PALETTE.length], value: (i) => frames.clearance[i * no + k] }));
  if (data.self_collision) clearance.push({ name: 'self-collision gap', color: '#5d6875', dash: true, value: (i) => frames.self_gap[i] });
  if (clearance.length) {
    // Framed on the close approaches: up to four times the largest of the series' minima
    // (a far obstacle's curve leaves the top), never past the largest value.
    let top = 0, highest = 0, lowest = 0;
    for (const s of clearance) {
      let least = Infinity;
      for (let i = 0; i < n; i++) {
        const v = s.value(i);
        if (Number.isFinite(v)) {
          least = Math.min(least, v);
          lowest = Math.min(lowest, v);
          highest = Math.max(highest, v);
        }
      }
      if (Number.isFinite(least)) top = Math.max(top, least);
    }
    const margins = data.obstacles.map((o) => o.margin).concat(data.self_collision ? [data.self_collision.margin] : []);
    const [lo, hi] = rangeOf([], 0, [lowest, Math.min(highest, 4 * top), 2 * Math.max(0, ...margins)]);
    const guides = [{ value: 0, color: '#b3261e' }];
    data.obstacles.forEach((o, k) => o.margin > 0 && guides.push({ value: o.margin, color: clearance[k].color, dash: true }));
    if (data.self_collision && data.self_collision.margin > 0) guides.push({ value: data.self_collision.margin, color: '#5d6875', dash: true });
    plots.push(new Plot(parent, {
      title: 'clearance (m)', times, series: clearance, marks, guides,
      range: [lo, hi],
      readout: (t, at) => {
        let best = null;
        for (const s of clearance) {
          const v = valueAt(s.value, at);
          if (Number.isFinite(v) && (best === null || v < best.v)) best = { v, name: s.name };
        }
        return best ? `nearest ${(best.v * 1000).toFixed(1)} mm (${best.name})` : '';
      },
    }, onSeek));
  }

  // Orientation windows: angle / max while each applies.
  const nw = data.windows.length;
  if (nw) {
    const series = data.windows.map((w, k) => ({
      name: `${w.name} (max ${w.max_angle_deg.toFixed(1)}°)`,
      color: PALETTE[(k + 4) % PALETTE.length],
      value: (i) => frames.window_angle[i * nw + k] / w.max_angle_deg,
    }));
    plots.push(new Plot(parent, {
      title: 'orientation windows: angle / max', times, series, marks,
      guides: [{ value: 1, color: '#b3261e', dash: true }],
      range: rangeOf(series, n, [0, 1]),
      spans: data.windows.map((w, k) => ({ from: w.start_time, to: w.end_time, color: ['rgba(120, 80, 200, 0.06)', 'rgba(30, 120, 200, 0.06)'][k % 2] })),
      readout: (t, at) =>
        data.windows
          .map((w, k) => ({ w, v: valueAt((i) => frames.window_angle[i * nw + k], at) }))
          .filter((e) => Number.isFinite(e.v))
          .map((e) => `${e.w.name} ${e.v.toFixed(1)}°`)
          .join(' · '),
    }, onSeek));
  }
  return plots;
}
