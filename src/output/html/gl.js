// The WebGL 2 renderer: two shader programs, unit geometry, and a draw call that puts opaque
// things first and transparent ones back to front.
//
// Lit program: Lambert shading from a head light and a fill light, with a hemisphere ambient
// term and a small specular highlight; two-sided (a normal facing away from the eye is
// flipped), so meshes of any winding look right. `uFlat` shades by the triangle's own normal,
// taken from screen-space derivatives of the world position: meshes need no stored normals.
// Line program: unlit coloured lines (the floor grid).

const LIT_VS = `#version 300 es
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aColor;
uniform mat4 uModel;
uniform mat4 uViewProj;
uniform mat3 uNormalMatrix;
out vec3 vWorld;
out vec3 vNormal;
out vec4 vColor;
void main() {
  vec4 world = uModel * vec4(aPosition, 1.0);
  vWorld = world.xyz;
  vNormal = uNormalMatrix * aNormal;
  vColor = aColor;
  gl_Position = uViewProj * world;
}`;

const LIT_FS = `#version 300 es
precision highp float;
in vec3 vWorld;
in vec3 vNormal;
in vec4 vColor;
uniform vec4 uColor;
uniform bool uVertexColor;
uniform bool uFlat;
uniform vec3 uEye;
uniform vec3 uKey;
uniform vec3 uFill;
out vec4 outColor;
void main() {
  vec3 n = uFlat ? normalize(cross(dFdx(vWorld), dFdy(vWorld))) : normalize(vNormal);
  vec3 v = normalize(uEye - vWorld);
  if (dot(n, v) < 0.0) n = -n;
  float diffuse = 0.62 * max(dot(n, uKey), 0.0) + 0.22 * max(dot(n, uFill), 0.0);
  float ambient = mix(0.22, 0.38, 0.5 + 0.5 * n.z);
  float specular = 0.18 * pow(max(dot(n, normalize(uKey + v)), 0.0), 32.0);
  vec4 base = uVertexColor ? vColor : uColor;
  outColor = vec4(base.rgb * (ambient + diffuse) + specular, base.a);
}`;

const LINE_VS = `#version 300 es
layout(location = 0) in vec3 aPosition;
uniform mat4 uViewProj;
void main() { gl_Position = uViewProj * vec4(aPosition, 1.0); }`;

const LINE_FS = `#version 300 es
precision mediump float;
uniform vec4 uColor;
out vec4 outColor;
void main() { outColor = uColor; }`;

function compile(gl, vsSource, fsSource) {
  const program = gl.createProgram();
  for (const [type, source] of [[gl.VERTEX_SHADER, vsSource], [gl.FRAGMENT_SHADER, fsSource]]) {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
      throw new Error('shader: ' + gl.getShaderInfoLog(shader));
    }
    gl.attachShader(program, shader);
  }
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
    throw new Error('shader program: ' + gl.getProgramInfoLog(program));
  }
  const uniforms = {};
  const count = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS);
  for (let i = 0; i < count; i++) {
    const name = gl.getActiveUniform(program, i).name;
    uniforms[name] = gl.getUniformLocation(program, name);
  }
  return { program, uniforms };
}

// ---- geometry: plain arrays, turned into GPU meshes by Renderer.mesh ----

/** A sphere of radius 1: `lon` segments around z, `lat` from pole to pole. */
function sphereGeometry(lon, lat) {
  const positions = [];
  const indices = [];
  for (let i = 0; i <= lat; i++) {
    const theta = (Math.PI * i) / lat;
    for (let j = 0; j <= lon; j++) {
      const phi = (2 * Math.PI * j) / lon;
      positions.push(Math.sin(theta) * Math.cos(phi), Math.sin(theta) * Math.sin(phi), Math.cos(theta));
    }
  }
  for (let i = 0; i < lat; i++) {
    for (let j = 0; j < lon; j++) {
      const a = i * (lon + 1) + j;
      const b = a + lon + 1;
      indices.push(a, b, a + 1, b, b + 1, a + 1);
    }
  }
  return { positions, normals: positions.slice(), indices };
}

