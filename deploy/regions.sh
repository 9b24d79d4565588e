#!/usr/bin/env bash
# deploy/regions.sh: a large extract generated region by region and merged (issue 18; deploy/README.md).
#
#   deploy/regions.sh plan INPUT.osm.pbf DIR [--grid COLSxROWS] [--margin-km KM] [--batch N]
#       splits INPUT's bounds into a grid of core boxes and cuts one extract per region, its core plus
#       the margin, N regions a pass of `osmium extract` (default 4: osmium keeps about 2.2 GB of id
#       sets per region it cuts; strategy complete_ways: every way with a node in the box comes
#       whole). Writes DIR/regions.tsv (index, core, extract), DIR/osmium-extract-K.json and
#       DIR/extracts/rN.osm.pbf.
#   deploy/regions.sh region DIR INDEX
#       generates region INDEX (0-based; a Kubernetes Indexed Job's JOB_COMPLETION_INDEX, a Slurm
#       array's SLURM_ARRAY_TASK_ID, a GNU parallel argument) into DIR/maps/rINDEX.sqlite.
#   deploy/regions.sh merge DIR -o ALL.sqlite [--overwrite] [-q] [--json]
#       merges the regions' maps (lanemap merge).
#   deploy/regions.sh run INPUT.osm.pbf ALL.sqlite [--grid COLSxROWS] [--margin-km KM] [--batch N] [--jobs N] [--dir DIR] [--overwrite]
#       all three on one machine, the regions as GNU parallel jobs (xargs -P when parallel is missing).
#
# The margin must hold everything a road or junction in the core depends on: the junctions at both
# ends of every way that reaches into the core, and what those junctions' ways bring (a dual
# carriageway's other half, a slip road). The default, 5 km, is several times the longest way of a
# country's extract; merge equals the one-run map when it suffices (tests/cli/regions.sh).
# Environment: LANEMAP (default build/lanemap, else lanemap on PATH), OSMIUM (default osmium).
set -euo pipefail

die() { echo "lanemap: error: $*" >&2; exit 1; }
here=$(cd "$(dirname "$0")/.." && pwd)
LANEMAP=${LANEMAP:-$([ -x "$here/build/lanemap" ] && echo "$here/build/lanemap" || command -v lanemap || true)}
OSMIUM=${OSMIUM:-osmium}
[ -n "$LANEMAP" ] && [ -x "$LANEMAP" ] || die "lanemap not found (build it, or set LANEMAP)"

usage() { sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit "${1:-0}"; }

# plan INPUT DIR [--grid CxR] [--margin-km KM]
plan() {
    local input=$1 dir=$2; shift 2
    local grid=2x2 margin=5 batch=4
    while [ $# -gt 0 ]; do
        case $1 in
            --grid) grid=${2:?--grid needs COLSxROWS}; shift 2 ;;
            --batch) batch=${2:?--batch needs N}; shift 2 ;;
            --margin-km) margin=${2:?--margin-km needs KM}; shift 2 ;;
            *) die "plan: unknown option '$1'" ;;
        esac
    done
    [ -f "$input" ] || die "input '$input' does not exist"
    [[ $grid =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] || die "--grid '$grid' is not COLSxROWS (e.g. 4x2)"
    local cols=${BASH_REMATCH[1]} rows=${BASH_REMATCH[2]}
    awk -v m="$margin" 'BEGIN { exit !(m + 0 > 0) }' || die "--margin-km '$margin' is not a positive number"
    [[ $batch =~ ^[1-9][0-9]*$ ]] || die "--batch '$batch' is not a positive whole number"
    command -v "$OSMIUM" >/dev/null || die "osmium-tool is not installed (scripts/install-deps.sh)"
    local box
    box=$("$OSMIUM" fileinfo -g header.boxes "$input" | head -1 | tr -d '()')
    if [ -z "$box" ]; then
        # No bounds in the header: the data's own (a pass over the file).
        box=$("$OSMIUM" fileinfo -e -g data.bbox "$input" | tr -d '()')
    fi
    [[ $box =~ ^-?[0-9.]+,-?[0-9.]+,-?[0-9.]+,-?[0-9.]+$ ]] || die "cannot read the bounds of '$input' (got '$box')"
    mkdir -p "$dir/extracts" "$dir/maps"
    # Cores tile the bounds; the outer ones reach to the world's edge, so that nothing the clip keeps
    # falls outside every core. Extracts are the cores within the bounds plus the margin.
    rm -f "$dir"/osmium-extract-*.json
    awk -v box="$box" -v cols="$cols" -v rows="$rows" -v km="$margin" -v batch="$batch" -v dir="$dir" -v input="$(cd "$(dirname "$input")" && pwd)/$(basename "$input")" '
    BEGIN {
        split(box, b, ",")
        pi = atan2(0, -1)
        dlat = km / 111.32
        dlon = km / (111.32 * cos((b[2] + b[4]) / 2 * pi / 180))
        tsv = dir "/regions.tsv"
        print "index\tcore\textract\tbounds" > tsv
        n = 0
        for (r = 0; r < rows; r++) for (c = 0; c < cols; c++) {
            x0 = b[1] + (b[3] - b[1]) * c / cols; x1 = b[1] + (b[3] - b[1]) * (c + 1) / cols
            y0 = b[2] + (b[4] - b[2]) * r / rows; y1 = b[2] + (b[4] - b[2]) * (r + 1) / rows
            cx0 = c == 0 ? -180 : x0; cx1 = c == cols - 1 ? 180 : x1
            cy0 = r == 0 ? -90 : y0;  cy1 = r == rows - 1 ? 90 : y1
            ex0 = x0 - dlon; ex1 = x1 + dlon; ey0 = y0 - dlat; ey1 = y1 + dlat
            if (n % batch == 0) {
                if (n) { print "\n  ]\n}" > cfg; close(cfg) }
                cfg = sprintf("%s/osmium-extract-%d.json", dir, n / batch)
                printf "{\n  \"directory\": \"%s/extracts\",\n  \"extracts\": [\n", dir > cfg
            }
            printf "%s    {\"output\": \"r%d.osm.pbf\", \"output_format\": \"pbf\", \"bbox\": [%.7f, %.7f, %.7f, %.7f]}", (n % batch ? ",\n" : ""), n, ex0, ey0, ex1, ey1 > cfg
            printf "%d\t%.9f,%.9f,%.9f,%.9f\t%s/extracts/r%d.osm.pbf\t%s\n", n, cx0, cy0, cx1, cy1, dir, n, box > tsv
            n++
        }
        print "\n  ]\n}" > cfg
    }'
    for cfg in "$dir"/osmium-extract-*.json; do
        "$OSMIUM" extract --config "$cfg" --strategy complete_ways --overwrite --no-progress "$input" >&2
    done
    echo "$(($(wc -l <"$dir/regions.tsv") - 1)) regions in $dir/regions.tsv (bounds $box, margin $margin km)" >&2
}

