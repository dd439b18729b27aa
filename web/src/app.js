// tgLang Studio: the page. Loads in stages: this module (toolbar, files, terminal, engine
// worker) makes the page usable with a plain text editor; Monaco (monaco_editor.js) replaces
// it when it has loaded; the engine's wasm compiles in its worker meanwhile.
import './app.css';
import { EngineClient, STOP_GRACE_MS } from './engine_client.js';
import { createTerminal, ansi } from './terminal.js';
import { createViewerPanel } from './viewer_panel.js';
import * as project from './project.js';
import { UserError, isText, extension, checkPath, importUpdates } from './project.js';

const $ = (id) => document.getElementById(id);
const timings = { start: performance.now() };
const CHECK_DELAY_MS = 350;
const SAVE_DELAY_MS = 250;

const DEFAULT_FILES = new Map([
  ['main.tg', `// Welcome to tgLang Studio. Ctrl/Cmd+Enter runs, Esc stops.
import "lib.tg" as lib;

for i from 1 through 5 {
    print(i, "squared is", lib::square(i));
}
`],
  ['lib.tg', `// A second file: main.tg imports it.
func square(int x) -> int {
    return x * x;
}
`],
]);

// ---------------------------------------------------------------- state
const state = {
  files: new Map(),       // path -> string (text) | Uint8Array (binary input)
  open: [],               // tab order
  active: null,           // the shown file
  outputs: new Map(),     // path -> {data: Uint8Array, size} of the last run
  theme: localStorage.getItem('tglang-theme') ?? 'dark',
  camera: null,           // from a share link: applied to the first scene shown
};
let editor = null;        // the Monaco wrapper once loaded
let lastRun = null;

const client = new EngineClient(new URL('engine.worker.js', document.baseURI));
const terminal = createTerminal($('terminal'), {
  onLink: (file, line, col) => openFile(file, { line, col }),
  isFile: (p) => state.files.has(p),
  replEval: (input) => replEval(input),
  replComplete: (text) => client.replComplete(text).catch(() => true),
  onInterrupt: () => stop(),
}, { theme: state.theme });
const viewerPromise = fetch('build-info.json').then((r) => r.json()).catch(() => ({}))
  .then((info) => createViewerPanel($('viewer'), {
    hasViewer: !!info.hasViewer, theme: state.theme,
    actions: { run: () => run(), examples: () => toggleGallery(true) },
  }));

let statusFromCheck = false;   // the status line shows the checker's problems (a check may replace it)
let statusFromRun = false;     // it shows how the last run ended (an edit makes that stale)
function setStatus(text, fromCheck = false, fromRun = false) {
  $('status').textContent = text;
  statusFromCheck = fromCheck;
  statusFromRun = fromRun;
}
function showBanner(text) {
  $('banner').textContent = text;
  $('banner').hidden = !text;
}
// Every user-facing failure goes through here: a message, never a broken page.
function report(e, what) {
  const message = e instanceof UserError ? e.message : `${what}: ${e?.message ?? e}`;
  terminal.write(ansi('31', message) + '\r\n');
  setStatus(message);
  return message;
}

// ---------------------------------------------------------------- autosave
let saveTimer = null;
let saveFailureReported = false;
function scheduleSave() {
  if (readOnly) return;   // another tab edits the project (see "one editing tab")
  clearTimeout(saveTimer);
  $('save-state').textContent = 'editing…';
  saveTimer = setTimeout(saveNow, SAVE_DELAY_MS);
}
async function saveNow() {
  clearTimeout(saveTimer);
  if (readOnly) return;
  try {
    await project.save({ files: [...state.files], open: state.open, active: state.active, args: $('args').value, savedAt: Date.now() });
    $('save-state').textContent = 'saved';
    localStorage.removeItem(PENDING_KEY);
    saveFailureReported = false;
    channel?.postMessage({ type: 'saved' });   // read-only tabs follow
  } catch (e) {
    $('save-state').textContent = 'not saved';
    // once per failure streak, not at every keystroke
    if (!saveFailureReported) report(e, 'autosave failed (the project is only in this tab; download a zip to keep it)');
    saveFailureReported = true;
  }
}
// IndexedDB is asynchronous and a closing page may not finish a write: the text files also go
// to localStorage synchronously when the page goes away, and win at start-up if newer.
const PENDING_KEY = 'tglang-pending-edits';
function savePendingSync() {
  if (readOnly || $('save-state').textContent === 'saved') return;
  try {
    const text = [...state.files].filter(([, d]) => typeof d === 'string');
    localStorage.setItem(PENDING_KEY, JSON.stringify({ savedAt: Date.now(), files: text, active: state.active, open: state.open }));
  } catch { /* over the quota: IndexedDB's copy is what there is */ }
}
function takePending(saved) {
  let pending = null;
  try { pending = JSON.parse(localStorage.getItem(PENDING_KEY) ?? 'null'); } catch { /* damaged: ignore */ }
  localStorage.removeItem(PENDING_KEY);
  if (!pending || !Array.isArray(pending.files) || !(pending.savedAt > (saved?.savedAt ?? 0))) return saved;
  const files = new Map(saved?.files ?? []);
  for (const [p, d] of pending.files) if (typeof p === 'string' && typeof d === 'string') files.set(p, d);
  return { ...saved, files: [...files], active: pending.active, open: pending.open, savedAt: pending.savedAt };
}
// The last run's outputs (.tgvis, .off, ...) under their own key, written when a run (or a
// new project) changes them, not at every keystroke: a reload lists them again.
async function saveOutputs() {
  if (readOnly) return;
  try {
    await project.save({ outputs: project.outputsToSave([...state.outputs.values()]), savedAt: Date.now() }, 'current-outputs');
  } catch (e) {
    report(e, 'the outputs could not be autosaved');
  }
}
async function restoreOutputs() {
  let saved = null;
  try { saved = await project.loadSaved('current-outputs'); } catch { /* none */ }
  const list = Array.isArray(saved?.outputs) ? saved.outputs.filter((o) => typeof o?.path === 'string' && o.data instanceof Uint8Array) : [];
  state.outputs = new Map(list.map((o) => [o.path, { path: o.path, size: o.size ?? o.data.byteLength, data: o.data, kept: true }]));
  renderOutputs();
  const scenes = list.filter((o) => o.path.endsWith('.tgvis'));
  if (scenes.length) viewScene(scenes[scenes.length - 1].path);
}

