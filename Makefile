# suspension-env: the two quick-start commands are `make demo` and `make test`.
# Both create the virtual environment and install everything they need (idempotent).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
TORCH  := torch==2.13.0
OUT    ?= runs/demo

.PHONY: install browser test app demo bench lint clean

install: $(STAMP)

# torch is installed first and pinned: 2.13.0 is a CPU build; anything else pulls CUDA wheels.
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet "$(TORCH)"
	$(BIN)/python -m pip install --quiet -e ".[train,app,video,dev]" "$(TORCH)"
	touch $(STAMP)

# The app's end-to-end test drives Debian's Chromium (Playwright, installed with the dev extra, uses
# the system browser, never a download of its own). As root with apt-get (CI), install it when missing;
# elsewhere say that the browser test will skip.
browser:
	@if command -v chromium >/dev/null 2>&1; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
		echo "installing Debian's chromium for the app's browser test"; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	else echo "note: chromium is not installed (Debian: apt-get install chromium): the app's browser test will skip"; fi

# pytest exits 5 when it collects no test: report it and do not fail on it.
test: install browser
	@$(BIN)/python -m pytest -q; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "pytest collected no tests"; rc=0; fi; exit $$rc

app: install
	$(BIN)/suspension-env app

demo: install
	$(BIN)/suspension-env demo --out $(OUT)

bench: install
	$(BIN)/python benchmarks/accuracy.py

lint: install
	$(BIN)/ruff check suspension_env agents tests benchmarks
	$(BIN)/mypy suspension_env agents

clean:
	rm -rf $(VENV) runs .pytest_cache
