// The Studio's 3-D viewer for .tgvis scenes (issue 11), on three.js.
//
//   import { createViewer } from './viewer/viewer.js';
//   const v = createViewer(containerElement, { theme: 'dark', onPick: (info) => ... });
//   v.showScene(arrayBufferOfTgvis, { keepCamera: true });   // -> {ok, error?, warnings}
//   v.clear(); await v.screenshot();  /* Blob image/png */  await v.exportGLB();  /* Blob */
//   v.onPick(fn) -> unsubscribe; v.dispose();
//
// A pick also dispatches a 'tgvis-pick' CustomEvent (detail: the info) on the container.
// info = {structure, structureKind, element: 'face'|'point'|'node'|'edge'|'cell', index,
//         position: [x, y, z] (world, f64), quantities: [{name, kind, on, index, value}],
//         plus vertex / node / nodes / face / cell where they apply}.
//
// The scene draws on demand (after input, option changes or a resize), never in a
// continuous loop: an idle viewer costs nothing, which matters with a million points on
// a shared machine. Positions go to the GPU relative to the scene's centre (f64 on the CPU),
// so the camera, the clipping plane and the picking ray live in that centred frame and
// every position reported to the user is converted back to world coordinates.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFExporter } from 'three/addons/exporters/GLTFExporter.js';
import { parseTgvis } from '../tgvis.js';
import { sceneBounds } from './geometry_buffers.js';
import { pixelsPerUnitAtUnitDistance } from './materials.js';
import { ViewerPanel } from './panel.js';
import { PickIdRanges, nearestPickInWindow, pickPointOnCpu } from './picking.js';
import { QUANTITY_MODULES, STRUCTURE_MODULES } from './registry.js';

// A click must not move further than this (CSS pixels) between press and release to pick:
// otherwise it was an orbit drag.
const CLICK_SLOP = 4;
// Pixels read around the cursor when picking (odd), so thin curves and small points are
// found a couple of pixels off.
const PICK_WINDOW = 9;
// The direction the framed view looks from when the scene has no camera (z up, as tgLang
// scenes are): front-right, a little above.
const DEFAULT_VIEW_DIRECTION = new THREE.Vector3(0.9, -1.6, 0.9).normalize();
// Level of detail while the camera moves: if a full frame takes longer than this (software
// WebGL with a million points takes seconds), point clouds draw an even sample sized to fit
// it until the camera has rested for REST_MS, then everything is drawn again.
const FRAME_BUDGET_MS = 50;
const REST_MS = 250;
const MIN_DETAIL = 0.002;
// Scenes with fewer points than this never need the sample, so they skip timing a frame.
const LOD_MIN_POINTS = 100_000;

export function createViewer(container, options = {}) {
  return new TgvisViewer(container, options);
}

