// The standalone viewer page (demo.html): opens a .tgvis file from the file picker, by drag
// and drop, or from ?scene=URL, and shows it. window.tgvisViewer is the viewer, for the
// browser tests and for poking at it from the console.
import { createViewer } from './viewer.js';

const container = document.getElementById('viewer');
const status = document.getElementById('status');
const keepCamera = document.getElementById('keep-camera');
const viewer = createViewer(container, { theme: 'dark' });
window.tgvisViewer = viewer;

function show(buffer, label) {
  const t0 = performance.now();
  const result = viewer.showScene(buffer, { keepCamera: keepCamera.checked });
  status.textContent = result.ok
    ? `${label}: ${(buffer.byteLength / 1e6).toFixed(2)} MB, shown in ${(performance.now() - t0).toFixed(0)} ms`
    : `${label}: not shown`;
  return result;
}

async function openFile(file) {
  if (file) show(await file.arrayBuffer(), file.name);
}

document.getElementById('file').addEventListener('change', (e) => openFile(e.target.files[0]));
document.getElementById('light').addEventListener('change', (e) => {
  viewer.setTheme(e.target.checked ? 'light' : 'dark');
});
container.addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dragging'); });
container.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
container.addEventListener('drop', (e) => {
  e.preventDefault();
  document.body.classList.remove('dragging');
  openFile(e.dataTransfer.files[0]);
});

const sceneUrl = new URLSearchParams(location.search).get('scene');
if (sceneUrl) {
  fetch(sceneUrl).then((r) => {
    if (!r.ok) throw new Error(`${r.status} ${r.statusText}`);
    return r.arrayBuffer();
  }).then((b) => show(b, sceneUrl), (e) => { status.textContent = `${sceneUrl}: ${e.message}`; });
}
