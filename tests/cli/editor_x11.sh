# lanemap-editor in a real X window (Xvfb and the openbox window manager), driven by synthetic input
# with xdotool as a user would: open a map, click a line, drag one of its nodes, mark the first
# junction of the review queue reviewed, Save As through the file dialog, quit; open the copy again
# and, from it, the first map through File > Open. Screenshots (ImageMagick's import) along the way
# are left in $LANEMAP_X11_SHOTS when that is set. Skips when Xvfb, xdotool, openbox or ImageMagick
# is missing.
source "$(dirname "$0")/lib.sh"
EDITOR=$(realpath -m "$1")
for tool in Xvfb xdotool openbox import convert; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (apt-get install xvfb xdotool openbox imagemagick)"
done
cd "$WORK"
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q

# A display of our own.
D=""
for n in $(seq 91 160); do
  [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] || { D=$n; break; }
done
[ -n "$D" ] || skip "no free X display number"
Xvfb ":$D" -screen 0 1600x1000x24 -nolisten tcp >xvfb.log 2>&1 &
XPID=$!
export DISPLAY=":$D"
EPID=""
WPID=""
trap 'kill $EPID $WPID $XPID 2>/dev/null; wait 2>/dev/null; rm -rf "$WORK"' EXIT
for _ in $(seq 50); do xdotool getdisplaygeometry >/dev/null 2>&1 && break; sleep 0.1; done
xdotool getdisplaygeometry >/dev/null 2>&1 || { cat xvfb.log; fail "Xvfb did not start"; finish; }
openbox >openbox.log 2>&1 &
WPID=$!
sleep 0.5
export QT_QPA_PLATFORM=xcb XDG_CONFIG_HOME="$WORK/config" XDG_RUNTIME_DIR="$WORK/runtime"
mkdir -m 700 -p "$XDG_RUNTIME_DIR"

shot() { # shot NAME: the whole screen as NAME.png (kept in $LANEMAP_X11_SHOTS when set)
  import -window root "$1.png"
  [ -n "${LANEMAP_X11_SHOTS:-}" ] && mkdir -p "$LANEMAP_X11_SHOTS" && cp "$1.png" "$LANEMAP_X11_SHOTS/"
  return 0
}
window_of() { # window_of TITLE-PATTERN: the id of the visible window whose title matches (15 s at most)
  local w
  for _ in $(seq 150); do
    w=$(xdotool search --onlyvisible --name "$1" 2>/dev/null | head -1)
    [ -n "$w" ] && { echo "$w"; return 0; }
    sleep 0.1
  done
  return 1
}
gone() { # gone PID: waits up to 10 s for the process to end
  for _ in $(seq 100); do kill -0 "$1" 2>/dev/null || return 0; sleep 0.1; done
  return 1
}
settle() { sleep "${1:-0.4}"; }
# The map view on screen: the bounding box of its background colour (#282C34), as X Y W H.
map_box() {
  convert "$1" -fill black +opaque '#282C34' -fill white -opaque '#282C34' -format '%@' info: |
    sed -E 's/^([0-9]+)x([0-9]+)\+([0-9]+)\+([0-9]+)$/\3 \4 \1 \2/'
}

# A node in the middle of the longest line, where the first view is centred: it lies at the view's
# centre on screen.
read -r LINE LON LAT <<<"$(sql town.sqlite "SELECT id, printf('%.9f', ST_X(ST_PointN(geom, 2))), printf('%.9f', ST_Y(ST_PointN(geom, 2))) FROM markings ORDER BY ST_NumPoints(geom) DESC, id LIMIT 1" | tr '|' ' ')"
[ -n "$LINE" ] || { fail "no marking to edit"; finish; }
"$EDITOR" town.sqlite --center "$LAT,$LON" --zoom 21 >editor.log 2>&1 &
EPID=$!
WID=$(window_of 'town.sqlite.*lanemap-editor')
check "the editor's window appears" test -n "$WID"
[ -n "$WID" ] || { cat editor.log; finish; }
xdotool windowactivate --sync "$WID" 2>/dev/null || xdotool windowfocus --sync "$WID"
settle 1
shot 1-open
read -r MX MY MW MH <<<"$(map_box 1-open.png)"
check "the map view is on screen (${MW}x${MH} at $MX,$MY)" test "${MW:-0}" -gt 400 -a "${MH:-0}" -gt 300
CX=$((MX + MW / 2))
CY=$((MY + MH / 2))
check "the credit is in the window's corner" bash -c "convert 1-open.png -crop 150x14+$((MX + MW - 155))+$((MY + MH - 19)) -format '%[fx:mean]' info: | awk '{exit !(\$1 > 0.5)}'"

