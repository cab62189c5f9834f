#!/bin/sh
# freeboard modes --added-mass: a five-pontoon bridge on the WAMIT hemisphere of tests/data
# (read from there, through a path relative to the case file). Iterated (the default with
# hydro.wamit): the columns, every mode converged with its period and the period of its A(w)
# within the tolerance; a fixed-frequency run at mode 1's own frequency gives mode 1 back;
# infinite; an iteration cap leaves modes unconverged without failing. Refused: a frequency-
# dependent choice on a case without A(w), constant with hydro.wamit, an unknown choice.
# Usage: cli_modes_added_mass.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1

# Without frequency-dependent data: refused with a sentence that says what to give.
printf 'bridge:\n  pontoons: 5\n  radius: 0\nhydro:\n  wamit: none\n' > b5.yml
"$fb" modes b5.yml --out none --added-mass iterated > out.txt 2> err.txt
check "no A(w): iterated refused (exit 1)" [ $? -eq 1 ]
check "no A(w): explained" grep -q 'needs frequency-dependent added mass A(w).*hydro.wamit' err.txt
check "no A(w): nothing written" [ ! -e none/modes.csv ]
"$fb" modes b5.yml --out none --added-mass infinite > /dev/null 2>&1
check "no A(w): infinite refused" [ $? -eq 1 ]
"$fb" modes b5.yml --out c --count 3 > out.txt 2>&1
check "no A(w): constant is the default" grep -q "added mass: the case's constant" out.txt
check "constant: iterations 0, converged 1" \
    sh -c "tail -n +2 c/modes.csv | cut -d, -f8,10,11 | grep -qvx 'constant,0,1' && exit 1 || exit 0"

wamit="$src/tests/data/wamit/sphere"
if [ ! -r "$wamit/sphere.1" ]; then
    echo "FAIL: $wamit not found (tests/data/wamit is part of the project)"
    failures=$((failures + 1))
    echo "$pass passed, $failures failed"
    [ $failures -eq 0 ]
    exit
fi
mkdir case
ln -s "$wamit" case/sphere
printf 'bridge:\n  pontoons: 5\n  radius: 0\nhydro:\n  wamit: sphere/sphere\n' > case/s5.yml

"$fb" modes case/s5.yml --out it --count 8 --added-mass iterated > out.txt 2>&1
check "iterated runs" [ $? -eq 0 ]
check "header says iterated" grep -q "added mass: A(w) of hydro.wamit 'sphere/sphere' iterated to each mode's own frequency" out.txt
check "modes.csv header" [ "$(head -n 1 it/modes.csv)" = "mode,period,frequency,direction,vertical,horizontal,torsion,added_mass,added_mass_period,iterations,converged,period_change,start_period,mac_start,outside_table,residual" ]
check "eight modes" [ "$(wc -l < it/modes.csv)" -eq 9 ]
awk -F, 'NR > 1 { if ($8 != "iterated" || $11 != 1 || $10 < 1 || $10 > 50 || $12 > 1e-6) bad = 1;
         d = $9 - $2; if (d < 0) d = -d; if (d > 1e-6 * $2) bad = 1 } END { exit bad }' it/modes.csv
check "every mode converged, its A at its own period (1e-6)" [ $? -eq 0 ]
check "the terminal counts them" grep -q '8 of 8 modes converged' out.txt
check "shapes.csv" [ "$(wc -l < it/shapes.csv)" -gt 8 ]

"$fb" modes case/s5.yml --out def --count 8 > /dev/null 2>&1
check "iterated is the default with hydro.wamit" cmp -s it/modes.csv def/modes.csv

# Fixed at mode 1's own frequency gives mode 1's period back.
w1=$(awk -F, 'NR == 2 { printf "%.15g", 2 * 3.14159265358979323846 / $9 }' it/modes.csv)
"$fb" modes case/s5.yml --out fx --count 3 --added-mass-frequency "$w1" > out.txt 2>&1
check "fixed runs" [ $? -eq 0 ]
check "fixed: header" grep -q "at w = " out.txt
t_it=$(awk -F, 'NR == 2 { print $2 }' it/modes.csv)
t_fx=$(awk -F, 'NR == 2 { print $2 }' fx/modes.csv)
check "fixed at mode 1's frequency = iterated mode 1 (1e-9)" \
    awk -v a="$t_it" -v b="$t_fx" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-9 * a) }'
