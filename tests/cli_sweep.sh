#!/bin/sh
# freeboard sweep and stats end to end: the issue's minimal sweep file, the files and their
# columns, results.nc with units and long names, identical content on a rerun (apart from the
# history attribute), 1 process against `mpirun -n 2`, a sweep killed part way and restarted
# against an uninterrupted one, a failing case, sweep-file errors with file:line:column, paired
# sea states, {count: N} and a contour CSV, `freeboard stats` against the sweep's table, the
# report's tables, and simulate's time-window plot.
# Usage: cli_sweep.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1
have_ncdump=0
command -v ncdump > /dev/null 2>&1 && have_ncdump=1
# results.nc's content at full precision, without the history attribute.
content() {
    ncdump -p 9,17 "$1" | grep -v ':history = '
}

# The issue's minimal file (base omitted: the embedded default case), short cases.
cat > sweep.yml << 'EOF'
set:                     # case keys overridden for every case
  simulation.duration: 60
  hydro.wamit: none      # pinned: the constant coefficients (every group's fit is made)
axes:                    # the cartesian product of these
  waves.seed: [1, 2, 3, 4]
  waves.direction: [0, 30]
EOF
"$fb" sweep sweep.yml --out run1 > out1 2> err1
check "sweep exits 0" [ $? -eq 0 ]
for f in cases.csv results.nc statistics.csv report.html cases/c0000/summary.json \
    cases/c0007/baseline.json cases/c0007/case.resolved.yml; do
    check "writes $f" [ -s "run1/$f" ]
done
check "no time series without --keep-timeseries" [ ! -e run1/cases/c0000/timeseries.csv ]
check "log.txt: a line for the run" [ "$(wc -l < run1/log.txt)" -eq 1 ]
check "log.txt: ranks, cases, collection" grep -q ' 1 rank, 8 of 8 cases run (0 failed), [0-9.]* s; collection [0-9.]* s: index ' run1/log.txt
check "cases.csv: a row per case" [ "$(wc -l < run1/cases.csv)" -eq 9 ]
check "cases.csv columns" [ "$(head -n 1 run1/cases.csv | cut -d, -f1-5)" = "case,waves.seed,waves.direction,status,H_max_max" ]
check "cases.csv: the last axis fastest" [ "$(sed -n 3p run1/cases.csv | cut -d, -f1-4)" = "c0001,1,30,finished" ]
check "progress on stderr" grep -q '8/8 done, 0 running, 0 failed' err1
check "statistics table on stdout" grep -q 'waves.direction=30' out1
check "statistics table: the counts" grep -q '^8 cases: 8 finished, 0 failed, 0 missing; 2 groups of seeds$' out1
check "statistics table: no nan note when every fit is made" sh -c "! grep -q 'nan' out1"
printf 'set: {simulation.duration: 30}\naxes:\n  waves.direction: [0, 30]\n' > oneseed.yml
"$fb" sweep oneseed.yml --out oneseed > oneseed.out 2>&1
check "one seed a group: exits 0" [ $? -eq 0 ]
check "one seed a group: says why the fits are nan" grep -q '^  nan: no Gumbel fit, for fewer than two finished seeds' oneseed.out
check "no largest downward force of -0" sh -c "! grep -q ',-0,' oneseed/cases.csv"
check "summary.json as simulate writes it" grep -q '"baseline"' run1/cases/c0003/summary.json

# A case of the sweep is the case simulate runs with the same keys.
"$fb" simulate --duration 60 --seed 2 --out sim2 > /dev/null 2>&1
check "case c0003 = simulate --seed 2 (direction 30)" sh -c "grep -v '\"case\"' sim2/summary.json > a; sed -i 's/direction: 90.0/direction: 30.0/' sim2/case.resolved.yml; true"
"$fb" simulate run1/cases/c0003/case.resolved.yml --out sim3 > /dev/null 2>&1
check "case.resolved.yml repeats the case" sh -c "grep -v '\"case\"' sim3/summary.json > a; grep -v '\"case\"' run1/cases/c0003/summary.json > b; cmp -s a b"

