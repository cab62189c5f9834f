#!/bin/sh
# freeboard simulate's results: timeseries.nc (its header by ncdump, its numbers equal to the
# CSV's), --format, --channels (a pattern matching nothing is a usage error naming it),
# --threads 1 and 2 giving the same files, the result set swapped in whole (an interrupted run
# leaves the old set; files of others kept), log.txt, window.csv; a bridge's quantities over
# the dimensions pontoon and station.
# Usage: cli_series.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1
py=/usr/bin/python3

# Both formats in one run: the same numbers (NetCDF read back through ncdump as text would
# round; the comparison is the library's reader, in python by the netCDF4 module).
"$fb" simulate --duration 60 --format both --out both > out.txt 2>&1
check "--format both exits 0" [ $? -eq 0 ]
for f in case.resolved.yml timeseries.nc timeseries.csv summary.json window.csv log.txt; do
    check "writes $f" [ -s "both/$f" ]
done
check "the output says what it wrote" grep -q 'timeseries.nc,timeseries.csv' out.txt
ncdump -hs both/timeseries.nc > header.txt
check "ncdump -h: time is unlimited" grep -q 'time = UNLIMITED ; // (601 currently)' header.txt
check "ncdump -h: eta3(time) in m" grep -q 'eta3:units = "m"' header.txt
check "ncdump -h: time's standard_name" grep -q 'time:standard_name = "time"' header.txt
check "ncdump -h: CF-1.8" grep -q ':Conventions = "CF-1.8"' header.txt
check "ncdump -h: the resolved case as an attribute" grep -q ':case = "name: ' header.txt
check "ncdump -h: shuffle and deflate level 1" grep -q 'Fz_deck:_DeflateLevel = 1' header.txt
cat > same.py <<'PY'
import sys, csv, netCDF4, numpy as np
nc = netCDF4.Dataset(sys.argv[1])
rows = list(csv.reader(open(sys.argv[2])))
head, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
assert np.array_equal(nc["time"][:], data[:, 0]), "time"
for i, name in enumerate(head[1:], start=1):
    assert np.array_equal(np.asarray(nc[name][:]), data[:, i]), name
print(len(head) - 1, "columns equal")
PY
check "timeseries.nc equals timeseries.csv bit for bit (17 digits read back)" $py same.py both/timeseries.nc both/timeseries.csv
check "log.txt has the phases" sh -c 'grep -q "^phase set-up" both/log.txt && grep -q "^phase solve" both/log.txt && grep -q "^phase output" both/log.txt && grep -q "^phase figures" both/log.txt'
check "window.csv: timeseries.csv's columns" [ "$(head -n 1 both/window.csv)" = "$(head -n 1 both/timeseries.csv | cut -d, -f1-21)" ]

# freeboard loads takes timeseries.nc as it takes timeseries.csv.
"$fb" simulate --duration 60 --format both --cells --out cl > /dev/null 2>&1
"$fb" loads --motions cl/timeseries.nc --out lnc.csv > /dev/null 2>&1
check "loads reads timeseries.nc" [ $? -eq 0 ]
"$fb" loads --motions cl/timeseries.csv --out lcsv.csv > /dev/null 2>&1
check "loads: the same loads from timeseries.nc and timeseries.csv" cmp -s lnc.csv lcsv.csv

# --threads 1 and 2: the same files.
"$fb" simulate --duration 60 --format csv --threads 1 --out t1 > /dev/null 2>&1
"$fb" simulate --duration 60 --format csv --threads 2 --out t2 > /dev/null 2>&1
check "--threads 1 and 2: the same timeseries.csv" cmp -s t1/timeseries.csv t2/timeseries.csv
check "--threads 1 and 2: the same summary.json" cmp -s t1/summary.json t2/summary.json
check "--threads 2 and --format both: the same CSV" cmp -s t2/timeseries.csv both/timeseries.csv