// ---------------------------------------------------------------- one editing tab
// Tabs of the Studio share one autosave. One tab edits (it holds a Web Lock); another is
// read-only and follows the editing tab's saves, until the user moves editing to it ("Edit
// here instead": the editing tab saves, becomes read-only and hands the lock over) or the
// editing tab closes (the lock passes by itself). No tab overwrites another's edits.
const LOCK_NAME = 'tglang-studio-project';
const LOCK_WAIT_MS = 400;   // a reload's new page may start before the old one let go
const channel = typeof BroadcastChannel === 'function' ? new BroadcastChannel('tglang-studio') : null;
let readOnly = false;
let releaseLock = null;
let lockQueued = false;

function holdLock() { return new Promise((resolve) => { releaseLock = resolve; }); }

// Resolves true if this tab holds the lock within `waitMs`; else false, and the request stays
// queued: when it is granted later, onLater() runs (this tab then edits).
function requestLock(waitMs, onLater) {
  if (!navigator.locks) return Promise.resolve(true);   // no Web Locks: nothing to coordinate with
  return new Promise((resolve) => {
    let decided = false;
    const timer = setTimeout(() => { decided = true; resolve(false); }, waitMs);
    lockQueued = true;
    navigator.locks.request(LOCK_NAME, (lock) => {
      lockQueued = false;
      clearTimeout(timer);
      if (!decided) { decided = true; resolve(true); } else onLater();
      return holdLock();
    }).catch((e) => {   // stolen by a tab that could not reach this one
      lockQueued = false;
      if (e?.name === 'AbortError') becomeReadOnly('Another tab took over editing this project');
    });
  });
}

function setReadOnly(on, text = '') {
  readOnly = on;
  document.body.classList.toggle('read-only', on);
  $('tab-lock').hidden = !on;
  $('tab-lock-text').textContent = text;
  if ($('plain-editor')) $('plain-editor').readOnly = on;   // until Monaco replaces it
  editor?.setReadOnly(on);
  $('args').readOnly = on;
  if (on) { clearTimeout(saveTimer); $('save-state').textContent = 'read-only'; }
}

// Project changes in a read-only tab are refused with the way out.
function refuseReadOnly() {
  if (readOnly) report(new UserError('this tab is read-only (the project is edited in another tab): press "Edit here instead" first'));
  return readOnly;
}

function becomeReadOnly(why) {
  setReadOnly(true, `${why}: this tab is read-only and shows that tab's saved work.`);
  if (!lockQueued) requestLock(0, () => becomeEditor('The other tab closed'));
}

async function becomeEditor(why) {
  let saved = null;
  try { saved = takePending(await project.loadSaved()); } catch (e) { report(e, 'the saved project cannot be read'); }
  setReadOnly(false);
  if (shareUnsaved) {
    // a share link opened while read-only: it becomes the project now, the saved one is kept
    shareUnsaved = false;
    if (saved) await project.save(saved, 'before-share').catch(() => {});
    scheduleSave();
    saveOutputs();
  } else {
    if (saved?.files?.length) applySaved(saved);
    await restoreOutputs();
    $('save-state').textContent = 'saved';
  }
  terminal.info(`${why}: this tab edits the project now.`);
}
let shareUnsaved = false;   // a share link was opened in a read-only tab (not saved yet)

// Shows a saved project; keepView: stay on the file shown (a read-only tab following).
function applySaved(saved, { keepView = false } = {}) {
  const files = new Map(saved.files.filter(([p, d]) => typeof p === 'string' && (typeof d === 'string' || d instanceof Uint8Array)));
  if (!files.size) return false;
  if (keepView && files.size === state.files.size && [...files].every(([p, d]) => state.files.get(p) === d)) return true;
  const outputs = state.outputs;
  const view = keepView && files.has(state.active) ? { open: state.open.filter((p) => files.has(p)), active: state.active } : saved;
  setProject(files, view);
  if (keepView) { state.outputs = outputs; renderOutputs(); }
  if (typeof saved.args === 'string') $('args').value = saved.args;
  return true;
}

async function takeOverEditing() {
  if (!readOnly) return;
  $('tab-lock-take').disabled = true;
  $('tab-lock-text').textContent = 'Asking the other tab to save and hand over…';
  channel?.postMessage({ type: 'take-over' });
  // the other tab answers by saving and releasing the lock, which grants this tab's queued
  // request (becomeEditor)
  await new Promise((r) => setTimeout(r, 3000));
  if (readOnly) $('tab-lock-text').textContent = 'The other tab does not answer (is it frozen?): close or reload it, then this tab edits.';
}
$('tab-lock-take').onclick = () => takeOverEditing().finally(() => { $('tab-lock-take').disabled = false; });

