#!/bin/sh
# The whole command as a user runs it: `freeboard simulate` end to end with every file and
# figure, timed by /usr/bin/time (wall, CPU, peak RSS) over BENCH_REPEAT runs (default 5; the
# median is printed), with the phases of the run's own log.txt (set-up, solve, output, figures).
# The targets (issue 15): the default pontoon, 3 h with baseline, at most 1.0 s wall; the
# default bridge, 3 h with baseline, at most 60 s and 500 MB; a 12-hour run within 10 % of the
# 3-hour run's peak RSS and at most 4.5 times its wall time (the CPU-time ratio is printed
# beside it: on a shared machine the wall time is noisy). Run it on an idle machine. The bridge's
# 12-hour runs (about 15 minutes each here) only with BENCH_BRIDGE_12H=1.
# The shallow-water deck (issue 21, `swe`, not part of `all`): the default pontoon with
# `model.deck: swe` (dx 0.5 m), 3 h with baseline, at most 30 s wall and 200 MB (and its
# shallow-water run alone, --no-baseline --threads 1, for the CPU time); the default bridge with
# swe on pontoons 19-21 (bridge.deck_models) and cells elsewhere, 3 h with baseline, at most 2
# times the same bridge with cells everywhere (the CPU-time ratio is the robust one on a shared
# machine). With BENCH_CALLGRIND=1 also the instructions of 600 s of the pontoon's swe run
# (valgrind --tool=callgrind), in all and in the shallow-water model's functions.
# Usage: bench/bench_cli.sh [FREEBOARD_BINARY] [pontoon|bridge|swe|all]   (default all)
set -eu
fb=${1:-build/apps/freeboard/freeboard}
fb=$(cd "$(dirname "$fb")" && pwd)/$(basename "$fb")
which=${2:-all}
src=$(cd "$(dirname "$0")/.." && pwd)
repeat=${BENCH_REPEAT:-5}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

# calc EXPR: arithmetic on decimals (awk, so that nothing beyond the base system is needed).
calc() { awk "BEGIN { print $1 }"; }