# --channels: the selection, and a pattern that matches nothing.
"$fb" simulate --duration 20 --format both --channels 'eta*,H_max' --out ch > /dev/null 2>&1
check "--channels writes the chosen columns" [ "$(head -n 1 ch/timeseries.csv)" = "t,eta1,eta2,eta3,eta4,eta5,eta6,eta3_acc,eta4_acc,eta5_acc,H_max" ]
check "--channels: the summary still covers every channel" grep -q '"Fz_deck"' ch/summary.json
ncdump -h ch/timeseries.nc > chh.txt
check "--channels in NetCDF: the chosen variables only" sh -c 'grep -q "double eta3(time)" chh.txt && ! grep -q "Fz_deck(time)" chh.txt'
"$fb" simulate --duration 20 --channels 'eta3,nothing*' --out nothing > /dev/null 2> err.txt
check "--channels: a pattern matching nothing exits 2" [ $? -eq 2 ]
check "--channels: the message names the pattern" grep -q "'nothing\*' matches no channel" err.txt
check "--channels: nothing written" [ ! -e nothing ]
"$fb" simulate --duration 20 --format json --out fmt > /dev/null 2> err.txt
check "--format json exits 2" [ $? -eq 2 ]

# The result set is one unit: a run into an existing folder replaces the old set whole and
# keeps what others put there; an interrupted run leaves the old set and no leftovers.
mkdir keep
echo "mine" > keep/notes.txt
"$fb" simulate --duration 20 --format csv --seed 1 --out keep > /dev/null 2>&1
check "a file of the user's is kept" [ "$(cat keep/notes.txt)" = "mine" ]
cp keep/timeseries.csv seed1.csv
"$fb" simulate --duration 20 --seed 2 --out keep > /dev/null 2>&1
check "a new set replaces the old one whole (no old CSV beside the new NetCDF)" [ ! -e keep/timeseries.csv ] && [ -s keep/timeseries.nc ]
check "the user's file survives a second run" [ "$(cat keep/notes.txt)" = "mine" ]
"$fb" simulate --duration 20 --format csv --seed 1 --out keep > /dev/null 2>&1
"$fb" simulate --duration 86400 --format csv --seed 2 --out keep > /dev/null 2>&1 &
pid=$!
for i in $(seq 100); do [ -n "$(ls | grep '^keep\.tmp\.')" ] && break; sleep 0.2; done
kill -INT $pid
wait $pid
check "an interrupted run exits 130" [ $? -eq 130 ]
check "an interrupted run leaves the old set" cmp -s keep/timeseries.csv seed1.csv
check "an interrupted run leaves no folder beside" [ -z "$(ls | grep '^keep\.')" ]
"$fb" simulate --duration 86400 --seed 2 --out keep > /dev/null 2>&1 &
pid=$!
for i in $(seq 100); do [ -n "$(ls | grep '^keep\.tmp\.')" ] && break; sleep 0.2; done
kill -KILL $pid
wait $pid
check "a killed run leaves its folder beside" [ -n "$(ls | grep '^keep\.tmp\.')" ]
check "a killed run leaves the old set" cmp -s keep/timeseries.csv seed1.csv
"$fb" simulate --duration 20 --format csv --seed 1 --out keep > /dev/null 2>&1
check "the next run removes the killed run's folder" [ -z "$(ls | grep '^keep\.')" ]

# A full disk (a 1 MB tmpfs in a mount namespace of its own; as root, as in CI): the reason
# "No space left on device", exit 1, nothing left behind, and no crash in HDF5's exit handler.
mkdir full
if unshare -m true 2> /dev/null; then
    for fmt in nc csv; do
        unshare -m sh -c "mount -t tmpfs -o size=1m tmpfs '$PWD/full' && '$fb' simulate --format $fmt --out '$PWD/full/r' > /dev/null 2> '$PWD/full_$fmt.txt'; echo \$? > '$PWD/full_$fmt.rc'; ls -A '$PWD/full' > '$PWD/full_$fmt.ls'"
        check "full disk ($fmt): exit 1" [ "$(cat full_$fmt.rc)" = 1 ]
        check "full disk ($fmt): the reason" grep -q "No space left on device" full_$fmt.txt
        check "full disk ($fmt): nothing left behind" [ ! -s full_$fmt.ls ]
    done
else
    echo "SKIP: no mount namespace (unshare -m): the full-disk checks are not run"
fi

