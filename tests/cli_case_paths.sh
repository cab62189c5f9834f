#!/bin/sh
# case.resolved.yml re-runs a case that names files, for every path key (waves.spectrum_file,
# waves.components[].spectrum_file, hydro.coefficients, hydro.wamit) and for a bridge: the
# resolved case, copied elsewhere and run from another directory, repeats the run exactly.
# The files are made here: a spectrum table, a coefficient file and a small synthetic WAMIT set.
# Usage: cli_case_paths.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1
mkdir -p in/data/w elsewhere/deeper

# The data files, beside the cases in in/data.
awk 'BEGIN { print "w,S"; for (i = 0; i <= 40; i++) { w = 0.4 + 0.05 * i;
     printf "%.3f,%.4f\n", w, 0.3 * exp(-((w - 1.2) / 0.3)^2) } }' > in/data/sea.csv
cat > in/data/coef.yml <<'YML'
format: freeboard-coefficients 1
density: 1025
long:
  - {period: [15, 15], kc: [0.5, 4], added_mass: 571900, linear_damping: 48600,
     quadratic_damping: 15000, cd: 0.55, area: 74.5, cases: 5}
transverse: []
vertical: []
YML
# WAMIT .1 (A and B on the diagonal, nondimensional with ULEN 1), .hst and .pot.
awk 'BEGIN { print " WAMIT Numeric Output -- synthetic"; split("1000 500 4000 1e5 1e6 1e6", a, " ");
  n = split("-1 0 20 12 8 6 5 4 3", per, " ");
  for (k = 1; k <= n; k++) for (i = 1; i <= 6; i++) {
    if (per[k] <= 0) printf " %12.6E %5d %5d %12.6E\n", per[k], i, i, a[i];
    else printf " %12.6E %5d %5d %12.6E %12.6E\n", per[k], i, i, a[i],
                0.05 * a[i] * exp(-((6.2832 / per[k]) - 1.1)^2) } }' > in/data/w/p.1
printf ' WAMIT hst synthetic\n 3 3 7.5E+02\n 4 4 5.2E+03\n 5 5 1.76E+05\n' > in/data/w/p.hst
printf 'p.pot\n 1000. HBOT\n 1 1 IRAD, IDIFF\n 1 NPER\n 6.0 PER\n 1 NBETA\n 0.0 BETA\n 1 NBODY\n p.gdf\n 0.0 0.0 0.0 0.0 XBODY(1-4)\n 1 1 1 1 1 1 IMODE(1-6)\n' > in/data/w/p.pot

sim='simulation:\n  duration: 12\n'
printf "waves:\n  spectrum: table\n  spectrum_file: data/sea.csv\n$sim" > in/table.yml
printf "waves:\n  spectrum: sum\n  components:\n    - {spectrum: table, spectrum_file: data/sea.csv}\n    - {spectrum: jonswap, hs: 1, tp: 6}\n$sim" > in/sum.yml
printf "hydro:\n  coefficients: data/coef.yml\n  viscous: cfd\n$sim" > in/coefficients.yml
printf "hydro:\n  wamit: data/w/p\n$sim" > in/wamit.yml
printf "bridge:\n  pontoons: 3\n  radius: 0\nhydro:\n  coefficients: data/coef.yml\nwaves:\n  spectrum: table\n  spectrum_file: data/sea.csv\nsimulation:\n  duration: 8\n  dt: 0.1\n" > in/bridge.yml

for c in table sum coefficients wamit bridge; do
    "$fb" simulate --format csv "in/$c.yml" --out "first_$c" > /dev/null 2> err.txt
    check "$c: runs" [ $? -eq 0 ]
    # The resolved case copied to another folder and run from a third one.
    cp "first_$c/case.resolved.yml" elsewhere/deeper/
    (cd elsewhere && "$fb" simulate --format csv deeper/case.resolved.yml --out "../again_$c" > /dev/null 2> ../err_$c.txt)
    check "$c: the resolved case runs from elsewhere" [ $? -eq 0 ]
    check "$c: and repeats the run exactly" cmp -s "first_$c/timeseries.csv" "again_$c/timeseries.csv"
    # (the default hydro.wamit, data:hydro/pontoon53/pontoon53, is the data folder's wherever)
    check "$c: its paths are absolute" \
        sh -c "! grep -E '(spectrum_file|wamit|coefficients): \"[^/]' first_$c/case.resolved.yml | grep -v ': \"data:'"
done
check "the table's path is the file's" grep -q "spectrum_file: \"$tmp/in/data/sea.csv\"" first_table/case.resolved.yml
check "the WAMIT prefix is the files'" grep -q "wamit: \"$tmp/in/data/w/p\"" first_wamit/case.resolved.yml

# Issue 20 item 13: with hydro.wamit and no .mmx the resolved case holds the mass used (the
# displaced mass rho A D of the default pontoon, 3.803e6 kg), not 0; without A_inf (PER = 0) in the .1
# file the memory report says there is nothing to check the Ogilvie A_inf against.
check "13: the resolved case holds the mass used" grep -q '^  mass: 3803038.26' first_wamit/case.resolved.yml
# A bridge's keeps body.mass 0: each pontoon's mass is its displaced mass less its own share of
# the girder's (fb_bridge_sim_create), not one number.
check "13: a bridge's keeps 0" grep -q '^  mass: 0.0$' first_bridge/case.resolved.yml
"$fb" simulate in/wamit.yml --out w_report > out.txt 2>&1
check "13: Ogilvie check against the table's A_inf" grep -q 'A_inf from the table, Ogilvie check [0-9.]* %' out.txt
grep -v '^ 0.000000E+00' in/data/w/p.1 > in/data/w/q.1 # PER = 0: infinite frequency
cp in/data/w/p.hst in/data/w/q.hst
cp in/data/w/p.pot in/data/w/q.pot
printf "hydro:\n  wamit: data/w/q\n$sim" > in/noinf.yml
"$fb" simulate in/noinf.yml --out w_noinf > out.txt 2>&1
check "13: no A_inf: runs" [ $? -eq 0 ]
check "13: no A_inf: no Ogilvie 0 %" sh -c "! grep -q 'Ogilvie check' out.txt"
check "13: no A_inf: says so" grep -q 'A_inf from the Ogilvie relation (no A_inf rows in the table): its spread over the frequencies up to [0-9.e+-]* %, A(w) rebuilt from it within [0-9.e+-]* %' out.txt

echo "$pass passed, $failures failed"
[ $failures -eq 0 ]
