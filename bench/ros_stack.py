"""The simulated ROS stack's speed (docs/ros.md): the AR display's rate, the simulator's, and the
relay's one-way delay, measured on a roscore of its own.

  /usr/bin/python3 bench/ros_stack.py build/release/ros [--size 360x288] [--tracker internal]
                   [--seconds 20] [--delay 1.0]

Prints one JSON object. The rates are messages received here per second over the measured
window, after a warm-up; the delay is each PSM1/measured_js's arrival after the relay minus its
arrival before it, matched by stamp.
"""

import argparse
import json
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "ros"))
import harness  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("package_root")
    ap.add_argument("--size", default="360x288", help="WxH, or 0x0 for the calibration's")
    ap.add_argument("--tracker", default="internal", choices=["internal", "external", "off"])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--warmup", type=float, default=8.0)
    ap.add_argument("--delay", type=float, default=1.0, help="round trip (s)")
    a = ap.parse_args()
    w, h = a.size.split("x")
    size = [f"image_width:={w}", f"image_height:={h}"]
    with harness.Stack(a.package_root) as stack:
        stack.roscore()
        harness.init_rospy("sarpd_bench_ros_stack")
        from sensor_msgs.msg import JointState
        raw_js = harness.Recorder("/PSM1/measured_js", JointState)
        delayed_js = harness.Recorder("/sarpd/delayed/PSM1/measured_js", JointState)
        ar = harness.Recorder("/sarpd/left/image_ar", None)
        stack.launch("stack", "sim.launch", f"delay:={a.delay}", f"tracker:={a.tracker}", *size)
        if not ar.wait_for(10, 120):
            print(stack.log("stack")[-3000:], file=sys.stderr)
            raise SystemExit("no /sarpd/left/image_ar within 120 s")
        time.sleep(a.warmup)
        t0 = time.monotonic()
        time.sleep(a.seconds)
        t1 = time.monotonic()

        def rate(rec):
            return sum(1 for t, _, _ in rec.snapshot() if t0 <= t < t1) / (t1 - t0)

        sent = {s: t for t, s, _ in raw_js.snapshot()}
        delays = sorted(t - sent[s] for t, s, _ in delayed_js.snapshot()
                        if s in sent and t0 <= t < t1)
        out = {
            "size": a.size, "tracker": a.tracker, "seconds": round(t1 - t0, 2),
            "image_ar_hz": round(rate(ar), 2), "sim_frames_hz": round(rate(raw_js), 2),
            "relay_delay_configured_s": a.delay / 2,
        }
        if delays:
            q = lambda f: round(1e3 * delays[int(f * (len(delays) - 1))], 2)  # noqa: E731
            out.update({"relay_delay_ms_median": round(1e3 * statistics.median(delays), 2),
                        "relay_delay_ms_p5": q(0.05), "relay_delay_ms_p95": q(0.95),
                        "relay_delay_ms_max": round(1e3 * delays[-1], 2),
                        "relay_messages": len(delays)})
        print(json.dumps(out))


if __name__ == "__main__":
    main()
