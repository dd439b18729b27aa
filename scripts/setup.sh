#!/usr/bin/env bash
# Installs everything tgLang Studio needs to build and test (Debian 12). Idempotent:
# when every package is already installed it does not touch apt at all.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

APT_PACKAGES=(
  build-essential cmake g++ ninja-build pkg-config
  libgtest-dev googletest
  clang libclang-rt-14-dev          # libFuzzer / ASan for tests/fuzz
  emscripten node-acorn             # WebAssembly build (Emscripten 3.1.6)
  libeigen3-dev nlohmann-json3-dev libnanoflann-dev   # header-only (geometry kernels)
  lua5.4 python3 python3-numpy
  chromium                          # headless: the engine's browser check, the Studio's e2e tests
)

missing=()
for p in "${APT_PACKAGES[@]}"; do
  if [[ "$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)" != installed ]]; then
    missing+=("$p")
  fi
done
# The image's node (NodeSource 20) must stay; Debian's nodejs only if there is no node.
if ! command -v node >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi

if ((${#missing[@]})); then
  echo "setup: installing: ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null 2>&1 || { echo "setup: need root (or sudo) to install packages" >&2; exit 1; }
    SUDO="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#APT_PACKAGES[@]} apt packages already installed"
fi

# Library sources both builds compile (OpenMesh, from Debian's source package).
bash scripts/deps.sh

# npm: only when package.json declares dependencies.
if [[ -f package.json ]] && command -v npm >/dev/null 2>&1; then
  if node -e 'const p=require("./package.json");
              process.exit(Object.keys({...p.dependencies,...p.devDependencies}).length?0:1)'; then
    if [[ -f package-lock.json ]]; then
      [[ -d node_modules ]] && [[ node_modules/.package-lock.json -nt package-lock.json ]] \
        && echo "setup: node_modules up to date" || npm ci --no-audit --no-fund
    else
      npm install --no-audit --no-fund
    fi
  fi
fi

for tool in cmake g++ em++ clang++ node python3; do
  command -v "$tool" >/dev/null 2>&1 || { echo "setup: $tool still missing" >&2; exit 1; }
done
echo "setup: ok"
