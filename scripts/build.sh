#!/usr/bin/env bash
# Builds tgLang: native into build/native, WebAssembly into build/wasm (the CLI tglang.js,
# and tglang_engine.mjs + .wasm, the Studio's engine: wasm/README.md).
#   bash scripts/build.sh            both
#   bash scripts/build.sh --native   native only
#   bash scripts/build.sh --wasm     wasm only
#   bash scripts/build.sh --engine   the Studio's engine only (wasm target tglang_engine)
# Extra: --debug (native CMAKE_BUILD_TYPE=Debug), -jN (default -j2).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

native=0 wasm=0 jobs=2 btype=Release wasm_target=()
for a in "$@"; do
  case "$a" in
    --native) native=1 ;;
    --wasm) wasm=1 ;;
    --engine) wasm=1; wasm_target=(--target tglang_engine) ;;
    --debug) btype=Debug ;;
    -j*) jobs="${a#-j}" ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "build.sh: unknown argument $a" >&2; exit 2 ;;
  esac
done
((native || wasm)) || { native=1; wasm=1; }

# Ninja for fresh build trees when available (an existing tree keeps its generator).
command -v ninja >/dev/null 2>&1 && export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"

if ((native)); then
  echo "== native build (build/native)"
  cmake -S . -B build/native -DCMAKE_BUILD_TYPE="$btype"
  cmake --build build/native -j"$jobs"
fi
if ((wasm)); then
  echo "== wasm build (build/wasm)"
  export NODE_PATH=/usr/share/nodejs   # Emscripten 3.1.6's linker needs Debian's acorn
  emcmake cmake -S . -B build/wasm -DCMAKE_BUILD_TYPE=Release
  cmake --build build/wasm -j"$jobs" "${wasm_target[@]}"
fi
