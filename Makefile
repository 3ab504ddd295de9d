# The two set-up commands of the README: `make run` (main job) and `make test` (all tests).
# Both install what is missing first (scripts/setup.sh is idempotent and fast).
PY := /usr/bin/python3
SCENE ?= examples/box_house.json
OUT ?= out

.PHONY: setup run test unit bench
setup:
	@bash scripts/setup.sh

run: setup
	@bin/faceton build examples/figure2_house.json --out $(OUT)

test: setup
	@bash scripts/test.sh

unit: setup
	@$(PY) -m pytest -q tests/unit

bench: setup
	@$(PY) bench/bench_kernel.py
