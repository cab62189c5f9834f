#!/bin/sh
# Every code block of the docs runs (issue 20 item 15), so that the docs cannot drift from the
# program: each ```python block of README.md and docs/*.md under Debian's /usr/bin/python3 with
# the package of python/ and the built library; each ```sh block of `freeboard` and `ncdump`
# commands against the built program (after `freeboard simulate` when it reads its results);
# each ```yaml block (a bridge case, a coefficient file, a harmonic case list with force files
# made for it, a sweep file with its base case), each in a fresh directory. Shell blocks that
# install or build are CI's (.ci/run runs the README's test command, and every command of the
# others), and the README's main command builds as the test command does and its last step runs
# here. A block without a language, or one that no rule runs, fails; ```text marks a diagram or
# a synopsis.
# Usage: cli_docs.sh FREEBOARD_BINARY SOURCE_DIR
set -u
fb=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/lib_cli.sh"
lib=$(cd "$(dirname "$fb")/../.." && pwd)/libfreeboard.so
mkdir "$tmp/bin" && ln -s "$fb" "$tmp/bin/freeboard"

# The blocks: one file per block, named FILE-LINE.LANG (LANG "none" for a block without one).
mkdir "$tmp/blocks"
for doc in "$src/README.md" "$src"/docs/*.md; do
    awk -v out="$tmp/blocks" -v name="$(basename "$doc" .md)" '
        /^```/ && !inside { inside = 1; lang = substr($0, 4); if (lang == "") lang = "none"; file = sprintf("%s/%s-%d.%s", out, name, NR, lang); printf "" > file; next }
        /^```/ && inside { inside = 0; close(file); next }
        inside { print > file }' "$doc"
done

# The commands of a shell block, one a line: continued lines joined, comments and blank lines
# dropped, blanks trimmed.
commands() {
    sed -e ':a' -e '/\\$/N; s/\\\n//; ta' "$1" | sed -e 's/ #.*$//' -e 's/^ *//' -e 's/ *$//' | grep -v '^$'
}

# A force signal for the harmonic case lists: amplitude 1e6 N at period T [s] after a (1 - cos)
# ramp of 7.5 s, 12 periods, every 0.25 s; CSV with the column COLUMN or openfoam.com's force.dat.
synth_force() { # synth_force PATH PERIOD COLUMN
    mkdir -p "$(dirname "$1")"
    case $1 in *.csv) fmt=csv ;; *) fmt=com ;; esac
    awk -v fmt="$fmt" -v T="$2" -v col="$3" 'BEGIN {
        pi = atan2(0, -1); w = 2 * pi / T; n = int((7.5 + 12 * T) / 0.25);
        if (fmt == "csv") print "t," col;
        else { print "# Force"; print "# Time        \ttotal_x total_y total_z\tpressure_x pressure_y pressure_z\tviscous_x viscous_y viscous_z" }
        for (i = 0; i <= n; i++) {
            t = 0.25 * i; r = t < 7.5 ? 0.5 * (1 - cos(pi * t / 7.5)) : 1;
            f = r * 1e6 * cos(w * t - 0.1);
            if (fmt == "csv") printf "%.2f,%.17g\n", t, f;
            else printf "%.2f %.9e 0 0 %.9e 0 0 0 0 0\n", t, f, f;
        }
    }' > "$1"
}