let followTimer = null;
channel?.addEventListener('message', async (e) => {
  if (e.data?.type === 'take-over' && !readOnly && releaseLock) {
    await saveNow();
    setReadOnly(true, 'Editing moved to another tab: this tab is read-only and shows that tab\'s saved work.');
    const release = releaseLock;
    releaseLock = null;
    release();
    requestLock(0, () => becomeEditor('The other tab closed'));
  } else if (e.data?.type === 'saved' && readOnly) {
    clearTimeout(followTimer);   // a burst of saves: read once it settles
    followTimer = setTimeout(async () => {
      try { const saved = await project.loadSaved(); if (readOnly && saved?.files) applySaved(saved, { keepView: true }); } catch { /* the next save tries again */ }
    }, 100);
  }
});

addEventListener('pagehide', () => { savePendingSync(); saveNow(); });
document.addEventListener('visibilitychange', () => { if (document.visibilityState === 'hidden') saveNow(); });

// ---------------------------------------------------------------- files and tabs
function setProject(files, { open, active } = {}) {
  for (const p of state.open) editor?.close(p);
  state.files = files;
  const tg = [...files.keys()].filter((p) => isText(p));
  state.open = (open ?? tg.slice(0, 4)).filter((p) => files.has(p) && isText(p));
  state.active = files.has(active) && isText(active) ? active : state.open[0] ?? null;
  if (state.active && !state.open.includes(state.active)) state.open.push(state.active);
  state.outputs.clear();
  renderOutputs();
  renderFiles();
  renderTabs();
  showActive();
}

function renderFiles() {
  const list = $('file-list');
  list.replaceChildren();
  for (const [path, data] of [...state.files].sort(([a], [b]) => a.localeCompare(b))) {
    const li = document.createElement('li');
    li.dataset.path = path;
    li.className = path === state.active ? 'current' : '';
    const name = Object.assign(document.createElement('span'), { className: 'name', textContent: path, title: path });
    const size = Object.assign(document.createElement('span'), { className: 'size', textContent: typeof data === 'string' ? '' : formatBytes(data.byteLength) });
    const rename = Object.assign(document.createElement('button'), { textContent: '✎', title: `Rename ${path}`, className: 'rename' });
    const del = Object.assign(document.createElement('button'), { textContent: '✕', title: `Delete ${path}`, className: 'delete' });
    li.append(name, size, rename, del);
    if (path.endsWith('.tgvis')) {
      const view = Object.assign(document.createElement('button'), { textContent: 'view', title: `Show ${path} in the viewer`, className: 'view' });
      view.onclick = (e) => { e.stopPropagation(); viewBytes(path, data); };
      li.insertBefore(view, rename);
    }
    li.onclick = (e) => { if (e.target === li || e.target === name) { if (isText(path)) openFile(path); } };
    rename.onclick = () => inlineName(li, path, (to) => renameFile(path, to));
    del.onclick = () => {
      // two clicks: a stray click does not lose a file
      if (del.dataset.armed) { deleteFile(path); return; }
      del.dataset.armed = '1';
      del.textContent = 'delete?';
      setTimeout(() => { delete del.dataset.armed; del.textContent = '✕'; }, 3000);
    };
    list.append(li);
  }
}

// An inline name field (no window.prompt: it blocks the page and tests cannot type in it).
function inlineName(li, initial, commit) {
  const input = Object.assign(document.createElement('input'), { value: initial, className: 'name-input' });
  li.replaceChildren(input);
  input.focus();
  input.select();
  let done = false;
  const finish = (ok) => {
    if (done) return;
    done = true;
    if (ok && input.value.trim() && input.value.trim() !== initial) {
      try { commit(input.value); } catch (e) { report(e, 'name'); }
    }
    renderFiles();
  };
  input.onkeydown = (e) => { if (e.key === 'Enter') finish(true); if (e.key === 'Escape') finish(false); };
  input.onblur = () => finish(true);
}

function newFile() {
  if (refuseReadOnly()) return;
  const li = document.createElement('li');
  $('file-list').prepend(li);
  let n = 1;
  while (state.files.has(`new${n}.tg`)) n++;
  inlineName(li, '', (name) => {
    const path = checkPath(name.includes('.') ? name : `${name}.tg`);
    if (state.files.has(path)) throw new UserError(`'${path}' exists already`);
    state.files.set(path, '');
    openFile(path);
    scheduleSave();
  });
  li.querySelector('input').placeholder = `new${n}.tg`;
}

function renameFile(from, toName) {
  if (refuseReadOnly()) return;
  const to = checkPath(toName);
  if (state.files.has(to)) throw new UserError(`'${to}' exists already`);
  if (isText(from) !== isText(to)) throw new UserError(`'${from}' -> '${to}': keep the kind of file (text or binary)`);
  state.files.set(to, state.files.get(from));
  state.files.delete(from);
  editor?.close(from);
  state.open = state.open.map((p) => (p === from ? to : p));
  if (state.active === from) state.active = to;
  renderFiles();
  renderTabs();
  showActive();
  scheduleSave();
  if (to.endsWith('.tg') || from.endsWith('.tg')) offerImportUpdates(from, to);
}

