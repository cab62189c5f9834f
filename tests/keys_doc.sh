#!/bin/sh
# The key table of docs/cli.md (between <!-- keys:begin --> and <!-- keys:end -->) is what
# tests/tools/keys_table prints from the case schema. Usage:
#   sh tests/keys_doc.sh KEYS_TABLE DOC            fails if the block differs
#   sh tests/keys_doc.sh KEYS_TABLE DOC --update   rewrites the block
set -eu
tool=$1
doc=$2
mode=${3:-check}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$tool" >"$tmp/table.md"
begin='<!-- keys:begin -->'
end='<!-- keys:end -->'
if [ "$(grep -c -x -F "$begin" "$doc")" != 1 ] || [ "$(grep -c -x -F "$end" "$doc")" != 1 ]; then
    echo "FAIL: $doc must hold one line '$begin' and one line '$end'" >&2
    exit 1
fi
# The block as it is, and the file with the block regenerated.
sed -n "\\|^$begin\$|,\\|^$end\$|p" "$doc" | sed '1d;$d' >"$tmp/current.md"
awk -v begin="$begin" -v end="$end" -v table="$tmp/table.md" '
    $0 == begin { print; while ((getline line < table) > 0) print line; skip = 1; next }
    $0 == end { skip = 0 }
    !skip { print }' "$doc" >"$tmp/doc.md"

if [ "$mode" = --update ]; then
    cp "$tmp/doc.md" "$doc"
    echo "updated the key table of $doc"
    exit 0
fi
if ! diff -u "$tmp/current.md" "$tmp/table.md" >"$tmp/diff"; then
    cat "$tmp/diff" >&2
    echo "FAIL: the key table of $doc is not the case schema's (src/io/case_schema.c); regenerate it with:" >&2
    echo "  cmake --build build --target keys_table && sh tests/keys_doc.sh build/tests/keys_table docs/cli.md --update" >&2
    exit 1
fi
echo "ok: the key table of $doc is the schema's ($(grep -c '^| `' "$tmp/table.md") keys)"
