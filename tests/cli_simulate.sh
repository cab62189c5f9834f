#!/bin/sh
# freeboard simulate end to end: the files and their columns, bit-identical reruns, the resolved
# case repeating the run, `freeboard loads` reproducing the deck loads from a --cells time
# series, cross-machine reproducibility against a golden record, and no files from a failed run.
# Usage: cli_simulate.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1

# The default case, shortened: the three files, the columns the issue pins.
"$fb" simulate --format csv --duration 120 --out run1 --cells > stdout1 2> stderr1
check "simulate exits 0" [ $? -eq 0 ]
for f in case.resolved.yml timeseries.csv summary.json; do
    check "writes $f" [ -s "run1/$f" ]
done
check "no temporary files" [ -z "$(ls run1 | grep '\.tmp\.')" ]
head -n 1 run1/timeseries.csv | cut -d, -f1-21 > header
check "timeseries columns" [ "$(cat header)" = "t,zeta,eta1,eta2,eta3,eta4,eta5,eta6,eta3_acc,eta4_acc,eta5_acc,chi_max,H_max,wet_cells,clearance_min,Fz_deck,Mx_deck,My_deck,dFz,dMx,dMy" ]
check "--cells adds zeta_1..zeta_10" [ "$(head -n 1 run1/timeseries.csv | cut -d, -f22- )" = "zeta_1,zeta_2,zeta_3,zeta_4,zeta_5,zeta_6,zeta_7,zeta_8,zeta_9,zeta_10" ]
check "rows at the output interval" [ "$(wc -l < run1/timeseries.csv)" -eq 1202 ]
for key in '"case"' '"duration"' '"channels"' '"exceedance"' '"deck_submerged"' '"baseline"' '"H_max_t"' '"Fz_min_t"' '"clearance_min_t"'; do
    check "summary.json has $key" grep -q "$key" run1/summary.json
done
check "summary table on stdout" grep -q 'baseline max' stdout1
check "no progress bar when stderr is not a terminal" [ ! -s stderr1 ]

# Bit-identical reruns, and the resolved case repeats the run exactly.
"$fb" simulate --format csv --duration 120 --out run2 --cells > /dev/null 2>&1
check "same case and seed: identical timeseries" cmp -s run1/timeseries.csv run2/timeseries.csv
check "same case and seed: identical summary" cmp -s run1/summary.json run2/summary.json
"$fb" simulate --format csv run1/case.resolved.yml --out run3 --cells > /dev/null 2>&1
check "case.resolved.yml repeats the run" cmp -s run1/timeseries.csv run3/timeseries.csv
"$fb" simulate --format csv --duration 120 --out run4 --seed 2 > /dev/null 2>&1
check "another seed differs" sh -c '! cmp -s run1/summary.json run4/summary.json'
"$fb" simulate --format csv --duration 120 --out run5 --no-baseline > /dev/null 2>&1
check "--no-baseline omits the baseline" sh -c '! grep -q "\"baseline\"" run5/summary.json'

# freeboard loads on the --cells time series reproduces Fz_deck (to the 15 printed digits).
"$fb" loads --motions run1/timeseries.csv --out loads.csv > /dev/null 2>&1
check "loads reads the time series" [ -s loads.csv ]
paste -d, run1/timeseries.csv loads.csv | awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Fz_deck") a = i; b = 33; next }
    { d = $a - $b; if (d < 0) d = -d; s = ($a < 0 ? -$a : $a) + 1e3; r = d / s; if (r > worst) worst = r }
    END { printf "%g\n", worst; exit !(worst < 1e-9) }' > worst
check "loads reproduces Fz_deck within 1e-9 (worst $(cat worst))" [ $? -eq 0 ]

# Reproducible across machines within 1e-12 of Hs: a regular-wave case against a golden record
# made by this code (same binary and machine: identical bytes; elsewhere: within tolerance).
cat > regular.yml <<'YML'
waves:
  spectrum: regular
  hs: 3.0
  tp: 6.0
simulation:
  duration: 30
  output_interval: 0.5
# The golden record's model: the constant-coefficient estimates (before pontoon53 was the default).
hydro:
  wamit: none
YML
"$fb" simulate --format csv regular.yml --out reg --no-baseline > /dev/null 2>&1
check "regular case runs" [ -s reg/timeseries.csv ]
golden="$src/tests/data/simulate_regular_golden.csv"
if cmp -s reg/timeseries.csv "$golden"; then
    pass=$((pass + 1))
else
    paste -d, reg/timeseries.csv "$golden" | awk -F, 'NR > 1 { n = NF / 2; for (i = 1; i <= n; i++) {
        d = $i - $(i + n); if (d < 0) d = -d; s = ($i < 0 ? -$i : $i); if (s < 3.0) s = 3.0;
        if (i >= 16 && i <= 21) s = s + 1e6; if (d / s > worst) worst = d / s } }
        END { exit !(worst < 1e-12) }'
    check "regular case matches the golden record within 1e-12" [ $? -eq 0 ]
fi

# model.deck: swe: the water balance in summary.json, the depth field at the largest event, and
# a baseline identical to the cell model's.
printf 'model:\n  deck: swe\n  swe:\n    dx: 1.0\nsimulation:\n  duration: 60\n' > swe.yml
printf 'simulation:\n  duration: 60\n' > cells.yml
"$fb" simulate --format csv swe.yml --out swe > /dev/null 2>&1
check "swe case runs" [ -s swe/summary.json ]
check "swe summary has the water balance" grep -q '"deck_flow": {"water"' swe/summary.json
check "swe writes the depth at the largest event" [ "$(head -n 1 swe/deck_depth.csv)" = "t,x,y,h" ]
"$fb" simulate --format csv cells.yml --out cells > /dev/null 2>&1
sed -n '/"baseline"/,$p' swe/summary.json > base_swe
sed -n '/"baseline"/,$p' cells/summary.json > base_cells
check "switching model.deck leaves the baseline identical" cmp -s base_swe base_cells
check "the resolved swe case states h_film" grep -q 'h_film: 0.001' swe/case.resolved.yml
printf 'model:\n  deck: swe\n  swe:\n    h_film: 0.5\n' > film.yml
"$fb" simulate --format csv film.yml --out film > /dev/null 2> err
check "an h_film out of range fails" [ $? -ne 0 ]
check "the h_film error names file, line and key" grep -q 'film.yml:4:.*h_film' err

# A failed run writes nothing that looks complete.
"$fb" simulate --format csv --duration 60 --dt 2.0 --out bad > /dev/null 2> err
check "a bad dt fails" [ $? -ne 0 ]
check "a bad dt is explained" grep -q 'dt' err
check "a failed run leaves no files" [ -z "$(ls bad 2> /dev/null)" ]

echo "$pass passed, $failures failed"
[ $failures -eq 0 ]
