# Two commands do all the set-up: `make lab` opens the tutorials, `make test` runs every test.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
LAB_ARGS ?=

.PHONY: lab test test-fast lint notebooks release grade student bench docs dist clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[notebook,test,robots,docs,course,mjcf-test]"
	touch $(STAMP)

# The student install: only what the notebooks need (the notebook extra), no test tools.
LAB_VENV := .venv-student
LAB_STAMP := $(LAB_VENV)/.installed
$(LAB_STAMP): pyproject.toml
	test -x $(LAB_VENV)/bin/python || $(PYTHON) -m venv $(LAB_VENV)
	$(LAB_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(LAB_VENV)/bin/python -m pip install --quiet -e ".[notebook]"
	touch $(LAB_STAMP)

# Jupyter refuses to run as root without --allow-root (Docker, Colab and many lab images run
# as root): given when make runs as root.
ROOT_ARGS := $(if $(filter 0,$(shell id -u)),--allow-root)

lab: $(LAB_STAMP)
	$(LAB_VENV)/bin/jupyter lab notebooks/ $(ROOT_ARGS) $(LAB_ARGS)

# pytest on tests/ and the doctests of symoro/, the generated-code compile tests, the
# tutorial notebooks under nbval, and the JupyterLab browser test (skipped without Chromium
# unless SYMORO_REQUIRE_BROWSER=1); then the API reference and the release files (sdist and
# wheel, checked by twine).
test: lint
	$(BIN)/python -m pytest tests -n 2
	$(BIN)/python -m pytest --doctest-modules symoro -n 2
	$(BIN)/python -m pytest --nbval notebooks --nbval-current-env -n 2 --dist loadfile \
		--nbval-sanitize-with notebooks/nbval_sanitize.cfg -p no:cacheprovider -o addopts=""
	$(MAKE) docs
	$(MAKE) dist

# ruff (pyflakes, pycodestyle, isort, bugbear, mccabe <= 12), mypy (strict on the core,
# the file formats and the robot description) and import-linter (the layers of pyproject.toml).
lint: $(STAMP)
	$(BIN)/ruff check symoro tests benchmarks examples
	$(BIN)/mypy
	$(BIN)/lint-imports

test-fast: $(STAMP)
	$(BIN)/python -m pytest tests -m "not browser" -x -q

# Re-execute the tutorials and save their outputs (what nbval compares against), without the
# widgets' state: a saved editor or menu shows its HTML snapshot, not a widget without a kernel.
# First, each notebook's install cell and (with a repository URL in pyproject.toml) its Colab
# and Binder badges (symoro/notebook/badges.py).
notebooks: $(STAMP)
	$(BIN)/python -m symoro.notebook.badges
	$(BIN)/jupyter nbconvert --to notebook --execute --inplace \
		--ExecutePreprocessor.record_timing=False --ExecutePreprocessor.store_widget_state=False \
		notebooks/*.ipynb
	$(BIN)/python -m symoro.notebook.student --strip-widget-state notebooks/*.ipynb

# The course for nbgrader: course/source/NN_name/NN_name.ipynb and the student versions in
# course/release/ (nbgrader's generate_assignment: solutions and hidden tests removed).
COURSE ?= course
release: $(STAMP)
	$(BIN)/python -m symoro.notebook.course release notebooks $(COURSE)

# Autograde submitted notebooks (SUBMISSIONS/<student>/NN_name.ipynb): the points per
# student and exercise in $(COURSE)/grades.csv, the feedback in $(COURSE)/feedback/.
grade: $(STAMP)
	@test -n "$(SUBMISSIONS)" || { echo "usage: make grade SUBMISSIONS=dir"; exit 2; }
	$(BIN)/python -m symoro.notebook.course grade $(SUBMISSIONS) $(COURSE)

# Deprecated for one release: the student versions are nbgrader's release (make release).
student: release
	@echo "make student is deprecated: the student versions are in $(COURSE)/release/ (make release)"

bench: $(STAMP)
	for b in benchmarks/bench_*.py; do $(BIN)/python $$b || exit 1; done

# The API reference and the tutorials as HTML in docs/_build/html; any warning fails it.
docs: $(STAMP)
	$(BIN)/sphinx-build -W --keep-going -n -E -b html docs docs/_build/html

# The sdist and the wheel in dist/, checked by twine.
dist: $(STAMP)
	rm -rf dist
	$(BIN)/python -m build --outdir dist .
	$(BIN)/twine check --strict dist/*

clean:
	rm -rf $(VENV) $(LAB_VENV) build dist *.egg-info docs/_build docs/_generated
