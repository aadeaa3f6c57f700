"""The ROS programs against a real master (Debian's rosmaster), not mocks.

Usage: /usr/bin/python3 tests/ros/ros_test.py BIN_DIR [TEST ...]
Tests: bag, sim, bad_params, replay, latency (all by default, each in a process of its own). Each starts its own master on a free
port with its own ROS_MASTER_URI and stops everything it started, by pid. Exit status 0 when all
pass; the latency table is printed (and written to $IMAGINAV_ROS_LATENCY when set).
"""
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

import rosbag

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bin")
MAP = os.path.join(ROOT, "maps", "test", "scenario8.yaml")


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Master:
    """rosmaster --core on a free port; the environment for its clients."""

    def __init__(self):
        self.port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % self.port,
                        ROS_HOME=tempfile.mkdtemp(prefix="imaginav_roshome_"))
        self.procs = []
        self.master = subprocess.Popen(["rosmaster", "--core", "-p", str(self.port)],
                                       env=self.env, stdout=subprocess.DEVNULL,
                                       stderr=subprocess.DEVNULL)
        for _ in range(100):
            try:
                socket.create_connection(("127.0.0.1", self.port), 0.1).close()
                return
            except OSError:
                time.sleep(0.1)
        raise RuntimeError("rosmaster did not start")

    def start(self, args, **kw):
        log = tempfile.TemporaryFile("w+")  # not a pipe: a chatty node never blocks on it
        p = subprocess.Popen(args, env=self.env, stdout=log, stderr=subprocess.STDOUT, text=True,
                             **kw)
        p.log = log
        self.procs.append(p)
        return p

    def run(self, args, timeout=60):
        return subprocess.run(args, env=self.env, capture_output=True, text=True,
                              timeout=timeout)

    def stop(self):
        for p in self.procs + [self.master]:
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        for p in self.procs + [self.master]:
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        shutil.rmtree(self.env["ROS_HOME"], ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()


def navigate(tmp, agent="unet60ext", path="p2", extra=()):
    out = os.path.join(tmp, "episode_" + agent)
    bag = os.path.join(tmp, agent + ".bag")
    r = subprocess.run([os.path.join(BIN, "imaginav-navigate"), "--map", MAP, "--path", path,
                        "--agent", agent, "--out", out, "--bag", bag] + list(extra),
                       capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, "imaginav-navigate --bag failed: " + r.stderr)
    return out, bag


def csv_rows(path):
    with open(path) as f:
        lines = [l.rstrip("\n").split(",") for l in f if l.strip()]
    return [dict(zip(lines[0], l)) for l in lines[1:]]


def test_bag(tmp):
    """A quick episode's bag holds every topic, with counts matching its cycles and scans."""
    out, bag = navigate(tmp)
    episode = csv_rows(os.path.join(out, "episode.csv"))[0]
    samples = len(csv_rows(os.path.join(out, "trajectory.csv")))
    # A goal reached or stuck adds a last sample after the last cycle.
    cycles = samples - (1 if episode["reason"] in ("goal_reached", "stuck") else 0)
    scans = (cycles + 1) // 2  # 5 Hz scans, 10 Hz control
    imaginations = (scans + 1) // 2  # 2.5 Hz imagination
    with rosbag.Bag(bag) as b:
        info = b.get_type_and_topic_info().topics
        counts = {t: info[t].message_count for t in info}
        types = {t: info[t].msg_type for t in info}
        stamps = [m.header.stamp.to_sec() for _, m, _ in b.read_messages(topics=["/scan"])]
    expected = {"/scan": scans, "/odom": cycles, "/tf": cycles, "/cmd_vel": cycles,
                "/local_plan": cycles, "/map": 1, "/imagination": imaginations}
    for topic, n in expected.items():
        check(counts.get(topic) == n, "%s: %s messages, expected %d" % (topic, counts.get(topic), n))
    check(1 <= counts.get("/global_plan", 0) <= int(episode["replans"]), "global_plan count")
    check(counts.get("/fused_map", 0) >= 1, "no fused_map")
    check(types["/scan"] == "sensor_msgs/LaserScan" and types["/map"] == "nav_msgs/OccupancyGrid"
          and types["/global_plan"] == "nav_msgs/Path" and types["/tf"] == "tf2_msgs/TFMessage",
          "message types %s" % types)
    check(abs(stamps[1] - stamps[0] - 0.2) < 1e-6, "scans are not 0.2 s apart in simulated time")
    # rosbag info reads it, as a user would.
    r = subprocess.run(["rosbag", "info", "--yaml", bag], capture_output=True, text=True)
    check(r.returncode == 0 and "/imagination" in r.stdout, "rosbag info: " + r.stderr)
    # The robot drove under a table with `none`: under_object markers.
    _, none_bag = navigate(tmp, agent="none")
    with rosbag.Bag(none_bag) as b:
        under = b.get_message_count(topic_filters=["/under_object"])
    check(under > 0, "none drives under the table on scenario8 p2, yet no /under_object marker")
    print("bag: %d cycles, %d scans, %d imaginations, topics %s" % (cycles, scans, imaginations,
                                                                   sorted(counts)))


def test_bad_params(tmp):
    """A bad ~model or ~postprocess, or an unknown private parameter (a typo): one line,
    non-zero exit, no output topic."""
    with Master() as m:
        for i, params in enumerate([["_model:=no_such_model"], ["_postprocess:=fancy"],
                                    ["_rate:=-1"], ["_model:=5"], ["_modle:=unet60"]]):
            r = m.run([os.path.join(BIN, "imaginav-ros-imagination"), "__ns:=/bad%d" % i]
                      + params, timeout=60)
            lines = [l for l in (r.stdout + r.stderr).splitlines() if l.strip()]
            check(r.returncode == 2, "%s: exit status %d" % (params, r.returncode))
            check(len(lines) == 1 and "FATAL" in lines[0] and "~" + params[0][1:].split(":=")[0]
                  in lines[0], "%s: expected one FATAL line naming the parameter, got %s"
                  % (params, lines))
            topics = m.run(["rostopic", "list"]).stdout
            check("/bad%d/imagination" % i not in topics, "%s: the topic was advertised" % params)
            print("bad_params: %s -> %s" % (params[0], lines[0].split("imaginav-ros-imagination: ")[-1]))
        # The simulation's parameters come from the same declarations: a choice, a range, a type.
        for i, param in enumerate(["_drive:=fly", "_speed:=0", "_seed:=-1", "_path:=3"]):
            r = m.run([os.path.join(BIN, "imaginav-ros-sim"), MAP, "__ns:=/badsim%d" % i, param],
                      timeout=60)
            lines = [l for l in (r.stdout + r.stderr).splitlines() if l.strip()]
            name = "~" + param[1:].split(":=")[0]
            check(r.returncode == 2, "%s: exit status %d" % (param, r.returncode))
            check(len(lines) == 1 and "FATAL" in lines[0] and name in lines[0],
                  "%s: expected one FATAL line naming %s, got %s" % (param, name, lines))
            print("bad_params: %s -> %s" % (param, lines[0].split("imaginav-ros-sim: ")[-1]))


def yaw(q):
    """tf2::getYaw's formula."""
    return math.atan2(2.0 * (q.x * q.y + q.w * q.z), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z)


def scan_yaml(msg):
    def num(v):
        return "inf" if v == math.inf else "-inf" if v == -math.inf else "nan" if v != v else repr(v)
    return ("angle_min: %r\nangle_increment: %r\nrange_min: %r\nrange_max: %r\nranges: [%s]\n"
            "intensities: [%s]\n" % (msg.angle_min, msg.angle_increment, msg.range_min,
                                     msg.range_max, ", ".join(num(r) for r in msg.ranges),
                                     ", ".join(num(c) for c in msg.intensities)))


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(maxsplit=4)
    w, h = int(parts[1]), int(parts[2])
    return w, h, data[len(data) - w * h:]


def test_replay(tmp):
    """A bag played into the node: grids at the episode's imagination rate, each equal to what
    imaginav-imagine gives for the same scan and pose, cell for cell."""
    _, bag = navigate(tmp)
    import rospy
    from nav_msgs.msg import OccupancyGrid
    with Master() as m:
        os.environ["ROS_MASTER_URI"] = m.env["ROS_MASTER_URI"]
        node = m.start([os.path.join(BIN, "imaginav-ros-imagination"), "_model:=unet60ext",
                        "_rate:=2.5", "_postprocess:=calibrated"])
        rospy.init_node("imaginav_replay_test", anonymous=True, disable_signals=True)
        got = []
        rospy.Subscriber("/imagination", OccupancyGrid, got.append, queue_size=100)
        for _ in range(100):  # the node is up when its topic is
            if "/imagination" in m.run(["rostopic", "list"]).stdout:
                break
            time.sleep(0.1)
        time.sleep(1.0)
        node.log.seek(0)
        ready = [l for l in node.log.read().splitlines() if "ready:" in l]
        check(len(ready) == 1 and "unet60ext" in ready[0] and "/scan" in ready[0],
              "the node said no ready line: %s" % ready)
        node.log.seek(0, 2)
        r = m.run(["rosbag", "play", "-q", "-r", "4", bag, "--topics", "/scan", "/tf"], 300)
        check(r.returncode == 0, "rosbag play: " + r.stderr)
        time.sleep(2.0)
        if node.poll() is not None:
            node.log.seek(0)
            raise AssertionError("the node stopped: " + node.log.read())
    with rosbag.Bag(bag) as b:
        scans = {msg.header.stamp: msg for _, msg, _ in b.read_messages(topics=["/scan"])}
        tfs = {}
        for _, msg, _ in b.read_messages(topics=["/tf"]):
            for t in msg.transforms:
                tfs[(t.header.stamp, t.child_frame_id)] = t.transform
        recorded = b.get_message_count(topic_filters=["/imagination"])
    stamps = [g.header.stamp.to_sec() for g in got]
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    check(len(got) >= recorded - 1, "%d grids for the %d the episode imagined" % (len(got), recorded))
    check(all(abs(g - 0.4) < 1e-3 for g in gaps), "grids not 0.4 s apart: %s" % gaps[:10])
    # Cell for cell against imaginav-imagine, on every 25th grid.
    compared = 0
    for g in got[::25]:
        scan = scans[g.header.stamp]
        odom = tfs[(g.header.stamp, "base_link")]
        mo = tfs[(g.header.stamp, "odom")]
        check(abs(mo.translation.x) + abs(mo.translation.y) + abs(mo.rotation.z) == 0,
              "map -> odom is not the identity without drift")
        pose = "%r,%r,%r" % (odom.translation.x, odom.translation.y, yaw(odom.rotation))
        scan_file = os.path.join(tmp, "scan.yaml")
        with open(scan_file, "w") as f:
            f.write(scan_yaml(scan))
        out = os.path.join(tmp, "imagine")
        r = subprocess.run([os.path.join(BIN, "imaginav-imagine"), "--model",
                            os.path.join(ROOT, "models", "unet60ext.pt"),
                            "--map", MAP, "--pose", pose, "--scan", scan_file, "--out", out,
                            "--precision", "fp32"],  # the node's default; auto is bf16 on some CPUs
                           capture_output=True, text=True, timeout=120)
        check(r.returncode == 0, "imaginav-imagine: " + r.stderr)
        w, h, cells = read_pgm(os.path.join(out, "result.pgm"))
        check((w, h) == (g.info.width, g.info.height), "window sizes differ")
        # The PGM's row 0 is the top of the grid; the message's row 0 its bottom.
        diff = 0
        for iy in range(h):
            for ix in range(w):
                mine = g.data[iy * w + ix] == 100
                theirs = cells[(h - 1 - iy) * w + ix] == 255
                diff += mine != theirs
        check(diff == 0, "stamp %s: %d cells differ from imaginav-imagine" % (g.header.stamp, diff))
        compared += 1
    print("replay: %d grids (the episode imagined %d), %d compared with imaginav-imagine, 0 cells "
          "differ" % (len(got), recorded, compared))


def test_latency(tmp):
    """Scans published at 10 Hz (60 x 60 models) and 5 Hz (100 x 100): the stamp-to-arrival
    latency of each grid, reported (no timing assertion: it depends on the machine)."""
    _, bag = navigate(tmp)
    import rospy
    from nav_msgs.msg import OccupancyGrid
    from sensor_msgs.msg import LaserScan
    from tf2_msgs.msg import TFMessage
    with rosbag.Bag(bag) as b:
        scans = [(msg.header.stamp, msg) for _, msg, _ in b.read_messages(topics=["/scan"])]
        tf_at = {}
        for _, msg, _ in b.read_messages(topics=["/tf"]):
            tf_at[msg.transforms[0].header.stamp] = msg
    rows = []
    with Master() as m:
        os.environ["ROS_MASTER_URI"] = m.env["ROS_MASTER_URI"]
        rospy.init_node("imaginav_latency_test", anonymous=True, disable_signals=True)
        scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=10)
        tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        for model, hz in (("unet60ext", 10.0), ("wide60ext", 10.0), ("mem100ext", 5.0)):
            ns = "/" + model
            node = m.start([os.path.join(BIN, "imaginav-ros-imagination"), "_model:=" + model,
                            "scan:=/scan", "imagination:=%s/imagination" % ns, "__name:=" + model])
            arrivals = []
            sub = rospy.Subscriber(ns + "/imagination", OccupancyGrid,
                                   lambda g: arrivals.append((rospy.get_rostime() - g.header.stamp).to_sec()),
                                   queue_size=100)
            for _ in range(200):
                if sub.get_num_connections() > 0 and scan_pub.get_num_connections() > 0:
                    break
                time.sleep(0.05)
            time.sleep(0.5)
            rate = rospy.Rate(hz)
            sent = 0
            for stamp, msg in scans[:40]:
                now = rospy.get_rostime()
                tf = tf_at[stamp]
                for t in tf.transforms:
                    t.header.stamp = now
                tf_pub.publish(tf)
                msg.header.stamp = now
                scan_pub.publish(msg)
                sent += 1
                rate.sleep()
            time.sleep(1.0)
            sub.unregister()
            node.send_signal(signal.SIGINT)
            node.wait(10)
            lat = sorted(arrivals[3:])  # the first grids include the model's first run
            check(len(lat) > 0, "%s: no grid arrived" % model)
            rows.append((model, hz, sent, len(arrivals), 1000 * lat[len(lat) // 2],
                         1000 * lat[min(len(lat) - 1, int(0.95 * len(lat)))], 1000 * lat[-1],
                         1000.0 / hz))
    table = ["| model | scan rate [Hz] | scans | grids | median [ms] | p95 [ms] | max [ms] | "
             "period [ms] |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        table.append("| %s | %g | %d | %d | %.1f | %.1f | %.1f | %.0f |" % r)
    print("latency (scan stamp to grid arrival):\n" + "\n".join(table))
    if os.environ.get("IMAGINAV_ROS_LATENCY"):
        with open(os.environ["IMAGINAV_ROS_LATENCY"], "w") as f:
            f.write("\n".join(table) + "\n")


def test_sim(tmp):
    """imaginav-ros-sim: driven by cmd_vel the robot moves and scans at 5 Hz; along a path the
    episode ends at its goal; a bad parameter is one line and exit status 2."""
    import rospy
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import LaserScan
    sim = os.path.join(BIN, "imaginav-ros-sim")
    with Master() as m:
        os.environ["ROS_MASTER_URI"] = m.env["ROS_MASTER_URI"]
        r = m.run([sim, MAP, "_drive:=fly"])
        lines = [l for l in (r.stdout + r.stderr).splitlines() if l.strip()]
        check(r.returncode == 2 and len(lines) == 1 and "~drive" in lines[0],
              "a bad ~drive: status %d, %s" % (r.returncode, lines))
        node = m.start([sim, MAP, "_drive:=cmd_vel", "_path:=p2"])
        rospy.init_node("imaginav_sim_test", anonymous=True, disable_signals=True)
        odom, scans = [], []
        rospy.Subscriber("/odom", Odometry, odom.append, queue_size=200)
        rospy.Subscriber("/scan", LaserScan, scans.append, queue_size=200)
        cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=5)
        for _ in range(100):
            if odom and cmd.get_num_connections() > 0:
                break
            time.sleep(0.1)
        check(odom, "no odometry from imaginav-ros-sim")
        y0 = odom[-1].pose.pose.position.y
        twist = Twist()
        twist.linear.x = 0.2
        start = time.time()
        scans.clear()
        while time.time() - start < 3.0:
            cmd.publish(twist)
            time.sleep(0.1)
        moved = math.hypot(odom[-1].pose.pose.position.x - odom[0].pose.pose.position.x,
                           odom[-1].pose.pose.position.y - y0)
        check(moved > 0.2, "the robot moved %.2f m in 3 s at 0.2 m/s" % moved)
        check(12 <= len(scans) <= 18, "%d scans in 3 s, expected about 15 (5 Hz)" % len(scans))
        codes = set(c for s in scans for c in s.intensities)
        check(codes <= {0.0, 1.0, 2.0, 3.0} and max(codes) > 0, "class codes %s" % codes)
        node.send_signal(signal.SIGINT)
        node.wait(10)
        path = m.start([sim, MAP, "_drive:=path", "_path:=p4", "_speed:=8"])
        path.wait(120)
        path.log.seek(0)
        log = path.log.read()
        check(path.returncode == 0 and "goal_reached" in log, "along p4: " + log[-300:])
    print("sim: moved %.2f m on cmd_vel, %d scans in 3 s; p4 driven to its goal" % (moved, len(scans)))


def test_preset(tmp):
    """The recommended agent by its preset name: the imagination node says it is ready with it,
    the simulator drives it to the goal; a preset that runs the oracle is refused in one line."""
    with Master() as m:
        os.environ["ROS_MASTER_URI"] = m.env["ROS_MASTER_URI"]
        node = m.start([os.path.join(BIN, "imaginav-ros-imagination"), "_model:=wide60ext-eroded"])
        ready = []
        for _ in range(200):
            node.log.seek(0)
            ready = [l for l in node.log.read().splitlines() if "ready:" in l]
            if ready or node.poll() is not None:
                break
            time.sleep(0.1)
        check(len(ready) == 1 and "wide60ext-eroded" in ready[0],
              "no ready line naming the preset: %s" % ready)
        node.send_signal(signal.SIGINT)
        node.wait(10)
        models = os.path.join(tmp, "models")
        os.makedirs(models)
        os.makedirs(os.path.join(tmp, "agents"))
        with open(os.path.join(tmp, "agents", "seer.yaml"), "w") as f:
            f.write("agent: oracle\n")
        r = m.run([os.path.join(BIN, "imaginav-ros-imagination"), "_model:=seer",
                   "_models_dir:=" + models], timeout=60)
        lines = [l for l in (r.stdout + r.stderr).splitlines() if l.strip()]
        check(r.returncode == 2 and len(lines) == 1 and "needs the true map" in lines[0],
              "a preset of the oracle: status %d, %s" % (r.returncode, lines))
        sim = m.start([os.path.join(BIN, "imaginav-ros-sim"), MAP, "_drive:=path", "_path:=p4",
                       "_speed:=8", "_agent:=wide60ext-eroded"])
        sim.wait(240)
        sim.log.seek(0)
        log = sim.log.read()
        check(sim.returncode == 0 and "goal_reached" in log and "wide60ext-eroded" in log,
              "along p4 with the preset: " + log[-300:])
    print("preset: the imagination node ready with wide60ext-eroded, a preset of the oracle "
          "refused, p4 driven to its goal by the preset")


TESTS = {"bag": test_bag, "sim": test_sim, "bad_params": test_bad_params, "replay": test_replay,
         "latency": test_latency, "preset": test_preset}


def main():
    names = sys.argv[2:]
    if len(names) != 1:  # each test in a process of its own (rospy initialises once per process)
        failed = [n for n in (names or TESTS)
                  if subprocess.run([sys.executable, os.path.abspath(__file__), BIN, n]).returncode]
        total = len(names or TESTS)
        print("ros_test: %d of %d passed%s" % (total - len(failed), total,
                                               "; failed: " + ", ".join(failed) if failed else ""))
        sys.exit(1 if failed else 0)
    failed = 0
    for name in names:
        tmp = tempfile.mkdtemp(prefix="imaginav_ros_test_")
        try:
            TESTS[name](tmp)
            print("PASS %s" % name)
        except Exception as e:  # report every test, then fail
            print("FAIL %s: %s" % (name, e))
            failed += 1
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
