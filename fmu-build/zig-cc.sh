#!/bin/sh
# The linker of the FMU's linux64 library (fmu-build/build-libs.sh passes it to rustc with
# `-C linker=`): zig's cc for glibc $FMU_GLIBC, through cargo-zigbuild's wrapper (`cargo-zigbuild
# zig cc`, which adapts rustc's linker arguments to zig; the arguments are those of the wrapper
# `cargo zigbuild --target x86_64-unknown-linux-gnu.$FMU_GLIBC` writes). Zig: CARGO_ZIGBUILD_PYTHON_PATH
# (python -m ziglang), set by build-libs.sh.
exec cargo-zigbuild zig cc -- -g -fno-sanitize=all -target "x86_64-linux-gnu.${FMU_GLIBC:?set by build-libs.sh}" "$@"
