#!/usr/bin/env bash
# The main job (README, first command): install what is missing, then build the example
# house of the paper's figure 2 into out/ (.FCStd, .ifc, .step, .png, report.json).
# Extra arguments replace the defaults: bash scripts/run.sh SCENE|DIR --out DIR
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ $# -eq 0 ]; then
  set -- examples/figure2_house_pillar.json --out out
fi
exec bin/faceton build "$@"
