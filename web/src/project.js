// The project: files (path -> string for text, Uint8Array for binary inputs), the open
// tabs, autosave to IndexedDB, zip download/upload, share links, input-mesh checks.
import { zipSync, unzipSync, deflateSync, inflateSync, strToU8, strFromU8 } from 'fflate';

export const TEXT_EXTENSIONS = ['.tg', '.txt', '.csv', '.md', '.json'];
export const MESH_EXTENSIONS = ['.stl', '.obj', '.off', '.ply', '.xyz'];
export const MAX_FILE_BYTES = 256 << 20;       // per input file: the engine's heap is 1 GB
export const MAX_TEXT_BYTES = 4 << 20;         // an editor tab; larger text is data, not a program
export const MAX_PROJECT_BYTES = 512 << 20;
export const MAX_SAVED_OUTPUT_BYTES = 64 << 20;   // run outputs autosaved with the project (web/README.md)
const MAX_SHARE_CHARS = 64 * 1024;             // a longer URL is often cut by chat apps and servers

export const isText = (path) => TEXT_EXTENSIONS.some((e) => path.toLowerCase().endsWith(e));
export const extension = (path) => (path.match(/\.[^./]+$/)?.[0] ?? '').toLowerCase();

export class UserError extends Error {}   // shown to the user as it is

