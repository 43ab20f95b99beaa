"""The simulated stack on its own roscore (issue 8's acceptance): the relays and the console from
their launch files, sarpd_sim started by hand so that it can be killed and restarted.

Checks, and prints as measured:
  1. /sarpd/left/image_ar flows (its rate is measured here and by bench/ros_stack.sh);
  2. the relay's one-way delay within +-5 ms of 0.5 s (the median; the percentiles printed; under
     a sanitizer's slowdown only never early);
  3. killing sarpd_sim: the console keeps running and says so (log and /sarpd/status); restarting
     it: image_ar from the new sim's frames within 2 s of its first frame (the part past the
     relay's delay scaled by a sanitizer's slowdown);
  4. malformed messages (images of the wrong size and encoding, JointStates of the wrong length
     and with NaN, a NaN master pose) are dropped and logged once each, and the console goes on.
"""

import statistics
import sys
import time

import harness

WIDTH, HEIGHT = "360", "288"
MIN_RATE_HZ = 4.0 / harness.SLOWDOWN
# issue 8's bound, on the median (the tails are measured, not asserted). Never early, in any
# build (the timestamps on this script's side stretch with a sanitizer's slowdown, and so does the
# bound). Never more than 5 ms late only at full speed (SARPD_TEST_SLOWDOWN unset: a release or
# dev build; bench/ros_stack.py measures it): under ThreadSanitizer the relay and this script's
# own subscribers fall behind the stack's traffic (a median of 944 ms in one CI run), which says
# how slow TSan is, not how the relay keeps time.
DELAY_EARLY_S = 0.005 * harness.SLOWDOWN
DELAY_LATE_S = 0.005 if harness.SLOWDOWN == 1 else None
# issue 8's bound on the recovery after a restart: 2 s from the new sim's first frame to the first
# AR frame made from it, 0.5 s of it the relay's delay. The rest is the stack's own work (the relay
# and the console reconnecting, a frame or two dropped until the new sim's joints arrive), which
# stretches with a sanitizer's slowdown (2.10 s in one TSan CI run, at 2.7 Hz of AR frames).
RECOVERY_S = 0.5 + 1.5 * harness.SLOWDOWN
SIM_SIZE = ["_image_width:=" + WIDTH, "_image_height:=" + HEIGHT]