// ---------------------------------------------------------------- imports across a rename
function offerImportUpdates(from, to) {
  const updates = importUpdates(state.files, from, to);
  if (!updates.length) return;
  const names = updates.map((u) => u.path).join(', ');
  const n = updates.reduce((k, u) => k + u.lines, 0);
  askUser(`${from} was renamed to ${to}: ${n} import line${n > 1 ? 's' : ''} in ${names} still name${n > 1 ? '' : 's'} the old path. Update ${n > 1 ? 'them' : 'it'}?`,
    'Update imports', 'Leave them').then((yes) => {
    if (!yes || readOnly) return;
    // again now: the texts may have changed while the question was open
    const now = importUpdates(state.files, from, to);
    for (const u of now) {
      state.files.set(u.path, u.text);
      editor?.replaceText(u.path, u.text);
    }
    if (!editor && state.active && now.some((u) => u.path === state.active)) showActive();
    terminal.info(`updated the imports of ${to} in ${now.map((u) => u.path).join(', ')}`);
    scheduleSave();
    scheduleCheck();
  });
}

// A question in a bar under the toolbar (not window.confirm: it blocks the page); a newer
// question replaces an unanswered one (which counts as "no").
let pendingQuestion = null;
function askUser(text, yes, no) {
  pendingQuestion?.(false);
  const box = $('confirm-box');
  $('confirm-text').textContent = text;
  $('confirm-ok').textContent = yes;
  $('confirm-cancel').textContent = no;
  box.hidden = false;
  // no focus on "yes": the Enter that finished the rename would press it
  return new Promise((resolve) => {
    pendingQuestion = (answer) => {
      pendingQuestion = null;
      box.hidden = true;
      resolve(answer);
    };
  });
}
$('confirm-ok').onclick = () => pendingQuestion?.(true);
$('confirm-cancel').onclick = () => pendingQuestion?.(false);

function deleteFile(path) {
  if (refuseReadOnly()) return;
  state.files.delete(path);
  editor?.close(path);
  closeTab(path);
  renderFiles();
  terminal.info(`deleted ${path}`);
  scheduleSave();
}

function renderTabs() {
  const tabs = $('tabs');
  tabs.replaceChildren();
  for (const path of state.open) {
    const tab = Object.assign(document.createElement('div'), { className: `tab${path === state.active ? ' current' : ''}`, textContent: path });
    tab.dataset.path = path;
    tab.setAttribute('role', 'tab');
    const close = Object.assign(document.createElement('span'), { className: 'close', textContent: '×', title: 'Close tab' });
    close.onclick = (e) => { e.stopPropagation(); closeTab(path); };
    tab.append(close);
    tab.onclick = () => openFile(path);
    tabs.append(tab);
  }
}

function closeTab(path) {
  const i = state.open.indexOf(path);
  if (i < 0) return;
  state.open.splice(i, 1);
  if (state.active === path) state.active = state.open[Math.min(i, state.open.length - 1)] ?? null;
  renderTabs();
  renderFiles();
  showActive();
  scheduleSave();
}

function openFile(path, position) {
  if (!state.files.has(path) || !isText(path)) return;
  if (!state.open.includes(path)) state.open.push(path);
  state.active = path;
  renderTabs();
  renderFiles();
  showActive();
  if (position && editor) editor.reveal(position.line, position.col);
  scheduleSave();
}

// The active file in Monaco, or in the plain textarea until Monaco has loaded.
function showActive() {
  const text = state.active ? state.files.get(state.active) : null;
  if (editor) {
    if (state.active) editor.open(state.active, text);
    else editor.editor.setModel(null);
  } else {
    const ta = $('plain-editor');
    ta.value = text ?? '';
    ta.disabled = !state.active;
  }
  if (state.active?.endsWith('.tg')) scheduleCheck();
}

function onEdit(path, text) {
  if (state.files.get(path) === text) return;
  if (readOnly) return;   // the editor is read-only; a following tab's own reload is not an edit
  state.files.set(path, text);
  // the last run's error (status line, markers in every file) is about the old text; the
  // check that follows the edit says what holds now
  if (statusFromRun && !client.busy) setStatus('edited since the last run', true);
  if (runMarkers) { editor?.clearMarkers('tglang-run'); runMarkers = false; }
  scheduleSave();
  scheduleCheck();
}
let runMarkers = false;   // the editor shows a runtime error's marker
$('plain-editor').addEventListener('input', (e) => { if (state.active && !editor) onEdit(state.active, e.target.value); });

// ---------------------------------------------------------------- diagnostics while typing
let checkTimer = null;
let checkGeneration = 0;
let markedFiles = new Set();
function scheduleCheck() {
  clearTimeout(checkTimer);
  checkTimer = setTimeout(checkNow, CHECK_DELAY_MS);
}
let engineLoaded = false;   // checks wait for the engine (the first one follows its start)
async function checkNow() {
  const path = state.active;
  if (!path?.endsWith('.tg') || !engineLoaded) return;
  const generation = ++checkGeneration;
  let diagnostics;
  try {
    diagnostics = await client.check(state.files, path);
  } catch (e) {
    if (!e.terminated) setStatus(`check failed: ${e.message}`);
    return;
  }
  if (generation !== checkGeneration) return;   // an older answer: a newer check is coming
  showDiagnostics(path, diagnostics, 'tglang-check');
}
function showDiagnostics(path, diagnostics, owner) {
  const byFile = new Map([[path, []]]);
  for (const f of markedFiles) byFile.set(f, []);
  for (const d of diagnostics) {
    const file = d.file && state.files.has(d.file) ? d.file : path;
    if (!byFile.has(file)) byFile.set(file, []);
    byFile.get(file).push(d);
  }
  markedFiles = new Set([...byFile].filter(([, l]) => l.length).map(([f]) => f));
  editor?.setMarkers(owner, byFile);
  window.studio.diagnostics = diagnostics;
  if (client.busy) return;
  if (diagnostics.length) {
    const d = diagnostics[0];
    setStatus(`${diagnostics.length} problem${diagnostics.length > 1 ? 's' : ''}: ${d.file}:${d.line}:${d.column} ${d.message}`, true);
  } else if (statusFromCheck) {
    setStatus('no problems');
  }
}