check "fixed: columns" sh -c "awk -F, 'NR == 2 { exit !(\$8 == \"fixed\" && \$10 == 0) }' fx/modes.csv"

"$fb" modes case/s5.yml --out inf --count 3 --added-mass infinite > /dev/null 2>&1
check "infinite: added_mass_period 0" sh -c "awk -F, 'NR == 2 { exit !(\$8 == \"infinite\" && \$9 == 0) }' inf/modes.csv"
check "infinite = the iteration's start" [ "$(awk -F, 'NR == 2 { print $13 }' it/modes.csv)" = "$(awk -F, 'NR == 2 { print $2 }' inf/modes.csv)" ]

"$fb" modes case/s5.yml --out cap --count 3 --max-iterations 1 > out.txt 2>&1
check "a cap of one iteration still writes" [ $? -eq 0 ]
check "... and marks modes unconverged" sh -c "cut -d, -f11 cap/modes.csv | grep -qx 0"
check "... and says so" grep -q 'raise --max-iterations' out.txt

# The Bjornafjorden bridge with its columns as beams (issue 20 item 6): a slow mode of this stiff
# model reaches a shape residual of about 1e-7 (what the eigenvalue solve gives it, measured
# 1.2e-7 for mode 1), above the fixed 1e-8 that used to fail it; the residual is reported.
sed -e 's/^\( *columns:\).*/\1 beam/' -e 's|^\(  wamit:\).*|\1 sphere/sphere|' \
    "$src/examples/bjornafjorden-bridge.yml" > case/beam.yml
"$fb" modes case/beam.yml --out beam --count 3 > out.txt 2> err.txt
check "beam columns, iterated: runs" [ $? -eq 0 ]
check "... the terminal shows the residual" grep -q 'residual' out.txt
awk -F, 'NR > 1 { if (!($16 > 0 && $16 < 1e-5) || $11 != 1) bad = 1 } END { exit bad }' beam/modes.csv
check "... every mode converged, residual in (0, 1e-5)" [ $? -eq 0 ]
awk -F, 'NR > 1 { if (!($16 > 0 && $16 <= 1e-8)) bad = 1 } END { exit bad }' it/modes.csv
check "the five-pontoon bridge's residuals reach 1e-8" [ $? -eq 0 ]

"$fb" modes case/s5.yml --out none --added-mass constant > /dev/null 2> err.txt
check "constant with hydro.wamit refused" [ $? -eq 1 ]
check "... explained" grep -q 'replaces hydro.added_mass' err.txt
"$fb" modes case/s5.yml --out none --added-mass sometimes > /dev/null 2> err.txt
check "unknown choice: usage error" [ $? -eq 2 ]
"$fb" modes case/s5.yml --out none --added-mass iterated --added-mass-frequency 1 > /dev/null 2>&1
check "a frequency with iterated: usage error" [ $? -eq 2 ]
"$fb" modes case/s5.yml --out none --tolerance 0.5 > /dev/null 2>&1
check "tolerance out of range: usage error" [ $? -eq 2 ]

# pontoon53 (the default hydro.wamit) has no infinite-frequency rows: infinite takes Ogilvie's
# A_inf, the one of the radiation memory (issue 17), and says so; it sits between A(w) at the
# table's top and below it, so its heave modes are within a few % of the iterated ones.
printf 'bridge:\n  pontoons: 5\n  radius: 0\n' > p53.yml
"$fb" modes p53.yml --out p53inf --count 12 --added-mass infinite > out.txt 2> err.txt
check "pontoon53: infinite runs" [ $? -eq 0 ]
check "pontoon53: infinite is Ogilvie's A_inf" grep -q "A_inf of hydro.wamit 'data:hydro/pontoon53/pontoon53' (Ogilvie's, as the radiation memory's)" out.txt
check "pontoon53: infinite writes its modes" [ "$(wc -l < p53inf/modes.csv)" -eq 13 ]

echo "$pass passed, $failures failed"
[ $failures -eq 0 ]
