// The scene: what is drawn where at a given time. Everything static (obstacles, waypoints,
// floor, the path) is built once; the robot is placed each frame from the samples, linearly
// interpolated between the two around the time (positions) or normalised-lerped
// (orientations). Nothing here evaluates the robot's kinematics: every pose comes from the data.

/** Colours, RGBA in [0, 1]. */
const COLORS = {
  capsule: [0.53, 0.6, 0.72, 1],
  capsuleOverMesh: [0.53, 0.6, 0.72, 0.3],
  mesh: [0.85, 0.86, 0.88, 1],
  obstacle: [0.85, 0.22, 0.18, 0.5],
  halfSpace: [0.85, 0.22, 0.18, 0.12],
  waypoint: [0.08, 0.5, 0.22, 1],
  tolerance: [0.12, 0.7, 0.32, 0.3],
  floor: [0.42, 0.45, 0.5, 0.16],
  workspace: [0.2, 0.6, 0.9, 0.8],
  grid: [0.3, 0.33, 0.38, 0.3],
  node: [0.16, 0.18, 0.22, 1],
  marker: [0.1, 0.1, 0.12, 1],
  axes: [[0.85, 0.2, 0.2, 1], [0.2, 0.7, 0.25, 1], [0.2, 0.35, 0.9, 1]],
  windows: [[0.45, 0.28, 0.85, 0.25], [0.15, 0.55, 0.9, 0.25], [0.95, 0.55, 0.1, 0.25], [0.8, 0.2, 0.6, 0.25]],
};

/** Piecewise-linear colour maps: [position, r, g, b] stops. */
const COLOR_MAPS = {
  // Viridis, for a quantity without a limit (speed).
  speed: [[0, 0.267, 0.005, 0.329], [0.25, 0.229, 0.322, 0.546], [0.5, 0.128, 0.567, 0.551], [0.75, 0.369, 0.789, 0.383], [1, 0.993, 0.906, 0.144]],
  // Green to red, for a fraction of a limit: red at the limit.
  tightest: [[0, 0.16, 0.6, 0.3], [0.6, 0.85, 0.8, 0.2], [0.9, 0.95, 0.5, 0.1], [1, 0.75, 0.08, 0.08]],
};

function colorAt(map, x) {
  const stops = COLOR_MAPS[map];
  const v = Math.max(0, Math.min(1, Number.isFinite(x) ? x : 0));
  for (let k = 1; k < stops.length; k++) {
    if (v <= stops[k][0]) {
      const [a, b] = [stops[k - 1], stops[k]];
      const f = (v - a[0]) / (b[0] - a[0] || 1);
      return [1, 2, 3].map((c) => a[c] + (b[c] - a[c]) * f);
    }
  }
  return stops[stops.length - 1].slice(1);
}

/** The sample interval [i, i + 1] holding time t, and the fraction a of the way through it. */
function locate(time, t) {
  const n = time.length;
  if (n < 2 || !(t > time[0])) return { i: 0, a: 0 };
  if (t >= time[n - 1]) return { i: n - 2, a: 1 };
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (time[mid] <= t) lo = mid;
    else hi = mid;
  }
  return { i: lo, a: (t - time[lo]) / (time[lo + 1] - time[lo]) };
}

/**
 * The `size` values at `offset` of each sample's row of `stride` values, interpolated at
 * `at` = {i, a}; exactly the stored values at a sample.
 */
function lerpRow(array, stride, offset, size, at) {
  const out = new Array(size);
  for (let k = 0; k < size; k++) {
    const x = array[at.i * stride + offset + k];
    if (at.a === 0) out[k] = x;
    else {
      const y = array[(at.i + 1) * stride + offset + k];
      out[k] = at.a === 1 ? y : x + (y - x) * at.a;
    }
  }
  return out;
}

function quatAt(array, stride, offset, at) {
  const q0 = lerpRow(array, stride, offset, 4, { i: at.i, a: 0 });
  if (at.a === 0) return q0;
  return quatNlerp(q0, lerpRow(array, stride, offset, 4, { i: at.i + 1, a: 0 }), at.a);
}