// ---------------------------------------------------------------- run and stop
function runTarget() {
  if (state.active?.endsWith('.tg')) return state.active;
  return state.files.has('main.tg') ? 'main.tg' : [...state.files.keys()].find((p) => p.endsWith('.tg'));
}

// `a "b c" 'd'` -> ['a', 'b c', 'd'] (the quoting of the conformance driver's args lines)
function splitArgs(text) {
  const args = [];
  const re = /"([^"]*)"|'([^']*)'|(\S+)/g;
  let m;
  while ((m = re.exec(text))) args.push(m[1] ?? m[2] ?? m[3]);
  return args;
}

function setRunning(on) {
  $('run').disabled = on;
  $('stop').disabled = !on;
  editor?.setRunning(on);
}

async function run() {
  if (client.busy) return;
  if (terminal.replMode) toggleRepl();
  const path = runTarget();
  if (!path) { report(new UserError('no .tg file to run: create one with "+ file"'), 'run'); return; }
  editor?.clearMarkers('tglang-run');
  runMarkers = false;
  terminal.write(ansi('2', `\r\n$ tglang run ${path}${$('args').value.trim() ? ' ' + $('args').value.trim() : ''}`) + '\r\n');
  setRunning(true);
  setStatus(`running ${path}…`);
  const t0 = performance.now();
  let result;
  let stdout = '';   // kept with the result (window.studio.lastRun) for tests and the console
  const STDOUT_KEPT = 1 << 20;
  try {
    result = await client.run(state.files, path, splitArgs($('args').value), {
      onStdout: (t) => { if (stdout.length < STDOUT_KEPT) stdout += t; terminal.write(t); },
      onStderr: (t) => terminal.writeError(t),
      onProgress: (p) => showProgress(p),
    });
  } catch (e) {
    setRunning(false);
    report(e, 'run failed');
    return;
  }
  setRunning(false);
  lastRun = { ...result, stdout, wallMs: performance.now() - t0, outputs: undefined };
  window.studio.lastRun = lastRun;
  showProgress(result, true);
  if (result.diagnostics?.length) {
    showDiagnostics(path, result.diagnostics, 'tglang-check');
    setStatus(`${path} does not compile: ${result.diagnostics.length} problem(s)`, true);
  } else if (result.stopped) {
    setStatus(`stopped${stopLatency !== null ? ` in ${stopLatency.toFixed(0)} ms` : ''}`, false, true);
    terminal.write(ansi('33', stopLine(result, lastRun.wallMs)) + '\r\n');
  } else if (result.error) {
    const e = result.error;
    if (e.file && state.files.has(e.file) && e.line > 0) {
      editor?.setMarkers('tglang-run', new Map([[e.file, [{ category: e.category, message: e.message, line: e.line, column: e.column }]]]));
      runMarkers = true;
    }
    setStatus(`${e.category}: ${e.message}${e.line ? ` (${e.file}:${e.line}:${e.column})` : ''}`, false, true);
  } else {
    setStatus(`exit code ${result.exitCode} in ${formatMs(result.elapsedMs)}`, false, true);
  }
  showOutputs(result.outputs ?? [], result);
}

// The one line a stopped run leaves in the terminal (the engine's interrupt trace is not
// shown): where it was, after how long, how far it got.
function stopLine(result, wallMs) {
  const e = result.error;
  const where = e?.file && e.line > 0 ? ` at ${e.file}:${e.line}:${e.column}` : '';
  if (result.killed) return `stopped after ${formatMs(wallMs)}: the engine did not stop within ${STOP_GRACE_MS} ms (one long library call) and was restarted`;
  return `stopped${where} after ${formatMs(result.elapsedMs)} (${formatCount(result.ticks)} VM ticks)`;
}
function formatCount(n) {
  if (!(n >= 0)) return '?';
  if (n < 1e4) return String(n);
  if (n < 1e6) return `${(n / 1e3).toFixed(1)}k`;
  if (n < 1e9) return `${(n / 1e6).toFixed(1)}M`;
  return `${(n / 1e9).toFixed(2)}G`;
}

let stopLatency = null;
async function stop() {
  if (!client.busy) return;
  const t0 = performance.now();
  stopLatency = null;
  setStatus('stopping…');
  await client.stop();
  stopLatency = performance.now() - t0;
  window.studio.stopLatencyMs = stopLatency;
}

function showProgress(p, final = false) {
  const parts = [final ? 'done' : 'running', formatMs(p.elapsedMs)];
  if (p.ticks !== undefined) parts.push(`${p.ticks.toLocaleString('en')} ticks`);
  if (p.memoryBytes !== undefined) parts.push(`memory ${formatBytes(p.memoryBytes)} (heap ${formatBytes(p.heapBytes)})`);
  if (final && p.exitCode !== undefined) parts.push(`exit ${p.exitCode}`);
  $('progress').textContent = parts.join(' · ');
}

client.onReplaced = (reason, { stop } = {}) => {
  if (stop && client.busy === 'run') return;   // the run's own stop line says it
  terminal.write(ansi('33', reason) + '\r\n');
  if (terminal.replMode) terminal.info('(the REPL session starts afresh)');
};