# region DIR INDEX
region() {
    local dir=$1 index=$2
    [ -f "$dir/regions.tsv" ] || die "'$dir' has no regions.tsv (deploy/regions.sh plan first)"
    local line
    line=$(awk -F'\t' -v i="$index" 'NR > 1 && $1 == i' "$dir/regions.tsv")
    [ -n "$line" ] || die "region '$index' is not in $dir/regions.tsv"
    local core extract bounds
    core=$(cut -f2 <<<"$line"); extract=$(cut -f3 <<<"$line"); bounds=$(cut -f4 <<<"$line")
    # Cut to the whole input's bounds (as the one-run map is), not the extract's.
    "$LANEMAP" generate "$extract" -o "$dir/maps/r$index.sqlite" --overwrite -q --bbox "$bounds" --region "$core"
}

# merge DIR -o OUT
merge() {
    local dir=$1; shift
    [ "${1:-}" = -o ] && [ -n "${2:-}" ] || die "merge: expected DIR -o ALL.sqlite"
    local out=$2; shift 2
    local n maps=()
    n=$(($(wc -l <"$dir/regions.tsv") - 1))
    for ((i = 0; i < n; i++)); do
        [ -f "$dir/maps/r$i.sqlite" ] || die "region $i has no map ($dir/maps/r$i.sqlite): run deploy/regions.sh region $dir $i"
        maps+=("$dir/maps/r$i.sqlite")
    done
    "$LANEMAP" merge "${maps[@]}" -o "$out" "$@"
}

cmd=${1:-}; [ $# -gt 0 ] && shift
case $cmd in
    plan) [ $# -ge 2 ] || usage 1; plan "$@" ;;
    region) [ $# -eq 2 ] || usage 1; region "$@" ;;
    merge) [ $# -ge 3 ] || usage 1; merge "$@" ;;
    run)
        [ $# -ge 2 ] || usage 1
        input=$1 out=$2; shift 2
        jobs=$(nproc) dir="" popts=() mopts=(-q)
        while [ $# -gt 0 ]; do
            case $1 in
                --jobs) jobs=${2:?}; shift 2 ;;
                --dir) dir=${2:?}; shift 2 ;;
                --overwrite) mopts+=(--overwrite); shift ;;
                --grid|--margin-km|--batch) popts+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
                *) die "run: unknown option '$1'" ;;
            esac
        done
        keep=1
        if [ -z "$dir" ]; then dir=$(mktemp -d); keep=0; fi
        [ "$keep" = 1 ] || trap 'rm -rf "$dir"' EXIT
        [ ! -e "$out" ] || [[ " ${mopts[*]} " == *" --overwrite "* ]] || die "output '$out' exists (use --overwrite to replace it)"
        plan "$input" "$dir" "${popts[@]}"
        n=$(($(wc -l <"$dir/regions.tsv") - 1))
        ok=1
        if command -v parallel >/dev/null; then
            seq 0 $((n - 1)) | parallel --will-cite --halt now,fail=1 -j "$jobs" "$0" region "$dir" {} || ok=0
        else
            seq 0 $((n - 1)) | xargs -P "$jobs" -I{} "$0" region "$dir" {} || ok=0
        fi
        [ "$ok" = 1 ] || die "a region's generate failed (its error is above); nothing was merged"
        merge "$dir" -o "$out" "${mopts[@]}"
        ;;
    -h|--help|help) usage 0 ;;
    *) usage 1 ;;
esac
