#!/usr/bin/env bash
# Sources of the libraries that both builds compile themselves, from Debian's source
# packages, into build/deps/ (cached: nothing is fetched when they are there).
#
# OpenMesh: Debian ships it only as x86 shared libraries, and the wasm build needs it
# compiled by em++; natively we compile the same nine Core files (no OpenMesh IO: mesh I/O
# is ours) into a static library too, so both targets run the same OpenMesh code and the
# CLI stays one binary with libstdc++ linked in (a shared libOpenMeshCore would bring a
# second, dynamic libstdc++ into the process).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

DEPS=build/deps
OPENMESH_DIR=$DEPS/openmesh
mkdir -p "$DEPS"

if [[ -f $OPENMESH_DIR/src/OpenMesh/Core/Mesh/PolyConnectivity.cc ]]; then
  echo "deps: OpenMesh source present ($OPENMESH_DIR)"
  exit 0
fi

SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO="sudo"
# apt-get source needs a deb-src entry: the machine's own mirror and suite, component main.
if ! grep -rqs "deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/; then
  uri=$(sed -n 's/^URIs: *//p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -1)
  suite=$(sed -n 's/^Suites: *//p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -1 | awk '{print $1}')
  uri=${uri:-http://deb.debian.org/debian} suite=${suite:-bookworm}
  echo "deps: adding a deb-src entry ($uri $suite main)"
  printf 'Types: deb-src\nURIs: %s\nSuites: %s\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
    "$uri" "$suite" | $SUDO tee /etc/apt/sources.list.d/tglang-src.sources >/dev/null
  $SUDO apt-get update -q
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && apt-get source --download-only -q openmesh 2>&1 | grep -v "unsandboxed" || true)
tarball=$(ls "$tmp"/openmesh_*.orig.tar.* 2>/dev/null | head -1 || true)
[[ -n $tarball ]] || { echo "deps: apt-get source openmesh failed" >&2; exit 1; }
mkdir -p "$tmp/x" && tar xf "$tarball" -C "$tmp/x"
rm -rf "$OPENMESH_DIR" && mv "$tmp"/x/OpenMesh-* "$OPENMESH_DIR"
[[ -f $OPENMESH_DIR/src/OpenMesh/Core/Mesh/PolyConnectivity.cc ]] || { echo "deps: unexpected OpenMesh layout" >&2; exit 1; }
echo "deps: OpenMesh source ($(basename "$tarball")) in $OPENMESH_DIR"
