# RockGIS developer commands. `make demo` runs the example site and draws a map; `make test`
# installs what it needs (Debian/Ubuntu, as root) and runs the whole test suite in a headless
# QGIS.

PYTHON := /usr/bin/python3
VERSION := $(shell sed -n 's/^version=//p' metadata.txt)
DIST ?= dist

# Debian packages the plugin and its tests need (Debian 12: QGIS 3.22, numba 0.56; Debian 13:
# QGIS 3.40, numba 0.61). xauth: xvfb-run needs it (only a recommendation of xvfb).
APT_PACKAGES := qgis python3-qgis qgis-providers python3-numpy python3-numba python3-scipy \
	python3-pytest python3-matplotlib python3-hypothesis python3-distributed xvfb xauth flake8 \
	git make

# The interpreter with the QGIS bindings; offscreen Qt, so no display is needed.
PYTEST := QT_QPA_PLATFORM=offscreen $(PYTHON) -m pytest --import-mode=importlib
MODEL_TESTS := $(PYTHON) tests/support/without_qgis.py --import-mode=importlib tests/model

.PHONY: deps test test-model test-other-debian demo lint package bench

deps:
	@missing=""; \
	for p in $(APT_PACKAGES); do \
		dpkg-query -W -f='$${Status}' "$$p" 2>/dev/null | grep -q "install ok installed" \
			|| missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then echo "deps: all required packages are installed."; exit 0; fi; \
	if ! command -v apt-get >/dev/null 2>&1; then \
		echo "deps: cannot install (no apt-get). Install QGIS >= 3.22 with its Python bindings,"; \
		echo "      then for the Python that runs QGIS: numpy scipy numba pytest matplotlib"; \
		echo "      hypothesis distributed flake8 (pip names). Missing Debian packages:$$missing"; \
		exit 1; \
	fi; \
	if [ "$$(id -u)" != 0 ]; then \
		echo "deps: missing packages:$$missing"; \
		echo "      run as root:  sudo apt-get update && sudo apt-get install -y$$missing"; \
		echo "      (or run 'sudo make deps')"; \
		exit 1; \
	fi; \
	echo "deps: installing:$$missing"; \
	apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $$missing

# Two tiers: the model tier (tests/model) with QGIS and GDAL blocked, then the plugin tier.
test: deps
	$(MODEL_TESTS)
	$(PYTEST) tests --ignore=tests/model

# The model tier alone: needs only numpy, scipy, numba, pytest and hypothesis for $(PYTHON)
# (make test-model PYTHON=python3 on a machine without QGIS).
test-model:
	$(MODEL_TESTS)

# The whole suite on the other Debian release (Debian 13 / QGIS 3.40 on a Debian 12 host,
# Debian 12 / QGIS 3.22 on a Debian 13 host), in a chroot that debootstrap builds and keeps in
# /var/cache/rockgis (as root; see .ci/other-debian).
test-other-debian:
	bash .ci/other-debian $(APT_PACKAGES)

# The example site through qgis_process (simulation, deposit statistics) and a map, into
# demo-output/ (see resources/demo/run_demo.py).
demo: deps
	QT_QPA_PLATFORM=offscreen $(PYTHON) resources/demo/run_demo.py

lint:
	flake8 --max-line-length=100 .

# The installable plugin: only committed files (git archive), under a folder rockgis/,
# without what .gitattributes marks export-ignore (tests, Makefile, CI, docs sources).
package:
	@test -n "$(VERSION)" || { echo "package: no version= in metadata.txt"; exit 1; }
	mkdir -p $(DIST)
	git archive --format=zip --prefix=rockgis/ -o $(DIST)/rockgis-$(VERSION).zip HEAD
	@echo "package: $(DIST)/rockgis-$(VERSION).zip"

# Kernel speed against ../shared/bench/minimal_loop.py on the same slope, the paper's
# 10,000 m3 event with fragmentation (in Python and through qgis_process, with where the
# qgis_process wall time goes), and a held-out-like event on a 1,600 x 1,600 grid both ways
# (rolling on and off, 1 and 2 threads, peak memory), the contact phase's cost per half cell
# on a smooth and a rough plane, and QGIS's own floor (native:buffer through qgis_process):
# printed figures, never a pass/fail.
# `make bench BENCH_ARGS=--quick` takes a few minutes. Then a regional run through
# qgis_process on a generated 4-million-cell DEM (sourceareas, the dask engine with tiles,
# memory of the client and each worker); the 100-million-cell run of docs/scaling.md is
# `tests/bench/regional.py` without --small (about 10 minutes, and 5 more the first time for
# the DEM).
bench: deps
	$(PYTHON) tests/bench/kernel.py $(BENCH_ARGS)
	$(PYTHON) tests/bench/regional.py --small
