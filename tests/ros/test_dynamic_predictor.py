"""The dynamic predictor end to end on ROS (issue 29): sarpd_sim in the realistic world publishes
each arm's setpoint_js beside its measured_js, as dVRK does; the relays carry both with the same
delay; sarpd_console with ~predictor dynamic learns each joint's response from the delayed pairs
and says its fit on /sarpd/status.

Checks, and prints as measured:
  1. /PSM1/setpoint_js and /PSM1/measured_js both come, and the slave lags: the setpoint and the
     measured joints of one stamp differ once the arm moves;
  2. both reach the console's side of the relay, /sarpd/delayed/PSM1/setpoint_js included;
  3. /sarpd/status says each arm's fit, "PSMn predictor: dynamic L ms, k/6 joints", with k >= 1:
     the path works end to end. How good the fit is is the predictor's own tests' and the demo's
     to say: at this stack's few frames a second (fewer under ASan) the first fits are rough, a
     lag of 0-32 ms where the lock-step demo finds the world's 36-41 ms (docs/ros.md);
  4. the console keeps publishing its AR display.
"""

import re
import sys
import time

import harness

WIDTH, HEIGHT = "360", "288"
# The fit needs the arms to move for a few seconds after the script's start (sarpd_sim waits
# ~script_start_s at rest): about 8 s in a release build; an ASan build, which sets no slowdown,
# gets there several times more slowly.
FIT_TIMEOUT_S = 120.0 * harness.SLOWDOWN
FIT = re.compile(r"^(PSM\d) predictor: dynamic (\d+) ms, (\d)/6 joints$")


def main():
    failures = []
    with harness.Stack(sys.argv[1]) as stack:
        stack.roscore()
        harness.init_rospy("sarpd_test_dynamic_predictor")
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String

        size = ["image_width:=" + WIDTH, "image_height:=" + HEIGHT]
        stack.launch("relays", "sim_robot.launch", "sim:=false", "delay:=1.0")
        stack.launch("console", "console_sim.launch", "delay:=1.0", "predictor:=dynamic", *size)
        keep_position = lambda m: list(m.position)
        setpoint = harness.Recorder("/PSM1/setpoint_js", JointState, keep=keep_position)
        measured = harness.Recorder("/PSM1/measured_js", JointState, keep=keep_position)
        delayed_setpoint = harness.Recorder("/sarpd/delayed/PSM1/setpoint_js", JointState)
        ar_left = harness.Recorder("/sarpd/left/image_ar", None)
        status = harness.Recorder("/sarpd/status", String, keep=lambda m: m.data)
        stack.node("sarpd_sim", "sarpd_sim", "_delay_s:=0.5", "_world:=realistic",
                   "_image_width:=" + WIDTH, "_image_height:=" + HEIGHT)

        # 3. The fit, said per arm whenever its usable joints change.
        def fitted(text):
            match = FIT.match(text or "")
            return match and int(match.group(3)) >= 1 and match.group(1)
        deadline = time.monotonic() + FIT_TIMEOUT_S
        while time.monotonic() < deadline:
            if {fitted(m) for _, _, m in status.snapshot()} >= {"PSM1", "PSM2"}:
                break
            time.sleep(0.2)
        for arm in ("PSM1", "PSM2"):
            said = [m for _, _, m in status.snapshot() if m and m.startswith(arm + " predictor")]
            print(f"measured: {arm}'s fit as said: {said}")
            good = [m for m in said if fitted(m) == arm]
            harness.check(bool(good), f"/sarpd/status says {arm}'s fit within "
                          f"{FIT_TIMEOUT_S:.0f} s, on at least one joint: "
                          + (good[0] if good else "none"), failures)

        # 1. The robot side sends both, and the slave lags its setpoint.
        sent = {s: q for _, s, q in setpoint.snapshot()}
        pairs = [(sent[s], q) for _, s, q in measured.snapshot() if s in sent]
        gap = max((max(abs(a - b) for a, b in zip(sp, q)) for sp, q in pairs), default=0.0)
        print(f"measured: {len(pairs)} (setpoint, measured) pairs of one stamp, the largest "
              f"joint gap {gap:.4f}")
        harness.check(len(pairs) >= 20, f"/PSM1/setpoint_js beside measured_js: {len(pairs)} "
                      "pairs of one stamp", failures)
        harness.check(gap > 1e-3, "the measured joints lag the setpoint", failures)
        # 2. Through the relay.
        n_delayed = len(delayed_setpoint.snapshot())
        harness.check(n_delayed >= harness.at_least(20),
                      f"/sarpd/delayed/PSM1/setpoint_js: {n_delayed} messages", failures)
        # 4. The display goes on.
        now = time.monotonic()
        harness.check(ar_left.wait_for(harness.at_least(10), 10, since=now)
                      and stack.alive("console"), "the console keeps publishing image_ar",
                      failures)
        harness.finish(failures, stack, ["console", "sarpd_sim", "relays"])


if __name__ == "__main__":
    main()
