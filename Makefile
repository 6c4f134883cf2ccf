# suspension-env: the two quick-start commands are `make demo` and `make test`.
# Both create the virtual environment and install everything they need (idempotent).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
TORCH  := torch==2.13.0
OUT    ?= runs/demo

.PHONY: install venvs browser test test-fast wheel test-wheel test-extended site-test app demo bench lint docs clean

# Python writes the bytecode of what it imports (__pycache__), whatever the shell says: the venv is installed without
# compiling its 19 000 modules (pip's default, 125 CPU s of the full install's 250 on this machine), and the quarter
# of them that the suite, the demo and the app import are compiled once, by the first import (35 CPU s).
unexport PYTHONDONTWRITEBYTECODE

install: $(STAMP)

# torch is installed first and pinned: 2.13.0 is a CPU build; anything else pulls CUDA wheels.
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet --no-compile "$(TORCH)"
	$(BIN)/python -m pip install --quiet --no-compile -e ".[train,app,video,ray,zoo,dev,docs]" "$(TORCH)"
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

# The package as users install it: the wheel built from this checkout (with the system Python's pip, in pip's isolated
# build environment: no venv of the checkout is needed, so make test starts it beside the venv's install), installed
# with its core dependencies only into a fresh venv outside the checkout, tested from a folder outside it
# (tests/installed); then the train extra is added (torch first) and the tests that need it run. Last, the newest
# Gymnasium: this venv has no Ray, so it resolves the newest release (the full install resolves to gymnasium 1.2.2,
# which Ray's RLlib pins), and the tests that touch Gymnasium's API (NEWEST_TESTS) run there, from a copy of tests/
# outside the checkout, on the installed wheel.
WHEEL_TMP ?= $(or $(TMPDIR),/tmp)/suspension-env-wheel-test
WHEEL_PY  := $(WHEEL_TMP)/venv/bin/python
WHEEL_RUN := cd $(WHEEL_TMP)/run && SUSPENSION_ENV_CHECKOUT=$(CURDIR) $(WHEEL_PY) -m pytest -q -p no:cacheprovider \
             --noconftest --rootdir=$(WHEEL_TMP)/run -c $(CURDIR)/pyproject.toml --strict-markers $(CURDIR)/tests/installed
# (make test builds the wheel before the venv's editable install starts, which would share build/ with it, and passes
# WHEEL_BUILT=1)
wheel:
	rm -rf $(WHEEL_TMP) && mkdir -p $(WHEEL_TMP)/dist $(WHEEL_TMP)/run $(WHEEL_TMP)/suite
	rm -rf build  # setuptools puts whatever an older build left in build/lib into the wheel (a stale top-level agents)
	$(PYTHON) -m pip wheel --quiet --no-deps -w $(WHEEL_TMP)/dist .
test-wheel: $(if $(WHEEL_BUILT),,wheel)
	$(PYTHON) -m venv $(WHEEL_TMP)/venv
	$(WHEEL_PY) -m pip install --quiet --upgrade pip
	$(WHEEL_PY) -m pip install --quiet $(WHEEL_TMP)/dist/suspension_env-*.whl pytest
	@echo "installed wheel, core dependencies only: $$(ls $(WHEEL_TMP)/dist)"
	$(WHEEL_RUN) -m "not train_extra"
	$(WHEEL_PY) -m pip install --quiet "$(TORCH)"
	$(WHEEL_PY) -m pip install --quiet "suspension-env[train] @ file://$$(ls $(WHEEL_TMP)/dist/suspension_env-*.whl)" "$(TORCH)"
	@echo "installed wheel with the train extra"
	$(WHEEL_RUN) -m train_extra
	$(WHEEL_PY) -m pip install --quiet pytest-xdist
	cp -r tests $(WHEEL_TMP)/suite/ && find $(WHEEL_TMP)/suite -name __pycache__ -prune -exec rm -rf {} +
	@cd $(WHEEL_TMP)/suite && $(WHEEL_PY) -c "import gymnasium, suspension_env; print('newest gymnasium', gymnasium.__version__, 'on the wheel:', suspension_env.__file__)"
	cd $(WHEEL_TMP)/suite && $(WHEEL_PY) -m pytest -q -p no:cacheprovider -c $(CURDIR)/pyproject.toml \
		--rootdir=$(WHEEL_TMP)/suite $(XDIST) $(NEWEST_TESTS) $(NEWEST_SKIP)

# The venv and the browser are set up side by side (their downloads overlap).
venvs:
	@$(MAKE) --no-print-directory -j2 install browser

# The suite runs on both cores (pytest-xdist): the modules that start Ray share one worker, so does each module whose
# tests share an expensive fixture, and the longest of these work units start first (tests/conftest.py: its order is
# kept with --no-loadscope-reorder, which would otherwise sort the units by their number of tests).
XDIST ?= -n 2 --dist loadgroup --no-loadscope-reorder

