#!/usr/bin/env bash
# Builds the FMU's libraries and prints fmu-build's --library options for them (stdout; the
# messages go to stderr). `make fmu-package` runs it:
#
#   cargo run --release -p fmu-build -- --system ... $(fmu-build/build-libs.sh)
#
#  - linux64: the package mooring-fmu-dist (a cdylib of mooring-fmu-binary's FMI functions)
#    in the test build's profile `release` and target directory, so every dependency compiled
#    by `cargo test --workspace --release` (or `cargo build --release`) is reused and only the
#    final crate is compiled and linked: `cargo rustc --release -p mooring-fmu-dist -- -C
#    linker=fmu-build/zig-cc.sh -C strip=symbols`, the linker zig's cc against its glibc 2.28
#    stubs (loads on RHEL 8, Ubuntu 20.04 and later; the Rust code does not depend on the glibc
#    version, and no C is compiled); copied to target/linux64/libmooring_fmu_binary.so and
#    checked: no GLIBC_ symbol version above 2.28, no symbol table, under 3 MB. Without
#    cargo-zigbuild or zig (PyPI ziglang in .venv), it says so and falls back to the plain host
#    linker (this machine's glibc).
#  - win64: `cargo build --profile dist --target x86_64-pc-windows-gnu` with Debian's MinGW-w64
#    linker (.cargo/config.toml); profile `dist` (root Cargo.toml): release with symbols
#    stripped, panic = "unwind". Without the target's std or the linker it says so and the FMU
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
# The zig-linked library replaces target/release/libmooring_fmu_dist.so until the next host
# build relinks it; its copy is what the FMU gets, replaced in one rename (two runs at once,
# e.g. `make install` by two of the Python tests, never see a half-written file).
dist_so=$target/release/libmooring_fmu_dist.so
so=$target/linux64/libmooring_fmu_binary.so
mkdir -p "$target/linux64"
take() { cp "$dist_so" "$so.$$" && mv -f "$so.$$" "$so"; }
if command -v cargo-zigbuild >/dev/null 2>&1 && [[ -x $py ]] && "$py" -m ziglang version >/dev/null 2>&1; then
    say "linux64: cargo rustc --release -p mooring-fmu-dist, linked by zig for glibc $GLIBC (zig $("$py" -m ziglang version))"
    FMU_GLIBC=$GLIBC CARGO_ZIGBUILD_PYTHON_PATH=$PWD/$py "$CARGO" rustc --release -p mooring-fmu-dist --lib -- \
        -C "linker=$PWD/fmu-build/zig-cc.sh" -C strip=symbols >&2
    take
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
    say "  both): linux64 is linked by the host's linker, which needs this machine's glibc" \
        "($(ldd --version 2>/dev/null | head -n1 | grep -o '[0-9.]*$' || echo '?')), not $GLIBC"
    "$CARGO" rustc --release -p mooring-fmu-dist --lib -- -C strip=symbols >&2
    take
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