// A project path: relative, '/'-separated, no '..', no empty parts, printable.
export function checkPath(path) {
  const p = String(path).trim().replace(/\\/g, '/').replace(/^\/+/, '');
  if (!p) throw new UserError('a file name cannot be empty');
  if (p.length > 200) throw new UserError('a file name is limited to 200 characters');
  const parts = p.split('/');
  if (parts.some((s) => s === '' || s === '.' || s === '..')) throw new UserError(`'${p}': empty, '.' or '..' parts are not allowed`);
  if (/[\x00-\x1f"*:<>?|]/.test(p)) throw new UserError(`'${p}': control characters and "*:<>?| are not allowed`);
  return p;
}

// ---------------------------------------------------------------- imports across a rename
// `import "PATH"` at the start of a line; PATH is relative to the importing file's folder
// (docs/language.md §7); library modules ("math", "geometry/surface_mesh") are not files.
const IMPORT_LINE = /^([ \t]*import[ \t]+")([^"\n]*)(")/gm;
const folderOf = (p) => p.slice(0, p.lastIndexOf('/') + 1);
function joinPath(folder, rel) {
  const out = [];
  for (const part of (folder + rel).split('/')) {
    if (part === '..') { if (!out.length) return null; out.pop(); } else if (part !== '.' && part !== '') out.push(part);
  }
  return out.join('/');
}
function relativePath(folder, target) {
  const a = folder.split('/').filter(Boolean);
  const b = target.split('/');
  let i = 0;
  while (i < a.length && i < b.length - 1 && a[i] === b[i]) i++;
  return [...a.slice(i).map(() => '..'), ...b.slice(i)].join('/');
}
// The files whose imports a rename from -> to breaks, with their text fixed:
// [{path, text, lines}]. The renamed file's own relative imports follow it to its new folder.
export function importUpdates(files, from, to) {
  const updates = [];
  for (const [path, text] of files) {
    if (typeof text !== 'string' || !path.endsWith('.tg')) continue;
    const self = path === to;
    const oldFolder = folderOf(self ? from : path);
    const newFolder = folderOf(path);
    let lines = 0;
    const fixed = text.replace(IMPORT_LINE, (whole, head, rel, tail) => {
      const target = joinPath(oldFolder, rel);
      let now = null;
      if (target === from) now = to;                                   // an import of the renamed file
      else if (self && target !== null && files.has(target)) now = target;   // the moved file's own import
      if (now === null) return whole;
      const replacement = relativePath(newFolder, now);
      if (replacement === rel) return whole;
      lines++;
      return head + replacement + tail;
    });
    if (lines) updates.push({ path, text: fixed, lines });
  }
  return updates;
}

// ---------------------------------------------------------------- IndexedDB autosave
const DB = 'tglang-studio';
const STORE = 'projects';

function openDb() {
  return new Promise((resolve, reject) => {
    const rq = indexedDB.open(DB, 1);
    rq.onupgradeneeded = () => rq.result.createObjectStore(STORE);
    rq.onsuccess = () => resolve(rq.result);
    rq.onerror = () => reject(rq.error);
  });
}

export async function loadSaved(key = 'current') {
  const db = await openDb();
  return new Promise((resolve, reject) => {
    const rq = db.transaction(STORE).objectStore(STORE).get(key);
    rq.onsuccess = () => resolve(rq.result ?? null);
    rq.onerror = () => reject(rq.error);
  });
}

export async function save(state, key = 'current') {
  const db = await openDb();
  return new Promise((resolve, reject) => {
    const tx = db.transaction(STORE, 'readwrite');
    tx.objectStore(STORE).put(state, key);
    tx.oncomplete = () => resolve();
    tx.onerror = () => reject(tx.error);
    tx.onabort = () => reject(tx.error ?? new Error('autosave aborted (storage full?)'));
  });
}

// The outputs of the last run as they are autosaved: in the order the run wrote them, up to
// MAX_SAVED_OUTPUT_BYTES together; the ones past the bound are marked kept: false (listed
// in this tab, gone after a reload).
export function outputsToSave(outputs) {
  let total = 0;
  const kept = [];
  for (const o of outputs) {
    o.kept = total + o.data.byteLength <= MAX_SAVED_OUTPUT_BYTES;
    if (!o.kept) continue;
    total += o.data.byteLength;
    kept.push({ path: o.path, size: o.size, data: o.data });
  }
  return kept;
}

// ---------------------------------------------------------------- zip
export function projectZip(files) {
  const entries = {};
  for (const [path, data] of files) entries[path] = typeof data === 'string' ? strToU8(data) : data;
  return zipSync(entries, { level: 6 });
}

// -> Map path -> data; throws UserError for anything that is not a usable project zip
export function readProjectZip(bytes) {
  if (bytes.byteLength > MAX_PROJECT_BYTES) throw new UserError(`the zip is larger than ${MAX_PROJECT_BYTES >> 20} MB`);
  if (bytes.byteLength < 22 || bytes[0] !== 0x50 || bytes[1] !== 0x4b) throw new UserError('this is not a zip file');
  let entries;
  let total = 0;
  try {
    entries = unzipSync(bytes, {
      filter: (f) => {
        total += f.originalSize;
        if (total > MAX_PROJECT_BYTES) throw new UserError(`the zip unpacks to more than ${MAX_PROJECT_BYTES >> 20} MB`);
        return !f.name.endsWith('/') && !f.name.startsWith('__MACOSX/');
      },
    });
  } catch (e) {
    if (e instanceof UserError) throw e;
    throw new UserError(`the zip cannot be read: ${e.message}`);
  }
  const files = new Map();
  const names = Object.keys(entries);
  // a zip of a folder: drop the folder name all entries share
  const first = names[0]?.split('/')[0];
  const common = names.length && names.every((n) => n.includes('/') && n.split('/')[0] === first) ? first.length + 1 : 0;
  for (const name of names) {
    const path = checkPath(name.slice(common));
    files.set(path, isText(path) ? decodeText(entries[name], path) : entries[name]);
  }
  if (!files.size) throw new UserError('the zip holds no files');
  return files;
}

export function decodeText(bytes, path) {
  try {
    return new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    throw new UserError(`'${path}' is not UTF-8 text`);
  }
}

// ---------------------------------------------------------------- share links
// #share=<base64url(deflate(JSON))>: {v:1, files:{path:text}, main, active, camera}. Only
// text files travel (input meshes would not fit a URL).
export function shareFragment({ files, main, active, camera }) {
  const text = {};
  for (const [path, data] of files) if (typeof data === 'string') text[path] = data;
  const packed = deflateSync(strToU8(JSON.stringify({ v: 1, files: text, main, active, camera: camera ?? null })), { level: 9 });
  let bin = '';
  for (let i = 0; i < packed.length; i += 0x8000) bin += String.fromCharCode(...packed.subarray(i, i + 0x8000));
  const fragment = 'share=' + btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  if (fragment.length > MAX_SHARE_CHARS)
    throw new UserError(`the project is too large for a link (${Math.round(fragment.length / 1024)} kB compressed; ` +
      `limit ${MAX_SHARE_CHARS / 1024} kB): download it as a zip instead`);
  return fragment;
}

export function parseShareFragment(hash) {
  const m = /^#?share=([A-Za-z0-9_-]*)$/.exec(hash);
  if (!m) return null;
  let json;
  try {
    const bin = atob(m[1].replace(/-/g, '+').replace(/_/g, '/'));
    const bytes = Uint8Array.from(bin, (c) => c.charCodeAt(0));
    json = JSON.parse(strFromU8(inflateSync(bytes)));
  } catch {
    throw new UserError('this share link is damaged (it does not decode); nothing was opened');
  }
  if (!json || json.v !== 1 || typeof json.files !== 'object' || json.files === null)
    throw new UserError('this share link is not a tgLang Studio project; nothing was opened');
  const files = new Map();
  for (const [path, data] of Object.entries(json.files)) {
    if (typeof data !== 'string') throw new UserError(`share link: '${path}' is not text; nothing was opened`);
    files.set(checkPath(path), data);
  }
  if (!files.size) throw new UserError('this share link holds no files; nothing was opened');
  const main = files.has(json.main) ? json.main : [...files.keys()].find((p) => p.endsWith('.tg'));
  return { files, main, active: files.has(json.active) ? json.active : main, camera: json.camera ?? null };
}

// ---------------------------------------------------------------- input meshes
// A cheap look at the bytes so that an obviously wrong file is refused at once with a
// reason (the engine's readers check everything else when a program loads the file).
export function checkMeshFile(name, bytes) {
  const ext = extension(name);
  if (ext === '.tgvis') return bytes.byteLength > MAX_FILE_BYTES ? `'${name}' is larger than ${MAX_FILE_BYTES >> 20} MB` : null;  // checked in full when viewed
  if (!MESH_EXTENSIONS.includes(ext)) return `'${name}': not an input mesh (${MESH_EXTENSIONS.join(', ')}), a scene (.tgvis), a text file (${TEXT_EXTENSIONS.join(', ')}) or a project .zip`;
  if (bytes.byteLength === 0) return `'${name}' is empty`;
  if (bytes.byteLength > MAX_FILE_BYTES) return `'${name}' is larger than ${MAX_FILE_BYTES >> 20} MB`;
  const head = new TextDecoder('latin1').decode(bytes.subarray(0, 512));
  const isBinaryText = () => bytes.subarray(0, 4096).includes(0);
  if (ext === '.stl') {
    const binaryOk = bytes.byteLength >= 84 &&
      84 + 50 * new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(80, true) === bytes.byteLength;
    if (!binaryOk && !/^\s*solid\b/.test(head)) return `'${name}' is neither a binary STL (size does not match its triangle count) nor an ASCII STL`;
  } else if (ext === '.ply') {
    if (!/^ply\r?\n/.test(head)) return `'${name}' is not a PLY file (it must start with "ply")`;
  } else if (ext === '.off') {
    if (!/^\s*(#.*\n\s*)*[A-Z]*OFF\b|^\s*\d/.test(head)) return `'${name}' is not an OFF file (no OFF header)`;
  } else if (isBinaryText()) {
    return `'${name}' is not a text ${ext.slice(1).toUpperCase()} file`;
  }
  return null;
}