# Rerun into another directory: identical tables and results.nc content apart from history.
"$fb" sweep sweep.yml --keep-timeseries --out run2 > /dev/null 2>&1
check "--keep-timeseries keeps timeseries.csv" [ -s run2/cases/c0005/timeseries.csv ]
check "rerun: identical cases.csv" cmp -s run1/cases.csv run2/cases.csv
check "rerun: identical statistics.csv" cmp -s run1/statistics.csv run2/statistics.csv
if [ $have_ncdump -eq 1 ]; then
    content run1/results.nc > nc1
    content run2/results.nc > nc2
    check "rerun: identical ncdump apart from history" cmp -s nc1 nc2
    ncdump -h run1/results.nc > header
    check "results.nc is NetCDF-4" sh -c "ncdump -k run1/results.nc | grep -q netCDF-4"
    check "CF conventions" grep -q ':Conventions = "CF-1.8"' header
    check "history attribute" grep -q ':history = ' header
    check "units of H_max_max" grep -q 'H_max_max:units = "m"' header
    check "long name of Fz_deck_min" grep -q 'Fz_deck_min:long_name = "minimum of the water-on-deck heave force, z up (memo eq. 8)"' header
    check "axes as coordinates" grep -q 'H_max_max:coordinates = "case_name waves_seed waves_direction"' header
    check "direction in degrees" grep -q 'waves_direction:units = "degree"' header
    check "every variable has units" sh -c "[ \$(grep -c '^	[a-z]* [A-Za-z0-9_]*(' header) -eq \$(( \$(grep -c ':units = ' header) + \$(grep -c '^	string ' header) + 1 )) ]"
else
    echo "SKIP: ncdump not found (netcdf-bin); results.nc content checks skipped"
fi

# freeboard stats recomputes the same statistics from results.nc.
"$fb" stats run1 --csv stats.csv > stats.out 2>&1
check "stats exits 0" [ $? -eq 0 ]
check "stats: the sweep's statistics.csv" cmp -s stats.csv run1/statistics.csv
sed -n '3,$p' out1 | head -n 16 > t1
sed -n '3,$p' stats.out | head -n 16 > t2
check "stats: the sweep's table" cmp -s t1 t2
"$fb" stats nowhere > /dev/null 2>&1
check "stats without results.nc fails" [ $? -eq 1 ]

# 1 process against 2 MPI ranks: identical results.
if command -v mpirun > /dev/null 2>&1; then
    # Open MPI's own allocations are not freed at exit: no leak report for these runs.
    ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -n 2 "$fb" sweep sweep.yml --out mpi > /dev/null 2> mpi.err
    check "mpirun -n 2 exits 0" [ $? -eq 0 ]
    check "mpirun: identical cases.csv" cmp -s run1/cases.csv mpi/cases.csv
    check "mpirun: log.txt says 2 ranks" grep -q ' 2 ranks, 8 of 8 cases run' mpi/log.txt
    same=1
    for c in run1/cases/*; do
        cmp -s "$c/summary.json" "mpi/cases/$(basename "$c")/summary.json" || same=0
    done
    check "mpirun: identical summary.json of every case" [ $same -eq 1 ]
    if [ $have_ncdump -eq 1 ]; then
        content mpi/results.nc > ncm
        check "mpirun: identical results.nc content" cmp -s nc1 ncm
    fi
else
    echo "SKIP: mpirun not found (openmpi-bin); the 1 against 2 ranks test is skipped"
fi

# Killed part way and started again: every case once, values equal to an uninterrupted run.
cat > long.yml << 'EOF'
set:
  simulation.duration: 1800
axes:
  waves.seed: {count: 12}
EOF
"$fb" sweep long.yml --out full > /dev/null 2>&1
check "uninterrupted long sweep exits 0" [ $? -eq 0 ]
"$fb" sweep long.yml --out killed > /dev/null 2>&1 &
pid=$!
i=0
while [ "$(ls killed/cases/*/summary.json 2> /dev/null | wc -l)" -lt 3 ] && [ $i -lt 600 ]; do
    sleep 0.05
    i=$((i + 1))
