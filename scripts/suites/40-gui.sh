#!/usr/bin/env bash
# GUI tests in the real FreeCAD GUI under Xvfb (tests/gui), plus the binding's FreeCADCmd
# tests (tests/app/test_binding.py) unless the App suite already imports them.
# Appends "passed failed" to the tally file given as $1; non-zero exit on any failure,
# a crash, a hang (timeout) or a run with no test.
set -uo pipefail
tally="${1:-/dev/null}"
cd "$(dirname "$0")/../.."
repo=$(pwd)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export HOME="$work/home"
mkdir -p "$HOME/.local/share/FreeCAD/Mod"
ln -s "$repo" "$HOME/.local/share/FreeCAD/Mod/FacetonWorkbench"
export QTWEBENGINE_CHROMIUM_FLAGS=--no-sandbox
export FACETON_GUI_RESULTS="$work/results.txt"
export FACETON_GUI_SHOTS="${FACETON_GUI_SHOTS:-$work/shots}"
export PYTHONDONTWRITEBYTECODE=1

passed=0 failed=0

# 1. the binding, headless (FreeCADCmd): a pose stream driving a real document
if ! grep -q "test_binding" TestFacetonApp.py 2>/dev/null; then
  log="$work/binding.log"
  FACETON_RUN_BINDING_TESTS=1 timeout 300 freecadcmd tests/app/test_binding.py >"$log" 2>&1
  rc=$?
  line=$(grep -E '^binding: [0-9]+ passed, [0-9]+ failed' "$log" | tail -n 1)
  grep -E '^(FAIL|ERROR):' "$log" || true
  # the failures' tracebacks (unittest prints them between its ==== and ---- rulers)
  grep -qE '^(FAIL|ERROR):' "$log" && sed -n '/^=\{20,\}$/,/^Ran [0-9]/p' "$log" | head -n 200
  p=$(sed -E 's/^binding: ([0-9]+) passed.*/\1/' <<<"$line"); f=$(sed -E 's/.* ([0-9]+) failed/\1/' <<<"$line")
  if [ -z "$line" ] || [ "$rc" -ne 0 ] && [ "${f:-0}" -eq 0 ]; then
    echo "binding tests: no result (exit $rc)"; tail -n 20 "$log"; f=$(( ${f:-0} + 1 ))
  fi
  echo "binding (freecadcmd): ${p:-0} passed, ${f:-0} failed"
  passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))
fi

# 2. the GUI under Xvfb
log="$work/gui.log"
timeout 900 xvfb-run -a -s "-screen 0 1600x1000x24" freecad tests/gui/run_gui_tests.py >"$log" 2>&1
rc=$?
if [ -f "$FACETON_GUI_RESULTS" ]; then
  grep -E '^(FAIL|SKIP)' "$FACETON_GUI_RESULTS" || true
  # a failure's whole traceback, so a flaky one can be read from the CI log alone
  [ -s "$FACETON_GUI_RESULTS.tracebacks" ] && sed -n '1,200p' "$FACETON_GUI_RESULTS.tracebacks"
  done_line=$(grep -E '^DONE ' "$FACETON_GUI_RESULTS" | tail -n 1)
fi
if [ -z "${done_line:-}" ]; then
  echo "GUI tests: no result (exit $rc: crash or timeout); log tail:"; tail -n 30 "$log"
  # (grep -c prints 0 *and* fails when nothing matches: no "|| echo 0", that made "0\n0")
  gp=$(grep -c '^PASS ' "$FACETON_GUI_RESULTS" 2>/dev/null); gp=${gp:-0}
  gf=$(grep -c '^FAIL ' "$FACETON_GUI_RESULTS" 2>/dev/null); gf=$(( ${gf:-0} + 1 ))
else
  read -r _ gp gf gs <<<"$done_line"
  echo "GUI (freecad under Xvfb): $gp passed, $gf failed, ${gs:-0} skipped; screenshots in $FACETON_GUI_SHOTS"
  if [ "$rc" -ne 0 ] && [ "$gf" -eq 0 ]; then gf=1; fi
fi
[ "${gp:-0}" -eq 0 ] && gf=$(( ${gf:-0} + 1 ))   # a zero-test run is a failure
passed=$((passed + gp)); failed=$((failed + gf))

echo "$passed $failed" >>"$tally"
echo "40-gui: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
