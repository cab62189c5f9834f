#!/bin/sh
# Builds examples/consumer against an installed freeboard four ways and runs each program:
# CMake with the shared and with the static target, pkg-config shared and static.
# Usage: check-installed.sh PREFIX BUILD_DIR
set -eu
prefix=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out"
expect="Fz = "
run() {
    what=$1
    shift
    LD_LIBRARY_PATH="$prefix/lib" "$@" > "$out/run.txt" || { echo "consumer ($what) failed"; exit 1; }
    grep -q "$expect" "$out/run.txt" || { echo "consumer ($what) printed:"; cat "$out/run.txt"; exit 1; }
    echo "consumer ($what): $(cat "$out/run.txt")"
}
for kind in shared static; do
    static=OFF
    [ "$kind" = static ] && static=ON
    cmake -S "$here" -B "$out/cmake-$kind" -DCMAKE_PREFIX_PATH="$prefix" -DFB_CONSUMER_STATIC=$static > /dev/null
    cmake --build "$out/cmake-$kind" > /dev/null
    run "cmake, $kind" "$out/cmake-$kind/consumer"
done
# The static CMake build must not carry a path of the machine that built freeboard: the
# dependencies are named by their imported targets.
if grep -q 'liblapack\.so' "$prefix"/lib/cmake/freeboard/freeboardTargets*.cmake; then
    echo "freeboardTargets.cmake hard-codes a LAPACK library path"
    exit 1
fi
flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs freeboard)
echo "$flags" | grep -q "$prefix" || { echo "pkg-config names no path under $prefix: $flags"; exit 1; }
# shellcheck disable=SC2086
cc -std=c11 "$here/main.c" -o "$out/pc-shared" $flags
run "pkg-config, shared" "$out/pc-shared"
# Static: the archive itself, then what `pkg-config --static` says it needs.
static_flags=$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --static --cflags --libs freeboard |
    sed 's/-lfreeboard\( \|$\)//')
# shellcheck disable=SC2086
cc -std=c11 "$here/main.c" -o "$out/pc-static" "$prefix/lib/libfreeboard.a" $static_flags
run "pkg-config, static" "$out/pc-static"
if ldd "$out/pc-static" | grep -q libfreeboard; then
    echo "the pkg-config static build links libfreeboard.so"
    exit 1
fi
