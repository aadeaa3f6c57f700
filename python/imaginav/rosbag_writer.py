"""Writes an episode's record stream as a ROS 1 bag.

`imaginav-navigate --bag` and experiments with `episode: {bag: true}` start this module with
Debian's /usr/bin/python3 and stream the episode to its standard input while the episode runs;
the bag is written with the rosbag Python API (Debian's python3-rosbag). Usage:

    python3 -m imaginav.rosbag_writer --out FILE.bag [--offset 1.0]

After its imports it prints `ready` on standard output; an error is one line on standard error
and exit status 2 (bad stream) or 3 (rosbag or a message package missing).

The stream (little-endian) starts with the line `imaginav-episode-stream 1` and holds records
of one kind byte and the simulated time [s, float64], then by kind:
  1 map       int32 width, height; float64 resolution, origin x, y; int8 cells (row 0 at the
              bottom): 100 occupied, 0 free
  2 scan      float64 angle_min, angle_increment, range_min, range_max; int32 n;
              float32 ranges[n]; uint8 class codes[n] (0 none, 1 wall, 2 chair, 3 table)
  3 cycle     float64 pose x, y, theta, odometry x, y, theta, v, w, command v, w; uint8 under;
              int32 n; n x float64 (x, y, theta) of the local plan
  4 grid      uint8 topic (0 fused_map, 1 imagination); then as map
  5 plan      uint8 fallback; int32 n; n x float64 (x, y)
  6 end       uint8 collision; float64 x, y, theta; uint32 length; the end reason's name
"""
import argparse
import math
import struct
import sys

MAGIC = b"imaginav-episode-stream 1\n"


def fail(code, text):
    sys.stderr.write("imaginav rosbag writer: " + text + "\n")
    sys.exit(code)


try:
    import rosbag
    import rospy
    from geometry_msgs.msg import PoseStamped, TransformStamped, Twist
    from nav_msgs.msg import OccupancyGrid, Odometry, Path
    from sensor_msgs.msg import LaserScan
    from tf2_msgs.msg import TFMessage
    from visualization_msgs.msg import Marker
except ImportError as e:
    fail(3, "needs Debian's ROS 1 Python packages (%s); `make ros` installs them" % e)


class Stream:
    def __init__(self, f):
        self.f = f

    def read(self, n):
        b = self.f.read(n)
        if len(b) != n:
            raise EOFError
        return b

    def unpack(self, fmt):
        return struct.unpack("<" + fmt, self.read(struct.calcsize("<" + fmt)))


def quaternion(msg_q, theta):
    msg_q.z = math.sin(theta / 2.0)
    msg_q.w = math.cos(theta / 2.0)


def grid_msg(s, stamp):
    w, h = s.unpack("ii")
    res, ox, oy = s.unpack("ddd")
    if w <= 0 or h <= 0 or w * h > (1 << 26):
        fail(2, "grid of %d x %d cells" % (w, h))
    g = OccupancyGrid()
    g.header.stamp = stamp
    g.header.frame_id = "map"
    g.info.map_load_time = stamp
    g.info.resolution = res
    g.info.width = w
    g.info.height = h
    g.info.origin.position.x = ox
    g.info.origin.position.y = oy
    g.info.origin.orientation.w = 1.0
    g.data = struct.unpack("%db" % (w * h), s.read(w * h))
    return g


def transform(parent, child, stamp, x, y, theta):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x = x
    t.transform.translation.y = y
    quaternion(t.transform.rotation, theta)
    return t


def compose_inverse(truth, odom):
    """map -> odom: truth * odom^-1, so that map -> base_link is the true pose."""
    tx, ty, tt = truth
    ox, oy, ot = odom
    dt = tt - ot
    c, s = math.cos(dt), math.sin(dt)
    return tx - (c * ox - s * oy), ty - (s * ox + c * oy), dt


def marker(ns, ident, stamp, x, y, kind, radius, rgb):
    m = Marker()
    m.header.stamp = stamp
    m.header.frame_id = "map"
    m.ns = ns
    m.id = ident
    m.type = kind
    m.action = Marker.ADD
    m.pose.position.x = x
    m.pose.position.y = y
    m.pose.orientation.w = 1.0
    m.scale.x = m.scale.y = 2.0 * radius
    m.scale.z = 0.05
    m.color.r, m.color.g, m.color.b = rgb
    m.color.a = 0.8
    return m


