# hydrolink: `make demo` and `make test` set everything up on a fresh Debian machine
# (system packages, .venv, the package with its test extras), then run.
PYTHON ?= python3
VENV   := .venv
VPY    := $(VENV)/bin/python
VPIP   := $(VENV)/bin/pip
CMAKE  := $(VENV)/bin/cmake
CTEST  := $(VENV)/bin/ctest
DEPS   := $(VENV)/.deps-installed
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
# The rerun CLI writes analytics config here rather than in $HOME.
export XDG_CONFIG_HOME := $(CURDIR)/build/xdg/config
export XDG_DATA_HOME   := $(CURDIR)/build/xdg/data

.PHONY: all setup system-deps install demo test ctest pytest bench sanitize clean

all: test

system-deps:
	@dpkg -s libsundials-dev libeigen3-dev >/dev/null 2>&1 || { \
	  echo "installing libsundials-dev libeigen3-dev (Debian)"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq libsundials-dev libeigen3-dev; }

$(VPY):
	$(PYTHON) -m venv $(VENV)

$(DEPS): pyproject.toml | $(VPY)
	$(VPIP) install -q --upgrade pip
	$(VPIP) install -q "scikit-build-core>=0.9" "pybind11>=2.11" cmake ninja
	touch $@

# The package and its runtime + test dependencies (from pyproject.toml). Incremental:
# scikit-build-core keeps its build tree under build/.
install: system-deps $(DEPS)
	$(VPIP) install -q --no-build-isolation ".[test]"

setup: install

demo: setup
	$(VPY) scenarios/out_of_phase_bump.py

ctest: system-deps $(DEPS)
	$(CMAKE) -S . -B build/cpp -G Ninja -DCMAKE_MAKE_PROGRAM=$(abspath $(VENV))/bin/ninja -DCMAKE_BUILD_TYPE=Release
	$(CMAKE) --build build/cpp
	$(CTEST) --test-dir build/cpp --output-on-failure

pytest: install
	$(VPY) -m pytest

test: ctest pytest

bench: setup
	$(VPY) benchmarks/solver_methods.py

clean:
	rm -rf build out
