#!/usr/bin/env bash
# FreeCADCmd tests (tests/app via TestFacetonApp.py): real documents, IFC, STEP, the CLI.
# Runs in a clean temporary HOME where the repo is the user Mod folder FacetonWorkbench
# (this FreeCAD build rejects -M), so FreeCAD loads Init.py and finds TestFacetonApp.
# Appends "passed failed" to the tally; a crash or a run of zero tests counts as a failure.
set -uo pipefail
tally="$1"
repo=$(cd "$(dirname "$0")/../.." && pwd)
home=$(mktemp -d)
log=$(mktemp)
trap 'rm -rf "$home" "$log"' EXIT
mkdir -p "$home/.local/share/FreeCAD/Mod"
ln -s "$repo" "$home/.local/share/FreeCAD/Mod/FacetonWorkbench"

HOME="$home" XDG_CONFIG_HOME="$home/.config" XDG_DATA_HOME="$home/.local/share" \
  timeout 1200 freecadcmd -t TestFacetonApp >"$log" 2>&1
rc=$?
# FreeCAD's progress output uses tabs and carriage returns; keep the unittest lines readable
tr '\t\r' '  ' <"$log" | sed -e 's/Recompute\.*//g' -e 's/( *[0-9]* %)//g' -e 's/^ *//' \
  | grep -aE '^(Ran |OK|FAILED|ERROR:|FAIL:|Traceback|File "|[A-Za-z.]*(Error|Exception)\b)' \
  | tail -n 80

ran=$(grep -aoE 'Ran [0-9]+ tests?' "$log" | tail -n 1 | grep -oE '[0-9]+')
ran=${ran:-0}
fails=$(grep -aoE 'FAILED \([^)]*\)' "$log" | tail -n 1)
f=$(grep -oE 'failures=[0-9]+' <<<"$fails" | grep -oE '[0-9]+')
e=$(grep -oE 'errors=[0-9]+' <<<"$fails" | grep -oE '[0-9]+')
failed=$(( ${f:-0} + ${e:-0} ))
ok=0; grep -aqE '^OK( |$)' "$log" && ok=1
if [ "$ran" -eq 0 ] || { [ "$ok" -eq 0 ] && [ "$failed" -eq 0 ]; } || { [ "$rc" -ne 0 ] && [ "$failed" -eq 0 ]; }; then
  # no tests ran, or the run ended without a verdict (crash, import error, timeout)
  echo "30-app: freecadcmd ended without a test verdict (exit $rc); last lines:"
  tail -n 30 "$log"
  failed=$(( failed > 0 ? failed : 1 ))
fi
passed=$(( ran - failed > 0 ? ran - failed : 0 ))
echo "${passed} ${failed}" >>"$tally"
echo "30-app: ${passed} passed, ${failed} failed"
[ "$failed" -eq 0 ]