export class TgvisViewer {
  constructor(container, { theme = 'dark', onPick = null, antialias = true } = {}) {
    this.container = container;
    this.pickListeners = new Set();
    if (onPick) this.pickListeners.add(onPick);
    this.panel = new ViewerPanel(container, {
      fit: () => this.fitView(),
      reset: () => this.resetView(),
      clip: (axis, fraction, flip) => this.setClipPlane(axis, fraction, flip),
      screenshot: () => this.screenshot().then((b) => download(b, 'scene.png')),
      exportGLB: () => this.exportGLB().then((b) => download(b, 'scene.glb')),
      changed: (s) => { if (s) s.userEdited = true; this.updateColorbars(); this.requestRender(); },
      layout: () => this.layoutChanged(),
    });
    this.panel.setTheme(theme);
    this.panel.root.classList.add('tgv-empty');   // until a scene is shown (no toolbar over nothing)
    this.theme = theme;

    this.renderer = new THREE.WebGLRenderer({ antialias, powerPreference: 'high-performance' });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.canvas = this.renderer.domElement;
    this.canvas.classList.add('tgv-canvas');
    this.panel.root.prepend(this.canvas);

    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
    this.camera.up.set(0, 0, 1);
    // A headlight (a light that moves with the camera) keeps every side of a surface lit.
    const headlight = new THREE.DirectionalLight(0xffffff, 1.9);
    headlight.position.set(0.4, 0.6, 1);
    this.camera.add(headlight);
    this.scene.add(this.camera, new THREE.HemisphereLight(0xffffff, 0x44464c, 1.1));
    this.root = new THREE.Group();
    this.scene.add(this.root);
    this.pickScene = new THREE.Scene();
    this.pickRoot = new THREE.Group();
    this.pickScene.add(this.pickRoot);
    this.pickTarget = null;
    this.pickRanges = new PickIdRanges();
    this.clipPlane = new THREE.Plane(new THREE.Vector3(1, 0, 0), 0);
    this.clip = { axis: 'off', fraction: 0.5, flip: false };
    this.shared = { pointScale: { value: 1 } };
    this.applyTheme();

    this.structures = [];
    this.sceneData = null;
    this.bounds = sceneBounds([]);
    this.centre = [0, 0, 0];
    this.makeControls();
    this.fitView();

    this.frameRequested = false;
    this.lastFrameMs = 0;
    this.cameraMoving = false;
    this.restTimer = null;
    this.fullFrameMs = 0;
    this.timeNextFullFrame = false;
    this.disposed = false;
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(this.panel.root);
    this.resize();

    let down = null;
    this.canvas.addEventListener('pointerdown', (e) => { down = { x: e.clientX, y: e.clientY }; });
    this.canvas.addEventListener('pointerup', (e) => {
      if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) <= CLICK_SLOP && e.button === 0) {
        this.pickAt(e.clientX, e.clientY);
      }
      down = null;
    });
  }

  // OrbitControls read camera.up once, when they are made: a scene with another up
  // direction gets new controls.
  makeControls() {
    const target = this.controls ? this.controls.target.clone() : new THREE.Vector3();
    if (this.controls) this.controls.dispose();
    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.target.copy(target);
    this.controls.addEventListener('change', () => this.cameraMoved());
    this.controls.update();
  }

  applyTheme() {
    this.scene.background = new THREE.Color(this.theme === 'light' ? 0xf4f5f7 : 0x1e1f22);
  }

  setTheme(theme) {
    this.theme = theme;
    this.panel.setTheme(theme);
    this.applyTheme();
    this.requestRender();
  }

  // ---------------------------------------------------------------- scenes
  // Parses and shows a .tgvis file (ArrayBuffer or a view of one). A malformed file leaves
  // the viewer empty with the reader's message in the panel; it never throws.
  //   keepCamera: keep the current view and the user's toggles (by structure name) when
  //               the new scene has the current one's title (a re-run of the same program)
  //               instead of the scene's camera or a framed view.
  showScene(input, { keepCamera = false } = {}) {
    let data;
    try {
      data = parseTgvis(input);
    } catch (e) {
      this.clear();
      const text = e && e.name === 'TgvisError' ? `Cannot show this scene: ${e.message}` : `Cannot show this scene: ${e}`;
      this.panel.showMessage(text, 'error');
      return { ok: false, error: e.message || String(e), warnings: [] };
    }
    // kept only across re-runs of the same program (the same scene title): another scene
    // may lie anywhere, so it gets its own camera or a framed view
    const sameScene = keepCamera && this.sceneData !== null && this.sceneData.title === data.title;
    const cameraWorld = this.cameraWorld();
    const remembered = sameScene ? this.rememberedState() : new Map();
    this.removeStructures();
    this.sceneData = data;
    this.bounds = sceneBounds(data.structures);
    this.centre = this.bounds.centre;
    const context = {
      centre: this.centre,
      diagonal: this.bounds.diagonal,
      defaultRadius: 0.005 * this.bounds.diagonal,  // docs/tgvis.md §5: 0.5 % of the diagonal
      quantityModules: QUANTITY_MODULES,
      shared: this.shared,
      index: 0,
    };
    const warnings = [...data.warnings];
    this.pickRanges.clear();
    data.structures.forEach((source, index) => {
      const Module = STRUCTURE_MODULES[source.kind];
      if (!Module) { warnings.push(`structure '${source.name}': kind ${source.kind} is not drawn by this viewer`); return; }
      const s = new Module(source, { ...context, index });
      const state = remembered.get(`${source.kind}:${source.name}`);
      if (state) this.restoreState(s, state);
      s.allocatePickIds(this.pickRanges);
      this.structures.push(s);
      this.root.add(s.object);
      this.pickRoot.add(s.pickObject);
    });
    const points = this.structures.reduce((n, s) => n + (s.kind === 'pointCloud' ? s.source.pointCount : 0), 0);
    this.fullFrameMs = 0;
    this.timeNextFullFrame = points >= LOD_MIN_POINTS;
    this.panel.root.classList.remove('tgv-empty');
    this.panel.setTitle(data.title);
    this.panel.showMessage(warnings.join('\n'), warnings.length ? 'warning' : '');
    this.panel.showStructures(this.structures);
    this.panel.showPick(null);
    this.setClipPlane(this.clip.axis, this.clip.fraction, this.clip.flip);
    if (sameScene) this.setCameraWorld(cameraWorld);
    else this.resetView();
    this.updateColorbars();
    this.requestRender();
    return { ok: true, warnings };
  }

  clear() {
    this.removeStructures();
    this.sceneData = null;
    this.panel.root.classList.add('tgv-empty');
    this.pickRanges.clear();
    this.panel.showStructures([]);
    this.panel.setTitle('');
    this.panel.showMessage('');
    this.panel.showPick(null);
    this.updateColorbars();
    this.requestRender();
  }

  removeStructures() {
    for (const s of this.structures) {
      this.root.remove(s.object);
      this.pickRoot.remove(s.pickObject);
      s.dispose();
    }
    this.structures = [];
  }

  // What the user set per structure (visibility, options, shown quantities), to carry over
  // to the same-named structure of the next run.
  rememberedState() {
    const m = new Map();
    for (const s of this.structures) {
      m.set(`${s.kind}:${s.name}`, {
        options: { ...s.options },
        colorQuantity: s.colorQuantity ? s.colorQuantity.name : null,
        vectors: s.vectorQuantities().filter((v) => v.visible).map((v) => v.name),
        userEdited: s.userEdited,
      });
    }
    return m;
  }

  restoreState(s, state) {
    if (!state.userEdited) return;  // nothing the user changed: the new file's settings rule
    for (const key of ['color', 'shading', 'edges', 'edgeColor', 'radius']) {
      if (state.options[key] !== s.options[key]) s.setOption(key, state.options[key]);
    }
    const stillThere = state.colorQuantity === null || s.colorQuantities().some((q) => q.name === state.colorQuantity);
    if (s.kind !== 'heatmap' && stillThere) s.setColorQuantity(state.colorQuantity);
    for (const v of s.vectorQuantities()) v.setVisible(state.vectors.includes(v.name));
    s.setVisible(state.options.visible);
    s.userEdited = true;
  }

  updateColorbars() {
    this.panel.showColorbars(this.structures.map((s) => s.colorbar()).filter(Boolean));
  }

  // ---------------------------------------------------------------- camera
  cameraWorld() {
    const c = this.centre;
    const p = this.camera.position;
    const t = this.controls.target;
    return {
      position: [p.x + c[0], p.y + c[1], p.z + c[2]],
      target: [t.x + c[0], t.y + c[1], t.z + c[2]],
      up: this.camera.up.toArray(),
      fov: this.camera.fov,
    };
  }

  setCameraWorld({ position, target, up, fov }) {
    const c = this.centre;
    const upChanged = !this.camera.up.equals(new THREE.Vector3(...up));
    this.camera.up.set(...up);
    this.camera.fov = fov;
    this.camera.position.set(position[0] - c[0], position[1] - c[1], position[2] - c[2]);
    if (upChanged) this.makeControls();
    this.controls.target.set(target[0] - c[0], target[1] - c[1], target[2] - c[2]);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.requestRender();
  }

  // Frame the bounding sphere in the free area (what the toolbar and the open structure
  // panel leave), keeping the current viewing direction.
  fitView() {
    const radius = Math.max(this.bounds.diagonal / 2, 1e-9);
    const dir = this.camera.position.clone().sub(this.controls.target);
    if (dir.lengthSq() === 0 || !Number.isFinite(dir.lengthSq())) dir.copy(DEFAULT_VIEW_DIRECTION);
    dir.normalize();
    this.applyViewOffset();
    const { h, free } = this.viewArea();
    const t = Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2);
    const halfV = Math.atan((t * free.height) / h);
    const halfH = Math.atan((t * free.width) / h);
    const distance = (1.08 * radius) / Math.sin(Math.min(halfV, halfH));
    this.controls.target.set(0, 0, 0);  // the bounds' centre is the local origin
    this.camera.position.copy(dir.multiplyScalar(distance));
    this.controls.update();
    this.fitted = true;   // until the camera is moved: a fitted view stays fitted on layout changes
    this.requestRender();
  }

  // The free area changed (the panel folded or unfolded, the view resized).
  layoutChanged() {
    if (this.fitted) this.fitView();
    else { this.applyViewOffset(); this.requestRender(); }
  }

  // The scene's own camera (plot.setCamera) if it has one, else the default framed view.
  resetView() {
    const cam = this.sceneData && this.sceneData.camera;
    if (cam) {
      this.setCameraWorld(cam);
      return;
    }
    if (!this.camera.up.equals(new THREE.Vector3(0, 0, 1))) {
      this.camera.up.set(0, 0, 1);
      this.makeControls();
    }
    this.camera.fov = 45;
    this.camera.updateProjectionMatrix();
    this.camera.position.copy(DEFAULT_VIEW_DIRECTION);
    this.controls.target.set(0, 0, 0);
    this.fitView();
  }

  // Near and far planes that follow the view, so depth precision holds both when the whole
  // scene is framed and when the camera is inside it.
  updateClippingRange() {
    const r = Math.max(this.bounds.diagonal / 2, 1e-9);
    const d = this.camera.position.length();
    this.camera.near = Math.max(d - 1.5 * r, Math.max(d, r) * 1e-4);
    this.camera.far = d + 1.5 * r;
    this.camera.updateProjectionMatrix();
  }

  // ---------------------------------------------------------------- clipping plane
  // axis 'off' | 'x' | 'y' | 'z'; fraction in [0, 1] across the scene's extent along that
  // axis; the part beyond the plane is cut away (flip: the part before it).
  setClipPlane(axis, fraction = 0.5, flip = false) {
    this.clip = { axis, fraction, flip };
    const k = { x: 0, y: 1, z: 2 }[axis];
    if (k === undefined) {
      this.renderer.clippingPlanes = [];
    } else {
      const { min, max } = this.bounds;
      const world = min[k] + fraction * (max[k] - min[k]);
      const local = world - this.centre[k];
      const normal = new THREE.Vector3();
      normal.setComponent(k, flip ? 1 : -1);
      // three keeps the side where normal . p + constant >= 0.
      this.clipPlane.set(normal, flip ? -local : local);
      this.renderer.clippingPlanes = [this.clipPlane];
    }
    this.requestRender();
  }

  // The view's size and its free rectangle (CSS pixels from the view's top left): the part
  // the toolbar and the open structure panel do not cover.
  viewArea() {
    const w = Math.max(1, this.panel.root.clientWidth);
    const h = Math.max(1, this.panel.root.clientHeight);
    const { top, left } = this.panel.reservedInsets();
    const l = Math.min(left, 0.6 * w);
    const t = Math.min(top, 0.5 * h);
    return { w, h, free: { left: l, top: t, width: w - l, height: h - t } };
  }

  // The projection's centre at the free rectangle's centre (three's view offset), so the
  // scene's centre, the orbit target, sits in the middle of what is visible.
  applyViewOffset() {
    const { w, h, free } = this.viewArea();
    const dx = free.left / 2;
    const dy = free.top / 2;
    if (dx === 0 && dy === 0) this.camera.clearViewOffset();
    else this.camera.setViewOffset(w, h, -dx, -dy, w, h);
    this.camera.updateProjectionMatrix();
  }

  // Client coordinates of the free area's centre: where the fitted scene's centre is drawn.
  viewCentre() {
    const r = this.canvas.getBoundingClientRect();
    const { free } = this.viewArea();
    return { x: r.left + free.left + free.width / 2, y: r.top + free.top + free.height / 2 };
  }

  // ---------------------------------------------------------------- drawing
  resize() {
    const w = Math.max(1, this.panel.root.clientWidth);
    const h = Math.max(1, this.panel.root.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.panel.layout(w);
    this.layoutChanged();
  }

  cameraMoved() {
    this.fitted = false;
    this.cameraMoving = true;
    clearTimeout(this.restTimer);
    this.restTimer = setTimeout(() => { this.cameraMoving = false; this.requestRender(); }, REST_MS);
    this.requestRender();
  }

  requestRender() {
    if (this.frameRequested || this.disposed) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
      if (!this.disposed) this.renderNow();
    });
  }

  prepareFrame() {
    this.updateClippingRange();
    this.shared.pointScale.value = pixelsPerUnitAtUnitDistance(this.camera, this.renderer.getDrawingBufferSize(new THREE.Vector2()).y);
  }

  renderNow() {
    const t0 = performance.now();
    this.prepareFrame();
    const sampled = this.cameraMoving && this.fullFrameMs > FRAME_BUDGET_MS;
    const detail = sampled ? Math.max(MIN_DETAIL, (0.8 * FRAME_BUDGET_MS) / this.fullFrameMs) : null;
    for (const s of this.structures) if (s.setDetail) s.setDetail(detail);
    this.renderer.setRenderTarget(null);
    this.renderer.render(this.scene, this.camera);
    if (this.timeNextFullFrame && !sampled) {
      // Once per scene with many points: wait for the GPU (a one-pixel read) to learn what a
      // full frame costs, which decides whether moving the camera draws a sample.
      const gl = this.renderer.getContext();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
      this.fullFrameMs = performance.now() - t0;
      this.timeNextFullFrame = false;
    }
    this.lastFrameMs = performance.now() - t0;
  }

  // Diagnostic for benchmarks: renders `frames` frames while orbiting the camera a little
  // each frame, waits for the GPU after each (a one-pixel read forces completion, or the
  // numbers would time command submission only) and returns milliseconds per frame.
  //   moving: time the frames drawn while the camera moves (the level-of-detail sample
  //           when full frames are slow) instead of full frames.
  measureFrameTime({ frames = 20, moving = false } = {}) {
    const gl = this.renderer.getContext();
    const pixel = new Uint8Array(4);
    const times = [];
    for (let i = 0; i < frames; i++) {
      this.camera.position.applyAxisAngle(this.camera.up, (2 * Math.PI) / 360);
      this.controls.update();
      clearTimeout(this.restTimer);
      this.cameraMoving = moving;
      const t0 = performance.now();
      this.renderNow();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      times.push(performance.now() - t0);
    }
    if (moving) this.cameraMoved();  // rests (and draws in full) REST_MS from now
    times.sort((a, b) => a - b);
    const mean = times.reduce((a, b) => a + b, 0) / times.length;
    return { frames, meanMs: mean, medianMs: times[times.length >> 1], minMs: times[0], maxMs: times[times.length - 1] };
  }

  // ---------------------------------------------------------------- picking
  // Picks at a viewport point (client coordinates, as in a mouse event): renders the id
  // pass, reads the pixels around the point, and reports the nearest element (picking.js).
  // Returns the info (also sent to onPick listeners and shown in the panel) or null.
  pickAt(clientX, clientY) {
    const rect = this.canvas.getBoundingClientRect();
    const size = this.renderer.getDrawingBufferSize(new THREE.Vector2());
    const sx = size.x / rect.width;
    const sy = size.y / rect.height;
    const px = Math.floor((clientX - rect.left) * sx);
    const pyTop = Math.floor((clientY - rect.top) * sy);
    const py = size.y - 1 - pyTop;  // GL rows count from the bottom
    if (px < 0 || py < 0 || px >= size.x || py >= size.y) return null;
    const info = this.pickPixel(px, py, size);
    this.panel.showPick(info);
    for (const fn of this.pickListeners) fn(info);
    this.container.dispatchEvent(new CustomEvent('tgvis-pick', { detail: info }));
    return info;
  }

  // Big point clouds (LOD_MIN_POINTS or more) are picked on the CPU (picking.js,
  // pickPointOnCpu) and left out of the id pass, whose cost on a software rasteriser is a
  // full frame of every point; everything else goes through the id pass. The nearer of the
  // two answers wins, as the depth test would decide.
  pickPixel(px, py, size) {
    const half = (PICK_WINDOW - 1) / 2;
    const bigClouds = this.structures.filter((s) => s.visible && s.kind === 'pointCloud' && s.source.pointCount >= LOD_MIN_POINTS);
    for (const s of bigClouds) s.pickObject.visible = false;
    const gpu = this.pickWithIdPass(px, py, size, half);
    for (const s of bigClouds) s.pickObject.visible = true;
    const candidates = gpu ? [gpu] : [];
    if (bigClouds.length) {
      this.camera.updateMatrixWorld();
      const viewProjection = new THREE.Matrix4().multiplyMatrices(this.camera.projectionMatrix, this.camera.matrixWorldInverse).elements;
      const scale = this.shared.pointScale.value;
      const plane = this.renderer.clippingPlanes.length ? this.clipPlane : null;
      const keep = plane ? (x, y, z) => plane.normal.x * x + plane.normal.y * y + plane.normal.z * z + plane.constant >= 0 : null;
      for (const s of bigClouds) {
        const r = s.options.radius;
        // The pick sprite is at least 3 pixels wide (materials.js), so at least 1.5 in radius.
        const hit = pickPointOnCpu(s.positionsLocal, viewProjection, size.x, size.y, px, py, (w) => Math.max(1.5, (r * scale) / w), half, keep);
        if (hit) candidates.push({ structure: s, part: 'point', index: hit.index, depth: hit.depth, covers: hit.screenDistance <= Math.max(1.5, (r * scale) / hit.depth), hx: px, hy: py });
      }
    }
    if (!candidates.length) return null;
    const covering = candidates.filter((c) => c.covers);
    const best = covering.length ? covering.reduce((a, b) => (b.depth < a.depth ? b : a)) : candidates[0];
    const ray = this.worldRay(best.hx, best.hy, size);
    const detail = best.detail || best.structure.describePick(best.part, best.index, ray);
    if (!detail) return null;
    return { structure: best.structure.name, structureKind: best.structure.kind, ...detail };
  }

  // The id pass (picking.js): renders the pick scene, reads the window around (px, py) and
  // returns {structure, part, index, detail, depth, covers, hx, hy} for the nearest id, or null.
  pickWithIdPass(px, py, size, half) {
    if (!this.structures.some((s) => s.visible && s.pickObject.visible)) return null;
    if (!this.pickTarget) {
      this.pickTarget = new THREE.WebGLRenderTarget(size.x, size.y, { depthBuffer: true, samples: 0 });
    } else if (this.pickTarget.width !== size.x || this.pickTarget.height !== size.y) {
      this.pickTarget.setSize(size.x, size.y);
    }
    const x0 = Math.max(0, px - half);
    const y0 = Math.max(0, py - half);
    const w = Math.min(size.x, px + half + 1) - x0;
    const h = Math.min(size.y, py + half + 1) - y0;
    const pixels = new Uint8Array(4 * w * h);
    const clearColor = this.renderer.getClearColor(new THREE.Color());
    const clearAlpha = this.renderer.getClearAlpha();
    this.prepareFrame();
    this.renderer.setRenderTarget(this.pickTarget);
    this.renderer.setClearColor(0x000000, 0);
    this.renderer.clear();
    this.renderer.render(this.pickScene, this.camera);
    this.renderer.readRenderTargetPixels(this.pickTarget, x0, y0, w, h, pixels);
    this.renderer.setRenderTarget(null);
    this.renderer.setClearColor(clearColor, clearAlpha);
    // nearestPickInWindow measures from the window's centre; a window clipped at the canvas
    // edge is not centred on the cursor, so shift the answer back.
    const hit = nearestPickInWindow(pixels, w, h);
    if (!hit) return null;
    const found = this.pickRanges.find(hit.id);
    if (!found) return null;
    const hx = x0 + (w - 1) / 2 + hit.dx;
    const hy = y0 + (h - 1) / 2 + hit.dy;
    const { structure, part } = found.owner;
    const detail = structure.describePick(part, found.index, this.worldRay(hx, hy, size));
    if (!detail) return null;
    // View depth of the hit, to compare with CPU-picked points.
    const c = this.centre;
    const local = new THREE.Vector3(detail.position[0] - c[0], detail.position[1] - c[1], detail.position[2] - c[2]);
    const depth = -local.applyMatrix4(this.camera.matrixWorldInverse).z;
    return { structure, part, index: found.index, detail, depth, covers: hx === px && hy === py, hx, hy };
  }

  // The ray through drawing-buffer pixel (x, y from the bottom) in world coordinates.
  worldRay(x, y, size) {
    const ndc = new THREE.Vector2(((x + 0.5) / size.x) * 2 - 1, ((y + 0.5) / size.y) * 2 - 1);
    const raycaster = new THREE.Raycaster();
    raycaster.setFromCamera(ndc, this.camera);
    const o = raycaster.ray.origin;
    const d = raycaster.ray.direction;
    const c = this.centre;
    return { origin: [o.x + c[0], o.y + c[1], o.z + c[2]], direction: [d.x, d.y, d.z] };
  }

  onPick(fn) {
    this.pickListeners.add(fn);
    return () => this.pickListeners.delete(fn);
  }

  // ---------------------------------------------------------------- output
  // A PNG of the current view. The frame is drawn and read in the same task: the canvas's
  // drawing buffer is not preserved between frames (preserving it costs every frame).
  screenshot() {
    return new Promise((resolve, reject) => {
      this.cameraMoving = false;
      this.renderNow();
      this.canvas.toBlob((blob) => (blob ? resolve(blob) : reject(new Error('the canvas gave no image'))), 'image/png');
    });
  }

  // The visible structures as glTF binary, in world coordinates (the centre is put back as
  // the root node's translation). Point clouds become glTF points, tubes and arrows
  // instanced meshes (EXT_mesh_gpu_instancing), heatmaps textured quads.
  async exportGLB() {
    const root = new THREE.Group();
    root.name = (this.sceneData && this.sceneData.title) || 'tgvis scene';
    root.position.set(...this.centre);
    for (const s of this.structures) {
      if (!s.visible) continue;
      const obj = s.exportObject();
      if (!obj) continue;
      for (const v of s.vectorQuantities()) {
        if (v.visible && v.mesh && v.mesh.count > 0) {
          const arrows = new THREE.InstancedMesh(v.mesh.geometry, new THREE.MeshStandardMaterial({ color: v.mesh.material.color }), v.mesh.count);
          arrows.instanceMatrix = v.mesh.instanceMatrix;
          arrows.name = v.mesh.name;
          obj.add(arrows);
        }
      }
      root.add(obj);
    }
    root.updateMatrixWorld(true);
    const glb = await new GLTFExporter().parseAsync(root, { binary: true, onlyVisible: true });
    return new Blob([glb], { type: 'model/gltf-binary' });
  }

  dispose() {
    this.disposed = true;
    clearTimeout(this.restTimer);
    this.resizeObserver.disconnect();
    this.removeStructures();
    this.controls.dispose();
    if (this.pickTarget) this.pickTarget.dispose();
    this.renderer.dispose();
    this.panel.dispose();
    this.pickListeners.clear();
  }
}

function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
