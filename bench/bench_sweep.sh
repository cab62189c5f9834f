#!/bin/sh
# Sweep overhead: 40 default cases (the embedded default case, 3 h each, with and without deck
# loads) with 1 process and with `mpirun -n 2`, the speed-up (target >= 1.8 on 2 cores), and the
# per-case overhead (start, write, collect) against a case's run time (target < 5 %).
#
# The runs are repeated (BENCH_REPEAT, default 3), 1 process, 1 rank and 2 ranks in turn, so
# that a change of the machine's speed in time falls on all three; each run's time is printed,
# and the speed-up of the best and of the median times. `mpirun` binds each rank to a core; the
# "1 rank" run (`mpirun -n 1`, bound like the ranks) is the like-for-like reference, the plain
# process (not bound, as a user runs it) the other one. From the cases' own log.txt (rank,
# prepare, run, write) the bench also prints how fast each core did a case in the 2-rank run
# (on a virtual machine the two cores need not be equally fast, nor a core as fast from one
# minute to the next) and the share of the run's time both cores were busy with cases.
# Usage: bench/bench_sweep.sh [FREEBOARD_BINARY]   (as root: mpirun --allow-run-as-root)
set -eu
fb=${1:-build/apps/freeboard/freeboard}
fb=$(cd "$(dirname "$fb")" && pwd)/$(basename "$fb")
repeat=${BENCH_REPEAT:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
printf 'axes:\n  waves.seed: {count: 40}\n' > sweep.yml
now() { date +%s.%N; }
mpi="mpirun --allow-run-as-root --oversubscribe"

# One timed sweep into a fresh directory: prints the seconds.
timed() {
    out=$1
    shift
    rm -rf "$out"
    t0=$(now)
    "$@" sweep sweep.yml --out "$out" > /dev/null 2>&1 || true
    t1=$(now)
    awk "BEGIN { print $t1 - $t0 }"
}

# Per-case means by rank from a sweep's log.txt files: "rank cases prepare run write".
per_rank() {
    cat "$1"/cases/*/log.txt | awk '
        { r = $2; sub(":", "", r); n[r]++; p[r] += $4; u[r] += $7; w[r] += $10 }
        END { for (r in n) printf "%s %d %.6f %.6f %.6f\n", r, n[r], p[r] / n[r], u[r] / n[r], w[r] / n[r] }' |
        sort -n
}

plain_t=""
one_t=""
two_t=""
busy_list=""
equal_list=""
i=0
while [ "$i" -lt "$repeat" ]; do
    i=$((i + 1))
    p=$(timed plain "$fb")
    o=$(timed one $mpi -n 1 "$fb")
    t=$(timed two $mpi -n 2 "$fb")
    plain_t="$plain_t $p"
    one_t="$one_t $o"
    two_t="$two_t $t"
    # The cores in this 2-rank run: each rank's cases and its time a case, and the share of
    # the run's wall time the cases kept both cores busy (the rest: Open MPI's start, each
    # rank's first case's warm-up, the last case's tail, the collection, the exit).
    line=$(per_rank two | awk -v wall="$t" '
        { c = $3 + $4 + $5; busy += $2 * c; txt = txt sprintf("rank %s: %d cases, %.3f s a case; ", $1, $2, c)
          lo = (NR == 1 || c < lo) ? c : lo; hi = (NR == 1 || c > hi) ? c : hi }
        END { printf "%scores %s; cores busy with cases %.1f %% of the run", txt,
              hi <= 1.1 * lo ? "equal" : sprintf("unequal (one %.0f %% slower)", 100 * (hi / lo - 1)),
              100 * busy / (2 * wall) }')
    busy=$(echo "$line" | awk '{ v = $(NF - 4); print v }')
    busy_list="$busy_list $busy"
    printf 'run %d: 1 process %.2f s, 1 rank %.2f s, 2 ranks %.2f s; speed-up %.2f (over 1 process %.2f)\n' \
        "$i" "$p" "$o" "$t" "$(awk "BEGIN { print $o / $t }")" "$(awk "BEGIN { print $p / $t }")"
    printf '       %s\n' "$line"
    # The 2-rank run's collection on rank 0, step by step, from the sweep's own log.txt.
    printf '       %s\n' "$(sed -n 's/.*; \(collection .*\)/\1/p' two/log.txt)"
    # The runs whose two ranks did a case equally fast (within 10 %): the speed-up the code
    # gives when the machine gives it two cores' worth.
    case $line in
    *"cores equal"*) equal_list="$equal_list $(awk "BEGIN { print $o / $t }")" ;;
    esac
done
cmp -s plain/cases.csv two/cases.csv && cmp -s one/cases.csv two/cases.csv && same=yes || same=no

# The collection alone: a rerun that finds every case finished (index, tables, results.nc,
# plots, report).
t0=$(now)
"$fb" sweep sweep.yml --out plain > /dev/null 2>&1 || true
t1=$(now)
collect=$(awk "BEGIN { print $t1 - $t0 }")
steps=$(tail -n 1 plain/log.txt | sed -n 's/.*; collection [0-9.]* s: \(.*\)/\1/p')

# Per case, from the plain run's log.txt: the overhead is the writing of a case's files and its
# share of the collection, against the case itself (preparation: wave synthesis and models,
# what simulate does too; and the runs with and without deck loads).
cat plain/cases/*/log.txt | awk -v collect="$collect" -v steps="$steps" '
    { prep += $4; run += $7; write += $10; n++ }
    END {
        printf "per case: prepare %.4f s, run (with and without deck loads) %.3f s, write %.5f s\n", prep / n, run / n, write / n
        printf "collection alone (a rerun, process start included): %.2f s, %.4f s per case\n", collect, collect / n
        printf "  its steps [s]: %s\n", steps
        oh = write / n + collect / n
        printf "per-case overhead (write, collect): %.4f s = %.2f %% of a case'"'"'s %.3f s (target < 5 %%)\n", oh, 100 * oh / ((prep + run) / n), (prep + run) / n
    }'

# Best and median of the repeats.
stat() { echo "$1" | tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { printf "%s %s", v[1], (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }
set -- $(stat "$plain_t")
pb=$1 pm=$2
set -- $(stat "$one_t")
ob=$1 om=$2
set -- $(stat "$two_t")
tb=$1 tm=$2
set -- $(stat "$busy_list")
bm=$2
printf '40 cases, %d runs each (best, median):\n' "$repeat"
printf '  1 process: %.2f s, %.2f s\n  1 rank:    %.2f s, %.2f s\n  2 ranks:   %.2f s, %.2f s\n' "$pb" "$pm" "$ob" "$om" "$tb" "$tm"
printf 'speed-up, 2 ranks over 1 rank:    best %.2f, median %.2f (target >= 1.8)\n' \
    "$(awk "BEGIN { print $ob / $tb }")" "$(awk "BEGIN { print $om / $tm }")"
printf 'speed-up, 2 ranks over 1 process: best %.2f, median %.2f\n' \
    "$(awk "BEGIN { print $pb / $tb }")" "$(awk "BEGIN { print $pm / $tm }")"
printf '2 ranks: the cores busy with cases %.1f %% of the run (median)\n' "$bm"
if [ -n "$equal_list" ]; then
    printf 'speed-up over 1 rank in the runs whose cores were equal (within 10 %%):%s\n' \
        "$(echo "$equal_list" | awk '{ for (i = 1; i <= NF; ++i) printf " %.2f", $i }')"
else
    printf 'no run had two equally fast cores\n'
fi
printf 'cases.csv identical for 1 process, 1 rank and 2 ranks: %s\n' "$same"
