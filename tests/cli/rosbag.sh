# lanemap import-rosbag on a ROS 1 bag written in the test by Debian's python3-rosbag from the real
# KITTI drive (its imported log: frames as CompressedImage, fixes as NavSatFix, attitude and yaw rate
# as Imu, speed as TwistStamped, intrinsics as CameraInfo): the replay of the bag's log equals the
# replay of the KITTI log, column for column; raw rgb8 Images read too; bad topics are one error line.
# Skips without the KITTI drive, python3-rosbag or a lanemap built with librosbag-storage-dev.
source "$(dirname "$0")/lib.sh"
DRIVE="$DATA/kitti/2011_09_26/2011_09_26_drive_0001_sync"
need_data kitti/2011_09_26/2011_09_26_drive_0001_sync/oxts/data/0000000000.txt
need_data osm/karlsruhe-kitti-0001-2015.osm
PY=/usr/bin/python3
"$PY" -c "import rosbag, sensor_msgs.msg, geometry_msgs.msg" 2>/dev/null || skip "python3-rosbag (with python3-sensor-msgs, python3-geometry-msgs) is not installed"
cd "$WORK"
"$LANEMAP" generate "$DATA/osm/karlsruhe-kitti-0001-2015.osm" -o ka.sqlite -q || { fail "generate"; finish; }
"$LANEMAP" import-kitti "$DRIVE" -o klog -q || { fail "import-kitti"; finish; }
"$PY" "$SRC/tests/cli/kitti_log_to_bag.py" klog drive.bag --raw 2 2>bag.log
check "python3-rosbag writes the drive as a bag" test -s drive.bag
if "$LANEMAP" import-rosbag drive.bag -o probe --image-topic x --navsat-topic y --camera klog/camera.yaml 2>&1 | grep -q "built without"; then
  skip "this lanemap was built without ROS bag support"
fi
TOPICS=(--image-topic /camera/image/compressed --navsat-topic /gps/fix --imu-topic /imu/data --twist-topic /vehicle/twist --camera-info-topic /camera/camera_info)
"$LANEMAP" import-rosbag drive.bag -o blog "${TOPICS[@]}" --camera klog/camera.yaml --json >import.json
check "import-rosbag: exit 0, 108 frames, intrinsics from the camera info" python3 -c "
import json; d = json.load(open('import.json')); assert d['frames'] == 108 and d['intrinsics_from_camera_info'] and d['frames_without_fix'] == 0, d"
check "the log says what wrote it and from which topics" bash -c "grep -q import-rosbag blog/lanemap-log.json && grep -q /gps/fix blog/lanemap-log.json"
check "frame times as the KITTI log's, to the nanosecond" cmp -s blog/image_02/timestamps.txt klog/image_00/timestamps.txt
"$LANEMAP" localize ka.sqlite --log klog -o k.csv -q
"$LANEMAP" localize ka.sqlite --log blog -o b.csv -q
check "the bag's replay equals the KITTI log's, every column of every frame" python3 - k.csv b.csv <<'PY'
import csv, sys
a, b = list(csv.DictReader(open(sys.argv[1]))), list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b) == 108, (len(a), len(b))
worst = {}
for x, y in zip(a, b):
    for k in x:
        try: d = abs(float(x[k]) - float(y[k]))
        except ValueError: d = 0 if x[k] == y[k] else 1e9
        worst[k] = max(worst.get(k, 0), d)
bad = {k: v for k, v in worst.items() if v > 1e-9}
assert not bad, bad
PY
# Raw sensor_msgs/Image (rgb8): the same pixels, the same detections.
"$LANEMAP" import-rosbag drive.bag -o rawlog --image-topic /camera/image_raw --navsat-topic /gps/fix --imu-topic /imu/data --camera klog/camera.yaml -q
check "rgb8 Images: 2 frames" test "$(ls rawlog/image_02/data | wc -l)" -eq 2
"$LANEMAP" detect blog/image_02/data/0000000000.png --calib klog/camera.yaml -o d1.csv -q
"$LANEMAP" detect rawlog/image_02/data/0000000000.png --calib klog/camera.yaml -o d2.csv -q
check "  ... detected as the compressed frame is" cmp -s d1.csv d2.csv
# Without --twist-topic the speed comes from the fixes' track: within 5 % of the twist's on average.
"$LANEMAP" import-rosbag drive.bag -o notwist --image-topic /camera/image/compressed --navsat-topic /gps/fix --imu-topic /imu/data --camera klog/camera.yaml -q
check "speed from the fixes where no twist is given (within 5 % on average)" python3 - <<'PY'
import os
def speeds(d):
    return [float(open(os.path.join(d, "oxts/data", f)).read().split()[8]) for f in sorted(os.listdir(os.path.join(d, "oxts/data")))]
a, b = speeds("blog"), speeds("notwist")
err = sum(abs(x - y) for x, y in zip(a, b)) / sum(a)
assert err < 0.05, err
PY
expect_error "a topic the bag does not have" "$LANEMAP" import-rosbag drive.bag -o e1 --image-topic /nope --navsat-topic /gps/fix --camera klog/camera.yaml
expect_error "a topic of another type" "$LANEMAP" import-rosbag drive.bag -o e2 --image-topic /gps/fix --navsat-topic /gps/fix --camera klog/camera.yaml
expect_error "no --camera" "$LANEMAP" import-rosbag drive.bag -o e3 --image-topic /camera/image_raw --navsat-topic /gps/fix
printf 'not a bag' >bad.bag
expect_error "a file that is not a bag" "$LANEMAP" import-rosbag bad.bag -o e4 --image-topic /a --navsat-topic /b --camera klog/camera.yaml
check "no log left by the failed runs" bash -c "! ls -d e1 e2 e3 e4 2>/dev/null"
finish
