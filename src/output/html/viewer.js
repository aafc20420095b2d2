// The page: reads the embedded data, fills the header, builds the scene, the controls and the
// plots, runs the playback, and exposes `window.trajoptViewer` for scripts and tests.

const TYPES = { f64: Float64Array, f32: Float32Array, u32: Uint32Array, u16: Uint16Array };

/** A typed array from {type, length, base64} (little-endian, as every browser's host). */
function decodeArray(spec) {
  const text = atob(spec.base64);
  const bytes = new Uint8Array(text.length);
  for (let k = 0; k < text.length; k++) bytes[k] = text.charCodeAt(k);
  const array = new TYPES[spec.type](bytes.buffer);
  if (array.length !== spec.length) throw new Error('embedded array of the wrong length');
  return array;
}

/** The per-sample arrays as typed arrays, plus `count`. */
function decodeFrames(frames) {
  const out = { count: frames.count };
  for (const [name, spec] of Object.entries(frames)) if (name !== 'count') out[name] = decodeArray(spec);
  return out;
}

const fmt = (x, digits) => (x === null || !Number.isFinite(x) ? '—' : x.toFixed(digits));

/** A number with ~3 significant digits, exponent form when tiny. */
function short(x) {
  if (x === null || !Number.isFinite(x)) return '—';
  if (x === 0) return '0';
  const a = Math.abs(x);
  return a >= 1e-3 && a < 1e5 ? x.toPrecision(3).replace(/\.?0+$/, '') : x.toExponential(1);
}

function fillHeader(data) {
  const run = data.run;
  document.getElementById('problem-name').textContent = run.problem;
  const status = document.getElementById('status');
  status.textContent = run.verified ? 'converged · verified' : run.converged ? 'converged · check failed' : run.status.replace(/_/g, ' ');
  status.className = 'badge ' + (run.verified ? 'good' : run.converged ? 'warn' : 'bad');
  status.title = run.status_message;
  document.getElementById('summary').textContent =
    `final time ${fmt(run.final_time, 4)} s · ${run.iterations} iterations · ` +
    `${data.joints.length} joints, ${data.capsules.length} capsules, ${data.obstacles.length} obstacles` +
    (run.overrides.length ? ` · --set ${run.overrides.join(' ')}` : '');
  // Each check's worst margin: how far inside its bound it stayed (negative: by how much it
  // was exceeded), as summary.json's value (worst excess) with the sign turned.
  const checks = document.getElementById('checks');
  const chip = (name, margin, unit, passed, title) => {
    const el = document.createElement('span');
    el.className = 'check' + (passed ? '' : ' failed');
    el.title = title;
    const b = document.createElement('b');
    b.textContent = name;
    el.append(b, ` ${short(margin)}${unit ? ' ' + unit : ''}`);
    const mark = document.createElement('span');
    mark.className = 'mark';
    mark.textContent = passed ? '✓' : '✗';
    el.appendChild(mark);
    checks.appendChild(el);
  };
  for (const c of data.checks) {
    chip(c.name, c.value === null ? null : -c.value, c.unit, c.passed,
      `worst margin ${c.value === null ? 'not measured' : -c.value} ${c.unit} (passes while the excess ${c.value} ≤ ${c.limit})`);
  }
  for (const w of data.waypoints) {
    chip('waypoint:' + w.name, w.tolerance - w.position_error, 'm', w.passed,
      `position error ${w.position_error} m of ${w.tolerance} m allowed, at t = ${w.time} s`);
  }
  const notes = document.getElementById('notes');
  notes.textContent = data.notes.join(' · ');
}

function drawLegend(scene) {
  const { lo, hi, label } = scene.colorScale(scene.colorMode);
  const legend = document.getElementById('legend');
  legend.textContent = '';
  const title = document.createElement('div');
  title.textContent = 'path: ' + label;
  const bar = document.createElement('canvas');
  bar.width = 140;
  bar.height = 10;
  const g = bar.getContext('2d');
  for (let x = 0; x < 140; x++) {
    const [r, gr, b] = colorAt(scene.colorMode, x / 139);
    g.fillStyle = `rgb(${255 * r}, ${255 * gr}, ${255 * b})`;
    g.fillRect(x, 0, 1, 10);
  }
  const ends = document.createElement('div');
  ends.className = 'ends';
  const [a, b] = [document.createElement('span'), document.createElement('span')];
  a.textContent = short(lo);
  b.textContent = short(hi);
  ends.append(a, b);
  legend.append(title, bar, ends);
}

