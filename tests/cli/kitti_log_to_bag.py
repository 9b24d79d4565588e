# Writes a ROS 1 bag (Debian's python3-rosbag, the real writer) from a lanemap drive log, as a logger
# on the car would have recorded it: each frame's PNG as sensor_msgs/CompressedImage, its OXTS record
# as sensor_msgs/NavSatFix (the stated accuracy as the covariance, no fix where the log has none),
# sensor_msgs/Imu (attitude as a quaternion in ENU, the body rate that turns at the record's yaw rate
# about the up axis) and geometry_msgs/TwistStamped (the forward speed), and the camera's intrinsics
# as sensor_msgs/CameraInfo, all stamped with the frame's time.
#   python3 kitti_log_to_bag.py LOGDIR OUT.bag [--raw N]   (--raw: the first N frames as rgb8 Images too)
import calendar, math, os, re, struct, sys, zlib

import rosbag, rospy
from geometry_msgs.msg import TwistStamped
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, Imu, NavSatFix, NavSatStatus

log, out = sys.argv[1], sys.argv[2]
raw = int(sys.argv[sys.argv.index("--raw") + 1]) if "--raw" in sys.argv else 0
cam = next(d for d in ("image_02", "image_00", "image_01", "image_03") if os.path.isdir(os.path.join(log, d, "data")))
frames = sorted(os.listdir(os.path.join(log, cam, "data")))
times = [l.strip() for l in open(os.path.join(log, cam, "timestamps.txt")) if l.strip()]
camera_text = open(os.path.join(log, "camera.yaml")).read()  # OpenCV's YAML: the size and camera_matrix
width = int(re.search(r"image_width:\s*(\d+)", camera_text).group(1))
height = int(re.search(r"image_height:\s*(\d+)", camera_text).group(1))
K = [float(v) for v in re.search(r"camera_matrix:.*?data:\s*\[([^\]]*)\]", camera_text, re.S).group(1).replace("\n", " ").split(",")]

def stamp(text):  # KITTI's "YYYY-MM-DD HH:MM:SS.nnnnnnnnn", UTC, to the nanosecond
    day, clock = text.split(" ")
    hms, frac = (clock.split(".") + ["0"])[:2]
    y, mo, d = map(int, day.split("-"))
    h, mi, s = map(int, hms.split(":"))
    return rospy.Time(calendar.timegm((y, mo, d, h, mi, s, 0, 0, 0)), int((frac + "000000000")[:9]))

def quaternion(roll, pitch, yaw):  # ZYX: body -> ENU
    cr, sr, cp, sp, cy, sy = math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2), math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)

def body_rate_for_up_rate(q, wu):  # the body rate whose component about the up axis is wu, none about the others
    x, y, z, w = q
    r20, r21, r22 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    return (wu * r20, wu * r21, wu * r22)  # R^T (0, 0, wu): the third row of R times wu

def png_pixels(path):  # a grey or RGB 8-bit PNG, unfiltered (for the --raw Images)
    data = open(path, "rb").read()
    pos, idat, w, h, ct = 8, b"", 0, 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR": w, h, _, ct = struct.unpack(">IIBB", body[:10])
        if kind == b"IDAT": idat += body
        pos += 12 + n
    bpp = {0: 1, 2: 3}[ct]
    stride, raw_rows, out, prev = w * bpp, zlib.decompress(idat), bytearray(), bytearray(w * bpp)
    for r in range(h):
        f, row = raw_rows[r * (stride + 1)], bytearray(raw_rows[r * (stride + 1) + 1:(r + 1) * (stride + 1)])
        for i in range(stride):
            a = row[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: row[i] = (row[i] + a) & 255
            elif f == 2: row[i] = (row[i] + b) & 255
            elif f == 3: row[i] = (row[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                row[i] = (row[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out += row; prev = row
    if bpp == 1: out = bytearray(v for g in out for v in (g, g, g))
    return w, h, bytes(out)

with rosbag.Bag(out, "w") as bag:
    for i, name in enumerate(frames):
        t = stamp(times[i])
        o = [float(v) for v in open(os.path.join(log, "oxts", "data", name[:-4] + ".txt")).read().split()]
        img = CompressedImage(format="png", data=open(os.path.join(log, cam, "data", name), "rb").read())
        img.header.stamp, img.header.frame_id, img.header.seq = t, "camera", i
        bag.write("/camera/image/compressed", img, t)
        if i < raw:
            w, h, rgb = png_pixels(os.path.join(log, cam, "data", name))
            im = Image(height=h, width=w, encoding="rgb8", is_bigendian=0, step=3 * w, data=rgb)
            im.header.stamp = t
            bag.write("/camera/image_raw", im, t)
        fix = NavSatFix(latitude=o[0], longitude=o[1], altitude=o[2])
        has_fix = not (o[26] == 0 and o[27] == 0)
        fix.status.status = NavSatStatus.STATUS_FIX if has_fix else NavSatStatus.STATUS_NO_FIX
        fix.status.service = NavSatStatus.SERVICE_GPS
        fix.position_covariance = [o[23] ** 2 / 2, 0, 0, 0, o[23] ** 2 / 2, 0, 0, 0, o[23] ** 2]
        fix.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
        fix.header.stamp, fix.header.frame_id = t, "gps"
        bag.write("/gps/fix", fix, t)
        imu = Imu()
        q = quaternion(o[3], o[4], o[5])
        imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = q
        imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z = body_rate_for_up_rate(q, o[22])
        imu.linear_acceleration.x, imu.linear_acceleration.y, imu.linear_acceleration.z = o[11], o[12], o[13]
        imu.header.stamp, imu.header.frame_id = t, "imu"
        bag.write("/imu/data", imu, t)
        tw = TwistStamped()
        tw.twist.linear.x = o[8]
        tw.header.stamp, tw.header.frame_id = t, "base_link"
        bag.write("/vehicle/twist", tw, t)
        if i == 0:
            ci = CameraInfo(width=width, height=height, distortion_model="plumb_bob")
            fx, fy, cx, cy = K[0], K[4], K[2], K[5]
            ci.K = [fx, 0, cx, 0, fy, cy, 0, 0, 1]
            ci.P = [fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0]
            ci.D = [0.0] * 5
            ci.header.stamp = t
            bag.write("/camera/camera_info", ci, t)
print(f"{len(frames)} frames written to {out}", file=sys.stderr)
