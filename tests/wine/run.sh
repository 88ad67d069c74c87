#!/usr/bin/env bash
# The FMU's Windows library under wine, against its Linux library.
#
#   tests/wine/run.sh [STEPS]     (default 300 steps of 0.1 s in each mode)
#
# Unpacks the FMU ($MOORING_FMU, else target/fmu/Mooring.fmu, as `make fmu-package` writes
# it), builds the harness of tests/wine (src/main.rs) for x86_64-pc-windows-gnu and for the
# host, and runs the same co-simulation (model = 1 equivalent and 2 lumped mass, the surge
# motion of src/main.rs) through binaries/win64/Mooring.dll under wine and through
# binaries/linux64/Mooring.so natively. Fails unless both runs succeed and Fx agrees: the
# equivalent model within 1e-12 relative at every step (it computes bit-identically: measured
# 0), the lumped-mass model within 1e-10 of the run's peak |Fx| (measured 1.6e-12, 5.9e-10
# pointwise at a zero crossing of Fx: the C runtimes' hypot, log1p, tanh, sin and cos differ
# in the last bit between glibc and MinGW-w64, see src/main.rs). Prints both measures.
#
# Headless: WINEDEBUG=-all, no DISPLAY, a WINEPREFIX of its own under target/wine (created on
# the first run, about 15 s). Wine 8.0 lacks bcryptprimitives.dll, which Rust's std imports
# ProcessPrng from: a test-only stand-in (shim/bcryptprimitives.c) is built beside the
# harness executable. It is never put in the FMU.
set -euo pipefail

STEPS=${1:-300}
TOL_EQUIVALENT=1e-12   # pointwise relative
TOL_LUMPED=1e-10       # relative to the peak |Fx|
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
case $target in /*) ;; *) target=$root/$target ;; esac
out=$target/wine
mkdir -p "$out"

fmu=${MOORING_FMU:-$target/fmu/Mooring.fmu}
[[ -f $fmu ]] || { echo "run.sh: $fmu does not exist (make fmu-package writes it)" >&2; exit 2; }
wine=${WINE:-}
if [[ -z $wine ]]; then
    for w in /usr/lib/wine/wine64 wine64 wine; do
        if command -v "$w" >/dev/null 2>&1; then wine=$w; break; fi
    done
fi
[[ -n $wine ]] || { echo "run.sh: wine is not installed (tools/setup.sh installs wine64)" >&2; exit 2; }
mingw=${MINGW_CC:-x86_64-w64-mingw32-gcc}
command -v "$mingw" >/dev/null || { echo "run.sh: $mingw missing (gcc-mingw-w64-x86-64)" >&2; exit 2; }

dir=$out/fmu
rm -rf "$dir" && mkdir -p "$dir"
unzip -q -o "$fmu" -d "$dir"
for lib in binaries/win64/Mooring.dll binaries/linux64/Mooring.so; do
    [[ -f $dir/$lib ]] || { echo "run.sh: the FMU has no $lib" >&2; exit 1; }
done

# The harness, for both platforms, in a target directory of its own (its own workspace).
hdir=$target/wine-harness
(cd "$here" && CARGO_TARGET_DIR=$hdir cargo build --release --locked -q)
(cd "$here" && CARGO_TARGET_DIR=$hdir cargo build --release --locked -q --target x86_64-pc-windows-gnu)
bin=$out/bin
mkdir -p "$bin"
cp "$hdir/x86_64-pc-windows-gnu/release/fmu-harness.exe" "$bin/"
"$mingw" -O2 -Wall -Wextra -Werror -shared -s -o "$bin/bcryptprimitives.dll" \
    "$here/shim/bcryptprimitives.c" -ladvapi32

export WINEPREFIX=$out/prefix WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml="
unset DISPLAY WAYLAND_DISPLAY
wineserver=$(dirname "$(readlink -f "$(command -v "$wine")")")/wineserver
[[ -x $wineserver ]] || wineserver=wineserver
# This prefix's wineserver only (it would linger a few seconds after the last program).
trap '"$wineserver" -k >/dev/null 2>&1 || true' EXIT

echo "run.sh: $STEPS steps per mode through binaries/win64/Mooring.dll under $wine"
set +e
"$wine" "$bin/fmu-harness.exe" run "$dir" win64 "$STEPS" >"$out/win64.txt" 2>"$out/win64.err"
rc=$?
set -e
if [[ $rc -ne 0 ]]; then
    cat "$out/win64.err" >&2
    echo "run.sh: FAILED: the Windows harness exited with $rc under wine" >&2
    exit 1
fi
"$hdir/release/fmu-harness" run "$dir" linux64 "$STEPS" >"$out/linux64.txt" 2>"$out/linux64.err" || {
    cat "$out/linux64.err" >&2
    echo "run.sh: FAILED: the native harness" >&2
    exit 1
}
if "$hdir/release/fmu-harness" compare "$out/win64.txt" "$out/linux64.txt" \
    "$TOL_EQUIVALENT" "$TOL_LUMPED"; then
    echo "run.sh: ok: win64 (wine) and linux64 Fx agree (traces in $out)"
else
    echo "run.sh: FAILED: win64 and linux64 traces differ (traces in $out)" >&2
    exit 1
fi
