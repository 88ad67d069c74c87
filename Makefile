# The two commands of the README's Quick start: `make fmu` and `make test`.
SHELL := /bin/bash
CARGO ?= cargo

.PHONY: setup fmu test lint

setup:
	@tools/setup.sh

## The main job: (until the FMU exists) the quasi-static force-offset curve of the slack system.
fmu: setup
	$(CARGO) run --release --bin mooring -- static --system examples/slack.json --range 60 --points 121 -o target/demo/slack-static.csv
	@echo "wrote target/demo/slack-static.csv"

lint: setup
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets --release -- -D warnings

## Every test.
test: setup lint
	$(CARGO) test --workspace --release
