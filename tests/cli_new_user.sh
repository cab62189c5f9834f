#!/bin/sh
# What a new user found (issue 20): errors, messages and defaults, one block per item.
# Usage: cli_new_user.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib_cli.sh"
cd "$tmp" || exit 1

# Item 2: a runaway. A body mass far from the displaced mass is refused before the run (the
# displaced mass named); a motion leaving the model's range stops the run with the time, the
# channel and a likely cause (a roll moment the stiffness cannot hold: the old check caught it
# at 10 rad, 6.55 s, advising a smaller dt).
printf 'body:\n  mass: 1e5\nsimulation:\n  duration: 60\n' > light.yml
"$fb" simulate light.yml --out light > out.txt 2> err.txt
check "2: a light body is refused (exit 1)" [ $? -eq 1 ]
check "2: the displaced mass named" grep -q 'body.mass: 1e+05 kg is 2.63 % of the displaced mass 3.803e+06 kg' err.txt
check "2: nothing written" [ ! -e light/summary.json ]
printf 'body:\n  mass: 3803\n' > tonnes.yml
"$fb" simulate tonnes.yml --out tonnes > out.txt 2> err.txt
check "2: a mass in tonnes is refused before running" grep -q 'a mass in tonnes?' err.txt
printf 'body:\n  load: [0, 0, 0, 4e8, 0, 0]\nsimulation:\n  duration: 30\n' > roll.yml
"$fb" simulate roll.yml --out roll > out.txt 2> err.txt
check "2: a roll runaway stops the run (exit 1)" [ $? -eq 1 ]
check "2: its time and channel" grep -Eq 't = -?[0-9.]+ s: eta4 \(roll\) = [0-9.]+ rad, beyond 0.5 rad' err.txt
check "2: a likely cause" grep -q 'Likely cause: a body.load moment' err.txt
printf 'bridge:\n  pontoons: 3\n  radius: 0\nbody:\n  load: [0, 0, 0, 1e10, 0, 0]\nsimulation:\n  duration: 10\n' > bridge_roll.yml
"$fb" simulate bridge_roll.yml --out bridge_roll > out.txt 2> err.txt
check "2: a bridge pontoon's runaway stops the bridge (exit 1)" [ $? -eq 1 ]
check "2: the pontoon's channel named" grep -Eq 's: p0[1-3]_eta4 \(roll\) = ' err.txt
# The bridge's check before the run: the static balance of the whole bridge (girder,
# hydrostatics, springs together) with a pontoon mass of 1e5 kg lifts it beyond half the draft.
printf 'bridge:\n  pontoons: 4\n  radius: 0\nbody:\n  mass: 1e5\nsimulation:\n  duration: 10\n' > bridge_light.yml
"$fb" simulate bridge_light.yml --out bridge_light > out.txt 2> err.txt
check "2: a light bridge is refused before the run (exit 1)" [ $? -eq 1 ]
check "2: the bridge's message names the displaced mass" grep -q "body.mass: 1e+05 kg is 2.63 % of a pontoon's displaced mass 3.803e+06 kg" err.txt
check "2: and the pontoon and its offset" grep -Eq 'would settle [0-9.]+ m upwards at pontoon [1-4] \(p0[1-4]\), beyond half its draft' err.txt
check "2: the bridge: nothing written" [ ! -e bridge_light/summary.json ]
printf 'bridge:\n  pontoons: 4\n  radius: 0\nbody:\n  mass: 3803\nsimulation:\n  duration: 10\n' > bridge_tonnes.yml
"$fb" simulate bridge_tonnes.yml --out bridge_tonnes > out.txt 2> err.txt
check "2: a bridge's mass in tonnes is refused before running" grep -q 'a mass in tonnes?' err.txt

