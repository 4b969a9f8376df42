# Pathglide developer commands.  `make demo` and `make test` are the two a new user needs;
# each creates .venv/ on first use (Python 3.11, the bpy wheel, test dependencies).
#
# Other Blender versions:  make test-blender VENV=.venv-4.2 BPY_VERSION=4.2.23

PYTHON      ?= python3.11
BPY_VERSION ?= 4.5.17
VENV        ?= .venv
PY          := $(VENV)/bin/python
STAMP       := $(VENV)/.pathglide-bpy-$(BPY_VERSION)
# A hung Blender process must never hang the build (see docs/testing.md).
TIMEOUT     ?= timeout --kill-after=30

.PHONY: demo test test-core test-blender bench build validate clean venv

venv: $(STAMP)

$(STAMP): requirements-dev.txt pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info[:2] == (3, 11) else "Python 3.11 is required (the bpy wheels are built for it); set PYTHON=...")'
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements-dev.txt "bpy==$(BPY_VERSION)"
	$(PY) -m pip install --quiet --no-deps -e .
	@rm -f $(VENV)/.pathglide-bpy-*
	@touch $@

demo: $(STAMP)
	$(TIMEOUT) 900 $(PY) demo/make_demo.py
	@$(TIMEOUT) 300 $(PY) tools/build_extension.py --quiet

test: test-core test-blender

test-core: $(STAMP)
	$(TIMEOUT) 900 $(PY) -m pytest tests/core -q

test-blender: $(STAMP)
	$(TIMEOUT) 1800 $(PY) -m pytest tests/blender -q

bench: $(STAMP)
	$(TIMEOUT) 1800 $(PY) tests/bench/run_all.py

build: $(STAMP)
	$(TIMEOUT) 300 $(PY) tools/build_extension.py

validate: build

clean:
	rm -rf dist build *.egg-info .pytest_cache demo/*.blend demo/*.blend1 demo/*.png demo/frames
