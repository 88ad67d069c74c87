#!/usr/bin/env bash
# Installs the packager, the CLI and the FMU's libraries into PREFIX (`make install PREFIX=DIR`):
#
#   tools/install.sh PREFIX [--library PLATFORM=PATH ...]
#
#   PREFIX/bin/mooring, PREFIX/bin/fmu-build        (from target/release, stripped)
#   PREFIX/lib/mooring-fmu/binaries/<platform>/Mooring.<so|dll>   (the --library files: what
#                                                   fmu-build/build-libs.sh prints)
#
# The installed fmu-build finds the libraries there, relative to its own executable, and runs
# no cargo: `PREFIX/bin/fmu-build --system S.json -o S.fmu` works from any directory.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -lt 1 || -z $1 ]]; then
    echo "usage: tools/install.sh PREFIX [--library PLATFORM=PATH ...]" >&2
    exit 2
fi
prefix=$1
shift
target=${CARGO_TARGET_DIR:-target}
mkdir -p "$prefix"
prefix=$(cd "$prefix" && pwd)
for bin in mooring fmu-build; do
    install -D -m 0755 -s "$target/release/$bin" "$prefix/bin/$bin"
done
lib=$prefix/lib/mooring-fmu/binaries
rm -rf "$lib"
n=0
while [[ $# -gt 0 ]]; do
    [[ $1 == --library && $# -ge 2 ]] || { echo "install: expected --library PLATFORM=PATH, got $1" >&2; exit 2; }
    platform=${2%%=*}
    path=${2#*=}
    case $platform in
        linux*) ext=so ;;
        win*) ext=dll ;;
        darwin*) ext=dylib ;;
        *) echo "install: unknown platform $platform" >&2; exit 2 ;;
    esac
    install -D -m 0644 "$path" "$lib/$platform/Mooring.$ext"
    echo "install: $lib/$platform/Mooring.$ext (from $path)" >&2
    n=$((n + 1))
    shift 2
done
if ((n == 0)); then
    echo "install: no --library given: the installed fmu-build would have no library to package" >&2
    exit 2
fi
echo "install: $prefix/bin/mooring, $prefix/bin/fmu-build ($("$prefix/bin/fmu-build" --version))" >&2
