#!/bin/sh
# freeboard hydro and hydro.radiation_memory: the fits of pontoon53 (data/hydro) and of the
# WAMIT hemisphere (tests/data) written as CSV with a gnuplot script; a case without WAMIT data
# refused with nothing written; simulate with each memory model (true, state-space,
# convolution, false) and summary.json's radiation_memory per pair; state-space asked for by
# name refused when a pair would fall back; a bridge's summary.json; a misspelt model refused
# with the choices.
# Usage: cli_hydro.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$2/tests/lib_cli.sh"
cd "$tmp" || exit 1
ln -s "$src/data/hydro/pontoon53" pontoon53
ln -s "$src/tests/data/wamit/sphere" sphere

# pontoon53: the ten pairs fitted within the default tolerance, the body passive.
printf 'name: p53\nhydro:\n  wamit: pontoon53/pontoon53\n' > p53.yml
"$fb" hydro p53.yml --out H > out.txt 2> err.txt
check "hydro pontoon53 runs" [ $? -eq 0 ]
if command -v gnuplot > /dev/null 2>&1; then
    check "hydro's figure drawn whole, under its own name" sh -c '[ -s H/hydro.svg ] && [ -s H/hydro.png ] && ! grep -q "cannot write" err.txt && [ -z "$(ls H | grep tmp)" ]'
fi
for f in pairs.csv kernel.csv transfer.csv transfer_fit.csv hydro.gp; do
    check "hydro writes $f" [ -s "H/$f" ]
done
check "pairs.csv header" [ "$(head -1 H/pairs.csv)" = "i,j,model,order,damping_poles,error,norm,reason" ]
check "pontoon53: ten pairs, all state-space" [ "$(grep -c ',state-space,' H/pairs.csv)" -eq 10 ]
check "pontoon53: every error within 0.02" awk -F, 'NR > 1 && !($6 <= 0.02) { bad = 1 } END { exit bad }' H/pairs.csv
check "pontoon53: passive" grep -q 'passive$' out.txt
check "kernel.csv header" grep -q '^t,K11,K11_fit,K15,K15_fit' H/kernel.csv
# K33(t) of the fit against the convolution's from 0.5 s on, within 3 % of its peak (observed
# 1.4 %; before 0.5 s they differ by up to 9 %: the convolution tapers B above 0.8 w_max, the
# fit follows the table to w_max and has its own tail).
check "kernel.csv: K33 of the fit within 3 % of the convolution's" awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "K33") c = i; next } { a = $c < 0 ? -$c : $c; if (a > top) top = a; if ($1 >= 0.5) { d = $(c + 1) - $c; if (d < 0) d = -d; if (d > worst) worst = d } } END { exit !(worst <= 0.03 * top) }' H/kernel.csv
check "transfer.csv: 138 frequencies" [ "$(($(wc -l < H/transfer.csv) - 1))" -eq 138 ]
check "transfer_fit.csv: 400 frequencies" [ "$(($(wc -l < H/transfer_fit.csv) - 1))" -eq 400 ]

# The hemisphere: surge, sway and heave fitted, the rest dropped with the reason.
printf 'name: sph\nhydro:\n  wamit: sphere/sphere\n' > sph.yml
"$fb" hydro sph.yml --out S > out.txt 2> err.txt
check "hydro sphere runs" [ $? -eq 0 ]
check "sphere: three pairs state-space" [ "$(grep -c ',state-space,' S/pairs.csv)" -eq 3 ]
check "sphere: the others dropped" [ "$(grep -c ',dropped,' S/pairs.csv)" -eq 33 ]
check "sphere: a drop says why" grep -q 'below 0.001' S/pairs.csv

# No WAMIT data: refused, nothing written.
printf 'name: none\nhydro:\n  wamit: none\n' > none.yml
"$fb" hydro none.yml --out N > out.txt 2> err.txt
check "hydro without wamit exits 1" [ $? -eq 1 ]
check "it says why" grep -q 'no hydro.wamit' err.txt
check "nothing written" [ ! -e N/pairs.csv ]

# simulate with each model on pontoon53 (60 s; the hemisphere under the default deck is unstable).
for mode in true state-space convolution false; do
    extra=""
    [ "$mode" = false ] && extra="  frequency: 1.0\n"
    printf "name: m\nsimulation:\n  duration: 60\nhydro:\n  wamit: pontoon53/pontoon53\n  radiation_memory: %s\n$extra" "$mode" > "m_$mode.yml"
    "$fb" simulate --format csv "m_$mode.yml" --out "M_$mode" --no-baseline > /dev/null 2> err.txt
    check "simulate radiation_memory: $mode runs" [ $? -eq 0 ]