# Click the line, then drag its node 40 px right in small steps (one undo step in the editor).
xdotool mousemove "$CX" "$CY" click 1
settle
xdotool mousemove "$CX" "$CY" mousedown 1
for k in 1 2 3 4 5 6 7 8; do xdotool mousemove "$((CX + 5 * k))" "$CY"; sleep 0.05; done
xdotool mouseup 1
settle
shot 2-dragged
# N shows the head of the review queue; Ctrl+R marks it reviewed.
xdotool key n
settle
xdotool key ctrl+r
settle
check "the title marks unsaved changes" bash -c "xdotool getwindowname $WID | grep -q '\\*'"
# Save As through Qt's file dialog: type the path, Enter.
xdotool key ctrl+shift+s
DLG=$(window_of 'Save the map as')
check "Save As opens a file dialog" test -n "$DLG"
settle
xdotool type --delay 10 "$WORK/copy.sqlite"
xdotool key Return
for _ in $(seq 50); do [ -s copy.sqlite ] && break; sleep 0.1; done
settle
shot 3-saved-as
check "Save As wrote the copy" test -s copy.sqlite
check "the window now edits the copy, saved" bash -c "xdotool getwindowname $WID | grep -q 'copy.sqlite' && ! xdotool getwindowname $WID | grep -q '\\*'"
xdotool key ctrl+q
check "Quit closes the editor (nothing unsaved)" gone "$EPID"

# What the session did, read back from the files.
MOVED=$(sql copy.sqlite "SELECT printf('%.3f %.3f', (ST_X(ST_PointN(geom, 2)) - $LON) * 111320 * cos(radians($LAT)), (ST_Y(ST_PointN(geom, 2)) - $LAT) * 110574) FROM markings WHERE id = $LINE")
check "the dragged node moved about 40 px (2.0 m at zoom 21) east: $MOVED m" bash -c "echo $MOVED | awk '{exit !(\$1 > 1.6 && \$1 < 2.5 && \$2 > -0.3 && \$2 < 0.3)}'"
check "the copy records one modify and one review" test "$(sql copy.sqlite "SELECT group_concat(action, ',') FROM (SELECT action FROM edits ORDER BY action)")" = "modify,review"
check "one junction more is reviewed in the copy" test "$(sql copy.sqlite "SELECT count(*) FROM junctions WHERE review_status = 'reviewed'")" -eq "$(($(sql town.sqlite "SELECT count(*) FROM junctions WHERE review_status = 'reviewed'") + 1))"
check "the first map is as it was" test "$(sql town.sqlite "SELECT count(*) FROM edits") $(sql town.sqlite "SELECT printf('%.9f', ST_X(ST_PointN(geom, 2))) FROM markings WHERE id = $LINE")" = "0 $LON"
check "no journal or temporary left" bash -c "! ls -a | grep -qE '\\.journal\\.json|\\.tmp-'"

# Open the copy again, then the first map from the File menu's Open (a dialog, a path, Enter).
"$EDITOR" copy.sqlite >editor2.log 2>&1 &
EPID=$!
WID=$(window_of 'copy.sqlite.*lanemap-editor')
check "the copy opens" test -n "$WID"
if [ -n "$WID" ]; then
  xdotool windowactivate --sync "$WID" 2>/dev/null || xdotool windowfocus --sync "$WID"
  settle 1
  shot 4-reopened
  xdotool key ctrl+o
  DLG=$(window_of 'Open a lane map')
  check "Open shows a file dialog" test -n "$DLG"
  settle
  xdotool type --delay 10 "$WORK/town.sqlite"
  xdotool key Return
  WID2=$(window_of 'town.sqlite.*lanemap-editor')
  check "File > Open shows the first map in the window" test -n "$WID2"
  [ -n "$WID2" ] || for w in $(xdotool search --onlyvisible --name "."); do echo "  window $w: $(xdotool getwindowname $w)"; done
  settle 1
  shot 5-opened
  check "the copy's window went" bash -c "! xdotool search --onlyvisible --name 'copy.sqlite.*lanemap-editor' >/dev/null 2>&1"
  [ -n "$WID2" ] && xdotool windowactivate --sync "$WID2" 2>/dev/null
  xdotool key ctrl+q
  check "Quit ends the editor" gone "$EPID"
fi
finish