# Item 3: misspelt motion columns are errors with a suggestion; a missing motion or elevation
# column is an error unless --zero names it; the summary lists the columns used.
printf 't,eta_3,ETA4,zeta\n0,0.1,0.01,1\n0.1,0.1,0.01,1.5\n' > misspelt.csv
"$fb" loads --motions misspelt.csv --out l.csv > out.txt 2> err.txt
check "3: a misspelt column is refused (exit 1)" [ $? -eq 1 ]
check "3: with a suggestion" grep -q "misspelt.csv:1: column 'eta_3' is not one freeboard reads; did you mean 'eta3'?" err.txt
check "3: nothing written" [ ! -e l.csv ]
printf 't,eta3,eta4,eta5\n0,0.1,0.01,0\n0.1,0.1,0.01,0\n' > nozeta.csv
"$fb" loads --motions nozeta.csv > out.txt 2> err.txt
check "3: a missing zeta is refused (exit 1)" [ $? -eq 1 ]
check "3: saying what to do" grep -q "no column 'zeta' (nor zeta_1 .. zeta_N): give it, or --zero zeta" err.txt
"$fb" loads --motions nozeta.csv --zero zeta > out.txt 2> err.txt
check "3: --zero zeta accepts it" [ $? -eq 0 ]
check "3: the summary lists the columns used" grep -q '^  columns    t, eta3, eta4, eta5, zeta zero; accelerations by differences of eta3, eta4, eta5$' out.txt
printf 't,eta3,zeta\n0,0.1,1\n0.1,0.1,1.5\n' > heave.csv
"$fb" loads --motions heave.csv > out.txt 2> err.txt
check "3: a missing eta4 is refused" grep -q "no column 'eta4': give it, or --zero eta4" err.txt
"$fb" loads --motions heave.csv --zero eta4,eta5 > out.txt 2> err.txt
check "3: --zero eta4,eta5" grep -q '^  columns    t, eta3, eta4 zero, eta5 zero, zeta;' out.txt
"$fb" loads --motions heave.csv --zero eta3,eta4,eta5 > out.txt 2> err.txt
check "3: --zero naming a column the record has: usage error" [ $? -eq 2 ]
"$fb" loads --motions heave.csv --zero roll > out.txt 2> err.txt
check "3: --zero with an unknown name: usage error" [ $? -eq 2 ]

# Item 5: the bridge's columns end on the pontoon deck, at pontoon.freeboard: with beam columns
# a higher deck gives shorter, stiffer columns and so a shorter first period. Pinned to the model
# this was found on: constant coefficients, each pontoon at its full displaced mass (with
# body.mass 0 the shorter columns' lighter share would go to the pontoons).
for f in 1.5 6.0; do
    printf "pontoon:\n  shape: circtangle\n  length: 53\n  beam: 14.9\n  draft: 5\n  freeboard: $f\nbridge:\n  pontoons: 5\n  radius: 0\n  columns: beam\nhydro:\n  wamit: none\nbody:\n  mass: 3803038.262061321\n" > deck$f.yml
    "$fb" modes deck$f.yml --out modes$f --count 2 > /dev/null 2>&1
done
t15=$(awk -F, 'NR == 2 { print $2 }' modes1.5/modes.csv)
t60=$(awk -F, 'NR == 2 { print $2 }' modes6.0/modes.csv)
check "5: the freeboard changes the modes ($t15 s, $t60 s)" awk -v a="$t15" -v b="$t60" 'BEGIN { exit !(b < a) }'

# Item 7: a UTF-8 byte-order mark (Excel's "CSV UTF-8") is accepted by every CSV reader; a
# file separated by semicolons is refused with the separator named.
bom=$(printf '\357\273\277')
printf '%st,eta3,eta4,eta5,zeta\n0,0.1,0.01,0,1\n0.1,0.1,0.01,0,1.5\n' "$bom" > bom_motions.csv
"$fb" loads --motions bom_motions.csv > out.txt 2> err.txt
check "7: loads reads a BOM" [ $? -eq 0 ]
printf '%st;eta3;eta4;eta5;zeta\n0;0,1;0,01;0;1\n' "$bom" > semi_motions.csv
"$fb" loads --motions semi_motions.csv > out.txt 2> err.txt
check "7: loads names semicolons" grep -q "semi_motions.csv:1: semicolons: the fields are separated by ';'" err.txt
awk -v b="$bom" 'BEGIN { pi = atan2(0, -1); w = 2 * pi / 15; print b "t,Fx";
    for (i = 0; i <= 600; i++) { t = 0.25 * i; printf "%.2f,%.10g\n", t, 7e6 * cos(w * t - 0.07) } }' > bom_force.csv