// ---------------------------------------------------------------- outputs and the viewer
// After a run: its outputs, and its last scene in the viewer; a run that wrote no scene
// empties the viewer (saying why) rather than leave the previous run's scene standing.
function showOutputs(outputs, result) {
  state.outputs = new Map(outputs.map((o) => [o.path, o]));
  saveOutputs().then(renderOutputs);   // marks the ones past the autosave bound
  renderOutputs();
  const scenes = outputs.filter((o) => o.path.endsWith('.tgvis'));
  if (scenes.length) { viewScene(scenes[scenes.length - 1].path); return; }
  const reason = result.diagnostics?.length ? 'compile' : result.stopped ? 'stopped' : result.error ? 'error' : 'no-scene';
  viewerPromise.then((v) => v.clear(reason));
}

function renderOutputs() {
  const list = $('output-list');
  list.replaceChildren();
  if (!state.outputs.size) { list.append(Object.assign(document.createElement('li'), { className: 'empty', textContent: lastRun ? 'none' : 'none yet' })); return; }
  for (const [path, o] of state.outputs) {
    const li = document.createElement('li');
    li.dataset.path = path;
    const name = Object.assign(document.createElement('span'), { className: 'name', textContent: path, title: path });
    const size = Object.assign(document.createElement('span'), { className: 'size', textContent: formatBytes(o.size) });
    if (o.kept === false) {
      li.classList.add('not-kept');
      size.textContent += ' (not autosaved)';
      li.title = `${path} is not autosaved: the outputs kept with the project are limited to ${project.MAX_SAVED_OUTPUT_BYTES >> 20} MB`;
    }
    const dl = Object.assign(document.createElement('button'), { textContent: 'save', title: `Download ${path}`, className: 'download' });
    dl.onclick = (e) => { e.stopPropagation(); downloadBytes(o.data, path.split('/').pop()); };
    li.append(name, size, dl);
    if (path.endsWith('.tgvis')) {
      const view = Object.assign(document.createElement('button'), { textContent: 'view', title: `Show ${path} in the viewer`, className: 'view' });
      view.onclick = (e) => { e.stopPropagation(); viewScene(path); };
      li.append(view);
    }
    list.append(li);
  }
}

async function viewScene(path) {
  const o = state.outputs.get(path);
  if (o) await viewBytes(path, o.data);
}
async function viewBytes(path, data) {
  const viewer = await viewerPromise;
  try {
    const bytes = data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength);
    viewer.show(path, bytes, { keepCamera: true });
    if (state.camera) { viewer.setCamera(state.camera); state.camera = null; }
  } catch (e) {
    report(e, `${path} cannot be shown`);
  }
}

// ---------------------------------------------------------------- REPL
function toggleRepl() {
  const on = !terminal.replMode;
  $('repl').classList.toggle('active', on);
  terminal.setReplMode(on);
}
async function replEval(input) {
  setRunning(true);
  try {
    await client.repl(input, { onStdout: (t) => terminal.replOutput(t, false), onStderr: (t) => terminal.replOutput(t, true) });
  } catch (e) {
    if (!e.terminated) report(e, 'REPL');
  } finally {
    setRunning(false);
  }
}

// ---------------------------------------------------------------- upload, download, drop
async function addUploads(fileList) {
  if (refuseReadOnly()) return;
  for (const f of fileList) {
    try {
      if (f.size > project.MAX_PROJECT_BYTES) throw new UserError(`'${f.name}' is ${formatBytes(f.size)}: larger than the ${project.MAX_PROJECT_BYTES >> 20} MB a project may hold`);
      if (extension(f.name) !== '.zip' && f.size > project.MAX_FILE_BYTES)
        throw new UserError(`'${f.name}' is ${formatBytes(f.size)}: input files are limited to ${project.MAX_FILE_BYTES >> 20} MB`);
      const bytes = new Uint8Array(await f.arrayBuffer());
      if (extension(f.name) === '.zip') {
        const files = project.readProjectZip(bytes);
        await project.save({ files: [...state.files], open: state.open, active: state.active }, 'before-upload');
        setProject(files, {});
        saveOutputs();
        terminal.info(`opened ${f.name}: ${files.size} files (the previous project is kept in the browser as 'before-upload')`);
      } else if (isText(f.name)) {
        const path = checkPath(f.name);
        if (bytes.byteLength > project.MAX_TEXT_BYTES) throw new UserError(`'${f.name}' is ${formatBytes(bytes.byteLength)}: text files are limited to ${project.MAX_TEXT_BYTES >> 20} MB (the editor holds them)`);
        state.files.set(path, project.decodeText(bytes, path));
        openFile(path);
        terminal.info(`added ${path}`);
      } else {
        const problem = project.checkMeshFile(f.name, bytes);
        if (problem) throw new UserError(problem);
        const path = checkPath(f.name);
        state.files.set(path, bytes);
        terminal.info(`added ${path} (${formatBytes(bytes.byteLength)}): load it with sm::load("${path}")`);
      }
    } catch (e) {
      report(e, `upload of '${f.name}' failed`);
    }
  }
  renderFiles();
  scheduleSave();
}

