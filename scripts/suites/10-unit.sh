#!/usr/bin/env bash
# Plain pytest under Debian's Python: bounding/ and devices/ (no FreeCAD, no Qt).
# Appends "passed failed" to the tally; a run that ends without a count (collection
# error, crash) or with a non-zero exit and no failure counted counts as one failure.
tally="$1"
log=$(mktemp)
/usr/bin/python3 -m pytest -q -p no:cacheprovider tests/unit 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
line=$(grep -E '[0-9]+ (passed|failed|errors?)' "$log" | tail -n 1)
count() { grep -oE "[0-9]+ $1" <<<"$line" | grep -oE '[0-9]+' | head -n 1; }
p=$(count passed); f=$(count failed); e=$(count 'errors?')
failed=$(( ${f:-0} + ${e:-0} ))
if [ "$rc" -ne 0 ] && [ "$failed" -eq 0 ]; then failed=1; fi
echo "${p:-0} ${failed}" >>"$tally"
rm -f "$log"
[ "$rc" -eq 0 ]
