# shellcheck shell=bash
# Shared by the bench/ scripts (sourced): timing a command as a whole process.
# Needs TMP (a scratch folder the script removes) set before use.

# run_timed PREFIX CMD...: runs CMD (its output dropped; its stderr shown and the script stopped if
# it fails) and sets ${PREFIX}_s (wall seconds) and ${PREFIX}_kb (peak resident KB, /usr/bin/time).
run_timed() {
  local prefix=$1; shift
  local t0=$EPOCHREALTIME
  /usr/bin/time -f "%M" -o "$TMP/time" "$@" >/dev/null 2>"$TMP/err" || { cat "$TMP/err" >&2; exit 1; }
  local t1=$EPOCHREALTIME kb
  read -r kb <"$TMP/time"
  printf -v "${prefix}_s" '%s' "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", b - a }')"
  printf -v "${prefix}_kb" '%s' "$kb"
}

# median: of the numbers on stdin, one a line.
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