def write(stream, bag, offset):
    s = Stream(stream)
    if s.f.read(len(MAGIC)) != MAGIC:
        fail(2, "the stream does not start with the imaginav episode header")
    under_id = 0
    while True:
        head = s.f.read(9)
        if not head:
            return
        if len(head) != 9:
            fail(2, "the stream ends inside a record")
        kind, t = struct.unpack("<Bd", head)
        stamp = rospy.Time.from_sec(t + offset)
        if kind == 1:
            g = grid_msg(s, stamp)
            latched = {"topic": "/map", "type": g._type, "md5sum": g._md5sum,
                       "message_definition": g._full_text, "latching": "1"}
            bag.write("/map", g, stamp, connection_header=latched)
        elif kind == 2:
            amin, inc, rmin, rmax = s.unpack("dddd")
            (n,) = s.unpack("i")
            msg = LaserScan()
            msg.header.stamp = stamp
            msg.header.frame_id = "base_link"
            msg.angle_min = amin
            msg.angle_max = amin + (n - 1) * inc
            msg.angle_increment = inc
            msg.range_min = rmin
            msg.range_max = rmax
            msg.ranges = s.unpack("%df" % n)
            msg.intensities = [float(c) for c in s.read(n)]
            bag.write("/scan", msg, stamp)
        elif kind == 3:
            x, y, th, ox, oy, oth, v, w, cv, cw = s.unpack("dddddddddd")
            (under,) = s.unpack("B")
            (n,) = s.unpack("i")
            local = [s.unpack("ddd") for _ in range(n)]
            mx, my, mth = compose_inverse((x, y, th), (ox, oy, oth))
            bag.write("/tf", TFMessage([transform("map", "odom", stamp, mx, my, mth),
                                        transform("odom", "base_link", stamp, ox, oy, oth)]),
                      stamp)
            odom = Odometry()
            odom.header.stamp = stamp
            odom.header.frame_id = "odom"
            odom.child_frame_id = "base_link"
            odom.pose.pose.position.x = ox
            odom.pose.pose.position.y = oy
            quaternion(odom.pose.pose.orientation, oth)
            odom.twist.twist.linear.x = v
            odom.twist.twist.angular.z = w
            bag.write("/odom", odom, stamp)
            cmd = Twist()
            cmd.linear.x = cv
            cmd.angular.z = cw
            bag.write("/cmd_vel", cmd, stamp)
            bag.write("/local_plan", path_msg(stamp, local), stamp)
            if under:
                bag.write("/under_object",
                          marker("under_object", under_id, stamp, x, y, Marker.CYLINDER, 0.1,
                                 (1.0, 0.5, 0.0)), stamp)
                under_id += 1
        elif kind == 4:
            (topic,) = s.unpack("B")
            if topic > 1:
                fail(2, "grid topic %d" % topic)
            bag.write("/fused_map" if topic == 0 else "/imagination", grid_msg(s, stamp), stamp)
        elif kind == 5:
            (_fallback,) = s.unpack("B")
            (n,) = s.unpack("i")
            bag.write("/global_plan",
                      path_msg(stamp, [s.unpack("dd") + (0.0,) for _ in range(n)]), stamp)
        elif kind == 6:
            (collision,) = s.unpack("B")
            x, y, _th = s.unpack("ddd")
            (length,) = s.unpack("I")
            s.read(length)
            if collision:
                bag.write("/collision",
                          marker("collision", 0, stamp, x, y, Marker.SPHERE, 0.25,
                                 (1.0, 0.0, 0.0)), stamp)
        else:
            fail(2, "unknown record kind %d" % kind)


def path_msg(stamp, poses):
    p = Path()
    p.header.stamp = stamp
    p.header.frame_id = "map"
    for x, y, th in poses:
        ps = PoseStamped()
        ps.header = p.header
        ps.pose.position.x = x
        ps.pose.position.y = y
        quaternion(ps.pose.orientation, th)
        p.poses.append(ps)
    return p


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="the bag to write")
    parser.add_argument("--offset", type=float, default=1.0,
                        help="added to the simulated time for the stamps [s] (ROS time 0 means "
                             "'latest' to tf)")
    args = parser.parse_args()
    sys.stdout.write("ready\n")
    sys.stdout.flush()
    try:
        with rosbag.Bag(args.out, "w") as bag:
            write(sys.stdin.buffer, bag, args.offset)
    except EOFError:
        fail(2, "the stream ends inside a record")
    except OSError as e:
        fail(2, "%s: %s" % (args.out, e.strerror or e))
    except Exception as e:  # one line for whatever the message packages raise
        fail(2, "%s: %s" % (type(e).__name__, str(e).splitlines()[0] if str(e) else ""))


if __name__ == "__main__":
    main()
