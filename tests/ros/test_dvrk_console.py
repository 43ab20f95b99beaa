"""sarpd_console against what a dVRK 2.x publishes (issue 30, "Ready for a real dVRK"), one check
per fix, with this script at the surgeon console (the masters and the pedals) and sarpd_sim as the
robot side, no relays:

  1. operator presence: without /console/operator_present the arms hold, whatever the masters do;
  2. the frame of servo_cp: PSM1 has a non-identity base frame; the console's servo_cp is in it,
     where measured_cp is (not in the kinematic base, 10 cm and 30 degrees away);
  3. the clutch: 1 holds, and 2 (a click, a quick tap) leaves it released, not stuck down;
  4. the operating state: PSM2 is DISABLED: nothing is sent to it, and /sarpd/status says so.

Then with this script as the robot side too (a still image, the joints): 5. joint names: dVRK 2.2's
outer_* names in a shuffled order give the console the same joints as 2.3's names in order (the
first servo_cp, engaged at the measured pose, is the same); and a dvrk_camera_registration JSON is
the console's hand-eye. 6. hand-eye captures: sarpd_capture saves a capture set, one capture per
press (1) or click (2) of the camera pedal, none for a release.
"""

import json
import math
import os
import sys
import threading
import time

import harness

SIZE = ["_image_width:=360", "_image_height:=288"]
BASE = [0.1, -0.05, 0.02, 0.0, 0.0, math.sin(math.pi / 12), math.cos(math.pi / 12)]  # 30 deg z
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "camera")


class Console:
    """The surgeon console: both masters at a pose, their grippers, the clutch and the operator
    pedal, published at 50 Hz from a thread."""

    def __init__(self, rospy):
        from geometry_msgs.msg import PoseStamped
        from sensor_msgs.msg import JointState, Joy
        self.rospy = rospy
        self.PoseStamped, self.JointState, self.Joy = PoseStamped, JointState, Joy
        self.pubs = {m: rospy.Publisher(f"/{m}/measured_cp", PoseStamped, queue_size=10)
                     for m in ("MTMR", "MTML")}
        self.grippers = {m: rospy.Publisher(f"/{m}/gripper/measured_js", JointState,
                                            queue_size=10) for m in ("MTMR", "MTML")}
        self.clutch = rospy.Publisher("/console/clutch", Joy, queue_size=10)
        self.present = rospy.Publisher("/console/operator_present", Joy, queue_size=10)
        self.x = 0.0
        self.clutch_button = 0
        self.present_button = None  # None: not published at all
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stop:
            now = self.rospy.Time.now()
            for m in ("MTMR", "MTML"):
                p = self.PoseStamped()
                p.header.stamp = now
                p.pose.position.x, p.pose.position.y, p.pose.position.z = self.x, 0.0, 0.3
                p.pose.orientation.w = 1.0
                self.pubs[m].publish(p)
                g = self.JointState()
                g.header.stamp = now
                g.position = [0.3]
                self.grippers[m].publish(g)
            j = self.Joy()
            j.header.stamp = now
            j.buttons = [self.clutch_button]
            self.clutch.publish(j)
            if self.present_button is not None:
                j.buttons = [self.present_button]
                self.present.publish(j)
            time.sleep(0.02)

    def move(self, dx, seconds=1.0):
        steps = 25
        for _ in range(steps):
            self.x += dx / steps
            time.sleep(seconds / steps)


def positions(recorder, t0, t1=None):
    t1 = t1 if t1 is not None else time.monotonic()
    return [p for t, _, p in recorder.snapshot() if t0 <= t <= t1]


def spread(ps):
    return max((math.dist(a, ps[0]) for a in ps), default=0.0)


def point(msg):
    p = msg.pose.position
    return (p.x, p.y, p.z)


