// The viewer panel: the three.js viewer (web/viewer/viewer.js, built by another branch,
// interface createViewer(el, {theme}) -> {showScene(arrayBuffer, {keepCamera}) -> {ok, error},
// clear(), dispose(), setTheme(t), cameraWorld(), setCameraWorld(camera)})
// when the build has it, else a plain list of the scene's structures read by tgvis.js, so a
// program's plot output is visible and checked either way.
import { parseTgvis, TgvisError } from '../tgvis.js';

export async function createViewerPanel(container, { hasViewer, theme }) {
  const title = document.createElement('div');
  title.className = 'viewer-title';
  title.textContent = 'Viewer: no scene yet (programs that plot write .tgvis files)';
  const body = document.createElement('div');
  body.className = 'viewer-body';
  container.append(title, body);

  let viewer = null;
  let viewerError = null;
  if (hasViewer) {
    try {
      // a URL the bundler leaves alone: viewer.js is its own bundle (three.js inside)
      const { createViewer } = await import(new URL('viewer/viewer.js', document.baseURI).href);
      viewer = createViewer(body, { theme });
    } catch (e) {
      viewerError = `3-D viewer failed to load (${e.message}); showing the scene's structures instead`;
    }
  }

  const summary = (s) => {
    const q = s.quantities?.length ? `, ${s.quantities.map((x) => `${x.kind} "${x.name}" on ${x.on}`).join(', ')}` : '';
    switch (s.kind) {
      case 'surfaceMesh': return `${s.vertexCount} vertices, ${s.faceCount} faces${q}`;
      case 'pointCloud': return `${s.pointCount} points${q}`;
      case 'curveNetwork': return `${s.nodeCount} nodes, ${s.edgeCount} edges${q}`;
      case 'heatmap': return `${s.nx} x ${s.ny} values, colormap ${s.colormap}`;
      default: return s.kind;
    }
  };

  return {
    get hasViewer() { return viewer !== null; },
    // {position, target, up, fov} in scene coordinates (what a share link carries)
    camera() { return viewer?.cameraWorld?.() ?? null; },
    setCamera(camera) {
      const ok = camera && ['position', 'target', 'up'].every((k) => Array.isArray(camera[k]) && camera[k].length === 3 &&
        camera[k].every(Number.isFinite)) && Number.isFinite(camera.fov);
      if (ok) viewer?.setCameraWorld?.(camera);   // a link's camera is untrusted input too
    },
    setTheme(t) { viewer?.setTheme?.(t); },
    // bytes: ArrayBuffer of a .tgvis file. Throws TgvisError for a malformed file.
    show(name, bytes, { keepCamera = true } = {}) {
      let scene;
      try {
        scene = parseTgvis(bytes);
      } catch (e) {
        title.textContent = `Viewer: ${name} cannot be shown`;
        body.replaceChildren(Object.assign(document.createElement('div'), {
          className: 'viewer-error', textContent: e instanceof TgvisError ? e.message : String(e),
        }));
        viewer?.clear();
        throw e;
      }
      title.textContent = `Viewer: ${name}${scene.title ? ` — ${scene.title}` : ''}`;
      title.dataset.scene = name;
      if (viewer) {
        const shown = viewer.showScene(bytes, { keepCamera });
        if (shown && shown.ok === false) throw new TgvisError(shown.error ?? 'the viewer could not show the scene');
        return scene;
      }
      const list = document.createElement('ul');
      list.className = 'scene-structures';
      for (const s of scene.structures) {
        const li = document.createElement('li');
        li.dataset.kind = s.kind;
        li.innerHTML = '<b></b> <span class="kind"></span>: <span class="what"></span>';
        li.querySelector('b').textContent = s.name;
        li.querySelector('.kind').textContent = s.kind;
        li.querySelector('.what').textContent = summary(s);
        list.append(li);
      }
      const note = document.createElement('p');
      note.className = 'viewer-note';
      note.textContent = viewerError ?? 'The 3-D viewer is not in this build; the scene holds:';
      body.replaceChildren(note, list);
      for (const w of scene.warnings ?? []) body.append(Object.assign(document.createElement('p'), { className: 'viewer-note', textContent: `warning: ${w}` }));
      return scene;
    },
    clear() {
      viewer?.clear();
      if (!viewer) body.replaceChildren();
      title.textContent = 'Viewer: no scene';
      delete title.dataset.scene;
    },
  };
}
