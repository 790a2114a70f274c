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

.PHONY: all setup system-deps install demo test ctest pytest lint docs bench fuzz sanitize valgrind viewer-check fmu clean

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
	$(VPIP) install -q "scikit-build-core>=0.9" "pybind11>=2.11" "fmpy>=0.3.20" "tomli>=2.0; python_version < '3.11'" cmake ninja
	touch $@

# The package and its runtime, test, lint and docs dependencies (pyproject.toml's extras,
# in one pip call). Incremental:
# scikit-build-core keeps its build tree under build/.
install: system-deps $(DEPS)
	$(VPIP) install -q --no-build-isolation ".[test,lint,docs]"

setup: install

demo: setup
	$(VPY) scenarios/out_of_phase_bump.py

# Every build runs cpp/tools/generate_presets.py (the C++ presets from the preset files) with
# the venv's Python, the one the package is built with.
NINJA := -G Ninja -DCMAKE_MAKE_PROGRAM=$(abspath $(VENV))/bin/ninja -DPython_EXECUTABLE=$(abspath $(VPY))

ctest: system-deps $(DEPS)
	$(CMAKE) -S . -B build/cpp $(NINJA) -DCMAKE_BUILD_TYPE=Release
	$(CMAKE) --build build/cpp
	$(CTEST) --test-dir build/cpp --output-on-failure

pytest: install
	$(VPY) -m pytest

# mypy --strict on python/hydrolink and scenarios/ (settings in pyproject.toml, [tool.mypy]);
# the compiled module's types are python/hydrolink/_core.pyi, checked against the built
# module by mypy.stubtest (its deliberate differences: tests/stubtest-allowlist.txt).
lint: install
	$(VPY) -m mypy
	$(VPY) -m mypy.stubtest hydrolink._core --mypy-config-file pyproject.toml \
	  --allowlist tests/stubtest-allowlist.txt

test: ctest pytest lint

# The API reference (docs/api, Sphinx autodoc + napoleon) as HTML in build/docs/html, read
# afresh each time (-E: a changed docstring is not hidden by Sphinx's cache); any warning
# fails the build.
docs: install
	$(VPY) -m sphinx -E -b html -W --keep-going -q docs/api build/docs/html

bench: setup
	$(VPY) benchmarks/solver_methods.py

# The nightly fuzz: the slow-marked hypothesis tests, 10 000 examples (HYDROLINK_FUZZ_EXAMPLES
# to change), randomly seeded; a failure prints the minimal example and its reproduction.
HYDROLINK_FUZZ_EXAMPLES ?= 10000
fuzz: install
	HYDROLINK_FUZZ_EXAMPLES=$(HYDROLINK_FUZZ_EXAMPLES) $(VPY) -m pytest -m slow tests/python/test_fuzz.py \
	  --hypothesis-show-statistics -p no:cacheprovider

# AddressSanitizer + UndefinedBehaviorSanitizer: the core and its C++ tests (ctest), then
# the module built the same way running the fuzz smoke tests. Any report fails the run
# (UBSan: -fno-sanitize-recover=all; ASan: halt_on_error, leaks checked in the C++ tests;
# Python itself never frees some memory at exit, so leak checking is off under Python).
SAN_ENV := ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1 \
           UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
SAN_PRELOAD = $(shell g++ -print-file-name=libasan.so) $(shell g++ -print-file-name=libubsan.so)
sanitize: install
	$(CMAKE) -S . -B build/sanitize $(NINJA) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHYDROLINK_SANITIZE=ON
	$(CMAKE) --build build/sanitize
	$(SAN_ENV) $(CTEST) --test-dir build/sanitize --output-on-failure
	$(CMAKE) -S . -B build/sanitize-py $(NINJA) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHYDROLINK_SANITIZE=ON \
	  -DHYDROLINK_PYTHON=ON -DHYDROLINK_TESTS=OFF -DPython_EXECUTABLE=$(abspath $(VPY)) \
	  -Dpybind11_DIR=$$($(VPY) -m pybind11 --cmakedir)
	$(CMAKE) --build build/sanitize-py
	rm -rf build/sanitize-py/stage && mkdir -p build/sanitize-py/stage
	cp -r python/hydrolink build/sanitize-py/stage/ && rm -f build/sanitize-py/stage/hydrolink/_core*.so
	cp build/sanitize-py/_core*.so build/sanitize-py/stage/hydrolink/
	PYTHONPATH=$(CURDIR)/build/sanitize-py/stage LD_PRELOAD="$(SAN_PRELOAD)" \
	  $(subst detect_leaks=1,detect_leaks=0,$(SAN_ENV)) \
	  $(VPY) -c "import hydrolink, sys; sys.exit(0 if 'sanitize-py' in hydrolink._core.__file__ else 'not the sanitized module')"
	PYTHONPATH=$(CURDIR)/build/sanitize-py/stage LD_PRELOAD="$(SAN_PRELOAD)" \
	  $(subst detect_leaks=1,detect_leaks=0,$(SAN_ENV)) \
	  $(VPY) -m pytest -q -p no:cacheprovider tests/python/test_fuzz.py tests/python/test_api.py \
	  tests/python/test_failure_paths.py tests/python/test_frequency_response.py