/** A closed cylinder of radius 1 along z from −½ to ½. */
function cylinderGeometry(segments) {
  const positions = [];
  const normals = [];
  const indices = [];
  for (let j = 0; j <= segments; j++) {
    const phi = (2 * Math.PI * j) / segments;
    const c = Math.cos(phi), s = Math.sin(phi);
    positions.push(c, s, -0.5, c, s, 0.5);
    normals.push(c, s, 0, c, s, 0);
  }
  for (let j = 0; j < segments; j++) {
    const a = 2 * j;
    indices.push(a, a + 2, a + 1, a + 1, a + 2, a + 3);
  }
  for (const z of [-0.5, 0.5]) {
    const center = positions.length / 3;
    positions.push(0, 0, z);
    normals.push(0, 0, Math.sign(z));
    for (let j = 0; j <= segments; j++) {
      const phi = (2 * Math.PI * j) / segments;
      positions.push(Math.cos(phi), Math.sin(phi), z);
      normals.push(0, 0, Math.sign(z));
    }
    for (let j = 0; j < segments; j++) {
      const a = center + 1 + j;
      if (z > 0) indices.push(center, a, a + 1);
      else indices.push(center, a + 1, a);
    }
  }
  return { positions, normals, indices };
}

/** An open cone: apex at the origin, axis +z, base circle of radius 1 at z = 1. */
function coneGeometry(segments) {
  const positions = [];
  const normals = [];
  const indices = [];
  const k = 1 / Math.SQRT2;
  for (let j = 0; j <= segments; j++) {
    const phi = (2 * Math.PI * j) / segments;
    const c = Math.cos(phi), s = Math.sin(phi);
    positions.push(0, 0, 0, c, s, 1);
    normals.push(c * k, s * k, -k, c * k, s * k, -k);
  }
  for (let j = 0; j < segments; j++) {
    const a = 2 * j;
    indices.push(a, a + 3, a + 1);
  }
  return { positions, normals, indices };
}

