# Pathglide developer commands.  `make demo` and `make test` are the two a new user needs;
# each creates .venv/ on first use: Python 3.11 and the bpy wheel, with what the demo
# needs (requirements-run.txt) for `make demo`, and the test and lint tools too
# (requirements-dev.txt) for everything else.
# `make lint typecheck` runs ruff and mypy, as CI does.
#
# Other Blender versions:  make test-blender VENV=.venv-4.2 BPY_VERSION=4.2.23

PYTHON      ?= python3.11
BPY_VERSION ?= 4.5.17
VENV        ?= .venv
PY          := $(VENV)/bin/python
RUN_STAMP   := $(VENV)/.pathglide-bpy-$(BPY_VERSION)-run
STAMP       := $(VENV)/.pathglide-bpy-$(BPY_VERSION)
# A hung Blender process must never hang the build (see docs/testing.md).
TIMEOUT     ?= timeout --kill-after=30

.PHONY: demo test test-core test-blender lint typecheck docs bench build validate clean venv

venv: $(STAMP)

$(RUN_STAMP): requirements-run.txt pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info[:2] == (3, 11) else "Python 3.11 is required (the bpy wheels are built for it); set PYTHON=...")'
	@rm -f $(VENV)/.pathglide-bpy-*
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements-run.txt "bpy==$(BPY_VERSION)"
	$(PY) -m pip install --quiet --no-deps -e .
	@touch $@

# Test-only references for surface paths (tests/core/surfaces, tests/bench/bench_surfaces.py):
# exact geodesics (pygeodesic) and EdgeFlip (potpourri3d).  Their metadata asks for
# numpy >= 2, which would replace the numpy 1.26 bpy needs (import bpy then fails); their
# wheels run on 1.26, so they go in with --no-deps after it (their other dependency,
# scipy, is in requirements-dev.txt), and the check below fails the step if they do not import.
# OMPL (RRT*/PRM*, the reference for routes in 3D: tests/support/ompl_reference.py) declares
# no dependencies; --no-deps keeps it that way.
NO_DEPS_REFS := pygeodesic==0.1.11 potpourri3d==1.4.0 ompl==2.0.1

$(STAMP): $(RUN_STAMP) requirements-dev.txt Makefile
	$(PY) -m pip install --quiet -r requirements-dev.txt "bpy==$(BPY_VERSION)"
	$(PY) -m pip install --quiet --no-deps $(NO_DEPS_REFS)
	$(PY) -c 'import numpy, pygeodesic.geodesic, potpourri3d, ompl.base, ompl.geometric; assert numpy.__version__ < "2", numpy.__version__'
	@touch $@

# Public GPS tracks the tests read (gpxpy's sample files, fetched from PyPI; see the tool).
SAMPLE_TRACKS := .cache/sample-tracks/gpxpy-1.6.2/.complete
$(SAMPLE_TRACKS): tools/sample_tracks.py
	$(TIMEOUT) 300 $(PY) tools/sample_tracks.py

demo: $(RUN_STAMP)
	$(TIMEOUT) 900 $(PY) demo/make_demo.py
	@$(TIMEOUT) 300 $(PY) tools/build_extension.py --quiet

test: test-core test-blender

test-core: $(STAMP) $(SAMPLE_TRACKS)
	$(TIMEOUT) 900 $(PY) -m pytest tests/core -q

test-blender: $(STAMP) $(SAMPLE_TRACKS)
	$(TIMEOUT) 1800 $(PY) -m pytest tests/blender -q

# The whole tree, tests included (settings in pyproject.toml).  Not `ruff format`: the
# code is not formatted that way.
lint: $(STAMP)
	$(TIMEOUT) 300 $(PY) -m ruff check .

# mypy imports the package by its name, `pathglide`, which is the repository root
# itself (package-dir in pyproject.toml): mypy does not run the import hook of the
# editable install, so it finds the package through a link named pathglide in
# $(MYPY_PATH), and names files by that link.  Settings in pyproject.toml.
MYPY_PATH := $(VENV)/mypy-path
typecheck: $(STAMP)
	@mkdir -p $(MYPY_PATH) && ln -sfn "$(CURDIR)" $(MYPY_PATH)/pathglide
	MYPYPATH=$(MYPY_PATH) $(TIMEOUT) 600 $(PY) -m mypy -p pathglide.core -p pathglide.addon

# docs/options.md from the option schema (a test checks that it is current).
docs: $(STAMP)
	$(TIMEOUT) 300 $(PY) tools/options_reference.py

bench: $(STAMP)
	$(TIMEOUT) 1800 $(PY) tests/bench/run_all.py

build: $(STAMP)
	$(TIMEOUT) 300 $(PY) tools/build_extension.py

validate: build

clean:
	rm -rf .cache dist build *.egg-info .pytest_cache .mypy_cache .ruff_cache demo/*.blend demo/*.blend1 demo/*.png demo/frames
