#!/bin/sh
# Bridge cases through the library's bridge run (bridge_run.h): the tiny bridge of
# tests/data/bridge_tiny gives the summary, the table and the time series that freeboard simulate
# wrote before the run moved into the library.
# Usage: cli_bridge.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
src=$2
data=$src/tests/data/bridge_tiny
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1
py=/usr/bin/python3

# The same summary, table and time series as before the move (the summary may add keys).
"$fb" simulate "$data/case.yml" --out OUT > table.txt 2> err.txt
check "tiny bridge runs" [ $? -eq 0 ]
check "the same table as before" cmp -s table.txt "$data/stdout_golden.txt"
cat > subset.py << 'PYEOF'
import json, sys
def same(a, b, path):
    # every key and value of the golden a is in b (numbers within 1e-12 relative)
    if isinstance(a, dict):
        return all(k in b and same(a[k], b[k], path + "." + k) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(same(x, y, path) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        ok = a == b or abs(a - b) <= 1e-12 * max(abs(a), abs(b))
        if not ok:
            print(path, a, b)
        return ok
    return a == b
sys.exit(0 if same(json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), "") else 1)
PYEOF
check "the same summary as before" $py subset.py "$data/summary_golden.json" OUT/summary.json
cat > sums.py << 'PYEOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[2])))
head, vals = rows[0], [[float(x) for x in r] for r in rows[1:]]
gold = [l.split() for l in open(sys.argv[1])][1:]
bad = len(gold) != len(head) or int(open(sys.argv[1]).readline()) != len(vals)
for j, (name, sa, s) in enumerate(gold):
    a = sum(abs(r[j]) for r in vals)
    b = sum(r[j] for r in vals)
    if name != head[j] or abs(a - float(sa)) > 1e-11 * max(1.0, abs(a)) or \
       abs(b - float(s)) > 1e-11 * max(1.0, a):
        print(name, head[j], a, sa, b, s)
        bad = True
sys.exit(1 if bad else 0)
PYEOF
check "the same time series as before (column sums)" $py sums.py "$data/timeseries_sums.txt" OUT/timeseries.csv
check "the summary gives each pontoon's station" grep -q '"pontoon": 2, "s": 250,' OUT/summary.json
check "the summary has the solver's counters" grep -q '"solver": {"unconverged_steps": 0}' OUT/summary.json

# Force stations the case chooses: channels numbered by the list, a station at a pontoon equal to
# the pontoon station's channel, the key in case.resolved.yml, stations off the girder refused.
sed 's/^  radius: 0$/  radius: 0\n  force_stations: [250, 78.125, 125]/' "$data/case.yml" > st.yml
"$fb" simulate st.yml --out ST > st.txt 2>&1
check "force stations: runs" [ $? -eq 0 ]
check "force stations: resolved case keeps them" grep -q '^  force_stations: \[250.0, 78.125, 125.0\]' ST/case.resolved.yml
head -n 1 ST/timeseries.csv | tr , '\n' > cols
check "force stations: three stations" [ "$(grep -c '^s0[0-9]_My$' cols)" -eq 3 ]
col() { head -n 1 "$1" | tr , '\n' | grep -nx "$2" | cut -d: -f1; }
cut -d, -f"$(col OUT/timeseries.csv s02_My)" OUT/timeseries.csv | tail -n +2 > a
cut -d, -f"$(col ST/timeseries.csv s01_My)" ST/timeseries.csv | tail -n +2 > b
check "force stations: at pontoon 2 = the pontoon station s02" cmp -s a b
cut -d, -f"$(col OUT/timeseries.csv s01_T)" OUT/timeseries.csv | tail -n +2 > a
cut -d, -f"$(col ST/timeseries.csv s03_T)" ST/timeseries.csv | tail -n +2 > b
check "force stations: at pontoon 1 = the pontoon station s01" cmp -s a b
check "force stations: in the summary" grep -q '"station": 2, "s": 78.125' ST/summary.json
check "force stations: the table lists them" grep -qE '^ +2 +78.1[23] ' st.txt
sed 's/^  radius: 0$/  radius: 0\n  force_stations: [100, 9000]/' "$data/case.yml" > far.yml
"$fb" simulate far.yml --out FAR > /dev/null 2> far.err
check "force stations: off the girder refused" grep -q 'bridge.force_stations: item 2 (9000 m) must lie on the girder' far.err
sed 's/^  radius: 0$/  radius: 0\n  force_stations: [100, -1]/' "$data/case.yml" > neg.yml
"$fb" simulate neg.yml --out NEG > /dev/null 2> neg.err
check "force stations: negative refused with file:line:column" grep -q 'neg.yml:5:.*bridge.force_stations: item 2 must be an arc length >= 0' neg.err

echo "cli_bridge: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
