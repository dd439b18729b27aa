// A small static server for build/web with the headers the Studio needs:
// Cross-Origin-Opener-Policy + Cross-Origin-Embedder-Policy make the page cross-origin
// isolated, so SharedArrayBuffer exists and Stop is a flag the worker reads between slices.
//
//   node scripts/serve.mjs [--port N] [--host H] [--root DIR]    (PORT env also works)
//   --no-isolation   leave COOP/COEP out (to test the Studio's fallback: Stop by message)
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';

const argv = process.argv.slice(2);
const opt = (name, dflt) => { const i = argv.indexOf(name); return i >= 0 ? argv[i + 1] : dflt; };
const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(opt('--root', path.join(here, '../build/web')));
const port = Number(opt('--port', process.env.PORT ?? 8080));
const host = opt('--host', '127.0.0.1');
const isolation = !argv.includes('--no-isolation');

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.json': 'application/json', '.wasm': 'application/wasm', '.ttf': 'font/ttf',
  '.svg': 'image/svg+xml', '.png': 'image/png', '.stl': 'application/octet-stream', '.map': 'application/json',
};
const COMPRESSIBLE = new Set(['.html', '.js', '.mjs', '.css', '.json', '.wasm', '.svg', '.map']);

const server = http.createServer((req, res) => {
  const common = isolation ? {
    'Cross-Origin-Opener-Policy': 'same-origin',
    'Cross-Origin-Embedder-Policy': 'require-corp',
    'Cross-Origin-Resource-Policy': 'same-origin',
    'X-Content-Type-Options': 'nosniff',
  } : { 'X-Content-Type-Options': 'nosniff' };
  let url;
  try { url = decodeURIComponent(new URL(req.url, 'http://x').pathname); } catch { res.writeHead(400, common).end('bad path'); return; }
  let file = path.normalize(path.join(root, url));
  if (file !== root && !file.startsWith(root + path.sep)) { res.writeHead(403, common).end('forbidden'); return; }
  if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
  fs.stat(file, (err, st) => {
    if (err || !st.isFile()) { res.writeHead(404, { ...common, 'Content-Type': 'text/plain' }).end('not found'); return; }
    const ext = path.extname(file);
    // no-cache + an ETag: the browser revalidates (a rebuilt Studio is seen at once) and gets
    // 304 for what did not change, which also lets it reuse its compiled-wasm cache
    const etag = `"${st.size.toString(16)}-${Math.floor(st.mtimeMs).toString(16)}"`;
    const headers = { ...common, 'Content-Type': TYPES[ext] ?? 'application/octet-stream', 'Cache-Control': 'no-cache', ETag: etag };
    if (req.headers['if-none-match'] === etag) { res.writeHead(304, headers).end(); return; }
    const gzip = COMPRESSIBLE.has(ext) && /\bgzip\b/.test(req.headers['accept-encoding'] ?? '');
    let body;
    try { body = gzip ? gzipped(file, etag) : fs.readFileSync(file); } catch { res.writeHead(500, common).end('read error'); return; }
    if (gzip) { headers['Content-Encoding'] = 'gzip'; headers.Vary = 'Accept-Encoding'; }
    res.writeHead(200, headers).end(req.method === 'HEAD' ? undefined : body);
  });
});

// gzip once per file version, not per request (the engine's wasm is 3 MB)
const gzipCache = new Map();
function gzipped(file, etag) {
  const hit = gzipCache.get(file);
  if (hit?.etag === etag) return hit.body;
  const body = zlib.gzipSync(fs.readFileSync(file), { level: 6 });
  gzipCache.set(file, { etag, body });
  return body;
}
server.on('error', (e) => {
  console.error(e.code === 'EADDRINUSE' ? `serve: port ${port} is in use: pass --port N (or PORT=N), or stop what uses it`
    : `serve: ${e.message}`);
  process.exit(1);
});
if (!fs.existsSync(path.join(root, 'index.html'))) {
  console.error(`serve: ${root}/index.html is missing: build the Studio first (npm run build:web)`);
  process.exit(1);
}
server.listen(port, host, () => {
  const { port: p } = server.address();
  console.log(`tgLang Studio: http://${host === '0.0.0.0' ? 'localhost' : host}:${p}/`);
});