/** A cube of side 1 centred on the origin, one normal per face. */
function cubeGeometry() {
  const positions = [];
  const normals = [];
  const indices = [];
  const faces = [
    [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
    [[-1, 0, 0], [0, 0, 1], [0, 1, 0]],
    [[0, 1, 0], [0, 0, 1], [1, 0, 0]],
    [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
    [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
    [[0, 0, -1], [0, 1, 0], [1, 0, 0]],
  ];
  for (const [n, u, v] of faces) {
    const base = positions.length / 3;
    for (const [a, b] of [[-1, -1], [1, -1], [1, 1], [-1, 1]]) {
      for (let k = 0; k < 3; k++) positions.push(0.5 * (n[k] + a * u[k] + b * v[k]));
      normals.push(...n);
    }
    indices.push(base, base + 1, base + 2, base, base + 2, base + 3);
  }
  return { positions, normals, indices };
}

/**
 * A tube of `radius` along the polyline `points` (arrays [x, y, z]), `sides` around, with a
 * colour per point. Ring frames are carried along the path (parallel transport), so the tube
 * does not twist.
 */
function tubeGeometry(points, radius, sides) {
  const positions = [];
  const normals = [];
  const indices = [];
  const n = points.length;
  let normal = null;
  for (let i = 0; i < n; i++) {
    const ahead = points[Math.min(i + 1, n - 1)];
    const behind = points[Math.max(i - 1, 0)];
    let tangent = V3.sub(ahead, behind);
    tangent = V3.len(tangent) > 1e-12 ? V3.normalize(tangent) : [1, 0, 0];
    if (normal === null) {
      normal = Math.abs(tangent[2]) < 0.9 ? V3.cross(tangent, [0, 0, 1]) : V3.cross(tangent, [1, 0, 0]);
    }
    // Remove the tangent part of the previous ring's normal.
    normal = V3.normalize(V3.sub(normal, V3.scale(tangent, V3.dot(normal, tangent))));
    const binormal = V3.cross(tangent, normal);
    for (let j = 0; j <= sides; j++) {
      const phi = (2 * Math.PI * j) / sides;
      const dir = V3.add(V3.scale(normal, Math.cos(phi)), V3.scale(binormal, Math.sin(phi)));
      positions.push(...V3.add(points[i], V3.scale(dir, radius)));
      normals.push(...dir);
    }
  }
  for (let i = 0; i + 1 < n; i++) {
    for (let j = 0; j < sides; j++) {
      const a = i * (sides + 1) + j;
      const b = a + sides + 1;
      indices.push(a, b, a + 1, b, b + 1, a + 1);
    }
  }
  return { positions, normals, indices, ringSize: sides + 1 };
}

// ---- the renderer ----

/**
 * The name of the WebGL renderer and whether it draws on the CPU (SwiftShader, llvmpipe: no
 * GPU, as in a virtual machine or a headless browser), asked of a throw-away context.
 */
function rendererInfo() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return { name: 'none', software: false };
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  const lose = gl.getExtension('WEBGL_lose_context');
  if (lose) lose.loseContext();
  return { name, software: /swiftshader|llvmpipe|softpipe|software/i.test(name) };
}

class Renderer {
  constructor(canvas) {
    // Multisampling is nearly free on a GPU and several times the frame time on the CPU: off there.
    this.info = rendererInfo();
    this.antialias = !this.info.software;
    const gl = canvas.getContext('webgl2', { antialias: this.antialias, alpha: false, preserveDrawingBuffer: false });
    if (!gl) throw new Error('this browser has no WebGL 2: the 3D view cannot be shown');
    this.gl = gl;
    this.canvas = canvas;
    this.lit = compile(gl, LIT_VS, LIT_FS);
    this.line = compile(gl, LINE_VS, LINE_FS);
    this.solids = {
      sphere: this.mesh(sphereGeometry(32, 20)),
      cylinder: this.mesh(cylinderGeometry(32)),
      cube: this.mesh(cubeGeometry()),
      cone: this.mesh(coneGeometry(40)),
    };
    gl.enable(gl.DEPTH_TEST);
  }

  /**
   * A GPU mesh from geometry arrays. `positions` may be a Uint16Array of coordinates
   * normalised to [0, 1] (quantised link meshes); `normals` and `colors` are optional.
   */
  mesh({ positions, normals, colors, indices }, mode) {
    const gl = this.gl;
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const attribute = (location, data, size, type, normalized) => {
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, size, type, normalized, 0, 0);
      return buffer;
    };
    const quantised = positions instanceof Uint16Array;
    attribute(0, quantised ? positions : new Float32Array(positions), 3, quantised ? gl.UNSIGNED_SHORT : gl.FLOAT, quantised);
    if (normals) attribute(1, new Float32Array(normals), 3, gl.FLOAT, false);
    const colorBuffer = colors ? attribute(2, new Float32Array(colors), 4, gl.FLOAT, false) : null;
    let indexType = null;
    let count = positions.length / 3;
    if (indices) {
      const wide = indices instanceof Uint32Array || (!(indices instanceof Uint16Array) && count > 65535);
      const data = wide ? Uint32Array.from(indices) : Uint16Array.from(indices);
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, data, gl.STATIC_DRAW);
      indexType = wide ? gl.UNSIGNED_INT : gl.UNSIGNED_SHORT;
      count = data.length;
    }
    gl.bindVertexArray(null);
    return { vao, count, indexType, mode: mode === undefined ? gl.TRIANGLES : mode, colorBuffer, hasNormals: !!normals };
  }

  /** Replaces the per-vertex colours of a mesh made with colours. */
  recolor(mesh, colors) {
    const gl = this.gl;
    gl.bindBuffer(gl.ARRAY_BUFFER, mesh.colorBuffer);
    gl.bufferSubData(gl.ARRAY_BUFFER, 0, new Float32Array(colors));
  }

  /** Lines from pairs of points in a flat array of coordinates. */
  lines(coordinates) {
    return this.mesh({ positions: coordinates }, this.gl.LINES);
  }

  /** Matches the drawing buffer to the canvas's size on the page; true when it changed. */
  resize() {
    const ratio = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(1, Math.round(this.canvas.clientWidth * ratio));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * ratio));
    if (this.canvas.width === w && this.canvas.height === h) return false;
    this.canvas.width = w;
    this.canvas.height = h;
    return true;
  }

  /**
   * Draws `items` seen by `view` ({viewProj, eye, key, fill}). An item is {mesh, model,
   * color, transparent, flat, vertexColor, lines}. Transparent items are sorted far to near
   * and drawn without writing depth, each closed solid back faces first.
   */
  draw(items, view) {
    const gl = this.gl;
    gl.viewport(0, 0, this.canvas.width, this.canvas.height);
    gl.clearColor(0.925, 0.937, 0.953, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);

    const lines = items.filter((it) => it.lines);
    if (lines.length) {
      gl.useProgram(this.line.program);
      gl.uniformMatrix4fv(this.line.uniforms.uViewProj, false, view.viewProj);
      gl.enable(gl.BLEND);
      gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
      for (const it of lines) {
        gl.uniform4fv(this.line.uniforms.uColor, it.color);
        gl.bindVertexArray(it.mesh.vao);
        gl.drawArrays(it.mesh.mode, 0, it.mesh.count);
      }
      gl.disable(gl.BLEND);
    }

    const u = this.lit.uniforms;
    gl.useProgram(this.lit.program);
    gl.uniformMatrix4fv(u.uViewProj, false, view.viewProj);
    gl.uniform3fv(u.uEye, view.eye);
    gl.uniform3fv(u.uKey, view.key);
    gl.uniform3fv(u.uFill, view.fill);
    const solid = items.filter((it) => !it.lines && !it.transparent);
    const clear = items
      .filter((it) => !it.lines && it.transparent)
      .map((it) => ({ it, depth: V3.len(V3.sub([it.model[12], it.model[13], it.model[14]], view.eye)) }))
      .sort((a, b) => b.depth - a.depth)
      .map((e) => e.it);

    gl.disable(gl.CULL_FACE);
    gl.disable(gl.BLEND);
    gl.depthMask(true);
    for (const it of solid) this.drawLit(it);

    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.depthMask(false);
    gl.enable(gl.CULL_FACE);
    for (const it of clear) {
      gl.cullFace(gl.FRONT);
      this.drawLit(it);
      gl.cullFace(gl.BACK);
      this.drawLit(it);
    }
    gl.disable(gl.CULL_FACE);
    gl.depthMask(true);
    gl.disable(gl.BLEND);
  }

  drawLit(it) {
    const gl = this.gl;
    const u = this.lit.uniforms;
    gl.uniformMatrix4fv(u.uModel, false, it.model);
    gl.uniformMatrix3fv(u.uNormalMatrix, false, it.normal || m3Normal(it.model));
    gl.uniform4fv(u.uColor, it.color || [1, 1, 1, 1]);
    gl.uniform1i(u.uVertexColor, it.vertexColor ? 1 : 0);
    gl.uniform1i(u.uFlat, it.flat || !it.mesh.hasNormals ? 1 : 0);
    if (!it.mesh.hasNormals) gl.vertexAttrib3f(1, 0, 0, 1);
    if (!it.vertexColor) gl.vertexAttrib4f(2, 1, 1, 1, 1);
    gl.bindVertexArray(it.mesh.vao);
    if (it.mesh.indexType) gl.drawElements(it.mesh.mode, it.mesh.count, it.mesh.indexType, 0);
    else gl.drawArrays(it.mesh.mode, 0, it.mesh.count);
  }
}
