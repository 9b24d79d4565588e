# `lanemap lanes` against golden JSON files: tests/cli/golden/NAME.args holds the arguments,
# NAME.json the expected output. LANEMAP_UPDATE_GOLDEN=1 rewrites the JSON files.
source "$(dirname "$0")/lib.sh"
GOLDEN="$(dirname "$0")/golden"
for args in "$GOLDEN"/*.args; do
  name=$(basename "$args" .args)
  mapfile -t argv <"$args"
  "$LANEMAP" lanes "${argv[@]}" >"$WORK/$name.json" 2>"$WORK/$name.err"
  if [ "${LANEMAP_UPDATE_GOLDEN:-}" = 1 ]; then cp "$WORK/$name.json" "$GOLDEN/$name.json"; fi
  if diff -u "$GOLDEN/$name.json" "$WORK/$name.json" >"$WORK/$name.diff"; then
    pass "$name"
  else
    fail "$name"; cat "$WORK/$name.diff"
  fi
done
finish
