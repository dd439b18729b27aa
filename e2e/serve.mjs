// A static file server for the viewer's browser test (and for trying demo.html by hand:
// `node e2e/serve.mjs [port]`, then open http://localhost:PORT/viewer/demo.html):
//   /node_modules/three/...  -> node_modules/three (demo.html's import map points there)
//   /scenes/...              -> the directory given as `scenesDir` (generated test files)
//   everything else          -> web/
import { createReadStream, existsSync, statSync } from 'node:fs';
import { createServer } from 'node:http';
import { dirname, extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css',
  '.json': 'application/json', '.wasm': 'application/wasm', '.png': 'image/png', '.tgvis': 'application/octet-stream',
};

export function startServer({ port = 0, scenesDir = null } = {}) {
  const mounts = [
    ['/node_modules/three/', join(ROOT, 'node_modules', 'three')],
    ...(scenesDir ? [['/scenes/', scenesDir]] : []),
    ['/', join(ROOT, 'web')],
  ];
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    const [prefix, dir] = mounts.find(([p]) => path.startsWith(p));
    const file = normalize(join(dir, path.slice(prefix.length)));
    // No escaping the mounted directory with ../
    if (!(file === dir || file.startsWith(dir + sep)) || !existsSync(file) || !statSync(file).isFile()) {
      res.writeHead(404, { 'content-type': 'text/plain' });
      res.end(`not found: ${path}`);
      return;
    }
    res.writeHead(200, { 'content-type': TYPES[extname(file)] || 'application/octet-stream', 'cache-control': 'no-store' });
    createReadStream(file).pipe(res);
  });
  return new Promise((ok) => server.listen(port, '127.0.0.1', () => ok({ server, port: server.address().port })));
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const { port } = await startServer({ port: Number(process.argv[2] || 8080) });
  console.log(`serving web/ on http://127.0.0.1:${port}/viewer/demo.html`);
}