done
check "true: summary.json says state-space" grep -q '"radiation_memory": {"model": "state-space"' M_true/summary.json
check "true: per pair order and error" grep -q '{"i": 3, "j": 3, "model": "state-space", "order": [0-9]*, "damping_poles": [0-9]*, "error": 0\.' M_true/summary.json
check "convolution: summary.json says so" grep -q '"radiation_memory": {"model": "convolution"' M_convolution/summary.json
check "false: no radiation_memory in summary.json" sh -c '! grep -q radiation_memory M_false/summary.json'
check "the resolved case keeps the choice" grep -q 'radiation_memory: state-space' M_state-space/case.resolved.yml
check "state-space and the convolution give different numbers" sh -c '! cmp -s M_true/timeseries.csv M_convolution/timeseries.csv'
check "true and state-space the same (no fallback here)" cmp -s M_true/timeseries.csv M_state-space/timeseries.csv
/usr/bin/python3 -c "import json; json.load(open('M_true/summary.json'))"
check "summary.json is JSON" [ $? -eq 0 ]

# state-space by name with a tolerance no fit meets: refused, naming the pair; true falls back.
printf 'name: t\nsimulation:\n  duration: 20\nhydro:\n  wamit: pontoon53/pontoon53\n  radiation_memory: state-space\n  state_space:\n    tolerance: 1e-9\n    max_order: 3\n' > tight.yml
"$fb" simulate tight.yml --out T --no-baseline > /dev/null 2> err.txt
check "state-space with a fallback exits 1" [ $? -eq 1 ]
check "it names the pair and the key" grep -q 'hydro.radiation_memory: state-space: the pair (.*) would fall back' err.txt
check "nothing written" [ ! -e T/summary.json ]
sed 's/radiation_memory: state-space/radiation_memory: true/' tight.yml > tight_true.yml
"$fb" simulate tight_true.yml --out TT --no-baseline > /dev/null 2> err.txt
check "true with a fallback runs" [ $? -eq 0 ]
check "the fallback is reported with its reason" grep -q '"model": "convolution", "order": [0-9]*, "damping_poles": [0-9]*, "error": [0-9.e-]*, "reason": "error' TT/summary.json

# A bridge of two pontoon53 pontoons: its summary.json carries the (first pontoon's) fits.
printf 'bridge:\n  pontoons: 2\n  radius: 0\nsimulation:\n  duration: 10\nhydro:\n  wamit: pontoon53/pontoon53\n' > bridge.yml
"$fb" simulate bridge.yml --out BR --no-baseline > /dev/null 2> err.txt
check "bridge on pontoon53 runs" [ $? -eq 0 ]
check "bridge summary.json: radiation_memory state-space" grep -q '"radiation_memory": {"model": "state-space"' BR/summary.json
/usr/bin/python3 -c "import json; d = json.load(open('BR/summary.json')); assert len(d['radiation_memory']['pairs']) == 10"
check "bridge summary.json: ten pairs" [ $? -eq 0 ]

# A misspelt model: the choices named.
printf 'name: b\nhydro:\n  wamit: sphere/sphere\n  radiation_memory: statespace\n' > bad.yml
"$fb" simulate bad.yml --out B > /dev/null 2> err.txt
check "misspelt model exits non-zero" [ $? -ne 0 ]
check "the choices are named" grep -q 'false, true, state-space or convolution' err.txt

# The default hydro.wamit (issue 17): pontoon53 from the data folder; $FREEBOARD_DATA_DIR
# without hydro/ is an error that names it; the default data with another pontoon are refused,
# saying what to give; hydro.wamit: none runs on the constant estimates.
"$fb" hydro --out D > out.txt 2> err.txt
check "hydro on the default case runs" [ $? -eq 0 ]
check "  ... on pontoon53 from the data folder" grep -q "hydro.wamit 'data:hydro/pontoon53/pontoon53'" out.txt
mkdir empty
FREEBOARD_DATA_DIR=$PWD/empty "$fb" hydro --out E > out.txt 2> err.txt
check "FREEBOARD_DATA_DIR without hydro/: exit 1" [ $? -eq 1 ]
check "  ... naming it" grep -q "FREEBOARD_DATA_DIR '$PWD/empty' holds no folder hydro/" err.txt
check "  ... nothing written" [ ! -e E ]
printf 'pontoon:\n  shape: circtangle\n  length: 40\n  beam: 14.9\n  draft: 5\n  freeboard: 3.5\nsimulation:\n  duration: 5\n' > long.yml
"$fb" simulate long.yml --out L > out.txt 2> err.txt
check "the default data with another pontoon: exit 1" [ $? -eq 1 ]
check "  ... saying what to give" grep -q 'hydro.wamit: the default, data:hydro/pontoon53/pontoon53, holds the hydrodynamics of the default pontoon.*hydro.wamit: none' err.txt
printf 'pontoon:\n  shape: circtangle\n  length: 40\n  beam: 14.9\n  draft: 5\n  freeboard: 3.5\nhydro:\n  wamit: none\nsimulation:\n  duration: 5\n' > none5.yml
"$fb" simulate none5.yml --out L2 --no-baseline > out.txt 2> err.txt
check "  ... and hydro.wamit: none runs" [ $? -eq 0 ]

echo "cli_hydro: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
