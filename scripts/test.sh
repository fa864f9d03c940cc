#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test: native unit tests (ctest), the WASM
# build of the core and the GLB round trip (node), and the page end to end (Playwright in the
# system Chromium). All suites run; the last line sums them up, and the exit status is 1 if any
# test failed.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --tests || { echo "test: setup failed"; exit 1; }

log=$(mktemp -d)
passed=0 failed=0 skipped=0
add() { passed=$((passed + ${1:-0})); failed=$((failed + ${2:-0})); skipped=$((skipped + ${3:-0})); }

echo "== native unit tests (ctest)"
ctest --test-dir build/native --output-on-failure -j2 2>&1 | tee "$log/ctest.txt"
total=$(sed -n 's/.*tests passed, \([0-9]*\) tests* failed out of \([0-9]*\).*/\2/p' "$log/ctest.txt" | tail -1)
bad=$(sed -n 's/.*tests passed, \([0-9]*\) tests* failed out of \([0-9]*\).*/\1/p' "$log/ctest.txt" | tail -1)
skip=$(grep -c "\*\*\*Skipped\| Skipped " "$log/ctest.txt" || true)
[ -n "$total" ] || { total=0; bad=1; }
add $((total - bad - skip)) "$bad" "$skip"

echo "== WASM core and GLB round trip (node --test)"
node --no-experimental-fetch --test --test-reporter=spec tests/wasm/ tests/roundtrip/ 2>&1 | tee "$log/node.txt"
n_pass=$(sed -n 's/^ℹ pass \([0-9]*\)/\1/p' "$log/node.txt" | tail -1)
n_fail=$(sed -n 's/^ℹ fail \([0-9]*\)/\1/p' "$log/node.txt" | tail -1)
n_skip=$(sed -n 's/^ℹ skipped \([0-9]*\)/\1/p' "$log/node.txt" | tail -1)
[ -n "$n_pass" ] || { n_pass=0; n_fail=1; }
add "$n_pass" "${n_fail:-0}" "${n_skip:-0}"

echo "== end to end (Playwright, system Chromium)"
PLAYWRIGHT_JSON_OUTPUT_NAME="$log/e2e.json" node node_modules/.bin/playwright test \
  --config tests/e2e/playwright.config.js --reporter=list,json 2>&1 | tee "$log/e2e.txt"
read -r e_pass e_fail e_skip < <(node -e '
  try {
    const s = require(process.argv[1]).stats;
    console.log(s.expected + s.flaky, s.unexpected, s.skipped);
  } catch { console.log(0, 1, 0); }' "$log/e2e.json")
add "$e_pass" "$e_fail" "$e_skip"

echo
echo "tests: $passed passed, $failed failed, $skipped skipped"
[ "$failed" = 0 ]
