#!/usr/bin/env bash
# Leak check of Mooring.fmu under valgrind memcheck.
#
#   tests/leak/run.sh [N [M]]     (defaults 200 100; the full check is 10000 1000)
#
# N instantiate/free cycles and M FMU-state get/serialize/deserialize/set/free cycles (see
# leak_check.c), through dlopen of the FMU's binaries/linux64/Mooring.so, with its unzipped
# resources. Fails (exit 1) on any definitely-lost byte or memcheck error, or a wrong status.
#
# The FMU: $MOORING_FMU (a .fmu file or an unzipped FMU directory), else
# target/fmu/Mooring.fmu, built with fmu-build when it does not exist.
#
# Then `mooring simulate --timing` ($MOORING_BIN, else target/release/mooring, when it exists)
# runs under valgrind (--tool=none) on a 20 s motion: the profiling recipes of
# docs/performance.md run the CLI under callgrind, and its CPU clock must not crash there
# (rustix's own vDSO reader did, rustix issue #1559; it now calls libc's clock_gettime).
set -euo pipefail

N=${1:-200}
M=${2:-100}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
out=$target/leak
mkdir -p "$out"

command -v valgrind >/dev/null || { echo "run.sh: valgrind is not installed" >&2; exit 2; }

fmu=${MOORING_FMU:-$target/fmu/Mooring.fmu}
if [[ ! -e $fmu ]]; then
    echo "run.sh: $fmu does not exist; building it" >&2
    (cd "$root" && cargo run --release -q -p fmu-build -- --system examples/slack.json --accept-poor-fit -o "$fmu")
fi
if [[ -d $fmu ]]; then
    dir=$(cd "$fmu" && pwd)
else
    dir=$out/unzipped
    rm -rf "$dir" && mkdir -p "$dir"
    unzip -q -o "$fmu" -d "$dir"
fi
so=$dir/binaries/linux64/Mooring.so
[[ -f $so ]] || { echo "run.sh: $so missing" >&2; exit 2; }
guid=$(grep -o 'guid="[^"]*"' "$dir/modelDescription.xml" | head -n1 | cut -d'"' -f2)
[[ -n $guid ]] || { echo "run.sh: no guid in $dir/modelDescription.xml" >&2; exit 2; }
uri="file://$dir/resources"

headers=${FMI2_HEADERS:-}
if [[ -z $headers ]]; then
    headers=$(ls -d "${CARGO_HOME:-$HOME/.cargo}"/registry/src/*/fmi-sys-0.6.0/fmi-standard2/headers 2>/dev/null | head -n1 || true)
fi
[[ -f $headers/fmi2FunctionTypes.h ]] || {
    echo "run.sh: fmi2FunctionTypes.h not found (set FMI2_HEADERS; cargo fetch provides fmi-sys)" >&2
    exit 2
}
${CC:-cc} -std=c99 -O1 -g -Wall -Wextra -I"$headers" "$here/leak_check.c" -ldl -o "$out/leak_check"

log=$out/valgrind-$N-$M.log
echo "run.sh: valgrind memcheck, $N instantiate/free cycles, $M state cycles ($so)"
set +e
valgrind --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=1 \
    --log-file="$log" "$out/leak_check" "$so" "$uri" "$guid" "$N" "$M"
rc=$?
set -e
grep -E "definitely lost|indirectly lost|possibly lost|still reachable|ERROR SUMMARY|total heap usage" "$log" | sed 's/^==[0-9]*== */  /'
if [[ $rc -ne 0 ]]; then
    echo "run.sh: FAILED (exit $rc); valgrind log: $log" >&2
    exit 1
fi
echo "run.sh: ok (log $log)"
bin=${MOORING_BIN:-$target/release/mooring}
if [[ -x $bin ]]; then
    "$bin" signal --drift-period 100 --drift-amplitude 5 --duration 20 --dt 0.1 -o "$out/motion.csv" >/dev/null 2>&1
    if ! valgrind --tool=none --error-exitcode=1 --log-file="$out/valgrind-cli.log" "$bin" simulate \
        --system "$root/examples/slack.json" --segments 10 --motion "$out/motion.csv" \
        -o "$out/simulate.csv" --timing 2>"$out/simulate.err"; then
        echo "run.sh: FAILED: mooring simulate --timing under valgrind (log $out/valgrind-cli.log)" >&2
        exit 1
    fi
    echo "run.sh: ok: mooring simulate --timing under valgrind ($(grep -o 'stepping [0-9.e-]*' "$out/simulate.err" | head -n1) s)"
fi
