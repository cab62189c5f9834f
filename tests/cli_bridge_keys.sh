#!/bin/sh
# The bridge keys of a case on the command line: a sway mooring at one pontoon (bridge.moorings)
# stiffens the bridge's lowest mode in freeboard modes and leaves the vertical ones and reaches freeboard simulate,
# whose case.resolved.yml keeps every bridge key and reads back to the same modes; stations,
# headings, heights, spring ends, beam columns and zones run; bad values are named with
# file:line:column.
# Usage: cli_bridge_keys.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1

# Five pontoons on a straight girder, with and without a sway mooring at the middle one (pinned
# to the model it was made on: the constant, uncoupled added mass (WAMIT's A(w) couples sway with
# roll) and each pontoon at its displaced mass).
printf 'hydro:\n  wamit: none\nbody:\n  mass: 3803038.262061321\nbridge:\n  pontoons: 5\n  radius: 0\n' > plain.yml
cp plain.yml moored.yml
printf '  moorings:\n    - {pontoon: 3, stiffness: [0, 5.0e6, 0, 0, 0, 0]}\n' >> moored.yml
"$fb" modes plain.yml --out mp --count 3 > /dev/null 2>&1
check "modes without moorings" [ $? -eq 0 ]
"$fb" modes moored.yml --out mm --count 3 > /dev/null 2>&1
check "modes with a mooring" [ $? -eq 0 ]
# The lowest mode (sway and roll of the pontoons, horizontal bending and torsion of the girder)
# stiffens; the vertical ones, which a sway spring does not touch, stay as they were.
period() { awk -F, -v m="$2" '$1 == m { print $2 }' "$1"; }
t1=$(period mp/modes.csv 1)
m1=$(period mm/modes.csv 1)
check "the mooring shortens the lowest period ($t1 s -> $m1 s)" \
    awk -v a="$t1" -v b="$m1" 'BEGIN { exit !(a > 0 && b < 0.9 * a) }'
t2=$(period mp/modes.csv 2)
m2=$(period mm/modes.csv 2)
check "the vertical mode 2 is untouched ($t2 s, $m2 s)" \
    awk -v a="$t2" -v b="$m2" 'BEGIN { d = a - b; exit !(d < 1e-9 * a && -d < 1e-9 * a) }'
check "  ... and vertical" [ "$(cut -d, -f4 mm/modes.csv | sed -n 3p)" = vertical ]

# Every new key at once: the model builds and simulate runs; its resolved case reads back.
cat > all.yml <<'YAML'
bridge:
  pontoons: 3
  length: 500
  radius: 2000
  stations: [120, 260, 390]
  headings: [0, 10, -10]
  heights: [16, 15, 14]
  end_heights: [18, 14]
  start: spring
  start_spring: [1e12, 1e12, 1e12, 1e14, 1e14, 1e14]
  end: pinned
  columns: beam
  column: {EA: 1.5e11, EIy: 9.0e11, EIz: 9.0e11}
  column_elements: 3
  zones:
    - {end: 250, EIy: 1.2e12}
    - {end: 500}
  moorings:
    - {pontoon: 1, stiffness: [2.0e5, 2.0e5, 0, 0, 0, 1.0e8]}
simulation:
  duration: 10
YAML
"$fb" modes all.yml --out ma --count 4 > /dev/null 2> err.txt
check "modes with every bridge key" [ $? -eq 0 ]
"$fb" simulate all.yml --out sa > /dev/null 2> err.txt
check "simulate with every bridge key" [ $? -eq 0 ]
for key in stations: headings: heights: end_heights: start_spring: 'columns: beam' column: \
    column_elements: zones: moorings: '- {pontoon: 1, stiffness'; do
    check "case.resolved.yml has $key" grep -qF -e "$key" sa/case.resolved.yml
done
"$fb" modes sa/case.resolved.yml --out mr --count 4 > /dev/null 2>&1
check "the resolved case gives the same modes" cmp -s ma/modes.csv mr/modes.csv

# Bad values: file, line, column and key.
printf 'bridge:\n  pontoons: 3\n  moorings:\n    - {pontoon: 4, stiffness: [1, 1, 1, 1, 1, 1]}\n' > bad1.yml
"$fb" modes bad1.yml --out none > /dev/null 2> err.txt
check "a mooring at pontoon 4 of 3 is refused" [ $? -ne 0 ]
check "  ... named" grep -q 'bad1.yml:4:8: bridge.moorings\[0\].pontoon: must be a pontoon number from 1 to 3' err.txt
printf 'bridge:\n  pontoons: 3\n  end: spring\n' > bad2.yml
"$fb" simulate bad2.yml --out none > /dev/null 2> err.txt
check "a spring end without its matrix is refused" [ $? -ne 0 ]
check "  ... named" grep -q "bad2.yml:1:1: bridge: missing required key 'end_spring'" err.txt
printf 'bridge:\n  pontoons: 3\n  stations: [100, 300, 200]\n' > bad3.yml
"$fb" modes bad3.yml --out none > /dev/null 2> err.txt
check "decreasing stations are refused" [ $? -ne 0 ]
check "  ... named" grep -q 'bad3.yml:3:24: bridge.stations\[2\]: must increase' err.txt

echo "$pass passed, $failures failed"
[ $failures -eq 0 ]