/** The page's state and its parts: scene, camera, controls, plots, playback. */
class Viewer {
  constructor(data, api) {
    this.data = data;
    this.api = api;
    this.frames = decodeFrames(data.frames);
    data.nodes.eeArray = decodeArray(data.nodes.ee);
    for (const m of data.meshes) {
      m.positionsArray = decodeArray(m.positions);
      m.indicesArray = decodeArray(m.indices);
    }
    fillHeader(data);
    const f = this.frames;
    this.tf = f.count ? f.time[f.count - 1] : 0;
    this.canvas = document.getElementById('scene');
    this.renderer = new Renderer(this.canvas);
    this.scene = new Scene(this.renderer, data, f);
    const c = data.extent.center;
    // A three-quarter view from in front of the work (beyond it, seen from the base) and to its
    // right: the robot behind its path, the path across the view.
    const azimuth = (Math.hypot(c[0], c[1]) > 1e-6 ? Math.atan2(c[1], c[0]) : 0) - (35 * Math.PI) / 180;
    this.camera = new OrbitCamera(c, data.extent.radius, azimuth);
    this.ui = {
      play: document.getElementById('play'),
      time: document.getElementById('time'),
      clock: document.getElementById('clock'),
      speed: document.getElementById('speed'),
      colour: document.getElementById('colour'),
      capsules: document.getElementById('show-capsules'),
      meshes: document.getElementById('show-meshes'),
      labels: document.getElementById('show-labels'),
      labelLayer: document.getElementById('labels'),
    };
    this.ui.time.max = String(this.tf);
    document.getElementById('meshes-toggle').hidden = data.meshes.length === 0;
    this.state = { t: 0, playing: false, last: null, dirty: true, layout: true, scheduled: false };
    this.labelPool = [];
    this.drawn = null;
    this.plots = buildPlots(document.getElementById('plots'), data, f, (t) => {
      this.pause();
      this.seek(t);
    });
    this.wire();
    drawLegend(this.scene);
  }

  /** Draws the scene, the labels and the plots at the current time, now. */
  render() {
    const { state, ui, renderer } = this;
    if (renderer.resize() || state.layout) {
      state.layout = false;
      for (const p of this.plots) p.layout();
    }
    const pose = this.scene.pose(state.t);
    const items = this.scene.items(pose, { capsules: ui.capsules.checked, meshes: ui.meshes.checked });
    const view = this.camera.view(this.canvas.width / this.canvas.height);
    renderer.draw(items, view);
    this.drawn = { time: state.t, ee: pose.ee, capsules: pose.capsules, sample: pose.sample };
    this.record(items);
    this.placeLabels(this.scene.labels(pose), view.viewProj);
    ui.time.value = String(state.t);
    ui.clock.textContent = `t = ${fmt(state.t, 3)} / ${fmt(this.tf, 3)} s`;
    ui.play.textContent = state.playing ? '❚❚' : '▶';
    for (const p of this.plots) p.draw(state.t, pose.sample);
    state.dirty = false;
  }

  /** What this frame drew, by kind (every tagged item went to a draw call), against the data. */
  record(items) {
    const kinds = {};
    for (const it of items) {
      const [kind] = it.tag.split(':');
      (kinds[kind] = kinds[kind] || new Set()).add(it.tag);
    }
    const count = (kind) => (kinds[kind] ? kinds[kind].size : 0);
    const d = this.data;
    this.api.stats = Object.assign(this.api.stats || {}, {
      drawn: { capsules: count('capsule'), obstacles: count('obstacle'), meshes: count('mesh'), waypoints: count('waypoint'), windows: count('window'), nodes: count('node') },
      data: { capsules: d.capsules.length, obstacles: d.obstacles.length, meshes: d.meshes.length, waypoints: d.waypoints.length, windows: d.windows.length, samples: this.frames.count },
      finalTime: this.tf,
      renderer: this.renderer.info.name,
      antialias: this.renderer.antialias,
      errors: this.api.errors,
    });
  }

  placeLabels(labels, viewProj) {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    const pool = this.labelPool;
    labels.forEach((l, k) => {
      if (!pool[k]) {
        pool[k] = document.createElement('div');
        this.ui.labelLayer.appendChild(pool[k]);
      }
      const el = pool[k];
      const p = m4Apply(viewProj, l.position);
      el.hidden = !(p[3] > 0);
      el.className = 'label ' + l.kind;
      if (el.textContent !== l.text) el.textContent = l.text;
      el.style.left = ((p[0] / p[3]) * 0.5 + 0.5) * w + 'px';
      el.style.top = (0.5 - (p[1] / p[3]) * 0.5) * h + 'px';
    });
    for (let k = labels.length; k < pool.length; k++) pool[k].hidden = true;
  }

