#!/usr/bin/env bash
# Regenerates cmake/tglang.order, the function order the native CLI is linked in (with lld,
# see CMakeLists.txt): first every function `tglang run` executes for print(1)
# (bench/workloads/startup.tg), then those the examples/ programs add, then the thesis
# listings' (../shared/seed/listings, when present), as valgrind's callgrind records them. Grouped at the start of the executable, a short script's code is
# a few 64 KiB fault-around windows instead of most of the 3 MB text: a page fault costs
# 10-20 us on the benchmark machine (2026-12-18), and start-up faulted in 38 windows.
#   bash scripts/startup_order.sh [path/to/tglang]   (default build/native/tglang)
# A stale file only costs start-up time: names that no longer exist are skipped, new
# functions go after the listed ones.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD
exe="$(realpath "${1:-build/native/tglang}")"
command -v valgrind >/dev/null || { echo "startup_order: valgrind is needed" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
names() {  # function names (mangled) that callgrind saw in a run of the arguments
  rm -f "$tmp/cg.out"
  timeout 300 valgrind -q --tool=callgrind --demangle=no --callgrind-out-file="$tmp/cg.out" "$@" >/dev/null 2>&1 || true
  [[ -f $tmp/cg.out ]] || return 0
  sed -nE 's/^c?fn=\([0-9]+\) (.*)$/\1/p' "$tmp/cg.out" | grep -vE '^(0x[0-9a-f]+|\(below main\).*)$'
}
{
  names "$exe" run bench/workloads/startup.tg
  for f in examples/*.tg; do
    (cd examples && names "$exe" run "$(basename "$f")")
  done
  listings=../shared/seed/listings
  if [[ -d $listings ]]; then
    for f in "$listings"/*.tg; do
      (cd "$tmp" && names "$exe" run "$root/$f")
    done
  fi
} | awk '!seen[$0]++' >"$tmp/order"
out=cmake/tglang.order  # one symbol per line (lld's format has no comments)
cp "$tmp/order" "$out"
echo "startup_order: $(wc -l <"$out") functions in $out"
