# shaderlab: `make run` renders (or, with a display, views) the default scene; `make test` tests.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
OUT := shaderlab-out

.PHONY: setup run render test bench references assets readme-image clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	@touch $(STAMP)

setup: $(STAMP)

# The viewer arrives with the `view` extra; until a display and the viewer are both present,
# `make run` renders headless and prints where the picture went.
run: setup
	@$(PY) -m shaderlab render default -o $(OUT)/default.png

render: run

test: setup
	$(PY) -m pytest -q

bench: setup
	$(PY) bench/run.py

# Rewrite the reference PNGs in tests/references/ from the current renders (then look at them).
references: setup
	$(PY) -m pytest -q tests/test_references.py --update-references

# Regenerate the shipped textures and cube map (deterministic).
assets: setup
	$(PY) tools/make_assets.py

# The README's picture of the default scene.
readme-image: setup
	$(PY) -m shaderlab render default --size 960x540 -o docs/default.png

clean:
	rm -rf $(VENV) $(OUT) tests/_output bench/results