  /** One animation frame: advance the time while playing, draw when something changed. */
  frame(now) {
    const state = this.state;
    state.scheduled = false;
    if (state.playing) {
      const dt = state.last === null ? 0 : (now - state.last) / 1000;
      state.last = now;
      state.t += dt * Number(this.ui.speed.value);
      if (state.t >= this.tf) {
        state.t = this.tf;
        state.playing = false;
      }
      state.dirty = true;
    }
    if (state.dirty) this.render();
    if (state.playing) this.schedule();
  }

  schedule() {
    if (!this.state.scheduled) {
      this.state.scheduled = true;
      requestAnimationFrame((now) => this.frame(now));
    }
  }

  redraw() {
    this.state.dirty = true;
    this.schedule();
  }

  /** Shows time t (clamped to [0, t_f]), drawn before returning. */
  seek(t) {
    this.state.t = Math.max(0, Math.min(this.tf, Number(t) || 0));
    this.render();
  }

  play() {
    if (this.state.t >= this.tf) this.state.t = 0;
    this.state.playing = true;
    this.state.last = null;
    this.redraw();
  }

  pause() {
    this.state.playing = false;
    this.redraw();
  }

  /** To the next (dir = 1) or previous (−1) sample time. */
  step(dir) {
    this.pause();
    const f = this.frames;
    const at = locate(f.time, this.state.t);
    let i = dir > 0 ? at.i + 1 : at.a > 0 ? at.i : at.i - 1;
    if (dir > 0 && at.a === 1) i = f.count - 1;
    this.seek(f.time[Math.max(0, Math.min(f.count - 1, i))]);
  }

  /** The controls, keys, camera input and resizing. */
  wire() {
    const ui = this.ui;
    ui.play.addEventListener('click', () => (this.state.playing ? this.pause() : this.play()));
    document.getElementById('prev').addEventListener('click', () => this.step(-1));
    document.getElementById('next').addEventListener('click', () => this.step(1));
    ui.time.addEventListener('input', () => {
      this.pause();
      this.seek(ui.time.value);
    });
    ui.colour.addEventListener('change', () => {
      this.scene.setColorMode(ui.colour.value);
      drawLegend(this.scene);
      this.redraw();
    });
    for (const box of [ui.capsules, ui.meshes]) box.addEventListener('change', () => this.redraw());
    ui.labels.addEventListener('change', () => document.getElementById('stage').classList.toggle('hide-labels', !ui.labels.checked));
    document.addEventListener('keydown', (e) => {
      // Focused controls keep their own keys (a button's space, a slider's arrows).
      if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement || e.target instanceof HTMLButtonElement) return;
      if (e.key === ' ') {
        e.preventDefault();
        this.state.playing ? this.pause() : this.play();
      } else if (e.key === 'ArrowRight') this.step(1);
      else if (e.key === 'ArrowLeft') this.step(-1);
      else if (e.key === 'Home') this.seek(0);
      else if (e.key === 'End') this.seek(this.tf);
    });
    attachOrbitControls(this.canvas, this.camera, () => this.redraw());
    new ResizeObserver(() => {
      this.state.layout = true;
      this.redraw();
    }).observe(document.getElementById('stage'));
  }
}

function main() {
  const api = { ready: false, errors: [], stats: null };
  window.trajoptViewer = api;
  window.addEventListener('error', (e) => api.errors.push(String(e.message)));
  const viewer = new Viewer(JSON.parse(document.getElementById('trajopt-data').textContent), api);
  Object.assign(api, {
    /** Shows time t, paused; returns what was drawn. */
    seek: (t) => {
      viewer.pause();
      viewer.seek(t);
      return api.drawn();
    },
    play: () => viewer.play(),
    pause: () => viewer.pause(),
    /** Time, end-effector position and capsule ends of the last frame drawn. */
    drawn: () => {
      const d = viewer.drawn;
      return d && { time: d.time, ee: d.ee.slice(), capsules: d.capsules.map((e) => e.map((p) => p.slice())), sample: Object.assign({}, d.sample) };
    },
  });
  // `#t=1.25` opens paused at that time; otherwise the motion plays once from the start.
  const hash = /(?:^#|&)t=([0-9.eE+-]+)/.exec(location.hash);
  viewer.seek(hash ? Number(hash[1]) : 0);
  // The first frame is on screen once the GPU has finished it: reading a pixel waits for that.
  const gl = viewer.renderer.gl;
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
  api.stats.firstFrameMs = performance.now();
  api.ready = true;
  document.documentElement.setAttribute('data-ready', 'true');
  if (!hash) viewer.play();
}

try {
  main();
} catch (error) {
  const message = document.getElementById('message');
  message.hidden = false;
  message.textContent = 'The view could not start: ' + (error && error.message ? error.message : error);
  if (window.trajoptViewer) window.trajoptViewer.errors.push(String(error && error.stack ? error.stack : error));
  document.documentElement.setAttribute('data-ready', 'error');
}
