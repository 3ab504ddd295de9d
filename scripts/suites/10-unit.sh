#!/usr/bin/env bash
# Plain pytest under Debian's Python: bounding/ and devices/ (no FreeCAD, no Qt).
tally="$1"
log=$(mktemp)
/usr/bin/python3 -m pytest -q -p no:cacheprovider tests/unit 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
line=$(grep -E '[0-9]+ (passed|failed)' "$log" | tail -n 1)
p=$(grep -oE '[0-9]+ passed' <<<"$line" | grep -oE '[0-9]+'); f=$(grep -oE '[0-9]+ failed' <<<"$line" | grep -oE '[0-9]+')
e=$(grep -oE '[0-9]+ error' <<<"$line" | grep -oE '[0-9]+')
echo "${p:-0} $(( ${f:-0} + ${e:-0} ))" >>"$tally"
rm -f "$log"
[ "$rc" -eq 0 ]