/** A "nice" grid spacing near `x`: 1, 2 or 5 times a power of ten. */
function niceStep(x) {
  if (!(x > 0 && Number.isFinite(x))) return 1;
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  const f = x / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

const IDENTITY_Q = [0, 0, 0, 1];

class Scene {
  constructor(renderer, data, frames) {
    this.renderer = renderer;
    this.data = data;
    this.frames = frames;
    const R = data.extent.radius;
    this.size = {
      tube: 0.0055 * R,
      dot: 0.011 * R,
      node: 0.006 * R,
      axis: 0.08 * R,
      axisRadius: 0.0028 * R,
      cone: 0.16 * R,
    };
    this.nc = data.capsules.length;
    this.nw = data.windows.length;
    this.nl = data.mesh_links.length;
    this.staticItems = this.buildStatic();
    this.path = this.buildPath();
    this.meshes = data.meshes.map((m) => ({
      mesh: renderer.mesh({ positions: m.positionsArray, indices: m.indicesArray }),
      link: m.link,
      local: m4Mul(m4Compose(m.position, m.rotation, m.scale), m4Compose(m.lo, IDENTITY_Q, m.extent)),
    }));
    this.colorMode = 'speed';
  }

  solid(name, model, color, extra) {
    return Object.assign({ mesh: this.renderer.solids[name], model, color, transparent: color[3] < 1 }, extra || {});
  }

  /** Obstacles, waypoints, solver nodes, floor and grid. */
  buildStatic() {
    const d = this.data;
    const items = [];
    d.obstacles.forEach((o, k) => {
      const color = o.shape === 'half_space' ? COLORS.halfSpace : COLORS.obstacle;
      for (const p of o.primitives) {
        items.push(this.solid(p.solid, m4Compose(p.position, p.rotation, p.scale), color, { tag: 'obstacle:' + k }));
      }
    });
    d.waypoints.forEach((w, k) => {
      const dot = this.size.dot;
      items.push(this.solid('sphere', m4Compose(w.position, IDENTITY_Q, [dot, dot, dot]), COLORS.waypoint, { tag: 'waypoint:' + k }));
      const r = w.tolerance;
      if (r > 0) items.push(this.solid('sphere', m4Compose(w.position, IDENTITY_Q, [r, r, r]), COLORS.tolerance, { tag: 'waypoint:' + k }));
    });
    const nodes = d.nodes.eeArray;
    for (let k = 0; 3 * k + 2 < nodes.length; k++) {
      const p = [nodes[3 * k], nodes[3 * k + 1], nodes[3 * k + 2]];
      const s = this.size.node;
      items.push(this.solid('sphere', m4Compose(p, IDENTITY_Q, [s, s, s]), COLORS.node, { tag: 'node:' + k }));
    }
    // The floor: a grid at its height (at z = 0 when there is none), and a slab when there is.
    const R = d.extent.radius;
    const c = d.extent.center;
    const z = d.floor === null ? 0 : d.floor;
    const half = 1.2 * R;
    const step = niceStep(R / 5);
    const lines = [];
    const [x0, x1] = [Math.floor((c[0] - half) / step) * step, Math.ceil((c[0] + half) / step) * step];
    const [y0, y1] = [Math.floor((c[1] - half) / step) * step, Math.ceil((c[1] + half) / step) * step];
    for (let x = x0; x <= x1 + 1e-9; x += step) lines.push(x, y0, z, x, y1, z);
    for (let y = y0; y <= y1 + 1e-9; y += step) lines.push(x0, y, z, x1, y, z);
    items.push({ mesh: this.renderer.lines(lines), lines: true, color: COLORS.grid, tag: 'grid' });
    if (d.floor !== null) {
      const t = 0.004 * R;
      const model = m4Compose([(x0 + x1) / 2, (y0 + y1) / 2, z - t / 2], IDENTITY_Q, [x1 - x0, y1 - y0, t]);
      items.push(this.solid('cube', model, COLORS.floor, { tag: 'floor' }));
    }
    // The workspace box the end-effector stays in: its twelve edges.
    if (d.workspace) {
      const [lo, hi] = [d.workspace.min, d.workspace.max];
      const corner = (i) => [0, 1, 2].map((a) => ((i >> a) & 1 ? hi[a] : lo[a]));
      const edges = [];
      for (let i = 0; i < 8; i++) {
        for (let a = 0; a < 3; a++) if (!((i >> a) & 1)) edges.push(...corner(i), ...corner(i + (1 << a)));
      }
      items.push({ mesh: this.renderer.lines(edges), lines: true, color: COLORS.workspace, tag: 'workspace' });
    }
    // The world frame at the base.
    for (let k = 0; k < 3; k++) {
      const end = [0, 0, 0];
      end[k] = 1.5 * this.size.axis;
      items.push(this.solid('cylinder', m4Segment([0, 0, 0], end, this.size.axisRadius), COLORS.axes[k], { tag: 'world_axes' }));
    }
    return items;
  }

  /** The end-effector path as a tube, coloured per sample. */
  buildPath() {
    const f = this.frames;
    const points = [];
    for (let i = 0; i < f.count; i++) points.push([f.ee[3 * i], f.ee[3 * i + 1], f.ee[3 * i + 2]]);
    if (points.length < 2) return null;
    const geometry = tubeGeometry(points, this.size.tube, 10);
    geometry.colors = this.pathColors('speed', geometry.ringSize);
    const mesh = this.renderer.mesh(geometry);
    return { mesh, ringSize: geometry.ringSize, item: { mesh, model: m4Compose([0, 0, 0], IDENTITY_Q, [1, 1, 1]), vertexColor: true, tag: 'path' } };
  }

  /** The range and per-sample values a path colour mode shows. */
  colorScale(mode) {
    const f = this.frames;
    if (mode === 'tightest') return { values: f.tightest, lo: 0, hi: 1, label: 'tightest limit (fraction)' };
    let hi = 0;
    for (const v of f.speed) if (v > hi) hi = v;
    return { values: f.speed, lo: 0, hi: hi || 1, label: 'end-effector speed (m/s)' };
  }

  pathColors(mode, ringSize) {
    const { values, lo, hi } = this.colorScale(mode);
    const colors = [];
    for (let i = 0; i < this.frames.count; i++) {
      const [r, g, b] = colorAt(mode, (values[i] - lo) / (hi - lo));
      for (let j = 0; j < ringSize; j++) colors.push(r, g, b, 1);
    }
    return colors;
  }

  setColorMode(mode) {
    this.colorMode = mode;
    if (this.path) this.renderer.recolor(this.path.mesh, this.pathColors(mode, this.path.ringSize));
  }

  /** Everything that moves, at time t: the robot's capsules, links and end-effector. */
  pose(t) {
    const f = this.frames;
    const at = locate(f.time, t);
    const capsules = [];
    for (let c = 0; c < this.nc; c++) {
      const ends = lerpRow(f.capsules, 6 * this.nc, 6 * c, 6, at);
      capsules.push([ends.slice(0, 3), ends.slice(3, 6)]);
    }
    const links = [];
    for (let l = 0; l < this.nl; l++) {
      links.push({ p: lerpRow(f.links, 7 * this.nl, 7 * l, 3, at), q: quatAt(f.links, 7 * this.nl, 7 * l + 3, at) });
    }
    const windows = [];
    for (let w = 0; w < this.nw; w++) {
      const spec = this.data.windows[w];
      if (Number.isFinite(spec.start_time) && t >= spec.start_time - 1e-9 && t <= spec.end_time + 1e-9) {
        windows.push({ index: w, angle: lerpRow(f.window_angle, this.nw, w, 1, at)[0] });
      }
    }
    return {
      time: t,
      sample: at,
      ee: lerpRow(f.ee, 3, 0, 3, at),
      eeRotation: quatAt(f.ee_rotation, 4, 0, at),
      capsules,
      links,
      windows,
    };
  }

  /** The drawables at `pose`, with the switches of `show` ({capsules, meshes}). */
  items(pose, show) {
    const items = this.staticItems.slice();
    if (this.path) items.push(this.path.item);
    const meshesShown = show.meshes && this.meshes.length > 0;
    if (show.capsules) {
      const color = meshesShown ? COLORS.capsuleOverMesh : COLORS.capsule;
      pose.capsules.forEach(([p0, p1], c) => {
        const r = this.data.capsules[c].radius;
        const tag = 'capsule:' + c;
        items.push(this.solid('cylinder', m4Segment(p0, p1, r), color, { tag }));
        items.push(this.solid('sphere', m4Compose(p0, IDENTITY_Q, [r, r, r]), color, { tag }));
        items.push(this.solid('sphere', m4Compose(p1, IDENTITY_Q, [r, r, r]), color, { tag }));
      });
    }
    if (meshesShown) {
      this.meshes.forEach((m, k) => {
        const link = pose.links[m.link];
        const model = m4Mul(m4Compose(link.p, link.q, [1, 1, 1]), m.local);
        items.push({ mesh: m.mesh, model, color: COLORS.mesh, flat: true, tag: 'mesh:' + k });
      });
    }
    // The end-effector: a dot and its frame; its z axis long while a window applies.
    const dot = this.size.dot;
    items.push(this.solid('sphere', m4Compose(pose.ee, IDENTITY_Q, [dot, dot, dot]), COLORS.marker, { tag: 'ee' }));
    for (let k = 0; k < 3; k++) {
      const unit = [0, 0, 0];
      unit[k] = 1;
      const length = k === 2 && pose.windows.length ? this.size.cone * 1.15 : this.size.axis;
      const end = V3.add(pose.ee, V3.scale(quatRotate(pose.eeRotation, unit), length));
      items.push(this.solid('cylinder', m4Segment(pose.ee, end, this.size.axisRadius), COLORS.axes[k], { tag: 'ee' }));
    }
    // Orientation windows: the cone of tool (z) axes within the window's angle of the
    // target's, its sides the same length whatever the angle (past 90° it opens backwards).
    for (const w of pose.windows) {
      const spec = this.data.windows[w.index];
      const half = (spec.max_angle_deg * Math.PI) / 180;
      const axis = quatRotate(spec.target, [0, 0, 1]);
      const side = this.size.cone;
      const r = side * Math.sin(half);
      const model = m4Compose(pose.ee, quatFromTo([0, 0, 1], axis), [r, r, side * Math.cos(half)]);
      items.push(this.solid('cone', model, COLORS.windows[w.index % COLORS.windows.length], { tag: 'window:' + w.index }));
    }
    return items;
  }

  /** Text labels at world points: waypoints (one per place), obstacles, active windows. */
  labels(pose) {
    const d = this.data;
    const out = [];
    const places = new Map();
    d.waypoints.forEach((w, k) => {
      const key = w.position.join(',');
      if (!places.has(key)) places.set(key, { position: w.position, lift: w.tolerance, names: [] });
      places.get(key).names.push(k + ': ' + w.name);
    });
    for (const p of places.values()) {
      out.push({ text: p.names.join(' · '), position: V3.add(p.position, [0, 0, p.lift + this.size.dot]), kind: 'waypoint' });
    }
    d.obstacles.forEach((o) => {
      if (o.shape === 'half_space') return;
      // Above the highest solid (its rotation aside: a label needs no more).
      let top = null;
      for (const p of o.primitives) {
        const reach = p.solid === 'sphere' ? p.scale[2] : 0.5 * Math.abs(p.scale[2]);
        const z = p.position[2] + reach;
        if (top === null || z > top[2]) top = [p.position[0], p.position[1], z];
      }
      if (top) out.push({ text: o.name, position: top, kind: 'obstacle' });
    });
    for (const w of pose.windows) {
      const spec = d.windows[w.index];
      const axis = quatRotate(spec.target, [0, 0, 1]);
      const tip = V3.add(pose.ee, V3.scale(axis, this.size.cone * (0.55 + 0.3 * out.filter((l) => l.kind === 'window').length)));
      out.push({ text: `${spec.name}: ${w.angle.toFixed(1)}° of ${spec.max_angle_deg.toFixed(1)}°`, position: tip, kind: 'window' });
    }
    return out;
  }
}
