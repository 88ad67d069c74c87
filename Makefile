# The two commands of the README's Quick start: `make fmu` and `make test`.
SHELL := /bin/bash
CARGO ?= cargo
PY := .venv/bin/python
FMU := target/fmu/Mooring.fmu
# How fmu-package runs the packager; `make test` runs the binary its test build made instead, so
# the library crate is compiled once for both (cargo's feature unification differs between
# `-p fmu-build` and `--workspace` with dev-dependencies, and each set is a compilation).
FMU_BUILD ?= $(CARGO) run --release -p fmu-build --
# How `make install` builds the binaries it installs; under `make test` (tests/python's
# test_install.py) the test build's, already there.
INSTALL_BUILD ?= $(CARGO) build --release -p mooring-cli -p fmu-build
# The same FMU with the memory model (a version-2 coefficient file).
MEMORY_FMU := target/fmu/MooringMemory.fmu
# The FMU of examples/spread8.json in three degrees of freedom with its equivalent model (the
# spread identified line by line by fmu-build, a version-3 coefficient file; default model
# equivalent), in its own directory: the OSP model description beside it has the name of the
# one beside Mooring.fmu.
SPREAD8_FMU := target/fmu/spread8/Spread8.fmu
# The FMU tests (tests/integration/fmu_*.rs, tests/python)
# find the FMUs and the CLI here.
export MOORING_FMU := $(CURDIR)/$(FMU)
export MOORING_MEMORY_FMU := $(CURDIR)/$(MEMORY_FMU)
export MOORING_SPREAD8_FMU := $(CURDIR)/$(SPREAD8_FMU)
export MOORING_BIN := $(CURDIR)/target/release/mooring
# Vessel.fmu of examples/vessel: another model on the same generic slave (the foreign-state
# tests load it beside Mooring.fmu).
VESSEL_FMU := target/fmu/vessel/Vessel.fmu
export MOORING_VESSEL_FMU := $(CURDIR)/$(VESSEL_FMU)

.PHONY: setup setup-system venv fmu fmu-package install check test lint bench vessel moordyn-compare
PREFIX ?= /usr/local

setup:
	@tools/setup.sh

# The two halves of setup: what the Rust builds need (apt packages, rustup target,
# cargo-zigbuild) and the Python venv (fmu-package's zig, the Python tests).
setup-system:
	@tools/setup.sh system
venv:
	@tools/setup.sh venv

## Package the FMU of the slack system (identifies the coefficients: S10020, order 3),
## MooringMemory.fmu (the memory model identified on the same motion) and Spread8.fmu, all with
## binaries/linux64 (glibc 2.28, stripped) and binaries/win64 (MinGW-w64) built by
## fmu-build/build-libs.sh, which says so when it falls back to the plain host build.
## SOURCE_DATE_EPOCH, when set, dates the archive's entries and generationDateAndTime. Then
## Vessel.fmu (examples/vessel/build_fmus.py), for the tests that load two FMUs in one process.
fmu-package: setup
	libs="$$(CARGO=$(CARGO) fmu-build/build-libs.sh)" && \
		$(FMU_BUILD) --system examples/slack.json -o $(FMU) $$libs && \
		$(FMU_BUILD) --system examples/slack.json --model memory -o $(MEMORY_FMU) $$libs && \
		mkdir -p target/fmu/spread8 && \
		$(FMU_BUILD) --system examples/spread8.json -o $(SPREAD8_FMU) $$libs && \
		$(PY) examples/vessel/build_fmus.py --out $(dir $(VESSEL_FMU)) >/dev/null

## A standalone installation (docs/fmu.md#installing): PREFIX/bin/mooring, PREFIX/bin/fmu-build
## and the FMU's libraries of build-libs.sh under PREFIX/lib/mooring-fmu/binaries/<platform>/;
## the installed fmu-build packages an FMU from any directory without cargo or this tree.
install: setup
	libs="$$(CARGO=$(CARGO) fmu-build/build-libs.sh)" && \
		$(INSTALL_BUILD) && \
		tools/install.sh "$(PREFIX)" $$libs

