// The viewer panel: the three.js viewer (web/viewer/viewer.js, built by another branch,
// interface createViewer(el, {theme}) -> {showScene(arrayBuffer, {keepCamera}) -> {ok, error},
// clear(), dispose(), setTheme(t), cameraWorld(), setCameraWorld(camera)})
// when the build has it, else a plain list of the scene's structures read by tgvis.js, so a
// program's plot output is visible and checked either way.
import { parseTgvis, TgvisError } from '../tgvis.js';

// The empty viewer says why it is empty and what to do: before any run, after a run that
// wrote no scene (the previous run's scene is not left standing), stopped or failed runs.
const PLOT_HINT = 'plot p("title");\np.addSurfaceMesh("mesh", m);\np.save("scene.tgvis");';
const EMPTY = {
  start: ['No scene yet', 'Programs that plot save .tgvis scenes; the last one a run writes shows here.'],
  'no-scene': ['No scene: this run wrote no .tgvis', 'Use plot … save(...) to see geometry here:'],
  stopped: ['No scene: the run was stopped before it wrote a .tgvis', 'Run it again to the end, or save the plot earlier:'],
  error: ['No scene: the run failed before it wrote a .tgvis', 'Fix the error (see the terminal) and run again.'],
  compile: ['No scene: the program does not compile', 'Fix the problems marked in the editor and run again.'],
};

// actions: {run(), examples()} behind the empty state's buttons
export async function createViewerPanel(container, { hasViewer, theme, actions = {} }) {
  const title = document.createElement('div');
  title.className = 'viewer-title';
  const body = document.createElement('div');
  body.className = 'viewer-body';
  const empty = document.createElement('div');
  empty.className = 'viewer-empty';
  empty.setAttribute('role', 'note');
  empty.innerHTML = `<svg class="viewer-empty-icon" viewBox="0 0 48 48" aria-hidden="true"><path d="M24 5 41 14.5v19L24 43 7 33.5v-19Z M7 14.5 24 24l17-9.5 M24 24v19" /></svg>
    <h3></h3><p class="why"></p><code class="plot-hint"></code>
    <div class="viewer-empty-actions"><button class="empty-run" title="Run the current file (Ctrl/Cmd+Enter)">▶ Run <kbd>Ctrl+Enter</kbd></button>
    <button class="empty-examples" title="Open an example that plots">Open an example</button></div>`;
  empty.querySelector('.plot-hint').textContent = PLOT_HINT;
  empty.querySelector('.empty-run').onclick = () => actions.run?.();
  empty.querySelector('.empty-examples').onclick = (e) => { e.stopPropagation(); actions.examples?.(); };
  const problem = Object.assign(document.createElement('div'), { className: 'viewer-error', hidden: true });
  container.append(title, body, empty, problem);
  function showEmpty(reason) {
    const [head, why] = EMPTY[reason] ?? EMPTY.start;
    title.textContent = reason === 'start' ? 'Viewer' : 'Viewer: no scene';
    delete title.dataset.scene;
    empty.dataset.reason = reason;
    empty.querySelector('h3').textContent = head;
    empty.querySelector('.why').textContent = why;
    empty.querySelector('.plot-hint').hidden = !['start', 'no-scene', 'stopped'].includes(reason);
    empty.hidden = false;
    problem.hidden = true;
  }
  showEmpty('start');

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
      empty.hidden = true;
      problem.hidden = true;
      try {
        scene = parseTgvis(bytes);
      } catch (e) {
        title.textContent = `Viewer: ${name} cannot be shown`;
        delete title.dataset.scene;
        // over the viewer, not instead of it: the next good scene draws in the same viewer
        problem.textContent = e instanceof TgvisError ? e.message : String(e);
        problem.hidden = false;
        if (viewer) viewer.clear(); else body.replaceChildren();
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
    // Empties the viewer and says why: reason 'start' | 'no-scene' | 'stopped' | 'error' | 'compile'.
    clear(reason = 'no-scene') {
      viewer?.clear();
      if (!viewer) body.replaceChildren();
      showEmpty(reason);
    },
    get emptyReason() { return empty.hidden ? null : empty.dataset.reason; },
  };
}
