#!/usr/bin/env bash
# THE test command: set-up, native + wasm builds, ctest (unit, conformance, listings),
# the conformance suite again under Node on the wasm build, the Studio engine's API tests
# (wasm/test/), the Studio's browser tests (e2e/, headless Chromium), and a 60 s fuzz run.
# Every stage runs even if an earlier one failed; exit status is non-zero if any failed.
# Environment: TG_FUZZ_SECONDS (per fuzz target, default 60); TG_STAGES="setup e2e" runs only
# the stages named (default: all).
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
LOGDIR=build/logs
mkdir -p "$LOGDIR"
FUZZ_SECONDS=${TG_FUZZ_SECONDS:-60}
export NODE_PATH=/usr/share/nodejs
command -v ninja >/dev/null 2>&1 && export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"

names=() results=() times=() notes=()
last_skipped=0
overall=0

# stage NAME COMMAND...   runs COMMAND, output teed to build/logs/NAME.log; exit 77 = SKIP
stage() {
  local name=$1; shift
  last_skipped=0
  if [[ -n ${TG_STAGES:-} && " $TG_STAGES " != *" $name "* ]]; then last_skipped=1; return 0; fi
  local log="$LOGDIR/$name.log" t0=$SECONDS rc
  echo
  echo "==================== $name"
  "$@" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  local status=PASS
  if ((rc == 77)); then status=SKIP
  elif ((rc != 0)); then status=FAIL; overall=1; fi
  names+=("$name") results+=("$status") times+=("$((SECONDS - t0))s") notes+=("")
}
# note PATTERN: the last line of the last stage's log matching PATTERN goes to the summary
note() { ((!last_skipped)) || return 0; notes[${#notes[@]}-1]=$(grep -E "$1" "$LOGDIR/${names[${#names[@]}-1]}.log" | tail -1); }

run_ctest() {
  [[ -x build/native/tglang ]] || { echo "build/native/tglang missing"; return 1; }
  ctest --test-dir build/native --output-on-failure -j2
}

run_wasm_conformance() {
  [[ -f build/wasm/tglang.js ]] || { echo "build/wasm/tglang.js missing"; return 1; }
  python3 tests/run_tg_test.py --exe "node build/wasm/tglang.js" --all tests/conformance
}

# The Studio engine's API (wasm/engine.mjs on build/wasm/tglang_engine.*): node --test.
run_engine_tests() {
  [[ -f build/wasm/tglang_engine.wasm ]] || { echo "build/wasm/tglang_engine.wasm missing"; return 1; }
  local out rc
  out=$(node --test wasm/test/ 2>&1)
  rc=$?
  echo "$out"
  echo "engine tests: $(sed -n 's/^# pass //p' <<<"$out") passed, $(sed -n 's/^# fail //p' <<<"$out") failed;" \
    "$(grep -o 'stop latency: [0-9.]* ms' <<<"$out" | head -1)"
  return $rc
}

# tgLang Studio in headless Chromium: the production bundle (build/web), then e2e/run.mjs.
run_e2e() {
  [[ -f build/wasm/tglang_engine.wasm ]] || { echo "build/wasm/tglang_engine.wasm missing"; return 1; }
  [[ -x /usr/bin/chromium ]] || { echo "/usr/bin/chromium missing (scripts/setup.sh installs it)"; return 1; }
  [[ -d node_modules/playwright-core ]] || { echo "node_modules missing (scripts/setup.sh runs npm ci)"; return 1; }
  node scripts/build_web.mjs || return 1
  local rc=0 studio viewer
  studio=$(node e2e/run.mjs 2>&1) || rc=1
  echo "$studio"
  # the 3-D viewer on its own page: the C++ writer's scenes (ctest makes them) and 1M points
  viewer=$(TGVIS_FIXTURES="$ROOT/build/native/tgvis-fixtures" node e2e/viewer.e2e.mjs 2>&1) || rc=1
  echo "$viewer"
  echo "e2e summary: $(grep -E '^e2e tests:' <<<"$studio" | tail -1) $(grep -E '^viewer e2e:' <<<"$viewer" | tail -1)"
  return $rc
}

run_fuzz() {
  if ! command -v clang++ >/dev/null 2>&1; then echo "clang++ not found: fuzzing skipped"; return 77; fi
  cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTG_FUZZ=ON \
    || return 1
  local targets
  targets=$(cat build/fuzz/fuzz_targets.txt 2>/dev/null)
  if [[ -z "$targets" ]]; then echo "no fuzz targets yet: fuzzing skipped"; return 77; fi
  local failed=0 t summary=""
  for t in $targets; do
    echo "---- $t: build"
    if ! cmake --build build/fuzz -j2 --target "$t"; then
      echo "fuzzer failed: $t does not build"; summary+="$t BUILD-FAIL; "; failed=1; continue
    fi
    local corpus=build/fuzz/corpus/$t art=build/fuzz/artifacts/$t
    rm -rf "$art"; mkdir -p "$corpus" "$art"
    seed_corpus "$t" "$corpus"
    local dict=()
    [[ -f tests/fuzz/$t.dict ]] && dict=(-dict="$ROOT/tests/fuzz/$t.dict")
    echo "---- $t: ${FUZZ_SECONDS}s on $(ls "$corpus" | wc -l) corpus files"
    # From a scratch directory: programs the fuzzer makes up may write files (ofile,
    # mesh.save, plot.save) under relative names it invented.
    local scratch
    scratch=$(mktemp -d)
    (cd "$scratch" && "$ROOT/build/fuzz/$t" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
      -max_len=16384 -print_final_stats=1 "${dict[@]}" -artifact_prefix="$ROOT/$art/" "$ROOT/$corpus") 2>&1 \
      | tee "$LOGDIR/fuzz_$t.log"
    local rc=${PIPESTATUS[0]}
    rm -rf "$scratch"
    local execs
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$LOGDIR/fuzz_$t.log" | tail -1)
    if ((rc != 0)); then
      echo "fuzzer failed: $t exit $rc; reproducer(s) in $art: $(ls "$art" | tr '\n' ' ')"
      echo "reproduce: build/fuzz/$t $art/<file>"
      summary+="$t FAIL; "
      failed=1
    else
      summary+="$t ok (${execs:-?} execs); "
    fi
  done
  echo "fuzz summary: $summary"
  return $failed
}

# seed_corpus TARGET DIR: copies seed inputs (libFuzzer adds new ones to DIR over runs).
seed_corpus() {
  local t=$1 dir=$2 f
  if [[ -d tests/fuzz/corpus/$t ]]; then cp -r tests/fuzz/corpus/"$t"/. "$dir"/; fi
  case "$t" in
    fuzz_frontend)
      while IFS= read -r -d '' f; do cp "$f" "$dir/seed_$(echo "$f" | tr '/' '_')"; done \
        < <(find tests/conformance -name '*.tg' -print0)
      if [[ -d ../shared/seed/listings ]]; then
        for f in ../shared/seed/listings/*.tg; do install -m 644 "$f" "$dir/listing_$(basename "$f")"; done
      fi ;;
    fuzz_tgb)
      # Bytecode of the conformance tests, if the native CLI can compile them.
      if [[ -x build/native/tglang ]]; then
        while IFS= read -r -d '' f; do
          build/native/tglang compile "$f" -o "$dir/seed_$(echo "${f%.tg}" | tr '/' '_').tgb" \
            >/dev/null 2>&1 || true
        done < <(find tests/conformance -name '*.tg' -print0)
      fi ;;
    fuzz_tgvis)
      # The .tgvis files the C++ writer makes for the JS reader's tests.
      if [[ -x build/native/tests/tgvis_fixtures ]]; then
        local tmp
        tmp=$(mktemp -d)
        build/native/tests/tgvis_fixtures "$tmp" >/dev/null && cp "$tmp"/*.tgvis "$dir"/
        rm -rf "$tmp"
      fi ;;
  esac
  return 0
}

stage setup bash scripts/setup.sh
stage build-native bash scripts/build.sh --native
stage build-wasm bash scripts/build.sh --wasm
stage ctest run_ctest
note 'tests passed|No tests were found|missing'
stage wasm-conformance run_wasm_conformance
note '^[0-9]+ passed, [0-9]+ failed$|missing'
stage engine run_engine_tests
note '^engine tests:|missing'
stage e2e run_e2e
note '^e2e summary:|missing'
stage fuzz run_fuzz
note '^fuzz summary:|skipped'

echo
echo "==================== summary"
printf '%-18s %-5s %7s  %s\n' STAGE RESULT TIME NOTE
for i in "${!names[@]}"; do
  printf '%-18s %-5s %7s  %s\n' "${names[$i]}" "${results[$i]}" "${times[$i]}" "${notes[$i]}"
done
echo "logs: $LOGDIR/<stage>.log"
if ((overall)); then echo "RESULT: FAIL"; else echo "RESULT: PASS"; fi
exit $overall
