#!/usr/bin/env bash
# Prints the dependency features that `make test`'s `cargo test --workspace --exclude
# mooring-bench` resolves but the README's `cargo build -p mooring-cli -p fmu-build`,
# fmu-build/build-libs.sh's `cargo rustc -p mooring-fmu-dist` (the FMU's linux64 library) or
# examples/vessel/build_fmus.py's `cargo build -p vessel-fmu` does not (each such difference
# makes `make test` compile the crates above that dependency twice). Empty output:
# build-support/feature-unify/Cargo.toml is complete.
set -euo pipefail
cd "$(dirname "$0")/.."
tree() { cargo tree "$@" -f '{p} [{f}]' --prefix none 2>/dev/null | sort -u; }
for set in "-p mooring-cli -p fmu-build" "-p mooring-fmu-dist" "-p vessel-fmu"; do
    # shellcheck disable=SC2086 # $set: the package options, split on purpose
    python3 - "$set" <(tree --workspace --exclude mooring-bench -e normal,build,dev) <(tree $set -e normal,build) <<'PY'
import re, sys
def load(path):
    d = {}
    for line in open(path):
        m = re.match(r'(\S+ v\S+)(?: \(.*?\))? \[(.*)\]', line.strip())
        if m:
            d.setdefault(m.group(1), set()).update(f for f in m.group(2).split(',') if f)
    return d
ws, bins = load(sys.argv[2]), load(sys.argv[3])
for k in sorted(bins):
    if k in ws and ws[k] != bins[k]:
        print(f"{sys.argv[1]}: {k}", 'test build only:', ','.join(sorted(ws[k] - bins[k])))
PY
done
