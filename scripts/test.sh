#!/usr/bin/env bash
# The whole test suite (README, second command); installs what is missing first: plain pytest (no FreeCAD), FreeCADCmd tests, GUI tests under Xvfb.
# Each suite appends "passed failed" to a tally; the last line is the combined count.
set -uo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh || exit 1
export PYTHONDONTWRITEBYTECODE=1
tally=$(mktemp); trap 'rm -f "$tally"' EXIT
status=0

for suite in scripts/suites/*.sh; do
  [ -f "$suite" ] || continue
  echo "=== suite: $(basename "$suite" .sh)"
  if ! bash "$suite" "$tally"; then status=1; fi
done

passed=$(awk '{p+=$1} END {print p+0}' "$tally")
failed=$(awk '{f+=$2} END {print f+0}' "$tally")
echo
echo "total: ${passed} passed, ${failed} failed"
[ "$failed" -eq 0 ] && [ "$status" -eq 0 ] && [ "$passed" -gt 0 ]
