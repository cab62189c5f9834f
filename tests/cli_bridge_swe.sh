#!/bin/sh
# The shallow-water deck on chosen pontoons of a bridge (bridge.deck_models) on the command line:
# freeboard simulate on the tiny bridge with swe on pontoon 2 names each pontoon's deck model in
# summary.json, gives the swe pontoon's water balance and its deck_depth_p02.csv, writes the key
# back in case.resolved.yml (read back: the same summary); bad entries are refused with
# file:line:column, a non-zero exit and no results folder.
# Usage: cli_bridge_swe.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1

sed 's/^name: tiny-bridge/name: tiny-swe/; s/^  radius: 0$/  radius: 0\
  deck_models:\
    - {pontoons: [2], deck: swe, swe: {dx: 1.0}}/' "$src/tests/data/bridge_tiny/case.yml" > swe.yml
"$fb" simulate swe.yml --out OUT > out.txt 2> err.txt
check "a bridge with a swe pontoon runs" [ $? -eq 0 ] || sed 's/^/    /' err.txt
check "the summary names the cell pontoons" grep -q '"pontoon": 1, "s": 125, "deck": "cells",' OUT/summary.json
check "  ... and the swe pontoon, with its balance" grep -q '"pontoon": 2, "s": 250, "deck": "swe", "deck_flow": {"water": ' OUT/summary.json
check "the baseline has no water balance" [ "$(grep -o '"deck_flow"' OUT/summary.json | wc -l)" -eq 1 ]
check "the table gives the swe deck's balance" grep -q '^  pontoon 2, shallow-water deck: inflow ' out.txt
check "deck_depth_p02.csv is written" [ -s OUT/deck_depth_p02.csv ]
check "  ... with its header" [ "$(head -n 1 OUT/deck_depth_p02.csv)" = "t,x,y,h" ]
check "  ... and no file for the cell pontoons" [ ! -e OUT/deck_depth_p01.csv ] && [ ! -e OUT/deck_depth.csv ]
if command -v ncdump > /dev/null 2>&1; then
    ncdump -h OUT/timeseries.nc > header.txt
    check "timeseries.nc's title names the swe pontoon" grep -q "shallow-water decks on pontoons 2; cells on the others" header.txt
fi
check "case.resolved.yml keeps the key" grep -q '^    - {pontoons: \[2\], deck: swe, swe: {dx: 1.0,' OUT/case.resolved.yml
"$fb" simulate OUT/case.resolved.yml --out BACK > /dev/null 2>&1
check "the resolved case runs" [ $? -eq 0 ]
check "  ... to the same summary" cmp -s OUT/summary.json BACK/summary.json

# Bad entries: named, exit non-zero, nothing written.
bad() { # bad NAME ENTRY MESSAGE
    printf 'bridge:\n  pontoons: 3\n  deck_models:\n    - %s\n' "$2" > "$1.yml"
    "$fb" simulate "$1.yml" --out "R$1" > /dev/null 2> err.txt
    check "$1: refused" [ $? -ne 0 ]
    check "$1: named" grep -qF "$3" err.txt || sed 's/^/    /' err.txt
    check "$1: nothing written" [ ! -e "R$1" ]
}
bad twice '{pontoons: [2, 2], deck: swe}' 'twice.yml:4:22: bridge.deck_models[0].pontoons: pontoon 2 is listed twice (items 1 and 2)'
bad range '{pontoons: [4], deck: swe}' 'range.yml:4:8: bridge.deck_models[0].pontoons: pontoon 4 does not exist: the bridge has pontoons 1 to 3 (bridge.pontoons)'
bad model '{pontoons: [1], deck: sph}' "model.yml:4:23: bridge.deck_models[0].deck: must be cells or swe, got 'sph'"
bad grid '{pontoons: [1], deck: cells, swe: {dx: 1}}' 'grid.yml:4:36: bridge.deck_models[0].swe: does not apply here: only for deck: swe'
printf 'bridge:\n  pontoons: 3\n  deck_models:\n    - {pontoons: all, deck: swe}\n    - {pontoons: [3], deck: cells}\n' > both.yml
"$fb" simulate both.yml --out Rboth > /dev/null 2> err.txt
check "both: refused" [ $? -ne 0 ]
check "both: named" grep -qF 'both.yml:5:8: bridge.deck_models[1].pontoons: pontoon 3 is named twice (here and in deck_models[0]); a pontoon has one deck model' err.txt
check "both: nothing written" [ ! -e Rboth ]

# The frequency domain has the cell model only.
"$fb" spectral swe.yml --out SP > /dev/null 2> err.txt
check "spectral refuses a swe pontoon" [ $? -ne 0 ] && grep -q 'pontoon 2 has swe' err.txt
check "  ... and writes nothing" [ ! -e SP ]

# Two swe pontoons, with one thread (the baseline's model replaces the other's once that run has
# ended: deck_depth_pNN.csv takes the grids kept from the run, it crashed before) and with two
# (side by side): the same results bit for bit, and the depth files either way.
sed 's/^name: tiny-bridge/name: two-swe/; s/^  radius: 0$/  radius: 0\
  deck_models:\
    - {pontoons: [1, 3], deck: swe, swe: {dx: 1.0}}/' "$src/tests/data/bridge_tiny/case.yml" > two.yml
for t in 1 2; do
    "$fb" simulate two.yml --threads $t --format csv --out T$t > /dev/null 2> err$t.txt
    check "two swe pontoons, --threads $t: runs" [ $? -eq 0 ] || sed 's/^/    /' err$t.txt
done
"$fb" simulate two.yml --threads 2 --no-baseline --format csv --out N2 > /dev/null 2> errn.txt
"$fb" simulate two.yml --threads 1 --no-baseline --format csv --out N1 > /dev/null 2>> errn.txt
check "  ... the same time series with 1 and 2 threads" cmp -s T1/timeseries.csv T2/timeseries.csv
check "  ... the same summary" cmp -s T1/summary.json T2/summary.json
check "  ... the same deck depths" sh -c 'cmp -s T1/deck_depth_p01.csv T2/deck_depth_p01.csv && cmp -s T1/deck_depth_p03.csv T2/deck_depth_p03.csv'
check "  ... and without the baseline" cmp -s N1/timeseries.csv N2/timeseries.csv

echo "$pass passed, $failures failed"
[ $failures -eq 0 ]