# Ctrl-C while the figures are drawn: exit 130, the old set kept, no figure half-written (a
# stand-in gnuplot that takes its time).
mkdir fakebin
printf '#!/bin/sh\nsleep 3\n' > fakebin/gnuplot
chmod +x fakebin/gnuplot
"$fb" simulate --duration 20 --format csv --seed 1 --out fig > /dev/null 2>&1
cp fig/timeseries.csv fig1.csv
PATH="$PWD/fakebin:$PATH" "$fb" simulate --duration 20 --format csv --seed 2 --out fig > /dev/null 2> fig_err.txt &
pid=$!
for i in $(seq 100); do [ -n "$(ls fig.tmp.*/window.gp 2> /dev/null)" ] && break; sleep 0.1; done
kill -INT $pid
wait $pid
check "Ctrl-C during the figures exits 130" [ $? -eq 130 ]
check "... says so" grep -q "interrupted while drawing the figures" fig_err.txt
check "... leaves the old set" cmp -s fig/timeseries.csv fig1.csv
check "... and no folder beside" [ -z "$(ls | grep '^fig\.')" ]

# A gnuplot that hangs (idle, as one was seen to in a futex wait writing a PNG) is stopped after
# FREEBOARD_PLOT_TIMEOUT seconds and the figure drawn once more: the command finishes, with the
# figure. The stand-in hangs on its first call only, then runs the real gnuplot.
mkdir hangbin
real_gnuplot=$(command -v gnuplot || true)
if [ -n "$real_gnuplot" ]; then
    cat > hangbin/gnuplot <<SH
#!/bin/sh
if [ ! -e "$PWD/hung_once" ]; then : > "$PWD/hung_once"; exec sleep 600; fi
exec "$real_gnuplot" "\$@"
SH
    chmod +x hangbin/gnuplot
    start=$(date +%s)
    FREEBOARD_PLOT_TIMEOUT=2 PATH="$PWD/hangbin:$PATH" "$fb" simulate --duration 20 --format csv --seed 3 --out hang > /dev/null 2> hang_err.txt
    rc=$?
    took=$(( $(date +%s) - start ))
    check "a hung gnuplot: exits 0" [ $rc -eq 0 ]
    check "... it did hang once" [ -e hung_once ]
    check "... stopped, not waited for (${took} s)" [ "$took" -lt 60 ]
    check "... the figure drawn the second time" sh -c '[ -s hang/window.png ] && [ -s hang/window.svg ]'
else
    echo "SKIP: no gnuplot: the hung-gnuplot check is not run"
fi

# A bridge: quantities over pontoon and station, with their arc lengths.
"$fb" simulate "$src/tests/data/bridge_tiny/case.yml" --duration 20 --format both --out br > /dev/null 2>&1
check "bridge: exits 0" [ $? -eq 0 ]
ncdump -h br/timeseries.nc > brh.txt
check "bridge: eta3(time, pontoon)" grep -q 'double eta3(time, pontoon)' brh.txt
check "bridge: My(time, station)" grep -q 'double My(time, station)' brh.txt
check "bridge: pontoon_s and station_s" sh -c 'grep -q "double pontoon_s(pontoon)" brh.txt && grep -q "double station_s(station)" brh.txt'
cat > bsame.py <<'PY'
import sys, csv, netCDF4, numpy as np
nc = netCDF4.Dataset(sys.argv[1])
rows = list(csv.reader(open(sys.argv[2])))
head, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
pontoons = list(nc["pontoon"][:])
for i, name in enumerate(head[1:], start=1):
    kind, q = name.split("_", 1)
    k = int(kind[1:]) - 1
    col = nc[q][:, k]
    assert np.array_equal(np.asarray(col), data[:, i]), name
assert pontoons == list(range(1, len(pontoons) + 1))
print("bridge columns equal")
PY
check "bridge: timeseries.nc equals timeseries.csv" $py bsame.py br/timeseries.nc br/timeseries.csv
"$fb" simulate "$src/tests/data/bridge_tiny/case.yml" --duration 20 --format csv --channels 'p0*_H_max,s02_*' --out brc > /dev/null 2>&1
check "bridge --channels: the chosen columns" [ "$(head -n 1 brc/timeseries.csv)" = "t,p01_H_max,p02_H_max,p03_H_max,s02_N,s02_T,s02_My,s02_Mz" ]

echo "$pass passed, $failures failed"
[ "$failures" -eq 0 ]
