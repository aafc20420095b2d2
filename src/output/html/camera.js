// The orbit camera: it circles a target point, z up. Drag to orbit, right-drag (or shift-,
// ctrl- or middle-drag) to pan, wheel or pinch to zoom, double-click to return to the first
// view.

class OrbitCamera {
  /** Frames the sphere (center, radius), seen from `azimuth` (rad, from +x towards +y). */
  constructor(center, radius, azimuth) {
    this.fovy = (40 * Math.PI) / 180;
    this.home = {
      target: center.slice(),
      // Nearly far enough for the sphere to fill the vertical field of view (it is the box's
      // circumscribed sphere, so the things in it fit).
      distance: (0.85 * radius) / Math.sin(this.fovy / 2),
      azimuth,
      elevation: (28 * Math.PI) / 180,
    };
    this.radius = radius;
    this.reset();
  }

  reset() {
    Object.assign(this, structuredClone(this.home));
  }

  eye() {
    const c = Math.cos(this.elevation);
    return V3.add(this.target, V3.scale([c * Math.cos(this.azimuth), c * Math.sin(this.azimuth), Math.sin(this.elevation)], this.distance));
  }

  /** {viewProj, eye, key, fill} for a viewport of the given aspect ratio. */
  view(aspect) {
    const eye = this.eye();
    const near = Math.max(this.distance - 4 * this.radius, this.distance * 0.01);
    const far = this.distance + 4 * this.radius;
    const view = m4LookAt(eye, this.target, [0, 0, 1]);
    const viewProj = m4Mul(m4Perspective(this.fovy, aspect, near, far), view);
    // Lights that follow the camera: the key from above and to the left of the eye, a weaker
    // fill from the right.
    const forward = V3.normalize(V3.sub(this.target, eye));
    const right = V3.normalize(V3.cross(forward, [0, 0, 1]));
    const key = V3.normalize(V3.add(V3.add(V3.scale(forward, -1), V3.scale(right, -0.5)), [0, 0, 0.9]));
    const fill = V3.normalize(V3.add(V3.scale(forward, -0.6), V3.scale(right, 0.9)));
    return { viewProj, eye, key, fill };
  }

  orbit(dx, dy) {
    this.azimuth -= dx * 0.008;
    const limit = Math.PI / 2 - 0.01;
    this.elevation = Math.max(-limit, Math.min(limit, this.elevation + dy * 0.008));
  }

  /** Moves the target by a drag of (dx, dy) pixels on a viewport `height` pixels high. */
  pan(dx, dy, height) {
    const eye = this.eye();
    const forward = V3.normalize(V3.sub(this.target, eye));
    const right = V3.normalize(V3.cross(forward, [0, 0, 1]));
    const up = V3.cross(right, forward);
    const perPixel = (2 * this.distance * Math.tan(this.fovy / 2)) / height;
    this.target = V3.add(this.target, V3.add(V3.scale(right, -dx * perPixel), V3.scale(up, dy * perPixel)));
  }

  zoom(factor) {
    this.distance = Math.max(this.radius * 0.05, Math.min(this.radius * 50, this.distance * factor));
  }
}

/** Mouse, touch and wheel input on `element` steering `camera`; `changed()` after each move. */
function attachOrbitControls(element, camera, changed) {
  const pointers = new Map();
  let mode = null;
  let pinch = null;

  element.addEventListener('contextmenu', (e) => e.preventDefault());
  element.addEventListener('pointerdown', (e) => {
    element.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, [e.clientX, e.clientY]);
    mode = e.button === 2 || e.button === 1 || e.shiftKey || e.ctrlKey ? 'pan' : 'orbit';
    element.classList.add('dragging');
    if (pointers.size === 2) pinch = pinchState(pointers);
  });
  element.addEventListener('pointermove', (e) => {
    const last = pointers.get(e.pointerId);
    if (!last) return;
    const [dx, dy] = [e.clientX - last[0], e.clientY - last[1]];
    pointers.set(e.pointerId, [e.clientX, e.clientY]);
    if (pointers.size === 2 && pinch) {
      // Two fingers: pinch to zoom, move together to pan.
      const now = pinchState(pointers);
      camera.zoom(pinch.spread / Math.max(now.spread, 1));
      camera.pan(now.center[0] - pinch.center[0], now.center[1] - pinch.center[1], element.clientHeight);
      pinch = now;
    } else if (mode === 'pan') {
      camera.pan(dx, dy, element.clientHeight);
    } else {
      camera.orbit(dx, dy);
    }
    changed();
  });
  const release = (e) => {
    pointers.delete(e.pointerId);
    pinch = pointers.size === 2 ? pinchState(pointers) : null;
    if (pointers.size === 0) element.classList.remove('dragging');
  };
  element.addEventListener('pointerup', release);
  element.addEventListener('pointercancel', release);
  element.addEventListener(
    'wheel',
    (e) => {
      e.preventDefault();
      camera.zoom(Math.exp(e.deltaY * (e.deltaMode === 1 ? 0.05 : 0.0015)));
      changed();
    },
    { passive: false },
  );
  element.addEventListener('dblclick', () => {
    camera.reset();
    changed();
  });
}

function pinchState(pointers) {
  const [a, b] = [...pointers.values()];
  return { spread: Math.hypot(a[0] - b[0], a[1] - b[1]), center: [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2] };
}
