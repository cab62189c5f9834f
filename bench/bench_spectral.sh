#!/bin/sh
# The whole `freeboard spectral` command as a user runs it, timed by /usr/bin/time (wall, CPU =
# user + system, peak RSS), against the issue's targets (issue 18):
#   (a) the default bridge (examples/bjornafjorden-bridge.yml: 38 pontoons, the default sea,
#       long-crested), 200 frequencies (the default) refined as the command refines them, drag
#       linearised: at most 2 s; printed beside it the same bridge in a sea spread over 15
#       directions (cos-2s, 60 deg), which has no target of its own;
#   (b) a 1,000-row scatter diagram on the default bridge (`--scatter`, generated here: Hs 0.5 to
#       3.2 m, Tp 3 to 7.5 s, ten directions, probability 1/1000 each): at most 60 s.
# The ratio printed is the CPU time over the target (wall time on the shared 2-core machine is
# noisier). (a) and its spread sea are run RUNS times (default 5) and the median run (by CPU time)
# is printed, with the range of the CPU times; (b) once.
# Usage: [RUNS=N] bench/bench_spectral.sh [FREEBOARD_BINARY] [a|b|all]   (default all)
set -eu
fb=${1:-build/apps/freeboard/freeboard}
fb=$(cd "$(dirname "$fb")" && pwd)/$(basename "$fb")
which=${2:-all}
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

calc() { awk "BEGIN { print $1 }"; }
runs=${RUNS:-5}

# run NAME ARGS...: one timed `freeboard spectral`; leaves NAME.cpu, NAME.wall, NAME.rss [MB].
run() {
    name=$1
    shift
    /usr/bin/time -f "%e %U %S %M" -o "$name.time" "$fb" spectral "$@" --out "out-$name" \
        > "$name.out" 2> "$name.err" || { echo "$name: freeboard spectral failed:"; cat "$name.err"; exit 1; }
    read -r wall user sys rss < "$name.time"
    calc "$user + $sys" > "$name.cpu"
    echo "$wall" > "$name.wall"
    calc "$rss / 1024" > "$name.rss"
}

# median NAME ARGS...: `run` RUNS times; leaves the median run's figures in NAME.* and the range
# of the CPU times in NAME.range.
median() {
    name=$1
    shift
    : > "$name.all"
    i=0
    while [ "$i" -lt "$runs" ]; do
        run "$name" "$@"
        echo "$(cat "$name.cpu") $(cat "$name.wall") $(cat "$name.rss")" >> "$name.all"
        i=$((i + 1))
    done
    sort -n "$name.all" > "$name.sorted"
    read -r cpu wall rss << EOF2
$(sed -n "$(((runs + 1) / 2))p" "$name.sorted")
EOF2
    echo "$cpu" > "$name.cpu"
    echo "$wall" > "$name.wall"
    echo "$rss" > "$name.rss"
    echo "$(head -n 1 "$name.sorted" | cut -d' ' -f1)-$(tail -n 1 "$name.sorted" | cut -d' ' -f1)" > "$name.range"
}

bridge=$src/examples/bjornafjorden-bridge.yml
echo "freeboard spectral end to end, $(nproc) CPUs, load average $(cut -d' ' -f1 /proc/loadavg 2> /dev/null || echo '?'); (a): median of $runs runs"
if [ "$which" = all ] || [ "$which" = a ]; then
    median a "$bridge"
    freq=$(/usr/bin/python3 -c "import netCDF4; print(netCDF4.Dataset('out-a/spectral.nc')['frequency'].shape[0])" 2> /dev/null || echo "?")
    printf '  (a) default bridge, long-crested, 200 frequencies refined to %s: %.2f s cpu (%s), %.2f s wall, %.0f MB (target 2 s: ratio %.2f)\n' \
        "$freq" "$(cat a.cpu)" "$(cat a.range)" "$(cat a.wall)" "$(cat a.rss)" "$(calc "$(cat a.cpu) / 2")"
    { cat "$bridge"; printf 'waves:\n  spreading: cos2s\n  direction: 60\n  directions: 15\n'; } > spread.yml
    median a15 spread.yml
    freq=$(/usr/bin/python3 -c "import netCDF4; print(netCDF4.Dataset('out-a15/spectral.nc')['frequency'].shape[0])" 2> /dev/null || echo "?")
    printf '      the same, cos-2s over 15 directions, refined to %s frequencies: %.2f s cpu (%s), %.2f s wall, %.0f MB (ratio to 2 s %.2f)\n' \
        "$freq" "$(cat a15.cpu)" "$(cat a15.range)" "$(cat a15.wall)" "$(cat a15.rss)" "$(calc "$(cat a15.cpu) / 2")"
fi
if [ "$which" = all ] || [ "$which" = b ]; then
    awk 'BEGIN { print "hs,tp,direction,probability"; split("0 10 20 30 45 60 75 90 120 150", d, " ");
                 for (i = 0; i < 1000; ++i)
                     printf "%.1f,%.1f,%s,0.001\n", 0.5 + 0.3 * int(i / 100), 3.0 + 0.5 * (int(i / 10) % 10), d[i % 10 + 1] }' > scatter.csv
    run b "$bridge" --scatter scatter.csv
    printf '  (b) default bridge, 1000-row scatter diagram: %.1f s cpu, %.1f s wall, %.0f MB (target 60 s: ratio %.2f)\n' \
        "$(cat b.cpu)" "$(cat b.wall)" "$(cat b.rss)" "$(calc "$(cat b.cpu) / 60")"
fi
