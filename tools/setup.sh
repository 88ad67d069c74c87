#!/usr/bin/env bash
# Installs what a fresh Debian machine lacks for building and testing, idempotently:
#  - libclang-dev (bindgen in fmi-sys, a dev-dependency, needs libclang);
#  - libzstd-dev and pkg-config (zstd-sys, under the same dev-dependency, links the system's
#    libzstd instead of compiling it: .cargo/config.toml);
#  - binutils (nm: the FMU test checks the library's exported symbols);
#  - valgrind, a C compiler and unzip (tests/leak: the leak check of the FMU's library);
#  - python3-venv when the Python has no venv/ensurepip;
#  - a Python venv in .venv with the pinned packages of tests/requirements.txt (ziglang among
#    them: zig, the linker of the linux64 library against glibc 2.28);
#  - cargo-zigbuild (pinned, `cargo install` into ~/.cargo/bin; a few minutes of compiling the
#    first time), rustup's target x86_64-pc-windows-gnu and Debian's MinGW-w64 C toolchain
#    (the FMU's libraries: fmu-build/build-libs.sh), wine64 (tests/wine: the Windows library
#    under wine).
# Fast when everything is already present.
set -euo pipefail
cd "$(dirname "$0")/.."

# apt-get install, with one apt-get update per run at most.
apt_install() {
    export DEBIAN_FRONTEND=noninteractive
    if [ -z "${APT_UPDATED:-}" ]; then apt-get update -qq; APT_UPDATED=1; fi
    apt-get install -y -qq "$@" >/dev/null
}

# `tools/setup.sh system`: the packages, toolchains and tools only; `tools/setup.sh venv`: the
# Python venv only (`make test` creates it while the lint runs); no argument: both.
what=${1:-all}
case $what in
    all | system | venv) ;;
    *)
        echo "usage: tools/setup.sh [system|venv]" >&2
        exit 2
        ;;
esac

if [ "$what" != venv ]; then
    # bindgen loads libclang.so / libclang-N.so (libclang-cpp.so, which other packages pull in, is not it).
    have_libclang() {
        ldconfig -p 2>/dev/null | grep -Eq '[[:space:]]libclang(-[0-9.]+)?\.so' && return 0
        ls /usr/lib/llvm-*/lib/libclang.so* /usr/lib/llvm-*/lib/libclang-[0-9]*.so* >/dev/null 2>&1
    }
    if ! have_libclang; then
        echo "setup: installing libclang-dev (needed by fmi-sys's bindgen)"
        apt_install libclang-dev
    fi

    # zstd for the fmi test importer's zip, linked from the system (.cargo/config.toml).
    if ! pkg-config --exists libzstd 2>/dev/null; then
        echo "setup: installing libzstd-dev and pkg-config (zstd-sys links the system's libzstd)"
        apt_install libzstd-dev pkg-config
    fi

    if ! command -v nm >/dev/null 2>&1; then
        echo "setup: installing binutils (nm)"
        apt_install binutils
    fi
    if ! command -v valgrind >/dev/null 2>&1 || ! command -v cc >/dev/null 2>&1; then
        echo "setup: installing valgrind and a C compiler (tests/leak)"
        apt_install valgrind gcc libc6-dev
    fi
    if ! command -v unzip >/dev/null 2>&1; then
        echo "setup: installing unzip (tests/leak unpacks the FMU)"
        apt_install unzip
    fi
    if ! command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1; then
        echo "setup: installing gcc-mingw-w64-x86-64 (the linker of binaries/win64/Mooring.dll)"
        apt_install gcc-mingw-w64-x86-64
    fi
    if [ ! -x /usr/lib/wine/wine64 ] && ! command -v wine64 >/dev/null 2>&1; then
        echo "setup: installing wine64 (tests/wine: the FMU's Windows library under wine)"
        apt_install wine64
    fi
    if command -v rustup >/dev/null 2>&1 \
        && ! rustup target list --installed 2>/dev/null | grep -qx x86_64-pc-windows-gnu; then
        echo "setup: rustup target add x86_64-pc-windows-gnu"
        rustup target add x86_64-pc-windows-gnu
    fi
    zigbuild_version=0.25.0
    if [ "$(cargo-zigbuild --version 2>/dev/null)" != "cargo-zigbuild $zigbuild_version" ]; then
        echo "setup: cargo install cargo-zigbuild $zigbuild_version (the linux64 library for glibc 2.28)"
        cargo install --locked --quiet "cargo-zigbuild@$zigbuild_version"
    fi

    if [ ! -x .venv/bin/python ] && ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then
        echo "setup: installing python3-venv"
        apt_install python3-venv
    fi
fi

if [ "$what" != system ]; then
    req=tests/requirements.txt
    if [ -f "$req" ]; then
        if [ ! -x .venv/bin/python ]; then
            echo "setup: creating Python venv .venv"
            python3 -m venv .venv
        fi
        stamp=.venv/.requirements.sha256
        want=$(sha256sum "$req" | cut -d' ' -f1)
        if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
            echo "setup: installing pinned Python packages from $req"
            # --no-compile: no byte-compiling of every module of every package up front (about 10
            # s); Python compiles the modules the tests import when they first import them.
            .venv/bin/python -m pip install -q --no-compile --disable-pip-version-check -r "$req"
            echo "$want" > "$stamp"
        fi
    fi
fi