function downloadBytes(bytes, name) {
  const url = URL.createObjectURL(new Blob([bytes]));
  const a = Object.assign(document.createElement('a'), { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

let dragDepth = 0;
addEventListener('dragenter', (e) => { if (e.dataTransfer?.types.includes('Files')) { dragDepth++; $('drop-overlay').hidden = false; } });
addEventListener('dragleave', () => { if (--dragDepth <= 0) { dragDepth = 0; $('drop-overlay').hidden = true; } });
addEventListener('dragover', (e) => e.preventDefault());
addEventListener('drop', (e) => {
  e.preventDefault();
  dragDepth = 0;
  $('drop-overlay').hidden = true;
  if (e.dataTransfer?.files?.length) addUploads(e.dataTransfer.files);
});

// ---------------------------------------------------------------- share links
async function share() {
  const viewer = await viewerPromise;
  try {
    const fragment = project.shareFragment({ files: state.files, main: runTarget(), active: state.active, camera: viewer.camera() });
    const url = `${location.origin}${location.pathname}#${fragment}`;
    $('share-link').value = url;
    $('share-box').hidden = false;
    const binary = [...state.files.values()].filter((d) => typeof d !== 'string').length;
    $('share-note').textContent = `${Math.round(url.length / 1024 * 10) / 10} kB${binary ? `; ${binary} binary file(s) not included (share a zip for those)` : ''}`;
    try { await navigator.clipboard.writeText(url); $('share-note').textContent += ' — copied'; } catch { /* no clipboard permission: the field is there */ }
  } catch (e) {
    report(e, 'share');
  }
}

// A shared project replaces the one in the tab (kept as 'before-share'). It is never run
// here: the user reads it and presses Run.
async function openShareLink() {
  let shared;
  try {
    shared = project.parseShareFragment(location.hash);
  } catch (e) {
    showBanner(e.message);
    report(e, 'share link');
    history.replaceState(null, '', location.pathname);
    return false;
  }
  if (!shared) return false;
  if (readOnly) shareUnsaved = true;
  else {
    const saved = await project.loadSaved().catch(() => null);
    if (saved) await project.save(saved, 'before-share').catch(() => {});
  }
  setProject(shared.files, { active: shared.active });
  saveOutputs();
  state.camera = shared.camera;
  history.replaceState(null, '', location.pathname);   // a reload keeps the edits, not the link
  terminal.write(ansi('36', `Opened a shared project (${shared.files.size} file${shared.files.size > 1 ? 's' : ''}). Nothing has run: read it, then press Run.`) + '\r\n');
  scheduleSave();
  return true;
}
addEventListener('hashchange', () => { if (location.hash.startsWith('#share=')) openShareLink(); });

// ---------------------------------------------------------------- examples gallery
let examples = null;
async function loadExamples() {
  if (examples) return examples;
  const r = await fetch('examples.json');
  if (!r.ok) throw new Error(`examples.json: HTTP ${r.status}`);
  examples = await r.json();
  const gallery = $('gallery');
  for (const ex of examples) {
    const card = Object.assign(document.createElement('div'), { className: 'example-card', tabIndex: 0, title: `Open ${ex.file}` });
    card.dataset.example = ex.name;
    const h = Object.assign(document.createElement('h3'), { textContent: ex.file });
    const kinds = document.createElement('div');
    for (const k of ex.kinds) kinds.append(Object.assign(document.createElement('span'), { className: 'badge', textContent: k }));
    card.append(h, kinds, Object.assign(document.createElement('p'), { textContent: ex.description }));
    const open = () => { showGallery(false); openExample(ex.name); };
    card.onclick = open;
    card.onkeydown = (e) => { if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); open(); } };
    gallery.append(card);
  }
  return examples;
}
function showGallery(on) {
  $('gallery').hidden = !on;
  $('examples').setAttribute('aria-expanded', String(on));
  if (on) $('gallery').querySelector('.example-card')?.focus();
}
async function openExample(name) {
  if (refuseReadOnly()) return;
  const ex = (await loadExamples()).find((e) => e.name === name);
  if (!ex) return;
  try {
    for (const d of ex.data) {
      if (state.files.has(d)) continue;
      const r = await fetch(`examples/${d}`);
      if (!r.ok) throw new Error(`examples/${d}: HTTP ${r.status}`);
      state.files.set(d, new Uint8Array(await r.arrayBuffer()));
    }
    state.files.set(ex.file, ex.source);
    openFile(ex.file);
    renderFiles();
    terminal.info(`example ${ex.file}: ${ex.description}`);
    scheduleSave();
  } catch (e) {
    report(e, `example ${name}`);
  }
}

// ---------------------------------------------------------------- theme
function applyTheme(t) {
  state.theme = t;
  document.body.classList.remove('dark', 'light');   // other classes (read-only, Monaco's) stay
  document.body.classList.add(t);
  localStorage.setItem('tglang-theme', t);
  editor?.setTheme(t);
  terminal.setTheme(t);
  viewerPromise?.then((v) => v.setTheme(t));
}

// ---------------------------------------------------------------- wiring
$('run').onclick = run;
$('args').oninput = scheduleSave;
$('args').onkeydown = (e) => { if (e.key === 'Enter') run(); };
$('stop').onclick = stop;
$('theme').onclick = () => applyTheme(state.theme === 'dark' ? 'light' : 'dark');
$('repl').onclick = toggleRepl;
$('new-file').onclick = newFile;
$('upload').onclick = () => $('upload-input').click();
$('upload-input').onchange = (e) => { addUploads([...e.target.files]); e.target.value = ''; };
$('download-zip').onclick = () => downloadBytes(project.projectZip(state.files), 'tglang-project.zip');
$('share').onclick = share;
$('share-close').onclick = () => { $('share-box').hidden = true; };
$('share-copy').onclick = () => { $('share-link').select(); navigator.clipboard?.writeText($('share-link').value).catch(() => document.execCommand('copy')); };
async function toggleGallery(open = $('gallery').hidden) {
  if (!open) { showGallery(false); return; }
  try { await loadExamples(); showGallery(true); } catch (e) { report(e, 'examples'); }
}
$('examples').onclick = () => toggleGallery();
addEventListener('pointerdown', (e) => {
  if (!$('gallery').hidden && !e.target.closest('#gallery, #examples, .empty-examples')) showGallery(false);
});
addEventListener('keydown', (e) => {
  if ((e.ctrlKey || e.metaKey) && e.key === 'Enter') { e.preventDefault(); run(); }
  else if (e.key === 'Escape' && client.busy) { e.preventDefault(); stop(); }
  else if (e.key === 'Escape' && !$('gallery').hidden) showGallery(false);
});

function formatBytes(n) {
  if (n === undefined) return '';
  if (n < 1024) return `${n} B`;
  if (n < 1 << 20) return `${(n / 1024).toFixed(1)} kB`;
  return `${(n / (1 << 20)).toFixed(1)} MB`;
}
function formatMs(ms) { return ms < 1000 ? `${ms.toFixed(0)} ms` : `${(ms / 1000).toFixed(2)} s`; }

// for the e2e tests and the console: read-only views of the state
window.studio = {
  state, timings, client,
  get monacoLoaded() { return editor !== null; },
  markerCount: () => editor?.markerCount() ?? 0,
  // where a terminal text cell is on the screen (for clicking links in tests)
  terminalCell: (row, col) => {
    const t = terminal.term;
    const r = document.querySelector('#terminal .xterm-screen').getBoundingClientRect();
    const y = row - t.buffer.active.viewportY;
    return { x: r.left + (col + 0.5) * (r.width / t.cols), y: r.top + (y + 0.5) * (r.height / t.rows), visible: y >= 0 && y < t.rows };
  },
  terminalText: () => {
    const b = terminal.term.buffer.active;
    const lines = [];
    for (let i = 0; i < b.length; i++) lines.push(b.getLine(i)?.translateToString(true) ?? '');
    return lines.join('\n');
  },
  get editor() { return editor; },
  get readOnly() { return readOnly; },
};

// ---------------------------------------------------------------- start-up
async function start() {
  applyTheme(state.theme);
  const sharing = location.hash.startsWith('#share=');
  let grantWaiter = null;
  let editing = await requestLock(LOCK_WAIT_MS, () => { if (grantWaiter) grantWaiter(); else becomeEditor('The other tab closed'); });
  if (!editing && sharing && channel) {
    // a share link is opened to be worked on here: the editing tab is asked to hand over
    channel.postMessage({ type: 'take-over' });
    editing = await new Promise((resolve) => {
      const timer = setTimeout(() => { grantWaiter = null; resolve(false); }, 3000);
      grantWaiter = () => { clearTimeout(timer); grantWaiter = null; resolve(true); };
    });
  }
  if (!editing) becomeReadOnly('This project is open for editing in another Studio tab');
  const fromShare = sharing && await openShareLink();
  if (!fromShare) {
    let saved = null;
    try { saved = await project.loadSaved(); } catch (e) { report(e, 'the saved project cannot be read'); }
    saved = takePending(saved);
    let restored = false;
    if (Array.isArray(saved?.files) && saved.files.length) {
      try {
        const files = new Map(saved.files.filter(([p, d]) => typeof p === 'string' && (typeof d === 'string' || d instanceof Uint8Array)));
        if (files.size) { setProject(files, saved); restored = true; }
        if (typeof saved.args === 'string') $('args').value = saved.args;
      } catch (e) { report(e, 'the saved project is damaged; starting with the default one'); }
    }
    if (!restored) setProject(new Map(DEFAULT_FILES), { open: ['main.tg', 'lib.tg'], active: 'main.tg' });
    else await restoreOutputs();
  }
  timings.shell = performance.now();
  client.ready.then((info) => {
    timings.engine = performance.now();
    engineLoaded = true;
    $('run').disabled = false;
    setStatus(`ready (engine ${formatMs(timings.engine - timings.start)}; stop via ${client.stopMode})`);
    scheduleCheck();
    if (client.hasServices) editor?.enableServices();
  }, (e) => {
    setStatus('the engine did not load');
    report(e, 'the engine did not load');
  });
  loadExamples().catch(() => {});
  // stage 2: Monaco after the shell has painted
  await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
  try {
    const link = Object.assign(document.createElement('link'), { rel: 'stylesheet', href: 'monaco_editor.css' });
    document.head.append(link);
    // by URL, so the bundler keeps Monaco (and its CSS) out of this first bundle
    const { createEditor } = await import(new URL('monaco_editor.js', document.baseURI).href);
    const container = $('editor');
    const plain = $('plain-editor');
    if (state.active && !plain.disabled) onEdit(state.active, plain.value);   // typed before Monaco arrived
    plain.remove();
    editor = createEditor(container, {
      onChange: onEdit, onRun: run, onStop: stop,
      onOpen: (file) => { if (!state.files.has(file) || !isText(file)) return false; openFile(file); return true; },
      getText: (file) => (typeof state.files.get(file) === 'string' ? state.files.get(file) : null),
      ask: (kind, path, line, col) => client.services(state.files, kind, path, line, col).catch(() => null),
    }, { theme: state.theme });
    if (client.hasServices) editor.enableServices();
    if (readOnly) editor.setReadOnly(true);
    timings.monaco = performance.now();
    showActive();
  } catch (e) {
    report(e, 'the full editor did not load; the plain editor stays');
  }
}
start();
