# Helpers for lanemap's CLI tests. Each test: bash TEST.sh LANEMAP DATA_DIR SOURCE_DIR [ARGS].
# Exit 0 pass, 1 fail, 77 skip (data missing).
set -uo pipefail
LANEMAP=$(realpath -m "$1")
DATA=$(realpath -m "$2")
SRC=$(realpath -m "$3")
shift 3
WORK=$(mktemp -d /tmp/lanemap-cli.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
FAILS=0

fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
pass() { echo "ok: $*"; }
check() { # check DESCRIPTION COMMAND...
  local what=$1; shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}
skip() { echo "SKIP: $*"; exit 77; }
need_data() { [ -e "$DATA/$1" ] || skip "shared data missing: $DATA/$1"; }
sql() { sqlite3 -batch -noheader "$1" ".load mod_spatialite" "$2"; }
finish() {
  if [ "$FAILS" -gt 0 ]; then echo "$FAILS check(s) failed"; exit 1; fi
  echo "all checks passed"; exit 0
}
# expect_error DESCRIPTION COMMAND...: exit 1 and exactly one stderr line "lanemap: error: ...".
expect_error() {
  local what=$1; shift
  "$@" >"$WORK/out.txt" 2>"$WORK/err.txt"
  local rc=$?
  local lines; lines=$(wc -l <"$WORK/err.txt")
  if [ "$rc" -eq 1 ] && [ "$lines" -eq 1 ] && grep -q '^lanemap: error: ' "$WORK/err.txt"; then
    pass "$what: $(cat "$WORK/err.txt")"
  else
    fail "$what: rc=$rc, stderr: $(head -c 400 "$WORK/err.txt")"
  fi
}
