# lanemap detect and lanemap calibrate --ground on real frames: outputs, formats, bad input.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
T="$DATA/camera/tusimple"
U="$DATA/camera/udacity"
need_data camera/tusimple/0000_image.png
need_data camera/udacity/camera_cal

# Image plane (no calibration): u,v filled, x,y empty.
"$LANEMAP" detect "$T/0000_image.png" -o pts.csv --overlay ov.png --mask mask.png -q
check "image plane: exit 0" test $? -eq 0
check "image plane: CSV header" test "$(head -1 pts.csv)" = "u,v,x,y,angle,strength"
check "image plane: more than 300 points" test "$(($(wc -l <pts.csv) - 1))" -gt 300
check "image plane: x,y empty" awk -F, 'NR > 1 && ($3 != "" || $4 != "") { exit 1 }' pts.csv
check "image plane: points inside the image" awk -F, 'NR > 1 && ($1 < 0 || $1 > 1279 || $2 < 0 || $2 > 719) { exit 1 }' pts.csv
check "overlay is a PNG" test "$(head -c 4 ov.png | tail -c 3)" = "PNG"
check "mask is a PNG" test "$(head -c 4 mask.png | tail -c 3)" = "PNG"
expect_error "existing output without --overwrite" "$LANEMAP" detect "$T/0000_image.png" -o pts.csv

# Calibrated: intrinsics from the chessboards, extrinsics from a straight-road frame, then metres.
"$LANEMAP" calibrate --chessboard 9x6 --square 0.025 "$U/camera_cal" -o cam.yaml -q
"$LANEMAP" calibrate --ground "$U/test_images/straight_lines1.jpg" --lane-width 3.7 --calib cam.yaml -o ground.yaml --json >ground.json
check "calibrate --ground: exit 0" test $? -eq 0
check "calibrate --ground: camera height 0.9-2 m" python3 -c "import json,sys; h=json.load(open('ground.json'))['camera_height_m']; sys.exit(0 if 0.9 < h < 2.0 else 1)"
"$LANEMAP" detect "$U/test_images/straight_lines2.jpg" --calib ground.yaml -o bev.csv -q
check "bird's-eye: x ahead 5-35 m" awk -F, 'NR > 1 && ($3 < 4.9 || $3 > 35.1) { exit 1 }' bev.csv
# Most points lie on the ego lane's two lines, about 1.85 m each side.
check "bird's-eye: lane lines at +-1.6..2.1 m" python3 - bev.csv <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
near = [r for r in rows if 1.6 < abs(float(r["y"])) < 2.1]
left = sum(1 for r in near if float(r["y"]) > 0); right = len(near) - left
print(len(rows), "points,", left, "on the left line,", right, "on the right")
sys.exit(0 if left > 100 and right > 50 else 1)
PY

# Several images and a directory: -o names a directory with one CSV per image.
mkdir -p frames && cp "$T/0000_image.png" "$T/0001_image.png" frames/
"$LANEMAP" detect frames -o outdir --overlay ovdir -q
check "directory: one CSV per image" test -s outdir/0000_image.csv -a -s outdir/0001_image.csv
check "directory: overlays" test -s ovdir/0000_image.png -a -s ovdir/0001_image.png

# --device: cpu always works; cuda works with a GPU and is otherwise a one-line error.
"$LANEMAP" detect "$T/0000_image.png" --device cpu -o cpu.csv -q
check "--device cpu: same points as auto without a GPU or with one" test "$(wc -l <cpu.csv)" -eq "$(wc -l <pts.csv)"
mkdir -p out
if "$LANEMAP" detect "$T/0000_image.png" --device cuda -o gpu.csv -q 2>gpu.err; then
  check "--device cuda: same points as the CPU" cmp -s cpu.csv gpu.csv
else
  expect_error "--device cuda without a GPU" "$LANEMAP" detect "$T/0000_image.png" --device cuda -o out/p.csv
fi
expect_error "--device bogus" "$LANEMAP" detect "$T/0000_image.png" --device tpu -o out/p.csv

# Bad input: one line, exit 1, nothing written.
expect_error "missing image" "$LANEMAP" detect "$WORK/none.png" -o out/p.csv
echo "not an image" >fake.png
expect_error "text file named .png" "$LANEMAP" detect fake.png -o out/p.csv
echo "garbage: [" >bad.yaml
expect_error "bad camera file" "$LANEMAP" detect "$T/0000_image.png" --calib bad.yaml -o out/p.csv
expect_error "missing camera file" "$LANEMAP" detect "$T/0000_image.png" --calib none.yaml -o out/p.csv
expect_error "bad --range" "$LANEMAP" detect "$T/0000_image.png" --range 30,5 -o out/p.csv
expect_error "no -o" "$LANEMAP" detect "$T/0000_image.png"
expect_error "ground: no lane lines in a chessboard photo" "$LANEMAP" calibrate --ground "$U/camera_cal/calibration2.jpg" --lane-width 3.7 --calib cam.yaml -o out/g.yaml
expect_error "ground: bad lane width" "$LANEMAP" calibrate --ground "$U/test_images/straight_lines1.jpg" --lane-width -1 --calib cam.yaml -o out/g.yaml
check "bad input: nothing written" test -z "$(ls -A out)"
finish
