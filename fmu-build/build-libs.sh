#!/usr/bin/env bash
# Builds the FMU's libraries and prints fmu-build's --library options for them (stdout; the
# messages go to stderr). `make fmu-package` runs it:
#
#   cargo run --release -p fmu-build -- --system ... $(fmu-build/build-libs.sh)
#
# All in the cargo profile `dist` (release without debug info, symbols stripped, panic =
# "unwind"; root Cargo.toml):
#  - linux64: `cargo zigbuild --target x86_64-unknown-linux-gnu.2.28` (zig's glibc 2.28
#    stubs: loads on RHEL 8, Ubuntu 20.04 and later); checked: no GLIBC_ symbol version above
#    2.28, no symbol table, under 3 MB. Without cargo-zigbuild or zig (PyPI ziglang in .venv),
#    it says so and falls back to the plain host build (this machine's glibc).
#  - win64: `cargo build --target x86_64-pc-windows-gnu` with Debian's MinGW-w64 linker
#    (.cargo/config.toml). Without the target's std or the linker it says so and the FMU
#    has no Windows binary.
# tools/setup.sh installs all of these.
set -euo pipefail
cd "$(dirname "$0")/.."
CARGO=${CARGO:-cargo}
GLIBC=2.28
MAX_BYTES=$((3 * 1024 * 1024))
target=${CARGO_TARGET_DIR:-target}
py=.venv/bin/python
say() { echo "build-libs: $*" >&2; }

libs=()
if command -v cargo-zigbuild >/dev/null 2>&1 && [[ -x $py ]] && "$py" -m ziglang version >/dev/null 2>&1; then
    say "linux64: cargo zigbuild --profile dist, glibc $GLIBC (zig $("$py" -m ziglang version))"
    CARGO_ZIGBUILD_PYTHON_PATH=$PWD/$py "$CARGO" zigbuild --profile dist -p mooring-fmu-binary --lib \
        --target "x86_64-unknown-linux-gnu.$GLIBC" >&2
    so=$target/x86_64-unknown-linux-gnu/dist/libmooring_fmu_binary.so
    newest=$(objdump -T "$so" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -uV | tail -n1)
    if [[ $(printf '%s\n%s\n' "$newest" "$GLIBC" | sort -V | tail -n1) != "$GLIBC" ]]; then
        say "FAILED: $so needs GLIBC_$newest, above $GLIBC"
        exit 1
    fi
    if readelf -S "$so" | grep -q '\.symtab'; then
        say "FAILED: $so is not stripped"
        exit 1
    fi
    bytes=$(stat -c %s "$so")
    if ((bytes >= MAX_BYTES)); then
        say "FAILED: $so is $bytes bytes, not under $MAX_BYTES"
        exit 1
    fi
    say "linux64: $so, $bytes bytes, stripped, newest symbol version GLIBC_$newest"
else
    say "FALLBACK: cargo-zigbuild or zig (ziglang in $py) is missing (tools/setup.sh installs"
    say "  both): linux64 is the plain host build, which needs this machine's glibc" \
        "($(ldd --version 2>/dev/null | head -n1 | grep -o '[0-9.]*$' || echo '?')), not $GLIBC"
    "$CARGO" build --profile dist -p mooring-fmu-binary --lib >&2
    so=$target/dist/libmooring_fmu_binary.so
fi
libs+=("--library" "linux64=$so")

win_std=$(rustc --print target-libdir --target x86_64-pc-windows-gnu 2>/dev/null || true)
if compgen -G "$win_std/libstd-*.rlib" >/dev/null && command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1; then
    say "win64: cargo build --profile dist --target x86_64-pc-windows-gnu (MinGW-w64)"
    "$CARGO" build --profile dist -p mooring-fmu-binary --lib --target x86_64-pc-windows-gnu >&2
    dll=$target/x86_64-pc-windows-gnu/dist/mooring_fmu_binary.dll
    say "win64: $dll, $(stat -c %s "$dll") bytes"
    libs+=("--library" "win64=$dll")
else
    say "NO WINDOWS BINARY: rustup target x86_64-pc-windows-gnu or x86_64-w64-mingw32-gcc" \
        "(gcc-mingw-w64-x86-64) is missing (tools/setup.sh installs both)"
fi
echo "${libs[@]}"
