# Two commands do all the set-up on a fresh machine: `make book` and `make test`.
# Both create .venv from environment.txt when it is missing or older than environment.txt, and install the
# book's pinned JavaScript (package-lock.json) with npm into node_modules/, copying the files the pages use into
# _vendor/, so that the built book works offline. Without npm the book loads those from public CDNs instead.

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
VENDOR := _vendor
VENDOR_STAMP := $(VENDOR)/.installed
HTML := _build/html/index.html
BOOK_SOURCES := _config.yml _toc.yml $(filter-out book/_ext,$(wildcard book/*)) $(wildcard book/_ext/*.*) $(wildcard book/_ext/static/*) \
	$(wildcard notebooks/*.ipynb) $(wildcard rovlib/*.py) $(wildcard rovlib/labs/*.py) $(wildcard weblab/*.js) \
	weblab/page.css package-lock.json
JB_BUILD = $(BIN)/jupyter-book build . --all --warningiserror --keep-going && touch $(HTML)
MJ := node_modules/mathjax-full/es5
WM := node_modules/@jupyter-widgets/html-manager
# Without npm there is nothing to vendor: the build falls back to the CDN defaults and says so in one line.
VENDOR_DEP := $(if $(shell command -v npm),$(VENDOR_STAMP))

.PHONY: book test test-browser test-install lab notebooks bench clean student test-student pdf tex-check tex-packages \
	assignments grade

$(STAMP): environment.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	touch $(STAMP)

# Only the files the pages load: MathJax's CommonHTML fonts (the math is typeset at build time by
# book/_ext/build_math.py with mathjax-full in Node, so no page loads MathJax itself); the widget manager's AMD
# bundle, its icon fonts and a shim (book/_ext/widgets-offline.js); require.js; uPlot's classic-script build and its
# style sheet for the static labs (book/_ext/weblab.py serves them with weblab/); jsep, the answer boxes' expression
# parser (book/_ext/answers.py serves it to the pages with an expression part).
# book/_ext/offline_assets.py checks they are there.
$(VENDOR_STAMP): package.json package-lock.json book/_ext/widgets-offline.js
	@set -e; \
	  npm ci --no-audit --no-fund --ignore-scripts --loglevel=error; \
	  rm -rf $(VENDOR); \
	  mkdir -p $(VENDOR)/mathjax/output/chtml/fonts $(VENDOR)/html-manager $(VENDOR)/requirejs $(VENDOR)/uplot \
	    $(VENDOR)/jsep; \
	  cp node_modules/mathjax-full/LICENSE $(VENDOR)/mathjax/; \
	  cp -r $(MJ)/output/chtml/fonts/woff-v2 $(VENDOR)/mathjax/output/chtml/fonts/; \
	  cp $(WM)/dist/embed-amd.js $(WM)/dist/*.woff2 $(WM)/dist/*.woff $(VENDOR)/html-manager/; \
	  cp book/_ext/widgets-offline.js $(VENDOR)/html-manager/widgets-offline.js; \
	  cp node_modules/requirejs/require.js $(VENDOR)/requirejs/; \
	  cp node_modules/uplot/dist/uPlot.iife.min.js node_modules/uplot/dist/uPlot.min.css node_modules/uplot/LICENSE \
	    $(VENDOR)/uplot/; \
	  cp node_modules/jsep/dist/iife/jsep.iife.min.js node_modules/jsep/LICENSE $(VENDOR)/jsep/; \
	  touch $(VENDOR_STAMP)

## make book: build the HTML book into _build/html, warnings as errors (always rebuilds)
book: $(STAMP) $(VENDOR_DEP)
	$(JB_BUILD)

# The built book, rebuilt by `make test` only when a source is newer than it.
$(HTML): $(STAMP) $(VENDOR_DEP) $(BOOK_SOURCES)
	$(JB_BUILD)

## make test: build the book if it is missing or stale, then unit tests, doctests, every notebook (strict nbval),
## the static labs' Node tests (node --test weblab/, from tests/test_labs_web.py) and the headless-Chromium tests of
## the built book (tests/browser); the test files shared out among TEST_WORKERS processes (pytest-xdist; one file,
## one notebook, on one worker), by default one per core; the 25 slowest tests are listed at the end
TEST_WORKERS ?= auto
PYTEST_PARALLEL = -n $(TEST_WORKERS) --dist loadfile --durations=25
test: $(STAMP) $(HTML)
	$(BIN)/pytest $(PYTEST_PARALLEL) --nbval

## make test-browser: only the browser tests of the built book (rebuilt first if stale)
test-browser: $(STAMP) $(HTML)
	$(BIN)/pytest $(PYTEST_PARALLEL) tests/browser

## make test-install: the doors a reader uses, each in a fresh throwaway venv (a few minutes; CI runs it): every chapter
## with only `pip install .`, a chapter as Colab opens it, and repo2docker's dry run of binder/ (tests/test_install.py,
## tests/test_binder.py), the tests shared out among TEST_WORKERS processes and the chapters run one per core
test-install: $(STAMP)
	@set -e; tmp=$$(mktemp -d); trap 'rm -rf "$$tmp"' EXIT; \
	  $(PYTHON) -m venv "$$tmp/r2d"; "$$tmp/r2d/bin/pip" install --quiet --disable-pip-version-check jupyter-repo2docker; \
	  ROVLIB_INSTALL_TESTS=1 REPO2DOCKER="$$tmp/r2d/bin/repo2docker" $(BIN)/pytest -n $(TEST_WORKERS) --dist load \
	    --durations=10 tests/test_install.py tests/test_binder.py

## make lab: open the notebooks live in JupyterLab (jupyterlab-myst renders their prose as the book does)
lab: $(STAMP)
	$(BIN)/jupyter lab notebooks

## make notebooks: re-execute every chapter in place, storing its outputs and its prose's numbers (tools/run_notebooks.py)
notebooks: $(STAMP)
	$(BIN)/python tools/run_notebooks.py

## make bench: rl.simulate against python-control, rl.simulate_batch against looping rl.simulate, the labs' slider
## latency in a real kernel and in Chromium
bench: $(STAMP) $(HTML)
	$(BIN)/python bench/simulate.py
	$(BIN)/python bench/batch.py
	$(BIN)/python bench/labs.py
	$(BIN)/python bench/weblab.py

# --- Editions: the student edition (no solutions) and the PDF ------------------------------------------------------
STUDENT_CONFIG := _config-student.yml
STUDENT_HTML := _build/student/html
PDF := _build/latex/book.pdf

# _config-student.yml is _config.yml with sphinx-exercise's hide_solutions true, html_copy_source false (the copied
# sources hold the solutions) and the theme's download buttons off (they would offer those sources), nothing else; it
# is committed so that plain `jupyter-book build` can use it.
$(STUDENT_CONFIG): _config.yml
	sed -e '1i # GENERATED from _config.yml by `make student`: no solutions, no copied sources. Edit _config.yml.' \
	  -e 's/^    hide_solutions: false$$/    hide_solutions: true/' \
	  -e 's/^    html_copy_source: true$$/    html_copy_source: false/' \
	  -e 's/^      use_download_button: true$$/      use_download_button: false/' _config.yml > $@
	grep -q '^    hide_solutions: true$$' $@ && grep -q '^    html_copy_source: false$$' $@ \
	  && grep -q '^      use_download_button: false$$' $@

## make student: the student edition, every solution left out of the HTML files, into _build/student/html
student: $(STAMP) $(VENDOR_DEP) $(STUDENT_CONFIG)
	$(BIN)/jupyter-book build . --all --warningiserror --keep-going --config $(STUDENT_CONFIG) \
	  --path-output _build/student
	rm -rf $(STUDENT_HTML) && mv _build/student/_build/html $(STUDENT_HTML)

## make test-student: the browser tests on the student edition (build it first with make student), except those
## marked one_edition, which check what both editions share and run once, in make test
test-student: $(STAMP)
	BOOK_HTML=$(STUDENT_HTML) $(BIN)/pytest $(PYTEST_PARALLEL) tests/browser

# What `make pdf` needs besides the book's environment (Debian packages; .ci/run installs them when missing)
TEX_PACKAGES := texlive-xetex texlive-latex-recommended texlive-latex-extra texlive-fonts-recommended fonts-freefont-otf \
	latexmk poppler-utils

tex-packages:
	@echo $(TEX_PACKAGES)

tex-check:
	@command -v xelatex >/dev/null 2>&1 && command -v latexmk >/dev/null 2>&1 || { \
	  echo "make pdf needs XeLaTeX and latexmk, which are not installed. On Debian or Ubuntu:"; \
	  echo "  sudo apt-get install --no-install-recommends $(TEX_PACKAGES)"; exit 1; }

## make pdf: the whole book as one PDF, _build/latex/book.pdf (XeLaTeX: checked first, the packages are above). Like
## the HTML book it executes nothing and shows the stored outputs; it reads every page again (the LaTeX builder's
## extension sets numfig_secnum_depth, so Sphinx cannot reuse the HTML build's environment).
pdf: tex-check $(STAMP)
	$(BIN)/jupyter-book build . --builder pdflatex --all --warningiserror --keep-going
	test -s $(PDF)
	@# the glued values this PDF shows, for tests/browser/test_pdf.py (the next HTML build writes _build/jupyter_execute again)
	rm -rf _build/latex/glue && mkdir -p _build/latex/glue
	cd _build/jupyter_execute && find . -name '*.glue.json' -exec cp --parents {} ../latex/glue/ \;
# --- end of the editions block --------------------------------------------------------------------------------------

# --- Assignments: otter-grader notebooks from the chapters' exercises, and their grading ----------------------------
ASSIGNMENTS := _build/assignments

## make assignments: for each chapter that publishes an answer spec, its otter-grader assignment in
## _build/assignments/NN-name/: student/ (the notebook to hand out, its public tests), autograder/ (the reference
## solution and the autograder zip for otter run or Gradescope); tools/assignments.py. Only some chapters:
## make assignments NOTEBOOKS="notebooks/01-heave-model.ipynb ..."
assignments: $(STAMP)
	$(BIN)/python tools/assignments.py build $(NOTEBOOKS)

## make grade SUBMISSIONS=DIR [JOBS=N]: grade an LMS export, DIR/STUDENT/NN-name.ipynb, with otter run (no container,
## no network) into DIR/grades.csv, one line per student printed (build the assignments first)
grade: $(STAMP)
	@test -n "$(SUBMISSIONS)" || { echo "usage: make grade SUBMISSIONS=DIR, with DIR/STUDENT/NN-name.ipynb"; exit 2; }
	$(BIN)/python tools/assignments.py grade --out $(ASSIGNMENTS) $(if $(JOBS),--jobs $(JOBS)) "$(SUBMISSIONS)"
# --- end of the assignments block ------------------------------------------------------------------------------------

clean:
	rm -rf _build .pytest_cache $(VENDOR)
	find . -name __pycache__ -not -path './$(VENV)/*' -not -path './node_modules/*' -exec rm -rf {} +