# valgrind on the failure paths (tests/cpp/test_failures.cpp: a normal run, too much work,
# an error-test failure, collapsed gas volumes, a throwing RHS and Jacobian; and
# tests/cpp/test_runge_kutta.cpp: the dopri5 stepper's runs and RK_* failures): no leak, no
# invalid access. Then the FMU library through its FMI 2.0/3.0 entry points alone
# (tests/fmi/fmu_smoke.cpp: many instances, run, reset, re-run, free, bad values refused) on
# an exported FMU's resources. Installs valgrind from Debian when missing.
valgrind: install
	@command -v valgrind >/dev/null 2>&1 || { echo "installing valgrind (Debian)"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq valgrind; }
	$(CMAKE) -S . -B build/cpp $(NINJA) -DCMAKE_BUILD_TYPE=Release
	$(CMAKE) --build build/cpp --target test_failures test_runge_kutta
	for t in test_failures test_runge_kutta; do \
	  valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=1 \
	    build/cpp/$$t || exit 1; done
	$(CMAKE) -S . -B build/fmu $(NINJA) -DCMAKE_BUILD_TYPE=Release -DHYDROLINK_FMU=ON -DHYDROLINK_TESTS=OFF \
	  -DPython_EXECUTABLE=$(abspath $(VPY))
	$(CMAKE) --build build/fmu --target fmu_smoke
	rm -rf build/fmu/smoke && $(VPY) -c "import hydrolink as hl, zipfile; \
	  zipfile.ZipFile(hl.export_fmu(hl.preset('IC-3'), 'build/fmu/smoke/IC-3.fmu', fmi_version='2.0')).extractall('build/fmu/smoke')"
	valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=1 -q \
	  build/fmu/fmu_smoke $(CURDIR)/build/fmu/smoke/resources
	rm -rf build/fmu/smoke_bus && $(VPY) -c "import hydrolink as hl, zipfile; \
	  zipfile.ZipFile(hl.export_fmu(hl.FullVehicle.from_roll_plane(hl.preset('IC-3'), layout='x'), 'build/fmu/smoke_bus/bus.fmu', \
	  fmi_version='2.0')).extractall('build/fmu/smoke_bus')"
	valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=1 -q \
	  build/fmu/fmu_smoke $(CURDIR)/build/fmu/smoke_bus/resources

# The FMUs (docs/fmi.md): the five thesis presets and the full vehicle (the IC-3 bus on two
# axles, X-coupled) as FMI 3.0 and 2.0 co-simulation
# and model-exchange FMUs in out/fmu/ (hl.export_fmu; the library is built with the package).
fmu: install
	$(VPY) -m hydrolink.fmi out/fmu

# The real-viewer check: every scenario's recording rendered by the Rerun viewer itself,
# headless (Xvfb + Mesa's software Vulkan driver; the GL backend cannot draw R32Float),
# screenshots kept in out/screenshots/ (<name>.png as it opens, <name>_all_views.png every
# view) and each view's region checked not blank (tools/viewer_check.py). Installs xvfb and
# mesa-vulkan-drivers from Debian when missing.
viewer-check: install
	@{ command -v Xvfb >/dev/null 2>&1 && dpkg -s mesa-vulkan-drivers >/dev/null 2>&1; } || { \
	  echo "installing xvfb mesa-vulkan-drivers (Debian)"; $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq xvfb mesa-vulkan-drivers; }
	$(VPY) tools/viewer_check.py

clean:
	rm -rf build out