# median FILE COLUMN: the median of a column of numbers.
median() {
    sort -g -k "$2" "$1" | awk -v c="$2" '{ v[NR] = $c } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

# bench NAME ARGS...: BENCH_REPEAT timed runs; prints each and the medians; leaves
# NAME.wall, NAME.rss (the medians) for the ratios.
bench() {
    name=$1
    shift
    : > "$name.runs"
    i=0
    while [ "$i" -lt "$repeat" ]; do
        rm -rf "out-$name"
        /usr/bin/time -f "%e %U %S %M" -o "$name.time" "$fb" simulate "$@" --out "out-$name" > /dev/null 2> "$name.err" || {
            echo "$name: freeboard simulate failed:"; cat "$name.err"; exit 1; }
        read -r wall user sys rss < "$name.time"
        phases=$(awk '/^phase/ { printf "%s %s ", $2, $3 }' "out-$name/log.txt")
        echo "$wall $user $sys $rss $phases" >> "$name.runs"
        printf '  %-22s run %d: wall %6.2f s, cpu %6.2f s, peak RSS %7.1f MB | %s\n' "$name" \
            $((i + 1)) "$wall" "$(calc "$user + $sys")" "$(calc "$rss / 1024")" "$phases"
        i=$((i + 1))
    done
    median "$name.runs" 1 > "$name.wall"
    median "$name.runs" 4 > "$name.rss"
    awk '{ print $2 + $3 }' "$name.runs" > "$name.cpus"
    median "$name.cpus" 1 > "$name.cpu"
    printf '  %-22s median: wall %.2f s, peak RSS %.1f MB; phases (median) set-up %s s, solve %s s, output %s s, figures %s s\n' \
        "$name" "$(cat "$name.wall")" "$(calc "$(cat "$name.rss") / 1024")" \
        "$(median "$name.runs" 6)" "$(median "$name.runs" 8)" "$(median "$name.runs" 10)" "$(median "$name.runs" 12)"
}

ratio() { calc "$1 / $2"; }

echo "freeboard simulate end to end, $repeat runs each, $(nproc) CPUs, gnuplot: $(command -v gnuplot || echo absent)"
if [ "$which" = all ] || [ "$which" = pontoon ]; then
    bench pontoon-3h
    bench pontoon-12h --duration 43200
    printf '  default pontoon 3 h: %.2f s wall (target 1.0 s: ratio %.2f)\n' "$(cat pontoon-3h.wall)" "$(ratio "$(cat pontoon-3h.wall)" 1.0)"
    printf '  pontoon 12 h / 3 h: wall %.2f (target <= 4.5; CPU %.2f), peak RSS %.3f (target <= 1.10)\n' \
        "$(ratio "$(cat pontoon-12h.wall)" "$(cat pontoon-3h.wall)")" "$(ratio "$(cat pontoon-12h.cpu)" "$(cat pontoon-3h.cpu)")" \
        "$(ratio "$(cat pontoon-12h.rss)" "$(cat pontoon-3h.rss)")"
fi
if [ "$which" = all ] || [ "$which" = bridge ]; then
    bench bridge-3h "$src/examples/bjornafjorden-bridge.yml"
    printf '  default bridge 3 h: %.1f s wall (target 60 s: ratio %.2f), peak RSS %.0f MB (target 500 MB)\n' \
        "$(cat bridge-3h.wall)" "$(ratio "$(cat bridge-3h.wall)" 60)" "$(calc "$(cat bridge-3h.rss) / 1024")"
    if [ "${BENCH_BRIDGE_12H:-0}" = 1 ]; then
        bench bridge-12h "$src/examples/bjornafjorden-bridge.yml" --duration 43200
        printf '  bridge 12 h / 3 h: wall %.2f (target <= 4.5; CPU %.2f), peak RSS %.3f (target <= 1.10)\n' \
            "$(ratio "$(cat bridge-12h.wall)" "$(cat bridge-3h.wall)")" "$(ratio "$(cat bridge-12h.cpu)" "$(cat bridge-3h.cpu)")" \
            "$(ratio "$(cat bridge-12h.rss)" "$(cat bridge-3h.rss)")"
    fi
fi
if [ "$which" = swe ]; then
    printf 'model:\n  deck: swe\n' > swe.yml
    sed 's/^bridge:$/bridge:\n  deck_models: [{pontoons: [19, 20, 21], deck: swe, swe: {dx: 0.5}}]/' \
        "$src/examples/bjornafjorden-bridge.yml" > bridge-swe.yml
    grep -q deck_models bridge-swe.yml || { echo "bench_cli.sh: no bridge: key in the example"; exit 1; }
    bench swe-3h swe.yml
    bench swe-3h-alone swe.yml --no-baseline --threads 1
    printf '  default pontoon, swe, 3 h with baseline: %.2f s wall (target 30 s: ratio %.2f), cpu %.2f s, peak RSS %.1f MB (target 200 MB); the swe run alone %.2f s cpu\n' \
        "$(cat swe-3h.wall)" "$(ratio "$(cat swe-3h.wall)" 30)" "$(cat swe-3h.cpu)" \
        "$(calc "$(cat swe-3h.rss) / 1024")" "$(cat swe-3h-alone.cpu)"
    bench bridge-cells-3h "$src/examples/bjornafjorden-bridge.yml"
    bench bridge-swe-3h bridge-swe.yml
    printf '  default bridge, swe on 19-21 / cells everywhere, 3 h with baseline: cpu %.2f s / %.2f s = %.2f, wall %.1f s / %.1f s = %.2f (target <= 2)\n' \
        "$(cat bridge-swe-3h.cpu)" "$(cat bridge-cells-3h.cpu)" "$(ratio "$(cat bridge-swe-3h.cpu)" "$(cat bridge-cells-3h.cpu)")" \
        "$(cat bridge-swe-3h.wall)" "$(cat bridge-cells-3h.wall)" "$(ratio "$(cat bridge-swe-3h.wall)" "$(cat bridge-cells-3h.wall)")"
    if [ "${BENCH_CALLGRIND:-0}" = 1 ]; then
        valgrind --tool=callgrind --callgrind-out-file=cg.out "$fb" simulate swe.yml --duration 600 \
            --no-baseline --threads 1 --out out-cg > /dev/null 2>&1
        callgrind_annotate --inclusive=yes cg.out 2> /dev/null | awk '
            /PROGRAM TOTALS/ { gsub(",", "", $1); total = $1 }
            /:fb_swe_advance_ex / { gsub(",", "", $1); swe = $1 }
            /:rates / { gsub(",", "", $1); rates = $1 }
            /:fb_swe_loads / { gsub(",", "", $1); loads = $1 }
            END { printf "  callgrind, 600 s of the pontoon with swe, no baseline: %.3f G instructions in all, %.3f G in the flow model'"'"'s steps (fb_swe_advance_ex with all it calls), of them %.3f G in rates and %.3f G in fb_swe_loads\n", total / 1e9, swe / 1e9, rates / 1e9, loads / 1e9 }'
    fi
fi
