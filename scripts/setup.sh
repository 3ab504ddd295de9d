#!/usr/bin/env bash
# Installs what the workbench, its main job and its tests need on Debian 12.
# Idempotent and fast when everything is present (one dpkg-query, one import check).
set -euo pipefail
cd "$(dirname "$0")/.."

DEB_PKGS=(freecad-python3 python3-numpy python3-scipy python3-hid python3-serial
          python3-pytest python3-hypothesis python3-pip xvfb xauth)

missing=()
for p in "${DEB_PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# PyPI packages for Debian's /usr/bin/python3, installed without dependencies so that
# pip never replaces Debian's numpy, which FreeCAD's Python modules are built against.
PIP_PKGS=()
[ -f scripts/pip-requirements.txt ] && mapfile -t PIP_PKGS < <(grep -vE '^\s*(#|$)' scripts/pip-requirements.txt)
for spec in "${PIP_PKGS[@]}"; do
  mod="${spec%%[=<> ]*}"; mod="${mod//-/_}"
  if ! /usr/bin/python3 -c "import ${mod}" 2>/dev/null; then
    echo "setup: pip installing ${spec} (no deps, Debian numpy kept)"
    /usr/bin/python3 -m pip install --quiet --no-deps --break-system-packages "${spec}"
  fi
done