def main():
    failures = []
    with harness.Stack(sys.argv[1]) as stack:
        stack.roscore()
        rospy = harness.init_rospy("sarpd_test_sim_stack")
        from sensor_msgs.msg import Image, JointState
        from geometry_msgs.msg import PoseStamped
        from std_msgs.msg import String

        # Half the calibration's 720 x 576: on 2 cores with llvmpipe the simulator's full-size
        # images come at 4 Hz (docs/ros.md, "Speed").
        size = ["image_width:=" + WIDTH, "image_height:=" + HEIGHT]
        stack.launch("relays", "sim_robot.launch", "sim:=false", "delay:=1.0")
        stack.launch("console", "console_sim.launch", "delay:=1.0", *size)
        raw_js = harness.Recorder("/PSM1/measured_js", JointState)
        delayed_js = harness.Recorder("/sarpd/delayed/PSM1/measured_js", JointState)
        raw_left = harness.Recorder("/endoscope/left/image_raw", None)
        ar_left = harness.Recorder("/sarpd/left/image_ar", None)
        ar_right = harness.Recorder("/sarpd/right/image_ar", None)
        status = harness.Recorder("/sarpd/status", String, keep=lambda m: m.data)
        stack.node("sarpd_sim", "sarpd_sim", "_delay_s:=0.5", *SIM_SIZE)

        # 1. The rate, over 10 s once the display runs.
        up = ar_left.wait_for(30, 90)
        harness.check(up, "the console publishes /sarpd/left/image_ar", failures)
        if not up:
            harness.finish(failures, stack, ["console", "sarpd_sim", "relays"])
        time.sleep(2.0)
        t0 = time.monotonic()
        time.sleep(10.0)
        t1 = time.monotonic()
        n_left = sum(1 for a in ar_left.snapshot() if t0 <= a[0] < t1)
        n_right = sum(1 for a in ar_right.snapshot() if t0 <= a[0] < t1)
        n_raw = sum(1 for a in raw_left.snapshot() if t0 <= a[0] < t1)
        rate = n_left / (t1 - t0)
        print(f"measured: image_ar left {rate:.1f} Hz, right {n_right / (t1 - t0):.1f} Hz, "
              f"the sim's left image_raw {n_raw / (t1 - t0):.1f} Hz")
        # Frames flow in real time; how fast is the benchmark's to say (bench/ros_stack.sh), not
        # a test's: this machine's speed swings 2-3x from hour to hour.
        harness.check(rate >= MIN_RATE_HZ, f"/sarpd/left/image_ar at {rate:.1f} Hz >= "
                      f"{MIN_RATE_HZ:.1f} Hz", failures)

        # 2. The relay's delay: each joint state's arrival on both sides, matched by stamp.
        sent = {s: t for t, s, _ in raw_js.snapshot()}
        delays = [t - sent[s] for t, s, _ in delayed_js.snapshot() if s in sent]
        if len(delays) >= 50:
            delays.sort()
            median = statistics.median(delays)
            p95 = delays[int(0.95 * (len(delays) - 1))]
            p5 = delays[int(0.05 * (len(delays) - 1))]
            print(f"measured: relay one-way delay over {len(delays)} messages: median "
                  f"{median * 1e3:.2f} ms, 5th-95th percentile {p5 * 1e3:.2f}-{p95 * 1e3:.2f} ms")
            harness.check(median >= 0.5 - DELAY_EARLY_S,
                          f"the relay's median delay is at least 0.5 s - "
                          f"{DELAY_EARLY_S * 1e3:.0f} ms", failures)
            if DELAY_LATE_S is not None:
                harness.check(median <= 0.5 + DELAY_LATE_S,
                              f"the relay's median delay is at most 0.5 s + "
                              f"{DELAY_LATE_S * 1e3:.0f} ms", failures)
        else:
            harness.check(False, f"only {len(delays)} joint states matched across the relay",
                          failures)

        # 3. Kill the robot side, then bring it back.
        stack.stop("sarpd_sim", harness.signal.SIGKILL)
        killed = time.monotonic()
        time.sleep(3.0)
        harness.check(stack.alive("console"), "the console runs on without the robot side",
                      failures)
        lost = [m for t, _, m in status.snapshot() if t > killed and "lost" in m]
        harness.check(bool(lost), "/sarpd/status reports the loss: " + (lost[0] if lost else "-"),
                      failures)
        harness.check("the robot side is lost" in stack.log("console"),
                      "the console's log reports the loss", failures)
        restarted = time.monotonic()
        stack.node("sarpd_sim", "sarpd_sim", "_delay_s:=0.5", *SIM_SIZE)
        came = raw_left.wait_for(1, 60, since=restarted)
        first_raw = [a for a in raw_left.snapshot() if a[0] >= restarted][0] if came else None
        back = False
        if came:
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline and not back:
                back = any(t >= first_raw[0] and s >= first_raw[1]
                           for t, s, _ in ar_left.snapshot())
                time.sleep(0.05)
        if back:
            first_ar = min(t for t, s, _ in ar_left.snapshot()
                           if t >= first_raw[0] and s >= first_raw[1])
            recovery = first_ar - first_raw[0]
            print(f"measured: the restarted sim's first frame after {first_raw[0] - restarted:.2f} "
                  f"s (its start-up); the console showed the new frames {recovery:.2f} s after "
                  f"that (0.5 s of it the relay's delay)")
            harness.check(recovery <= RECOVERY_S,
                          f"the console recovers in {recovery:.2f} s <= {RECOVERY_S:.1f} s",
                          failures)
        else:
            harness.check(False, "the console shows the restarted sim's frames", failures)

        # 4. Malformed messages, five of each, on the console's own inputs.
        pubs = {
            "image": rospy.Publisher("/sarpd/delayed/endoscope/left/image_raw", Image,
                                     queue_size=10),
            "js": rospy.Publisher("/sarpd/delayed/PSM1/measured_js", JointState, queue_size=10),
            "mtm": rospy.Publisher("/MTMR/measured_cp", PoseStamped, queue_size=10),
        }
        time.sleep(2.0)  # connections
        for _ in range(5):
            small = Image(height=10, width=10, encoding="bgr8", step=30, data=bytes(300))
            small.header.stamp = rospy.Time.now()
            pubs["image"].publish(small)
            # A depth image: not a camera's (grey mono8 images are taken).
            depth = Image(height=int(HEIGHT), width=int(WIDTH), encoding="16UC1",
                          step=2 * int(WIDTH), data=bytes(2 * int(WIDTH) * int(HEIGHT)))
            depth.header.stamp = rospy.Time.now()
            pubs["image"].publish(depth)
            short = JointState(position=[0.1, 0.2, 0.3])
            short.header.stamp = rospy.Time.now()
            pubs["js"].publish(short)
            nan = JointState(position=[0.1, float("nan"), 0.1, 0.0, 0.0, 0.0])
            nan.header.stamp = rospy.Time.now()
            pubs["js"].publish(nan)
            pose = PoseStamped()
            pose.header.stamp = rospy.Time.now()
            pose.pose.position.x = float("nan")
            pose.pose.orientation.w = 1.0
            pubs["mtm"].publish(pose)
            time.sleep(0.1)
        needles = ["10 x 10 pixels", "encoding '16UC1'", "3 joint positions",
                   "joint 2 is not finite", "the position is not finite"]
        # Each kind is logged once however often it comes: wait until all are in (a sanitizer's
        # build takes longer to get there), then give a second repeat the time to show up.
        stack.wait_for_log("console", needles, 1.0 * harness.SLOWDOWN)
        time.sleep(1.0)
        after = time.monotonic()
        log = stack.log("console")
        for needle in needles:
            n = log.count(needle)
            harness.check(n == 1, f"'{needle}' logged once (found {n} times)", failures)
        harness.check(ar_left.wait_for(harness.at_least(15), 5, since=after)
                      and stack.alive("console"),
                      "the console keeps publishing after the malformed messages", failures)
        harness.finish(failures, stack, ["console", "sarpd_sim", "relays"])


if __name__ == "__main__":
    main()
