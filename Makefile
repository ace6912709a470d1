# pacman-lab: every target does its own set-up from nothing (a virtual environment in .venv).
#   make test       unit tests + every notebook (fast mode, via nbmake) + the book build check
#   make reproduce  every chapter at paper scale (pacman-lab reproduce --mode paper), then the book
#   make book       the static HTML book from executed copies of the notebooks (paper mode)
#   make lab        JupyterLab on the notebooks
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
BUILD  ?= build
# IPOPT and BLAS spin a second thread for no gain on 2 cores (measured with IPOPT 3.14 + MUMPS); pytest and the
# batch runner use the cores instead.
export OMP_NUM_THREADS ?= 1
export PYTHONHASHSEED ?= 0

.PHONY: install test reproduce book book-fast lab bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --upgrade pip
	$(PY) -m pip install -e ".[test,book,lab]"
	$(PY) -m ipykernel install --sys-prefix --name python3 --display-name "Python 3 (pacman-lab)"
	touch $(STAMP)

install: $(STAMP)

# The notebooks are MyST Markdown sources (jupytext). make test converts each into an .ipynb copy
# under build/, nbmake runs each copy as a test and keeps its outputs, and the last test builds
# the book from those copies.
# Tests write into a fresh results folder, so no earlier run's caches stand in for the code.
test: $(STAMP)
	rm -rf $(BUILD)/executed/fast $(BUILD)/test-results && mkdir -p $(BUILD)/executed/fast
	for f in notebooks/*.md; do $(VENV)/bin/jupytext --quiet --to ipynb --output $(BUILD)/executed/fast/$$(basename $$f .md).ipynb $$f || exit 1; done
	PACMAN_LAB_MODE=fast PACMAN_LAB_OUT=$(CURDIR)/$(BUILD)/test-results PACMAN_LAB_BOOK_SRC=$(BUILD)/executed/fast PACMAN_LAB_BOOK_OUT=$(BUILD)/book-fast \
	  $(PY) -m pytest tests $(BUILD)/executed/fast book/tests --nbmake --nbmake-timeout=900 --overwrite

reproduce: $(STAMP)
	PACMAN_LAB_MODE=paper $(VENV)/bin/pacman-lab reproduce --mode paper
	$(MAKE) book

book: $(STAMP)
	PACMAN_LAB_MODE=paper $(PY) book/build.py --mode paper --execute --out $(BUILD)/book

book-fast: $(STAMP)
	PACMAN_LAB_MODE=fast $(PY) book/build.py --mode fast --execute --out $(BUILD)/book-fast

# JupyterLab opens the .md sources as notebooks (jupytext), so edits are saved to the sources.
lab: $(STAMP)
	$(VENV)/bin/jupyter lab notebooks

bench: $(STAMP)
	for b in benchmarks/bench_*.py; do $(PY) $$b || exit 1; done

clean:
	rm -rf $(BUILD) results
