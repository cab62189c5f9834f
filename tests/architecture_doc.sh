#!/bin/sh
# docs/architecture.md keeps its tables short (issue 16: no cell over 300 characters; a module's
# detail is its paragraph in "Modules in more detail"): the doc passes the check, and the check
# fails, naming the file, line and the cell's length, on a copy where one cell is 301 characters.
# usage: architecture_doc.sh SOURCE_DIR
set -eu
src=$1
check=$src/tests/tools/check_doc_tables.py
doc=$src/docs/architecture.md
/usr/bin/python3 "$check" "$doc"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The copies: the module table's first row with a third cell of exactly 300 characters (passes)
# and of 301 (fails).
line=$(grep -n '^| status |' "$doc" | head -n 1 | cut -d: -f1)
[ -n "$line" ] || { echo "FAIL: no '| status |' row in $doc" >&2; exit 1; }
with_cell() {
    awk -v n="$line" -v cell="$1" -F '|' 'NR == n { $4 = " " cell " " } { print }' OFS='|' "$doc"
}
with_cell "long$(printf '%296s' '' | tr ' ' 'x')" > "$tmp/ok.md"
/usr/bin/python3 "$check" "$tmp/ok.md" || {
    echo "FAIL: the check refused a cell of 300 characters" >&2; exit 1; }
with_cell "long$(printf '%297s' '' | tr ' ' 'x')" > "$tmp/architecture.md"
if /usr/bin/python3 "$check" "$tmp/architecture.md" > "$tmp/out" 2>&1; then
    echo "FAIL: the check passed a cell of 301 characters" >&2
    exit 1
fi
grep -qF "$tmp/architecture.md:$line: cell 3 (\"longxxx" "$tmp/out" &&
    grep -qF "is 301 characters, over 300" "$tmp/out" || {
    echo "FAIL: the check did not name $tmp/architecture.md:$line and 301 characters:" >&2
    cat "$tmp/out" >&2; exit 1; }
grep -q "check_doc_tables: 1 cell(s) over 300 characters" "$tmp/out" || {
    echo "FAIL: expected exactly the 1 problem:" >&2; cat "$tmp/out" >&2; exit 1; }
echo "architecture_doc: ok"
