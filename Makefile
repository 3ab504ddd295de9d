# Shortcuts for the README's two commands, `bash scripts/run.sh` (main job) and
# `bash scripts/test.sh` (all tests); both install what is missing first (scripts/setup.sh
# is idempotent and fast). The scripts need only bash, so a bare Debian 12 without make
# can run them.
PY := /usr/bin/python3
SCENE ?= examples/box_house.json
OUT ?= out

.PHONY: setup run test unit bench
setup:
	@bash scripts/setup.sh

run:
	@bash scripts/run.sh examples/figure2_house_pillar.json --out $(OUT)

test:
	@bash scripts/test.sh

unit: setup
	@$(PY) -m pytest -q tests/unit

bench: setup
	@$(PY) bench/bench_kernel.py
	@$(PY) bench/bench_groups.py
	@$(PY) bench/bench_recompute.py
	@$(PY) bench/bench_devices.py
	@$(PY) bench/bench_gui.py
