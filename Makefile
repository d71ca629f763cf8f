# footfall: `make demo` grounds a bundled sample, `make test` runs the suite; both set up from nothing.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
SHARED ?= ../shared/data

.PHONY: demo test fuzz eval bench large clean setup browser-deps blender-addon test-blender mutate

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(VENV)/.installed: pyproject.toml setup.py src/footfall/_speedups.c | $(BIN)/python
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[test]'
	touch $@

setup: $(VENV)/.installed

demo: $(VENV)/.installed
	@mkdir -p out
	$(BIN)/footfall ground data/sample_walk_in_place.bvh -o out/sample_walk_grounded.bvh --force
	@echo "grounded clip written to out/sample_walk_grounded.bvh"

test: $(VENV)/.installed
	$(BIN)/python -m pytest -q

fuzz: $(VENV)/.installed
	FOOTFALL_FUZZ_EXAMPLES=10000 $(BIN)/python -m pytest -q tests/test_fuzz.py

eval: $(VENV)/.installed
	$(BIN)/python benchmarks/accuracy.py $(SHARED) docs/accuracy.md

bench: $(VENV)/.installed
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[bench]'
	$(BIN)/python benchmarks/speed.py

# The benchmark's inputs (72,000 frames each: smooth random angles, a real walk tiled) grounded once
# by the CLI, no timing: a long take's paths (threaded kinematics, many flights) run to the end; ~15 s
large: $(VENV)/.installed
	$(BIN)/python benchmarks/make_inputs.py out/bench
	$(BIN)/footfall ground out/bench/smooth_72000.bvh out/bench/tiled_72000.bvh -o out/bench/grounded --force -q

# Debian's Chromium for the viewer test (needs root and the package registry; else it skips)
browser-deps:
	@command -v chromium >/dev/null 2>&1 || { [ "$$(id -u)" = 0 ] && \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null); }

clean:
	rm -rf $(VENV) out .pytest_cache

# Planted mutants against the contract suite (benchmarks/mutants.py): each must be caught; ~10 min.
# Then mutmut over the modules the contract tests hold ([tool.mutmut] in pyproject.toml); ~6 min
mutate: $(VENV)/.installed
	$(BIN)/python benchmarks/mutants.py
	$(BIN)/python -m pip install --quiet --disable-pip-version-check mutmut
	rm -rf mutants && $(BIN)/mutmut run > /dev/null && $(BIN)/mutmut results | grep -c survived | xargs echo "mutmut survivors:"

# The Blender extension: dist/footfall_blender.zip (footfall's core vendored, numpy only)
blender-addon:
	$(PYTHON) blender/build.py dist/footfall_blender.zip

# The extension's tests, headless in bpy 4.5 (Blender as a Python module: Python 3.11, ~1 GB) in
# its own venv; says why and stops cleanly where bpy cannot be installed here.
BLENDER_VENV ?= .venv-blender
test-blender: blender-addon
	@if [ ! -x $(BLENDER_VENV)/bin/python ]; then python3.11 -m venv $(BLENDER_VENV) || { echo "test-blender skipped: no python3.11 for bpy 4.5"; exit 0; }; fi
	@$(BLENDER_VENV)/bin/python -c "import bpy" 2>/dev/null || $(BLENDER_VENV)/bin/python -m pip install --quiet --disable-pip-version-check 'bpy==4.5.*' pytest numpy || { echo "test-blender skipped: bpy 4.5 could not be installed (PyPI unreachable?)"; exit 0; }
	$(BLENDER_VENV)/bin/python -m pytest -q -p no:cacheprovider tests_blender
