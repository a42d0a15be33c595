# Two commands do all the set-up on a fresh machine: `make book` and `make test`.
# Both create .venv from environment.txt when it is missing or older than environment.txt.

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
HTML := _build/html/index.html
BOOK_SOURCES := _config.yml _toc.yml $(wildcard book/*) $(wildcard notebooks/*.ipynb) $(wildcard rovlib/*.py)

.PHONY: book test lab bench clean

$(STAMP): environment.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	touch $(STAMP)

## make book: build the HTML book into _build/html, warnings as errors
book: $(STAMP)
	$(BIN)/jupyter-book build . --warningiserror --keep-going

## make test: unit tests, doctests and every notebook (strict nbval)
test: $(STAMP)
	$(BIN)/pytest --nbval

## make lab: open the notebooks live in Jupyter Lab
lab: $(STAMP)
	$(BIN)/jupyter lab notebooks

## make bench: performance against python-control
bench: $(STAMP)
	$(BIN)/python bench/simulate.py

clean:
	rm -rf _build .pytest_cache
	find . -name __pycache__ -not -path './$(VENV)/*' -exec rm -rf {} +
