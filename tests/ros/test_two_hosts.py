"""Two hosts (issue 8): the robot side (roscore, sarpd_sim, the relays, and sarpd_tracker) in one
network namespace, the console in another, joined by a veth pair the test creates; each side
knows only ROS_MASTER_URI and its own ROS_IP. The console draws with the tracker's hand-eyes
(tracker:=external), so tracking runs on the other "machine" too.

Needs root (network namespaces); otherwise it says why and exits with 77 (CTest: skipped).
Checks: the console (host B) shows the robot side's frames, publishes /sarpd/left/image_ar and
receives the tracker's hand-eyes across the link; a watcher on host B counts the AR frames.
"""

import os
import shutil
import subprocess
import sys
import time

import harness

NS_ROBOT, NS_CONSOLE = f"sarpdA{os.getpid()}", f"sarpdB{os.getpid()}"
IP_ROBOT, IP_CONSOLE = "10.231.7.1", "10.231.7.2"
SIZE = ["image_width:=360", "image_height:=288"]


def ip(*args):
    return subprocess.run(["ip"] + list(args), capture_output=True, text=True)


def make_namespaces():
    """The two namespaces and their link, or the reason they could not be made."""
    if os.geteuid() != 0:
        return "not root: creating network namespaces needs root (CAP_NET_ADMIN)"
    if shutil.which("ip") is None:
        return "no 'ip' command (iproute2)"
    veth_robot, veth_console = f"vA{os.getpid()}"[:15], f"vB{os.getpid()}"[:15]
    steps = [
        ("netns", "add", NS_ROBOT), ("netns", "add", NS_CONSOLE),
        ("link", "add", veth_robot, "type", "veth", "peer", "name", veth_console),
        ("link", "set", veth_robot, "netns", NS_ROBOT),
        ("link", "set", veth_console, "netns", NS_CONSOLE),
        ("-n", NS_ROBOT, "addr", "add", IP_ROBOT + "/24", "dev", veth_robot),
        ("-n", NS_CONSOLE, "addr", "add", IP_CONSOLE + "/24", "dev", veth_console),
        ("-n", NS_ROBOT, "link", "set", veth_robot, "up"),
        ("-n", NS_CONSOLE, "link", "set", veth_console, "up"),
        ("-n", NS_ROBOT, "link", "set", "lo", "up"),
        ("-n", NS_CONSOLE, "link", "set", "lo", "up"),
    ]
    for step in steps:
        r = ip(*step)
        if r.returncode != 0:
            remove_namespaces()
            return f"'ip {' '.join(step)}' failed: {r.stderr.strip()}"
    return None


def remove_namespaces():
    for ns in (NS_ROBOT, NS_CONSOLE):
        ip("netns", "delete", ns)


def watch(seconds, handeyes_wanted):
    """Host B's view: AR frames and tracker hand-eyes received in `seconds`, printed as three
    numbers with the seconds watched. A slow build's tracker (TSan: its first search takes many
    seconds) is given up to SLOWDOWN times as long to send the hand-eyes wanted."""
    rospy = harness.init_rospy("sarpd_test_watcher")
    from geometry_msgs.msg import PoseStamped
    ar = harness.Recorder("/sarpd/left/image_ar", None)
    he = harness.Recorder("/sarpd/tracker/PSM1/T_cam_base", PoseStamped)
    start = time.monotonic()
    time.sleep(seconds)
    he.wait_for(handeyes_wanted, seconds * (harness.SLOWDOWN - 1))
    print(len(ar.snapshot()), len(he.snapshot()), f"{time.monotonic() - start:.1f}", flush=True)
    rospy.signal_shutdown("done")


def main():
    why = make_namespaces()
    if why:
        print("skipped: " + why)
        sys.exit(harness.SKIP)
    failures = []
    robot = ("ip", "netns", "exec", NS_ROBOT)
    console = ("ip", "netns", "exec", NS_CONSOLE)
    try:
        with harness.Stack(sys.argv[1], master_host=IP_ROBOT) as stack:
            stack.roscore(prefix=robot)
            stack.launch("robot", "sim_robot.launch", "delay:=1.0", *SIZE, prefix=robot)
            stack.launch("tracker", "tracker_sim.launch", *SIZE, prefix=robot)
            # Host B: the same master, its own address.
            stack.env["ROS_IP"] = IP_CONSOLE
            stack.launch("console", "console_sim.launch", "delay:=1.0", "tracker:=external",
                         *SIZE, prefix=console)
            first = "first frame from the robot side"
            harness.check(first in stack.wait_for_log("console", [first], 90),
                          "the console on host B gets the robot side's frames from host A",
                          failures)
            handeyes_wanted = harness.at_least(5)
            r = subprocess.run(console + (sys.executable, __file__, "--watch", "10",
                                          str(handeyes_wanted)),
                               env=stack.env, capture_output=True, text=True,
                               timeout=60 + 10 * harness.SLOWDOWN)
            counts = r.stdout.split()
            frames, handeyes, watched = (int(counts[-3]), int(counts[-2]), float(counts[-1])) \
                if len(counts) >= 3 else (0, 0, 10.0)
            print(f"measured: on host B in {watched:.1f} s, {frames} AR frames "
                  f"({frames / watched:.1f} Hz) and {handeyes} tracker hand-eyes from host A")
            harness.check(frames >= harness.at_least(20), "host B receives /sarpd/left/image_ar",
                          failures)
            harness.check(handeyes >= handeyes_wanted, "host B receives sarpd_tracker's hand-eyes",
                          failures)
            harness.check(stack.alive("console") and stack.alive("robot"),
                          "both sides still run", failures)
            if failures and r.stderr:
                print(r.stderr[-2000:])
            logs = ["console", "robot", "tracker"]
            if failures:
                harness.finish(failures, stack, logs)
    finally:
        remove_namespaces()
    harness.finish(failures)


if __name__ == "__main__":
    if len(sys.argv) > 3 and sys.argv[1] == "--watch":
        watch(float(sys.argv[2]), int(sys.argv[3]))
    else:
        main()
