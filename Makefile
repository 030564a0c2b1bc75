# meshlines developer commands. Each target creates the virtual environment when it is missing.
#   make demo   install and run the main job on built-in data (a small study and its report)
#   make test   install and run the test suite (unit tests, doctests, examples)
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
# the install stamp changes whenever the project metadata or the pinned constraints change
STAMP := $(VENV)/.installed-$(shell cat pyproject.toml requirements/constraints.txt | cksum | cut -d' ' -f1)
DEMO_OUT ?= out/demo

.PHONY: install demo test bench lint clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip==26.3" "setuptools==84.2.1" "wheel==0.48.0"

# setuptools ends every editable build with an informational notice (a 10-line "Editable installation."
# warning about same-named folders in the working directory), which pip shows even with --quiet; it is not
# about this project, so the build backend's warnings filter drops it (tests/test_packaging.py checks)
EDITABLE_QUIET := PYTHONWARNINGS="ignore:Editable installation"

$(STAMP): $(BIN)/python pyproject.toml requirements/constraints.txt
	$(EDITABLE_QUIET) $(BIN)/python -m pip install --quiet -c requirements/constraints.txt -e ".[dev]"
	$(BIN)/python -m meshlines._warmup  # compile and cache the numba kernels once (about 90 s)
	rm -f $(VENV)/.installed-*
	touch $(STAMP)

install: $(STAMP)

demo: install
	VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow $(BIN)/meshlines demo --out $(DEMO_OUT)

test: install
	VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow $(BIN)/pytest -q

bench: install
	$(BIN)/python benchmarks/bench_smoothing.py

clean:
	rm -rf $(VENV) build *.egg-info out results .pytest_cache

lint: install
	$(BIN)/ruff check . && $(BIN)/ruff format --check .
