#!/usr/bin/env bash
# The "start" command: set-up, native build (full if build/native/tglang is missing,
# else an incremental no-op-when-fresh build), then the tglang REPL.
# (Will start tgLang Studio instead once it exists.)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
if [[ ! -x build/native/tglang ]]; then
  bash scripts/build.sh --native
else
  cmake --build build/native -j2
fi
exec build/native/tglang repl "$@"