"$fb" harmonic --force bom_force.csv --kc 4 --period 15 --length 14.9 --displaced-mass 3803e3 > out.txt 2> err.txt
check "7: harmonic reads a BOM" [ $? -eq 0 ]
sed 's/,/;/' bom_force.csv > semi_force.csv
"$fb" harmonic --force semi_force.csv --kc 4 --period 15 --length 14.9 --displaced-mass 3803e3 > out.txt 2> err.txt
check "7: harmonic names semicolons" grep -q "semi_force.csv:1: semicolons" err.txt
printf '%st,fx\n0,-7300\n1,-7300\n' "$bom" > bom_hull.csv
"$fb" drag --force bom_hull.csv --speed 1.5432 --area 14.9 > out.txt 2> err.txt
check "7: drag reads a BOM" [ $? -eq 0 ]
printf '%sheading,force,area\n0,bom_hull.csv,14.9\n' "$bom" > bom_table.csv
"$fb" drag --table bom_table.csv --speed 1.5432 > out.txt 2> err.txt
check "7: drag --table reads a BOM" [ $? -eq 0 ]
printf 'heading;force;area\n0;bom_hull.csv;14.9\n' > semi_table.csv
"$fb" drag --table semi_table.csv --speed 1.5432 > out.txt 2> err.txt
check "7: drag --table names semicolons" grep -q "semi_table.csv:1: semicolons" err.txt
awk -v b="$bom" 'BEGIN { print b "w,S"; for (i = 0; i <= 40; i++) { w = 0.4 + 0.05 * i;
     printf "%.3f,%.4f\n", w, 0.3 * exp(-((w - 1.2) / 0.3)^2) } }' > bom_sea.csv
printf 'waves:\n  spectrum: table\n  spectrum_file: bom_sea.csv\nsimulation:\n  duration: 5\n' > bom_sea.yml
"$fb" simulate bom_sea.yml --out bom_sea > out.txt 2> err.txt
check "7: a spectrum table with a BOM" [ $? -eq 0 ]
sed 's/,/;/' bom_sea.csv > semi_sea.csv
sed 's/bom_sea.csv/semi_sea.csv/' bom_sea.yml > semi_sea.yml
"$fb" simulate semi_sea.yml --out semi_sea > out.txt 2> err.txt
check "7: a spectrum table names semicolons" grep -q "semi_sea.csv:1: semicolons" err.txt
printf '%swaves.hs,waves.tp\n2.1,5.2\n' "$bom" > bom_contour.csv
printf 'set: {simulation.duration: 2, simulation.ramp: 0}\naxes:\n  sea_states: {file: bom_contour.csv}\n' > bom_sweep.yml
"$fb" sweep bom_sweep.yml --out bom_sweep > out.txt 2> err.txt
check "7: a sweep's contour CSV with a BOM" [ $? -eq 0 ]
printf 'waves.hs;waves.tp\n2.1;5.2\n' > semi_contour.csv
sed 's/bom_contour/semi_contour/' bom_sweep.yml > semi_sweep.yml
"$fb" sweep semi_sweep.yml --out semi_sweep > out.txt 2> err.txt
check "7: a contour CSV names semicolons" grep -q "semi_contour.csv:1:1: semicolons" err.txt

# Item 8: stray arguments are usage errors.
for c in "harmonic nothere.yml --force f.csv --kc 4 --period 15 --length 14.9 --displaced-mass 3e6" \
         "drag nothere.yml --force f.csv --speed 1 --area 1" \
         "dambreak nothere.yml --h0 1 --length 10 --dx 0.1 --time 1 --out p.csv" \
         "simulate a.yml b.yml" "sweep a.yml b.yml --out x"; do
    set -- $c
    "$fb" "$@" > out.txt 2> err.txt
    check "8: $1 with a stray argument exits 2" [ $? -eq 2 ]
    check "8: $1 names it" grep -q "unexpected argument" err.txt
done
set -- "$fb"