count=0
for block in "$tmp"/blocks/*; do
    [ -e "$block" ] || continue
    bname=$(basename "$block")
    dir="$tmp/run-$bname"
    mkdir "$dir"
    case $bname in
        *.text)
            ;; # a diagram or a usage synopsis: not code
        *.none)
            check "$bname: a code block without a language (\`\`\`sh, python, yaml; text when it is not code)" false ;;
        *.python)
            if [ "${FB_SANITIZED:-0}" = 1 ]; then
                echo "SKIP: $bname (a sanitizer build: its library cannot load into python; the plain build runs it)"
                continue
            fi
            count=$((count + 1))
            (cd "$dir" && PATH="$tmp/bin:$PATH" PYTHONPATH="$src/python" PYTHONDONTWRITEBYTECODE=1 FREEBOARD_LIBRARY="$lib" \
                /usr/bin/python3 "$block" > out.txt 2> err.txt)
            check "$bname runs" [ $? -eq 0 ] || sed 's/^/    /' "$dir/err.txt" | tail -5 ;;
        *.sh)
            count=$((count + 1))
            if commands "$block" | grep -qv '^\(freeboard\|ncdump\) '; then
                # An install or build block: CI runs it (.ci/run), and its freeboard command here.
                # The README marks its two: the line above the block's opening.
                doc=${bname%-*}
                at=${bname##*-}
                marker=""
                [ "$doc" = README ] && marker=$(sed -n "$((${at%.sh} - 1))p" "$src/README.md")
                if [ "$marker" = '<!-- main-command -->' ]; then
                    main=$(commands "$block" | tr '\n' ' ')
                    sed -n '/<!-- test-command -->/,/^```$/p' "$src/README.md" | sed '1,2d;$d' > "$dir/t.sh"
                    test=$(commands "$dir/t.sh" | tr '\n' ' ')
                    check "$bname: the main command builds as the test command does" [ "${main% && *}" = "${test% && *}" ]
                    last=${main##* && }
                    last=$(echo "$last" | sed 's|^\./build/apps/freeboard/freeboard |freeboard |; s/ *$//')
                    (cd "$dir" && PATH="$tmp/bin:$PATH" sh -e -c "$last" > out.txt 2> err.txt)
                    check "$bname: its last step ($last) runs" [ -s "$dir/results/bjornafjorden/summary.json" ] || sed 's/^/    /' "$dir/err.txt" | tail -5
                elif [ "$marker" = '<!-- test-command -->' ]; then
                    check "$bname: .ci/run runs the README's test command" grep -q "sed -n '/<!-- test-command -->/" "$src/.ci/run"
                else
                    commands "$block" > "$dir/cmds"
                    while IFS= read -r c; do
                        check "$bname: CI runs '$c'" grep -qF -- "$c" "$src/.ci/run"
                    done < "$dir/cmds"
                fi
                continue
            fi
            # Commands on the results of the main command (results/...) run after it.
            if ! commands "$block" | head -n 1 | grep -q '^freeboard '; then
                (cd "$dir" && "$fb" simulate > /dev/null 2>&1)
            fi
            (cd "$dir" && PATH="$tmp/bin:$PATH" sh -e "$block" > out.txt 2> err.txt)
            check "$bname runs" [ $? -eq 0 ] || sed 's/^/    /' "$dir/err.txt" | tail -5 ;;
        *.yaml)
            count=$((count + 1))
            first=$(grep -v '^ *#' "$block" | head -n 1)
            if echo "$first" | grep -q '^bridge:'; then
                # A bridge case: its modes.
                (cd "$dir" && "$fb" modes "$block" --count 2 --out m > out.txt 2> err.txt)
                check "$bname (a bridge case) runs" [ $? -eq 0 ] || sed 's/^/    /' "$dir/err.txt"
            elif echo "$first" | grep -q '^format: freeboard-coefficients'; then
                # A coefficient file: a short run on it.
                printf 'hydro:\n  viscous: cfd\n  coefficients: %s\nsimulation:\n  duration: 5\n' "$block" > "$dir/case.yml"
                (cd "$dir" && "$fb" simulate case.yml --out r > out.txt 2> err.txt)
                check "$bname (a coefficient file) is read" [ $? -eq 0 ] || sed 's/^/    /' "$dir/err.txt"
            elif grep -q '^cases:' "$block"; then
                # A harmonic case list: each force file it names made at its case's period (the
                # column it names), then the table with its coefficient file.
                cp "$block" "$dir/cases.yml"
                grep -o 'force: *\(\[[^]]*\]\|[^,}]*\)' "$block" | sed 's/^force: *//; s/[][]//g' | tr ',' '\n' |
                    sed 's/^ *//; s/ *$//' | while IFS= read -r f; do
                    line=$(grep -F "$f" "$block" | head -n 1)
                    period=$(echo "$line" | sed -n 's/.*period: *\([0-9.eE+-]*\).*/\1/p')
                    column=$(echo "$line" | sed -n 's/.*column: *\([A-Za-z0-9_]*\).*/\1/p')
                    synth_force "$dir/$f" "${period:-15}" "${column:-Fx}"
                done
                (cd "$dir" && "$fb" harmonic --table cases.yml --csv t.csv --coefficients c.yml > out.txt 2> err.txt)
                check "$bname (a harmonic case list) runs" [ $? -eq 0 ] || sed 's/^/    /' "$dir/err.txt"
                check "$bname: a row per case" [ "$(($(wc -l < "$dir/t.csv") - 1))" -eq "$(grep -c '^ *- *{name:' "$block")" ]
            elif grep -q '^axes:' "$block"; then
                # A sweep file: its base case (the default's), then the sweep as written.
                cp "$block" "$dir/sweep.yml"
                base=$(sed -n 's/^base: *\([^ #]*\).*/\1/p' "$block")
                [ -n "$base" ] && printf 'name: docs-sweep\n' > "$dir/$base"
                (cd "$dir" && "$fb" sweep sweep.yml --out s > out.txt 2> err.txt)
                check "$bname (a sweep file) runs" [ $? -eq 0 ] || sed 's/^/    /' "$dir/err.txt" | tail -5
                n=$(sed -n 's/^\([0-9]*\) cases: \1 finished.*/\1/p' "$dir/out.txt")
                check "$bname: every case finished (${n:-none})" [ -n "$n" ] && [ "$n" -gt 1 ] && [ "$(($(wc -l < "$dir/s/cases.csv") - 1))" -eq "$n" ]
            else
                check "$bname: a yaml block that no test runs (cli_docs.sh knows bridge cases, coefficient files, harmonic case lists and sweep files)" false
            fi ;;
        *)
            check "$bname: a code block in a language cli_docs.sh does not run" false ;;
    esac
done
check "some blocks were run ($count)" [ "$count" -ge 1 ]

# Item 16: the README names every command docs/cli.md describes, and the bridge, sweeps, MPI,
# the report and Python.
for c in $(grep -o '^## freeboard [a-z]*' "$src/docs/cli.md" | cut -d' ' -f3 | sort -u); do
    check "README names freeboard $c" grep -q "\`$c\`" "$src/README.md"
done
for w in bridge 'freeboard modes' sweep MPI 'HTML report' Python; do
    check "README's introduction mentions $w" sh -c "sed -n '1,/^## On a fresh/p' '$src/README.md' | tr '\n' ' ' | grep -q '$w'"
done

echo "$pass passed, $failures failed"
[ $failures -eq 0 ]
