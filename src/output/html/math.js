// The little linear algebra the renderer needs. Matrices are 4×4, column-major in a
// Float32Array (as WebGL takes them); vectors are [x, y, z]; quaternions are [x, y, z, w].

const V3 = {
  add: (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]],
  sub: (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
  scale: (a, s) => [a[0] * s, a[1] * s, a[2] * s],
  dot: (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
  cross: (a, b) => [
    a[1] * b[2] - a[2] * b[1],
    a[2] * b[0] - a[0] * b[2],
    a[0] * b[1] - a[1] * b[0],
  ],
  len: (a) => Math.hypot(a[0], a[1], a[2]),
  normalize: (a) => {
    const l = Math.hypot(a[0], a[1], a[2]);
    return l > 0 ? [a[0] / l, a[1] / l, a[2] / l] : [0, 0, 1];
  },
  lerp: (a, b, t) => [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t],
};

/** a · b */
function m4Mul(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      out[4 * c + r] =
        a[r] * b[4 * c] + a[4 + r] * b[4 * c + 1] + a[8 + r] * b[4 * c + 2] + a[12 + r] * b[4 * c + 3];
    }
  }
  return out;
}

/** Perspective projection, vertical field of view `fovy` (rad), OpenGL clip space. */
function m4Perspective(fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy / 2);
  const out = new Float32Array(16);
  out[0] = f / aspect;
  out[5] = f;
  out[10] = (far + near) / (near - far);
  out[11] = -1;
  out[14] = (2 * far * near) / (near - far);
  return out;
}

/** The view matrix of an eye at `eye` looking at `target`, `up` up. */
function m4LookAt(eye, target, up) {
  const z = V3.normalize(V3.sub(eye, target));
  let x = V3.cross(up, z);
  if (V3.len(x) < 1e-9) x = V3.cross([0, 1, 0], z);
  x = V3.normalize(x);
  const y = V3.cross(z, x);
  return new Float32Array([
    x[0], y[0], z[0], 0,
    x[1], y[1], z[1], 0,
    x[2], y[2], z[2], 0,
    -V3.dot(x, eye), -V3.dot(y, eye), -V3.dot(z, eye), 1,
  ]);
}

/** The 3×3 rotation matrix of a unit quaternion, column-major. */
function quatMatrix(q) {
  const [x, y, z, w] = q;
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w),
    2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
    2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y),
  ];
}

/** T(p) · R(q) · S(s): a solid placed by position, rotation and per-axis scale. */
function m4Compose(p, q, s) {
  const r = quatMatrix(q);
  return new Float32Array([
    r[0] * s[0], r[1] * s[0], r[2] * s[0], 0,
    r[3] * s[1], r[4] * s[1], r[5] * s[1], 0,
    r[6] * s[2], r[7] * s[2], r[8] * s[2], 0,
    p[0], p[1], p[2], 1,
  ]);
}

/** The rotation taking unit vector a onto unit vector b (half a turn about x when opposite). */
function quatFromTo(a, b) {
  const c = V3.cross(a, b);
  const d = V3.dot(a, b);
  if (d < -1 + 1e-12) {
    // Opposite: half a turn about any axis normal to a.
    const axis = V3.normalize(Math.abs(a[0]) < 0.9 ? V3.cross(a, [1, 0, 0]) : V3.cross(a, [0, 1, 0]));
    return [axis[0], axis[1], axis[2], 0];
  }
  const w = 1 + d;
  const n = Math.hypot(c[0], c[1], c[2], w);
  return [c[0] / n, c[1] / n, c[2] / n, w / n];
}

/** The unit cylinder (radius 1, z from −½ to ½) stretched onto the segment [p0, p1]. */
function m4Segment(p0, p1, radius) {
  const d = V3.sub(p1, p0);
  const length = V3.len(d);
  const q = length > 0 ? quatFromTo([0, 0, 1], V3.scale(d, 1 / length)) : [0, 0, 0, 1];
  return m4Compose(V3.lerp(p0, p1, 0.5), q, [radius, radius, length]);
}

/** v rotated by the unit quaternion q. */
function quatRotate(q, v) {
  const r = quatMatrix(q);
  return [
    r[0] * v[0] + r[3] * v[1] + r[6] * v[2],
    r[1] * v[0] + r[4] * v[1] + r[7] * v[2],
    r[2] * v[0] + r[5] * v[1] + r[8] * v[2],
  ];
}

/** Normalised linear interpolation of unit quaternions, along the shorter arc. */
function quatNlerp(a, b, t) {
  const sign = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1 : 1;
  const q = [0, 1, 2, 3].map((k) => a[k] + (sign * b[k] - a[k]) * t);
  const n = Math.hypot(q[0], q[1], q[2], q[3]) || 1;
  return q.map((x) => x / n);
}

/** The normal matrix of a model matrix: the inverse transpose of its upper 3×3, column-major. */
function m3Normal(m) {
  const a = m[0], b = m[1], c = m[2];
  const d = m[4], e = m[5], f = m[6];
  const g = m[8], h = m[9], i = m[10];
  // Cofactors of the 3×3 are the inverse transpose times the determinant.
  const A = e * i - f * h, B = f * g - d * i, C = d * h - e * g;
  const det = a * A + b * B + c * C;
  const s = det !== 0 ? 1 / det : 0;
  return new Float32Array([
    A * s, B * s, C * s,
    (c * h - b * i) * s, (a * i - c * g) * s, (b * g - a * h) * s,
    (b * f - c * e) * s, (c * d - a * f) * s, (a * e - b * d) * s,
  ]);
}

/** Clip-space [x, y, z, w] of world point p under the matrix m. */
function m4Apply(m, p) {
  const out = [0, 0, 0, 0];
  for (let r = 0; r < 4; r++) out[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
  return out;
}
