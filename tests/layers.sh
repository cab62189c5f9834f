#!/bin/sh
# The library's layers (docs/architecture.md, "Layers"): the tree passes the layer check, and
# the check fails, naming the file, line and layers, on a copy of the tree where a physics file
# includes an io header and a public header of solve includes one of run.
# usage: layers.sh SOURCE_DIR
set -eu
src=$1
check=$src/tests/tools/check_layers.py
/usr/bin/python3 "$check" "$src"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -R "$src/src" "$src/include" "$src/tests" "$tmp/"
printf '#include "series_private.h"\n' >> "$tmp/src/physics/deck.c"
printf '#include <freeboard/runner.h>\n' >> "$tmp/include/freeboard/sim.h"
line=$(wc -l < "$tmp/src/physics/deck.c")
hline=$(wc -l < "$tmp/include/freeboard/sim.h")
if /usr/bin/python3 "$check" "$tmp" > "$tmp/out" 2>&1; then
    echo "FAIL: the check passed a physics file that includes an io header" >&2
    exit 1
fi
grep -qF "src/physics/deck.c:$line: physics includes series_private.h of io" "$tmp/out" || {
    echo "FAIL: the check did not name src/physics/deck.c:$line:" >&2; cat "$tmp/out" >&2; exit 1; }
grep -qF "include/freeboard/sim.h:$hline: solve includes runner.h of run" "$tmp/out" || {
    echo "FAIL: the check did not name include/freeboard/sim.h:$hline:" >&2; cat "$tmp/out" >&2; exit 1; }
grep -q "check_layers: 2 problem(s)" "$tmp/out" || {
    echo "FAIL: expected exactly the 2 problems:" >&2; cat "$tmp/out" >&2; exit 1; }

# A source file outside the layers' folders is refused too.
touch "$tmp/src/stray.c"
if /usr/bin/python3 "$check" "$tmp" > "$tmp/out2" 2>&1 || ! grep -q "src/stray.c: not in a layer's folder" "$tmp/out2"; then
    echo "FAIL: a file directly in src/ was not refused" >&2; cat "$tmp/out2" >&2; exit 1
fi
echo "layers: ok"