# Item 9: messages.
"$fb" simulat > out.txt 2> err.txt
check "9: an unknown command exits 2" [ $? -eq 2 ]
check "9: did you mean" grep -q "freeboard: error: unknown command 'simulat'; did you mean 'simulate'?" err.txt
"$fb" help simulate > out.txt 2> err.txt
check "9: help COMMAND prints the command's help" grep -q '^Usage: freeboard simulate' out.txt
printf 'pontoon:\n\tlength: 50\n' > tab.yml
"$fb" simulate tab.yml > out.txt 2> err.txt
check "9: a tab in YAML: say that YAML indents with spaces" grep -q 'tab.yml:2:1: .*YAML indents with spaces, not tabs' err.txt
"$fb" simulate --duration -5 > out.txt 2> err.txt
check "9: --duration -5 is a usage error like --duration abc" [ $? -eq 2 ]
"$fb" simulate --duration abc > out.txt 2> err.txt
check "9: --duration abc exits 2" [ $? -eq 2 ]
"$fb" modes deck6.0.yml --count 2000 --out many > out.txt 2> err.txt
check "9: modes --count beyond the dofs says so" grep -q 'warning: --count 2000 is more than the model.s [0-9]* degrees of freedom' err.txt
printf 'pontoon:\n  draft: -5\n' > badcase.yml
"$fb" cells badcase.yml > out.txt 2> err.txt
check "9: a case error has the prefix" grep -q '^freeboard cells: error: badcase.yml:' err.txt
"$fb" harmonic --force nothere.csv --kc 4 --period 15 --length 14.9 --displaced-mass 3e6 > out.txt 2> err.txt
check "9: a reader's error has the prefix" grep -q '^freeboard harmonic: error: ' err.txt
# The sweep's outputs and figures are written by shared code: their errors name the command
# too (they said "freeboard: error:").
printf 'set:\n  simulation.duration: 5\naxes:\n  waves.seed: [1, 2]\n' > prefix.yml
"$fb" sweep prefix.yml --out prefix > /dev/null 2>&1
rm prefix/statistics.csv && mkdir -p prefix/statistics.csv/x
"$fb" sweep prefix.yml --out prefix > out.txt 2> err.txt
check "9: a sweep's output error exits 1" [ $? -eq 1 ]
check "9: a sweep's output error has the prefix" grep -q "^freeboard sweep: error: cannot write 'prefix/statistics.csv': Is a directory" err.txt
check "9: no error without the command" sh -c "! grep -q '^freeboard: error' err.txt"

# Item 10: --dt that the output interval is not a multiple of: what to set, and where from.
"$fb" simulate --dt 0.03 --duration 5 --out dt1 > out.txt 2> err.txt
check "10: --dt 0.03 is a usage error" [ $? -eq 2 ]
check "10: says what to set" grep -q 'simulation.output_interval 0.1 s (the default) is not a whole multiple of simulation.dt 0.03 s (--dt): give --output-interval 0.09 or 0.12' err.txt
"$fb" simulate --format csv --dt 0.03 --output-interval 0.09 --duration 2 --out dt2 > out.txt 2> err.txt
check "10: --output-interval makes it run" [ $? -eq 0 ]
check "10: at that interval" awk -F, 'NR == 3 { d = $1 - 0.09; exit !(d < 1e-12 && d > -1e-12) }' dt2/timeseries.csv
printf 'simulation:\n  duration: 5\n  dt: 0.03\n' > dt.yml
"$fb" simulate dt.yml --out dt3 > out.txt 2> err.txt
check "10: from a case: exit 1" [ $? -eq 1 ]
check "10: the key's file and line" grep -q 'simulation.dt 0.03 s (dt.yml:3:3)' err.txt

# Item 11: with spectrum: table, freeboard waves prints the table's own Hs and Tp (a Gaussian
# peak 0.3 exp(-((w - 1.2) / 0.3)^2): m0 = 0.09 sqrt(pi), Hs = 4 sqrt(m0) = 1.597 m, Tp = 2 pi /
# 1.2 = 5.236 s), not the unused defaults 2.1 m and 5.2 s.
printf 'waves:\n  spectrum: table\n  spectrum_file: bom_sea.csv\n' > table.yml
"$fb" waves table.yml --duration 100 --out - > /dev/null 2> err.txt
check "11: the table's Hs and Tp" grep -q "table 'bom_sea.csv': Hs 1.6 m, Tp 5.24 s (the table's)" err.txt

