#!/usr/bin/env bash
# Writes the manual pages from the programs' own --help texts (so they never disagree):
# lanemap.1, lanemap-COMMAND.1 for each command, lanemap-editor.1.
#   scripts/make-man.sh LANEMAP [EDITOR] OUTDIR VERSION
set -euo pipefail
LANEMAP=$1
if [ $# -eq 4 ]; then EDITOR=$2; OUT=$3; VERSION=$4; else EDITOR=""; OUT=$2; VERSION=$3; fi
mkdir -p "$OUT"
DATE=$(date -u -d "@${SOURCE_DATE_EPOCH:-$(date +%s)}" +%Y-%m-%d)

# roff-escape a help text: backslashes, and lines that start with . or ' (roff requests).
escape() { sed -e 's/\\/\\e/g' -e "s/^\\([.']\\)/\\\\\\&\\1/"; }

page() { # page NAME SUMMARY HELP-TEXT-FILE
  local name=$1 summary=$2 help=$3 upper
  upper=$(echo "$name" | tr '[:lower:]' '[:upper:]')
  {
    echo ".TH $upper 1 \"$DATE\" \"lanemap $VERSION\" \"lanemap manual\""
    echo ".SH NAME"
    echo "$name \\- $(echo "$summary" | escape)"
    echo ".SH SYNOPSIS"
    echo ".nf"
    grep -m1 '^Usage:' "$help" | sed 's/^Usage: //' | escape
    echo ".fi"
    echo ".SH DESCRIPTION"
    echo ".nf"
    # Everything after the usage line, as the program prints it.
    awk 'f; /^Usage:/ {f=1}' "$help" | escape
    echo ".fi"
    echo ".SH EXIT STATUS"
    echo "0 on success; 1 for bad input or a failed check, with one line \\fBlanemap: error: ...\\fR on"
    echo "standard error and no half-written output; 2 for an internal error."
    echo ".SH COPYRIGHT"
    echo "Maps derived from OpenStreetMap data are \\(co OpenStreetMap contributors (ODbL)."
    echo ".SH SEE ALSO"
    echo "\\fBlanemap\\fR(1), \\fBlanemap-editor\\fR(1)"
  } >"$OUT/$name.1"
}

tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
"$LANEMAP" --help >"$tmp"
page lanemap "lane-marking maps from OpenStreetMap, and a camera localizer on them" "$tmp"
# The commands: the indented names of the overview.
for cmd in $(awk '/^  [a-z]/ {print $1}' "$tmp"); do
  "$LANEMAP" "$cmd" --help >"$tmp.cmd"
  summary=$(sed -n '3p' "$tmp.cmd")
  page "lanemap-$cmd" "${summary%.}" "$tmp.cmd"
done
rm -f "$tmp.cmd"
if [ -n "$EDITOR" ]; then
  QT_QPA_PLATFORM=offscreen "$EDITOR" --help >"$tmp"
  page lanemap-editor "hand-correct a lane map over aerial imagery" "$tmp"
fi
ls "$OUT"/*.1 | wc -l | xargs echo "lanemap: manual pages:"
