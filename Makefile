# shaderlab: `make run` renders (or, with a display, views) the default scene; `make test` tests.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
OUT := shaderlab-out

.PHONY: fuzz setup run render test test-nogpu stress lowest lint package-check bench references assets readme-image clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[view,video]' --group dev
	@touch $(STAMP)

setup: $(STAMP)

# The viewer where there is a display; a headless render, and where it went, where there is none.
run: setup
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then \
		$(PY) -m shaderlab view default; \
	else \
		echo "no display: rendering headless"; \
		$(PY) -m shaderlab render default -o $(OUT)/default.png; \
	fi

render: run

test: setup
	$(PY) -m pytest -q

# The tests not marked gpu, with EGL hidden (glvnd finds no vendor): each must pass with no OpenGL
# context at all, so `-m "not gpu"` stays a real subset (a test that renders but is unmarked fails).
test-nogpu: setup
	__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json SHADERLAB_REQUIRE_GPU= $(PY) -m pytest -q -m "not gpu"

# The window tests, RUNS times in a row, while one CPU hog per core keeps the machine busy.
RUNS ?= 5
stress: setup
	$(PY) tools/stress.py --runs $(RUNS)

# The whole suite with every dependency at the lowest version pyproject.toml allows (tools/lowest.txt),
# in a scratch venv (.venv-lowest). Downloads those versions once; not part of CI.
lowest:
	$(PYTHON) -m venv .venv-lowest
	.venv-lowest/bin/python -m pip install --quiet --upgrade pip
	.venv-lowest/bin/python -m pip install --quiet -r tools/lowest.txt
	.venv-lowest/bin/python -m pip install --quiet --no-deps -e . && .venv-lowest/bin/python -m pip install --quiet --group test
	.venv-lowest/bin/python -m pip check
	.venv-lowest/bin/python -m pytest -q

# A long seeded fuzz run (tools/fuzz.py): each failure becomes a reproducer folder in fuzz-failures/.
# `make test` runs a fixed-seed slice of it (tests/test_fuzz.py). SEED=N CASES=N to change the run.
fuzz: setup
	$(PY) tools/fuzz.py --seed $(or $(SEED),1) --cases $(or $(CASES),300) --out fuzz-failures

# Style and types (ruff, mypy; settings in pyproject.toml).
lint: setup
	$(VENV)/bin/ruff check src tests bench tools examples
	$(VENV)/bin/mypy

# Build the wheel and sdist, install the wheel into a clean venv, and run it from outside the repo.
package-check: setup
	bash .ci/package-check

# Renderer against plain moderngl, loading against tomllib and trimesh, a cold `render default` against a
# plain moderngl script, the scaling curve (docs/scale.png), and the viewer's save-to-frame latency
# (Xvfb if no display).
bench: setup
	$(PY) bench/run.py
	$(PY) bench/loading.py
	$(PY) bench/cold_start.py
	$(PY) bench/scale.py
	$(PY) bench/session.py
	$(PY) bench/reload_latency.py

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
	rm -rf $(VENV) .venv-lowest $(OUT) tests/_output bench/results fuzz-failures