# Item 14: freeboard init writes every key of docs/cli.md's key tables (those that do not apply
# to the default case commented out, with what they apply to), and the file loads back to the
# default case. bridge.zones is the one exception: it replaces bridge.girder (not both).
"$fb" init > init.yml
missing=""
for key in $(grep -o '^| `[a-z_]*\.[a-z_.]*`' "$src/docs/cli.md" | sed 's/^| `//; s/`$//' | grep -v -E '\.(csv|nc|svg|png|txt|json)$' | sort -u); do
    [ "$key" = bridge.zones ] && continue
    section=${key%%.*}; rest=${key#*.}; last=${key##*.}
    awk -v s="$section" -v k="$last" '
        /^[#]? *[a-z_]+:/ && $0 !~ /^ / { line = $0; sub(/^# */, "", line); sub(/:.*/, "", line); top = line }
        { line = $0; sub(/^ *(# *)?/, "", line); if (top == s && line ~ ("^" k ":")) found = 1 }
        END { exit !found }' init.yml || missing="$missing $key"
done
check "14: init writes every key (missing:$missing)" [ -z "$missing" ]
check "14: a key that does not apply is commented out" grep -q '^  # frequency: 0.0 ' init.yml
"$fb" simulate --format csv init.yml --duration 5 --out init_run > /dev/null 2>&1
"$fb" simulate --format csv --duration 5 --out default_run > /dev/null 2>&1
check "14: the written case is the default case" cmp -s init_run/timeseries.csv default_run/timeseries.csv

# Item 14: docs/cli.md's dambreak example prints the program's figures; its help names the
# default scheme.
"$fb" dambreak --h0 1 --length 40 --dx 0.05 --time 2 --out p.csv > out.txt 2> err.txt
check "14: dambreak example: gate" grep -q 'gate (x = 0)    h 0.4455 m, u 2.0831 m/s' out.txt
check "14: dambreak example: front" grep -q 'front           11.1 m' out.txt
check "14: dambreak example: L1" grep -q 'L1 error        0.02419 m^2' out.txt
check "14: the docs say the same" grep -q 'gate depth 0.4455 m (Ritter 0.44444 m), gate velocity 2.0831 m/s (2.0881 m/s), front 11.1 m, L1' "$src/docs/cli.md"
"$fb" dambreak --help > out.txt
check "14: dambreak --help names Hancock, the default" grep -q 'MUSCL-Hancock sub-steps' out.txt

# Item 12: the sweep's table keeps whole group labels (the two groups differ only at the end of
# labels longer than 40 characters), and marks the fits of maxima that are mostly zero.
printf 'set: {simulation.duration: 5, simulation.ramp: 0, waves.hs: 0.5}\naxes:\n  pontoon.freeboard: [3.5000001, 3.5000002]\n  model.alpha: [1.2]\n  waves.direction: [90.0]\n  waves.seed: {count: 2}\n' > labels.yml
"$fb" sweep labels.yml --out labels > out.txt 2>&1
check "12: whole labels (1)" grep -q '^  pontoon.freeboard=3.5000001 model.alpha=1.2 waves.direction=90 H_max' out.txt
check "12: whole labels (2)" grep -q '^  pontoon.freeboard=3.5000002 model.alpha=1.2 waves.direction=90 H_max' out.txt
# (pinned to the constant coefficients, on which these 20 s have mostly no exceedance)
printf 'set: {simulation.duration: 20, simulation.ramp: 0, waves.hs: 2.5, hydro.wamit: none}\naxes:\n  waves.seed: {count: 5}\n' > zeros.yml
"$fb" sweep zeros.yml --out zeros > out.txt 2>&1
check "12: a fit of mostly zero maxima is marked" grep -q '^  all  *H_max .* \*$' out.txt
check "12: and explained" grep -q 'most of the group.s maxima are zero' out.txt
# statistics.csv carries the same caveat: the zero maxima counted, and the mark as a column.
check "12: statistics.csv has the caveat's columns" sh -c "head -1 zeros/statistics.csv | grep -q ',events_per_hour_se,zero_maxima,mostly_zero\$'"
check "12: statistics.csv marks the fit of mostly zero maxima" awk -F, '$2 == "H_max" && $4 == "with" { found = 1; if (!($(NF) == 1 && $(NF-1) > 2 && $(NF-1) < 5)) exit 1 } END { exit !found }' zeros/statistics.csv
check "12: report.html marks it and says why" grep -q 'id="mostly-zero".*most of the group.s maxima are zero' zeros/report.html
"$fb" sweep labels.yml --out labels > out.txt 2>&1
check "12: no mark when every maximum is zero (no fit)" sh -c "! grep -q '^  \*: most' out.txt"
check "12: statistics.csv: every maximum zero, counted, not marked" awk -F, '$2 == "pontoon.freeboard" { next } $5 == "H_max" && $7 == "with" { found = 1; if (!($(NF) == 0 && $(NF-1) == 2)) exit 1 } END { exit !found }' labels/statistics.csv
check "12: report.html: no mark when every maximum is zero" sh -c "! grep -q 'id=\"mostly-zero\"' labels/report.html"

echo "$pass passed, $failures failed"
[ $failures -eq 0 ]