def stage_sim(stack, rospy, failures):
    from geometry_msgs.msg import PoseStamped
    from std_msgs.msg import String
    stack.node("sarpd_sim", "sarpd_sim", "_delay_s:=0.0", "_publish_masters:=false",
               "_base_frame_PSM1:=" + json.dumps(BASE), "_disabled_arms:=[PSM2]", *SIZE)
    stack.node("sarpd_console", "sarpd_console", "_scenario:=peg-transfer", "_delay_s:=0.0",
               "_tracker:=off", *SIZE)
    servo1 = harness.Recorder("/PSM1/servo_cp", PoseStamped, keep=point)
    servo2 = harness.Recorder("/PSM2/servo_cp", PoseStamped, keep=point)
    measured1 = harness.Recorder("/PSM1/measured_cp", PoseStamped, keep=point)
    status = harness.Recorder("/sarpd/status", String, keep=lambda m: m.data)
    console = Console(rospy)
    log = stack.wait_for_log("sarpd_console", ["PSM1: follows its master"], 60)
    harness.check("PSM1: follows its master" in log, "PSM1 started from its measured joints",
                  failures)
    if "PSM1: follows its master" not in log:
        return console

    # 1. No operator: the arms hold while the master moves.
    time.sleep(1.0)
    t0 = time.monotonic()
    console.move(0.02)
    held = positions(servo1, t0)
    harness.check(len(held) > 10 and spread(held) < 1e-4,
                  f"no operator: PSM1 holds ({len(held)} commands within "
                  f"{1e3 * spread(held):.3f} mm) while its master moves 20 mm", failures)

    # 2. servo_cp in dVRK's base frame: where measured_cp is, at rest.
    at_rest = positions(measured1, t0)
    if held and at_rest:
        gap = math.dist(held[-1], at_rest[-1])
        print(f"measured: servo_cp {1e3 * gap:.2f} mm from measured_cp at rest")
        harness.check(gap < 0.002, f"servo_cp is in the base frame of measured_cp "
                      f"({1e3 * gap:.2f} mm apart at rest)", failures)

    # The operator sits down: the arm follows (20 mm of the master, 4 mm of the slave).
    console.present_button = 1
    time.sleep(0.5)
    t0 = time.monotonic()
    console.move(0.02)
    moved = positions(servo1, t0)
    harness.check(len(moved) > 10 and spread(moved) > 0.003,
                  f"operator present: PSM1 follows ({1e3 * spread(moved):.2f} mm)", failures)

    # 3. The clutch: pressed holds; clicked (2) is released again.
    console.clutch_button = 1
    time.sleep(0.5)
    t0 = time.monotonic()
    console.move(0.02)
    clutched = positions(servo1, t0)
    harness.check(spread(clutched) < 1e-4,
                  f"clutch 1: PSM1 holds ({1e3 * spread(clutched):.3f} mm)", failures)
    console.clutch_button = 2
    time.sleep(0.5)
    t0 = time.monotonic()
    console.move(-0.02)
    clicked = positions(servo1, t0)
    harness.check(spread(clicked) > 0.003,
                  f"clutch 2 (clicked): PSM1 follows again ({1e3 * spread(clicked):.2f} mm)",
                  failures)

    # 4. PSM2 is DISABLED: never a command, and the status says why.
    n2 = len(servo2.snapshot())
    said = [s for _, _, s in status.snapshot() if "PSM2" in s and "DISABLED" in s]
    harness.check(n2 == 0, f"nothing sent to the disabled PSM2 ({n2} commands)", failures)
    harness.check(bool(said), "/sarpd/status: " + (said[0] if said else "nothing about PSM2"),
                  failures)
    return console


def fake_robot(rospy, names, positions_, seconds, stop):
    """A still stereo image and PSM1's joints under `names`, 5 Hz, as a robot side."""
    from sensor_msgs.msg import Image, JointState
    left = rospy.Publisher("/jhu_daVinci/left/image_raw", Image, queue_size=2)
    right = rospy.Publisher("/jhu_daVinci/right/image_raw", Image, queue_size=2)
    js = rospy.Publisher("/PSM1/measured_js", JointState, queue_size=10)
    jaw = rospy.Publisher("/PSM1/jaw/measured_js", JointState, queue_size=10)
    data = bytes([120]) * (720 * 576 * 3)
    end = time.monotonic() + seconds
    while time.monotonic() < end and not stop.is_set():
        now = rospy.Time.now()
        for pub, frame in ((left, "left"), (right, "right")):
            img = Image()
            img.header.stamp = now
            img.header.frame_id = frame
            img.width, img.height, img.encoding, img.step = 720, 576, "bgr8", 720 * 3
            img.data = data
            pub.publish(img)
        m = JointState()
        m.header.stamp = now
        m.name = list(names)
        m.position = list(positions_)
        js.publish(m)
        j = JointState()
        j.header.stamp = now
        j.position = [0.3]
        jaw.publish(j)
        time.sleep(0.2)


def first_servo(stack, rospy, name, names, positions_, registration):
    from geometry_msgs.msg import PoseStamped
    servo = harness.Recorder("/PSM1/servo_cp", PoseStamped,
                             keep=lambda m: (point(m), (m.pose.orientation.x,
                                                        m.pose.orientation.y,
                                                        m.pose.orientation.z,
                                                        m.pose.orientation.w)))
    stack.node(name, "sarpd_console", "_arms:=[PSM1]", "_rig:=jhu_daVinci",
               "_left_camera_info:=" + os.path.join(DATA, "davinci_left.yaml"),
               "_right_camera_info:=" + os.path.join(DATA, "davinci_right.yaml"),
               f"_handeye_files:=[{registration}]", "_tracker:=off", "_delay_s:=0.0",
               "_require_operating_state:=false", "_require_operator_present:=false",
               "_base_frame:=identity")
    stop = threading.Event()
    robot = threading.Thread(target=fake_robot, args=(rospy, names, positions_, 40, stop),
                             daemon=True)
    robot.start()
    stack.wait_for_log(name, ["PSM1: follows its master"], 30)
    servo.wait_for(3, 20)
    stop.set()
    robot.join()
    stack.stop(name)
    got = servo.snapshot()
    return got[0][2] if got else None