## The main job: the FMU, simulated once in each mode through fmpy, and a plot of Fx.
fmu: fmu-package
	$(CARGO) build --release -p mooring-cli -p fmu-build
	target/release/mooring signal --drift-period 100 --drift-amplitude 20 --ramp 20 \
		--duration 400 --dt 0.1 -o target/fmu/motion.csv
	MPLBACKEND=Agg $(PY) tools/fmpy_demo.py --fmu $(FMU) --motion target/fmu/motion.csv \
		-o target/fmu/fx.png

lint: setup-system
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets --release -- -D warnings
	$(CARGO) fmt --manifest-path tests/wine/Cargo.toml -- --check
	CARGO_TARGET_DIR=$(CURDIR)/target/wine-harness \
		$(CARGO) clippy --manifest-path tests/wine/Cargo.toml --release -- -D warnings

## The everyday loop, under 2 minutes on a warm tree: formatting, lints, and every Rust test
## that needs no packaged FMU (`--skip fmu_` leaves out tests/integration/fmu_*.rs). No
## packaging, apt, venv or wine: those are `make test`'s.
check:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets --release -- -D warnings
	$(CARGO) test $(TEST_PACKAGES) --release -- --skip fmu_

## Every test: Rust (unit, integration, the FMU through the fmi crate), Python (fmpy,
## libcosim), the leak check under valgrind (reduced counts; the full check is
## `tests/leak/run.sh 10000 1000`) and the FMU's Windows library under wine against its
## Linux library (tests/wine/run.sh).
## The Python test files run in parallel (pytest-xdist, one worker per core; a file's tests
## stay on one worker, so its module fixtures run once). The test build leaves out
## mooring-fmu-dist (no tests; fmu-package links it, for the FMU, from the test build's
## compiled dependencies) and mooring-bench (benches/: no tests; criterion stays out of the
## build; `make lint` checks it).
TEST_PACKAGES := --workspace --exclude mooring-fmu-dist --exclude mooring-bench
test: export INSTALL_BUILD = true
## The venv is created while the lint runs (two make jobs: pip is one process; cargo takes the
## other job's place when it is done).
test: setup-system
	$(MAKE) --no-print-directory -j2 venv lint
	$(CARGO) test $(TEST_PACKAGES) --release --no-run
	$(MAKE) --no-print-directory fmu-package FMU_BUILD=target/release/fmu-build
	$(CARGO) test $(TEST_PACKAGES) --release
	$(PY) -m pytest -q -n auto --dist loadfile --durations=8 tests/python
	tests/leak/run.sh 200 100
	tests/wine/run.sh

## Cost of one fmi2SetReal + fmi2DoStep + fmi2GetReal cycle in each mode.
bench:
	$(CARGO) bench -p mooring-bench --bench fmi_cycle

## Side by side with MoorDyn (benches/moordyn/README.md): installs moordyn into .venv, about
## 8 minutes; options through ARGS, e.g. make moordyn-compare ARGS="--sweep 10,20 --repeat 1";
## spread8 in surge, sway and yaw: make moordyn-compare ARGS="--system spread8" (about 4 minutes).
moordyn-compare: setup
	$(PY) -m pip install -q --disable-pip-version-check -r benches/moordyn/requirements.txt
	$(CARGO) build --release -p mooring-cli --bin mooring
	MPLBACKEND=Agg $(PY) benches/moordyn/compare.py --mooring target/release/mooring \
		--out target/moordyn $(ARGS)

## The moored-vessel co-simulation example (examples/vessel/README.md): slack in surge, spread8
## and turret3 in surge, sway and yaw (Turret3.fmu built by examples/vessel/build_fmus.py).
vessel: fmu-package
	examples/vessel/run.sh