# pytest exits 5 when it collects no test: report it and do not fail on it. The wheel test needs no venv of the
# checkout, so it starts first, beside the venv's install (pip installs on one core; the wheel test fills the other);
# the site's strict build with its browser test starts once the venv is there, beside the main suite (each log is
# printed when it ends), and any of them failing fails make test. Beside the main suite's start and collection,
# tests/warm_kernels.py compiles the Numba kernels once into their cache (on a fresh clone each worker, and each
# process a test starts, would compile them at the same time); each worker waits for it before its first test
# (SUSPENSION_ENV_WARMING_KERNELS: the warm-up's process id and the file it writes when it ends; tests/conftest.py).
# The main suite includes the doctests: the docstrings' examples and the >>> examples of README.md and docs/*.md
# (pyproject's testpaths and --doctest-modules --doctest-glob).
WHEEL_LOG := $(or $(TMPDIR),/tmp)/suspension-env-wheel-test.log
SITE_LOG  := $(or $(TMPDIR),/tmp)/suspension-env-site-test.log
WARM_DONE := $(or $(TMPDIR),/tmp)/suspension-env-kernels-warmed
test:
	@echo "the wheel test runs in the background: $(WHEEL_LOG)"; \
	$(MAKE) --no-print-directory wheel > $(WHEEL_LOG) 2>&1 || { cat $(WHEEL_LOG); exit 1; }; \
	$(MAKE) --no-print-directory test-wheel WHEEL_BUILT=1 >> $(WHEEL_LOG) 2>&1 & wheel=$$!; \
	$(MAKE) --no-print-directory venvs || { wait $$wheel; exit 1; }; \
	$(BIN)/python -c "import gymnasium, ray; print('full suite: gymnasium', gymnasium.__version__, '(ray', ray.__version__ + ')')"; \
	echo "the site's build runs in the background: $(SITE_LOG)"; \
	$(MAKE) --no-print-directory site-test > $(SITE_LOG) 2>&1 & site=$$!; \
	warmed=$(WARM_DONE).$$$$; rm -f $$warmed; $(BIN)/python tests/warm_kernels.py --done $$warmed & warm=$$!; \
	SUSPENSION_ENV_WARMING_KERNELS="$$warm $$warmed" $(BIN)/python -m pytest -q $(XDIST) -m "not extended"; rc=$$?; \
	wait $$warm; rm -f $$warmed; \
	if [ $$rc -eq 5 ]; then echo "pytest collected no tests"; rc=0; fi; \
	wait $$wheel; wrc=$$?; echo "=== the wheel test and the newest Gymnasium (make test-wheel), exit $$wrc:"; \
	grep -v "^WARNING: Location" $(WHEEL_LOG) | tail -60; \
	wait $$site; src=$$?; echo "=== the site's build and browser test (make site-test), exit $$src:"; \
	tail -40 $(SITE_LOG); \
	[ $$rc -eq 0 ] && [ $$wrc -eq 0 ] && [ $$src -eq 0 ]

# The development loop (under 2 minutes on 2 cores): the suite without the slow tests (marked slow by tests/conftest.py's
# SLOW: the modules that start processes, servers or Ray, or train a policy, and the tests of 10 s or more; make test
# runs them); nor does it run the wheel test (with the newest Gymnasium) or the site's build.
test-fast: install
	$(BIN)/python -m pytest -q $(XDIST) -m "not slow and not extended"

# the tests marked extended (a sweep's SIGINT that races its first evaluation, a ray start cluster on the machine, the
# docs site's build and its browser test, each building the site): not in make test's main run, whose budget on CI
# is 20 minutes
test-extended: install
	$(BIN)/python -m pytest -q $(XDIST) -m extended

# The site as make docs builds it (strict), into a temporary folder, then the tests of the built site on that build
# (tests/docs: its pages, and in headless Chromium the search, the env tables, the pictures); make test runs this
# beside the main suite.
SITE_TMP ?= $(or $(TMPDIR),/tmp)/suspension-env-site-test
site-test: install browser
	rm -rf $(SITE_TMP)
	$(SPHINX) -q -d $(SITE_TMP)/doctrees docs $(SITE_TMP)/html
	SUSPENSION_ENV_SITE=$(SITE_TMP)/html $(BIN)/python -m pytest -q -p no:cacheprovider -m extended tests/docs

# what the newest Gymnasium runs (make test-wheel, on the installed wheel): everything that touches Gymnasium's API
# without Ray; not the kernel cache's test, which copies the package and the configs/ beside it as the checkout lays
# them out (the main suite runs it; the wheel's own tests compile the kernels in a fresh install)
NEWEST_TESTS := tests/envs tests/agents/test_vec_env.py tests/agents/test_callbacks.py tests/reliability/test_env_inputs.py
NEWEST_SKIP  := --deselect tests/envs/test_kernel_cache.py::test_read_only_install_caches_the_kernels_in_the_user_cache

app: install
	$(BIN)/suspension-env app

demo: install
	$(BIN)/suspension-env demo --out $(OUT)

bench: install
	$(BIN)/python benchmarks/accuracy.py

lint: install
	$(BIN)/ruff check suspension_env agents tests benchmarks
	$(BIN)/mypy suspension_env agents benchmarks

# the documentation site (Sphinx, MyST, furo; the docs extra) into docs/_build/html: every warning and every broken
# cross-reference fails the build (tests/docs/test_site.py runs the same build)
SPHINX := $(BIN)/sphinx-build -W --keep-going -n -b html
docs: install
	$(SPHINX) docs docs/_build/html

clean:
	rm -rf $(VENV) .venv-newest runs sweeps .pytest_cache