def stage_names(stack, rospy, failures):
    q = [0.1, -0.2, 0.15, 0.3, 0.2, -0.1]
    new = ["yaw", "pitch", "insertion", "roll", "wrist_pitch", "wrist_yaw"]
    old = ["outer_" + n if n != "insertion" else "outer_insertion" for n in new]
    order = [3, 0, 5, 2, 1, 4]
    registration = os.path.join(stack.dir, "PSM1-registration-open-cv.json")
    with open(registration, "w") as f:
        json.dump({"base-frame": {"reference-frame": "jhu_daVinci",
                                  "transform": [[0, 1, 0, 0.01], [1, 0, 0, -0.02],
                                                [0, 0, -1, 0.12], [0, 0, 0, 1]]}}, f)
    a = first_servo(stack, rospy, "console_names_new", new, q, registration)
    b = first_servo(stack, rospy, "console_names_old", [old[i] for i in order],
                    [q[i] for i in order], registration)
    harness.check(a is not None and b is not None,
                  "the console follows with a registration JSON and with either joint naming",
                  failures)
    if a is not None and b is not None:
        gap = math.dist(a[0], b[0]) + math.dist(a[1], b[1])
        harness.check(gap < 1e-9, f"dVRK 2.2's names, shuffled, give the joints of 2.3's names "
                      f"(first servo_cp {gap:.2e} apart)", failures)


def stage_capture(stack, rospy, failures):
    from sensor_msgs.msg import Joy
    out = os.path.join(stack.dir, "captures")
    stack.node("sarpd_capture", "sarpd_capture", f"_out:={out}", "_arm:=PSM1", "_board:=8x5",
               "_square_m:=0.004", "_rig:=jhu_daVinci",
               "_left_camera_info:=" + os.path.join(DATA, "davinci_left.yaml"),
               "_right_camera_info:=" + os.path.join(DATA, "davinci_right.yaml"))
    pedal = rospy.Publisher("/console/camera", Joy, queue_size=10)
    stop = threading.Event()
    q = [0.1, -0.2, 0.15, 0.3, 0.2, -0.1]
    robot = threading.Thread(
        target=fake_robot,
        args=(rospy, ["yaw", "pitch", "insertion", "roll", "wrist_pitch", "wrist_yaw"], q, 30,
              stop), daemon=True)
    robot.start()
    stack.wait_for_log("sarpd_capture", ["press console/camera"], 20)
    time.sleep(2.0)
    for button in (1, 0, 2):
        j = Joy()
        j.header.stamp = rospy.Time.now()
        j.buttons = [button]
        pedal.publish(j)
        time.sleep(1.0)
    stack.wait_for_log("sarpd_capture", ["capture 2 saved"], 10)
    stop.set()
    robot.join()
    stack.stop("sarpd_capture")
    index = os.path.join(out, "captures.json")
    images, rows = [], []
    if os.path.isfile(index):
        with open(index) as f:
            images = json.load(f).get("images", [])
        with open(os.path.join(out, "joints.csv")) as f:
            rows = [r for r in f.read().splitlines() if r and r[0] in "-0123456789"]
    print(f"measured: {len(images)} captures, {len(rows)} joint rows")
    harness.check(len(images) == 2 and len(rows) == 2,
                  f"two pedal presses, two captures ({len(images)} images, {len(rows)} rows)",
                  failures)
    harness.check(os.path.isfile(os.path.join(out, "rig.xml")), "the set has its rig", failures)
    if rows:
        values = [float(v) for v in rows[0].split(",")]
        harness.check(len(values) == 7 and all(abs(a - b) < 1e-9 for a, b in zip(values, q)),
                      f"the capture's joints are the robot's: {rows[0]}", failures)


def main():
    failures = []
    with harness.Stack(sys.argv[1]) as stack:
        stack.roscore()
        rospy = harness.init_rospy("sarpd_test_dvrk_console")
        console = stage_sim(stack, rospy, failures)
        stack.stop("sarpd_console")
        stack.stop("sarpd_sim")
        # The masters keep coming (operator present, clutch released) for the second stage.
        console.present_button = 1
        console.clutch_button = 0
        stage_names(stack, rospy, failures)
        console.stop = True
        stage_capture(stack, rospy, failures)
        harness.finish(failures, stack, ["sarpd_console", "sarpd_sim", "console_names_old",
                                         "sarpd_capture"])


if __name__ == "__main__":
    main()
