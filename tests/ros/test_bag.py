"""A session recorded with rosbag and played back (issue 8): sim.launch record:=true for a few
seconds, then replay.launch on the bag: the console draws the recorded robot side, delayed, and
follows the recorded masters."""

import os
import subprocess
import sys
import time

import harness

SIZE = ["image_width:=360", "image_height:=288"]


def main():
    failures = []
    with harness.Stack(sys.argv[1]) as stack:
        stack.roscore()
        harness.init_rospy("sarpd_test_bag")
        bag = os.path.join(stack.dir, "session.bag")
        ar = harness.Recorder("/sarpd/left/image_ar", None)
        stack.launch("record", "sim.launch", "record:=true", f"bag:={bag}", "tracker:=off", *SIZE)
        harness.check(ar.wait_for(15, 90), "the recorded stack runs", failures)
        time.sleep(8.0)
        stack.stop("record")
        info = subprocess.run(["rosbag", "info", bag], capture_output=True, text=True,
                              env=stack.env)
        print(info.stdout)
        harness.check(info.returncode == 0, "rosbag reads the session's bag", failures)
        for topic, present in [("/endoscope/left/image_raw", True), ("/PSM1/measured_js", True),
                               ("/MTMR/measured_cp", True), ("/PSM1/servo_cp", True),
                               ("/sarpd/left/image_ar", False), ("/sarpd/delayed/", False)]:
            harness.check((topic in info.stdout) == present,
                          f"{topic} {'is' if present else 'is not'} in the bag", failures)
        started = time.monotonic()
        stack.launch("replay", "replay.launch", f"bag:={bag}", "delay:=1.0", *SIZE)
        shown = ar.wait_for(30, 60, since=started)
        n = ar.count_since(started)
        print(f"measured: {n} AR frames from the played-back session")
        harness.check(shown, "the console draws the played-back session", failures)
        log = stack.log("replay")
        harness.check("first frame from the robot side" in log, "the console got its frames",
                      failures)
        harness.finish(failures, stack, ["replay", "record"])


if __name__ == "__main__":
    main()
