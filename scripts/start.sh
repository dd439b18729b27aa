#!/usr/bin/env bash
# The "start" command: tgLang Studio on http://127.0.0.1:8080/ (PORT=N or --port N to change).
# Set-up (apt packages and npm ci when missing), the wasm engine (incremental: a no-op when
# fresh; the native build is not needed), the web bundle into build/web, then a static
# server with the COOP/COEP headers the Studio's Stop needs. Arguments go to
# scripts/serve.mjs (--port N, --host H).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
if [[ ! -f build/wasm/build.ninja && ! -f build/wasm/Makefile ]] || [[ ! -f build/wasm/tglang_engine.wasm ]]; then
  bash scripts/build.sh --engine
else
  NODE_PATH=/usr/share/nodejs cmake --build build/wasm -j2 --target tglang_engine
fi
node scripts/build_web.mjs
exec node scripts/serve.mjs "$@"