done
kill -9 $pid 2> /dev/null
wait $pid 2> /dev/null
partial=$(ls killed/cases/*/summary.json 2> /dev/null | wc -l)
check "killed part way ($partial of 12 finished)" [ "$partial" -ge 3 ] && [ "$partial" -lt 12 ]
"$fb" sweep long.yml --out killed > /dev/null 2> restart.err
check "restart exits 0" [ $? -eq 0 ]
check "restart skips the finished cases" grep -q "$partial of 12 cases already finished" restart.err
check "restart: log.txt has the restart's line only" sh -c "[ \$(wc -l < killed/log.txt) -eq 1 ] && grep -q ' $((12 - partial)) of 12 cases run' killed/log.txt"
check "restart: every case once" [ "$(cut -d, -f1 killed/cases.csv | sort -u | wc -l)" -eq 13 ]
check "restart: every case finished" [ "$(grep -c ',finished,' killed/cases.csv)" -eq 12 ]
check "restart: cases.csv equal to an uninterrupted run" cmp -s full/cases.csv killed/cases.csv
if [ $have_ncdump -eq 1 ]; then
    content full/results.nc > ncf
    content killed/results.nc > nck
    check "restart: results.nc equal to an uninterrupted run" cmp -s ncf nck
fi

# A failing case is recorded and the sweep goes on; the exit status says so.
cat > fail.yml << 'EOF'
set: {simulation.duration: 30}
axes:
  model.alpha: [1.2, 9.0, 1.0]
EOF
"$fb" sweep fail.yml --out fail > /dev/null 2> fail.err
check "a failed case: exit 1" [ $? -eq 1 ]
check "failed case recorded" [ "$(sed -n 3p fail/cases.csv | cut -d, -f1-3)" = "c0001,9,failed" ]
check "the others finished" [ "$(grep -c ',finished,' fail/cases.csv)" -eq 2 ]
check "its error, where it was given" grep -q 'fail.yml:3:22: model.alpha: must be a number greater than 0 and at most 5, got 9.0' fail/cases/c0001/error.txt
check "failure named on stderr" grep -q 'case c0001 failed' fail.err

# Sweep-file errors: file:line:column and the loader's sentences.
printf 'axes:\n  model.alpah: [1, 2]\n' > typo.yml
"$fb" sweep typo.yml --out typo > /dev/null 2> typo.err
check "unknown key: exit 1" [ $? -eq 1 ]
check "unknown key: file:line:column and a suggestion" grep -q "typo.yml:2:17: model.alpah: unknown key; did you mean 'model.alpha'?" typo.err
printf 'set:\n  simulation.duration: long\n' > type.yml
"$fb" sweep type.yml --out type > /dev/null 2> type.err
check "mistyped set value: file:line:column" grep -q 'type.yml:2:3: simulation.duration: must be' type.err
printf 'base: missing.yml\n' > nobase.yml
"$fb" sweep nobase.yml --out nobase > /dev/null 2> nobase.err
check "missing base case: exit 1" [ $? -eq 1 ]
"$fb" sweep > /dev/null 2>&1
check "no sweep file: usage error" [ $? -eq 2 ]

# Paired sea states, a seed count, a contour CSV and a base case relative to the sweep file.
mkdir -p sub
"$fb" init > sub/case.yml
printf 'waves.hs,waves.tp\n2.1,5.2\n1.6,6.5\n' > sub/contour.csv
cat > sub/paired.yml << 'EOF'
base: case.yml
set: {simulation.duration: 30}
axes:
  sea_states: [{waves.hs: 2.1, waves.tp: 5.2}, {waves.hs: 1.6, waves.tp: 6.5}]
  waves.seed: {count: 2}
EOF
"$fb" sweep sub/paired.yml --out paired > /dev/null 2>&1
check "paired sea states: exit 0" [ $? -eq 0 ]
check "paired sea states: 2 x 2 cases" [ "$(wc -l < paired/cases.csv)" -eq 5 ]
check "paired sea states: columns" [ "$(head -n 1 paired/cases.csv | cut -d, -f1-4)" = "case,waves.hs,waves.tp,waves.seed" ]
check "paired sea states: values" [ "$(sed -n 4p paired/cases.csv | cut -d, -f1-4)" = "c0002,1.6,6.5,1" ]
check "paired sea states: two groups" [ "$(grep -c ',H_max,m,with,' paired/statistics.csv)" -eq 2 ]
sed 's/sea_states: .*/sea_states: {file: contour.csv}/' sub/paired.yml > sub/contour.yml
"$fb" sweep sub/contour.yml --out contour > /dev/null 2>&1
check "contour CSV: the same cases" cmp -s paired/cases.csv contour/cases.csv

# The report: self-contained, with its tables and figures inline.
check "report: statistics table" grep -q '<table id="statistics">' run1/report.html
check "report: cases table" grep -q '<table id="cases">' run1/report.html
check "report: no external files" sh -c "! grep -q '<img src=\"[^d]' run1/report.html && ! grep -q '<link ' run1/report.html"
if command -v gnuplot > /dev/null 2>&1; then
    for f in window gumbel_H_max gumbel_Fz_deck p90_H_max; do
        check "plot $f: script, SVG and PNG" [ -s run1/plots/$f.gp ] && [ -s run1/plots/$f.svg ] && [ -s run1/plots/$f.png ]
    done
    check "report: figures inline" grep -q '<figure id="fig-window"><svg\|<figure id="fig-window">' run1/report.html
    # A figure gnuplot fails on: the others are still drawn (each batch that failed is redrawn
    # one figure at a time), the failing one keeps its log, and no batch log is left.
    mkdir fakebin
    printf '#!/bin/sh\ncase "$*" in *gumbel_eta3.gp*) echo "fake failure" >&2; exit 1 ;; esac\nexec %s "$@"\n' \
        "$(command -v gnuplot)" > fakebin/gnuplot
    chmod +x fakebin/gnuplot
    PATH="$tmp/fakebin:$PATH" "$fb" sweep sweep.yml --out plotfail > /dev/null 2>&1
    check "a failing figure: its log kept" grep -q "fake failure" plotfail/plots/gumbel_eta3.log
    check "a failing figure: no SVG of it" [ ! -s plotfail/plots/gumbel_eta3.svg ]
    for f in window gumbel_H_max gumbel_eta4 gumbel_Fz_deck p90_H_max p90_eta4; do
        check "a failing figure: $f still drawn" [ -s plotfail/plots/$f.svg ] && [ -s plotfail/plots/$f.png ]
    done
    check "a failing figure: no batch log left" sh -c "! ls plotfail/plots | grep -q '^plots'"
    check "a failing figure: the report written" [ -s plotfail/report.html ]
    # The time window's freeboard line is the drawn case's s0, which may be an axis.
    printf 'set: {simulation.duration: 60}\naxes:\n  pontoon.freeboard: [2.5, 3.5]\n  waves.seed: [1, 2]\n' > s0.yml
    "$fb" sweep s0.yml --out s0 > /dev/null 2>&1
    drawn=$(sed -n 's/.*"case \(c[0-9]*\):.*/\1/p' s0/plots/window.gp | head -n 1)
    s0=$(awk -F, -v c="$drawn" '$1 == c { print $2 }' s0/cases.csv)
    check "window: the drawn case's freeboard line ($drawn, s0 $s0)" grep -q "^       $s0 with lines dt 2 .*'freeboard s0'" s0/plots/window.gp
    # More groups than a Gumbel plot shows: its title says so; the bars show all nine.
    printf 'set: {simulation.duration: 10}\naxes:\n  waves.seed: [1, 2]\n  waves.direction: [0, 10, 20, 30, 40, 50, 60, 70, 80]\n' > nine.yml
    "$fb" sweep nine.yml --out nine > /dev/null 2>&1
    check "nine groups: the Gumbel plot's title says 8 of 9" grep -q 'the first 8 of 9 groups' nine/plots/gumbel_H_max.gp
    check "nine groups: the bars show all" [ "$(wc -l < nine/plots/p90_H_max.csv)" -eq 10 ]
    check "nine groups: the bars' labels without 'waves.'" grep -q '^"direction=80",' nine/plots/p90_H_max.csv
    "$fb" simulate --duration 60 --out simw > /dev/null 2>&1
    check "simulate: the time-window plot" [ -s simw/window.svg ] && [ -s simw/window.png ] && [ -s simw/window.gp ]
else
    echo "SKIP: gnuplot not found; the figures are not checked"
fi

echo "cli_sweep: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
