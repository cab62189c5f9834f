#!/bin/sh
# freeboard drag --table: Cd per heading and section with the total (the CFD report's layout):
# the report's 7.3 kN at 3 knots on 14.9 m^2 gives 0.40; errors name the table's line.
# Usage: cli_drag_table.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1
mkdir -p cfd
printf 't,fx\n0,-7300\n1,-7300\n2,-7300\n' > cfd/hull1.csv
printf 't,fx\n0,-7400\n1,-7400\n2,-7400\n' > cfd/hull2.csv
printf 't,fx\n0,-72800\n1,-72800\n' > cfd/beam.csv
printf 'heading,force,area\n0,hull1.csv,14.9\n0,hull2.csv,14.9\n90,beam.csv,53\n' > cfd/table.csv
"$fb" drag --table cfd/table.csv --speed 1.5432 > out.txt 2> err.txt
check "table mode runs" [ $? -eq 0 ]
check "7.3 kN on 14.9 m^2 at 3 knots: Cd 0.401" grep -q 'hull1.csv .* 0.401$' out.txt
check "the heading's total: 14.7 kN on 29.8 m^2, Cd 0.404" grep -q '^0 .*total .*-14.7000 .*29.8 .*0.404$' out.txt
check "a second heading" grep -q '^90 .*total' out.txt
"$fb" drag --table cfd/table.csv --speed 1.5432 --json > out.json
check "json has the headings" grep -q '"headings"' out.json
printf 'heading,area\n0,14.9\n' > bad.csv
"$fb" drag --table bad.csv --speed 1.5432 > /dev/null 2> err.txt
check "a table without force is refused" [ $? -ne 0 ]
check "the error names the line" grep -q 'bad.csv:1:' err.txt
printf 'heading,force\nzero,cfd/hull1.csv\n' > bad2.csv
"$fb" drag --table bad2.csv --speed 1.5432 > /dev/null 2> err.txt
check "text in a heading is refused with its line" grep -q 'bad2.csv:2:' err.txt
# The same strictness as every reader (issue 19): hexadecimal is not a number, extra fields and
# repeated columns are refused, each with the line.
printf 'heading,force\n0x1,cfd/hull1.csv\n' > hex.csv
"$fb" drag --table hex.csv --speed 1.5432 --area 1 > /dev/null 2> err.txt
check "a hexadecimal heading is refused" grep -q "hex.csv:2: heading '0x1' is not a number" err.txt
printf 'heading,force\n0,cfd/hull1.csv,14.9\n' > extra.csv
"$fb" drag --table extra.csv --speed 1.5432 --area 1 > /dev/null 2> err.txt
check "an extra field is refused" grep -q "extra.csv:2: 3 fields, the header has 2 columns" err.txt
printf 'heading,force,heading\n0,cfd/hull1.csv,0\n' > twice.csv
"$fb" drag --table twice.csv --speed 1.5432 --area 1 > /dev/null 2> err.txt
check "a repeated column is refused" grep -q "twice.csv:1: column 3 'heading': given twice" err.txt
: > empty.csv
"$fb" drag --table empty.csv --speed 1.5432 --area 1 > /dev/null 2> err.txt
check "an empty table is refused with a sentence" grep -q "empty.csv: no header" err.txt
"$fb" drag --table nothere.csv --speed 1.5432 --area 1 > /dev/null 2> err.txt
check "a missing table is named" grep -q "heading table: cannot open 'nothere.csv'" err.txt
echo "$pass passed, $failures failed"
[ $failures -eq 0 ]
