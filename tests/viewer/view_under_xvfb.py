#!/usr/bin/env python3
"""`sarpd view` in a real window under Xvfb, driven by real X key events (issue 9).

Run under an X server (CTest runs it through `xvfb-run -a`):
    python3 tests/viewer/view_under_xvfb.py path/to/sarpd

For each case it starts the viewer with a JSON-lines log, waits until delayed frames are shown,
holds a movement key down for a while with xdotool (XTest: the events a keyboard gives), and reads
the log: the key must reach the viewer, the predicted tool must move at once (by the next
displayed frames) and the shown (delayed) tool one round trip after the key. Exit 0 when every case
passes, 1 with the reasons otherwise.
"""

import json
import os
import subprocess
import sys
import tempfile
import time

MOVED_M = 2e-4  # a tip has moved once it is 0.2 mm from where it was before the key


def wait_for(predicate, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise RuntimeError(f"timed out after {timeout_s} s waiting for {what}")


def read_log(path):
    lines = []
    try:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if line:
                    try:
                        lines.append(json.loads(line))
                    except json.JSONDecodeError:
                        pass  # the last line may be half written
    except FileNotFoundError:
        pass
    return lines


def distance(a, b):
    return sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5


def run_case(sarpd, delay_s, layout, key, held_name, workdir):
    log = os.path.join(workdir, f"view-{layout}-{delay_s}.jsonl")
    duration = 4.0 + 2.0 * delay_s + 3.0
    cmd = [sarpd, "view", "--delay", str(delay_s), "--layout", layout, "--no-tracking",
           "--image-size", "360x288", "--window-scale", "1", "--duration", str(duration),
           "--log", log]
    viewer = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        window = subprocess.run(["xdotool", "search", "--sync", "--onlyvisible", "--name",
                                 "^sarpd view$"], capture_output=True, text=True,
                                timeout=60, check=True).stdout.split()[0]
        # Delayed frames have started to come back: the viewer is up and shows the robot.
        wait_for(lambda: any("frame" in e and e["t"] > delay_s + 0.5 for e in read_log(log)),
                 60, "the first delayed frames in the log")
        # Keyboard focus on the viewer (no window manager here), then the key, held.
        subprocess.run(["xdotool", "mousemove", "--window", window, "50", "50"], check=True)
        subprocess.run(["xdotool", "windowfocus", "--sync", window], check=True, timeout=10)
        subprocess.run(["xdotool", "keydown", key], check=True)
        time.sleep(0.6)
        subprocess.run(["xdotool", "keyup", key], check=True)
        out, _ = viewer.communicate(timeout=duration + 60)
    finally:
        if viewer.poll() is None:
            viewer.kill()
            viewer.wait()
    problems = []
    if viewer.returncode != 0:
        return [f"{layout} d={delay_s}: sarpd view exited {viewer.returncode}: {out.strip()}"]
    entries = read_log(log)
    held = [e for e in entries if "held" in e and held_name in e["held"]]
    if not held:
        return [f"{layout} d={delay_s}: the key never reached the viewer (no '{held_name}' held)"]
    t_key = held[0]["t"]
    frames = [e for e in entries if "frame" in e]
    before = [e for e in frames if e["t"] < t_key]
    after = [e for e in frames if e["t"] >= t_key]
    if not before or not after:
        return [f"{layout} d={delay_s}: no frames around the key press at {t_key:.2f} s"]
    arm = before[-1]["selected"]
    pred0 = before[-1]["predicted"][arm]
    shown0 = before[-1]["shown"][arm]
    moved_pred = [distance(e["predicted"][arm], pred0) > MOVED_M for e in after]
    moved_shown = [distance(e["shown"][arm], shown0) > MOVED_M for e in after]
    if True not in moved_pred or True not in moved_shown:
        return [f"{layout} d={delay_s}: the tool did not move (predicted {True in moved_pred}, "
                f"shown {True in moved_shown})"]
    i_pred = moved_pred.index(True)
    i_shown = moved_shown.index(True)
    t_pred = after[i_pred]["t"]
    t_shown = after[i_shown]["t"]
    intervals = [b["t"] - a["t"] for a, b in zip(frames, frames[1:])]
    frame_s = sorted(intervals)[len(intervals) // 2]
    print(f"{layout} d={delay_s}: key at {t_key:.3f} s, prediction moved {t_pred - t_key:.3f} s "
          f"later (displayed frame {i_pred + 1} after the key), the delayed tool "
          f"{t_shown - t_key:.3f} s after the key (display frame {1000 * frame_s:.0f} ms, "
          f"{len(frames)} frames)")
    # Each bound is on the frames still showing the old position, not on the frame that shows the
    # new one, so a stall of the loaded machine between two frames (CI runs tests side by side)
    # makes the moving frame late without failing the case.
    # At once: no frame later than two displayed frames after the key (plus a control period)
    # still shows the prediction where it was.
    late_pred = [e["t"] - t_key for e in after[:i_pred] if e["t"] - t_key > 2 * frame_s + 0.02]
    if late_pred:
        shown_at = ", ".join(f"{e['t'] - t_key:.3f}" for e in after[:i_pred + 1])
        problems.append(f"{layout} d={delay_s}: {late_pred[-1]:.3f} s after the key the prediction "
                        f"had not moved (frames every {frame_s:.3f} s; frames after the key at "
                        f"{shown_at} s)")
    # After the round trip: the delayed tool moves no earlier than d after the key, and no frame
    # later than d after it (give or take two displayed frames) still shows it where it was.
    tolerance_s = 2 * frame_s + 0.05
    if t_shown - t_key < delay_s - tolerance_s:
        problems.append(f"{layout} d={delay_s}: the delayed tool moved {t_shown - t_key:.3f} s "
                        f"after the key, before the round trip of {delay_s} s")
    late_shown = [e["t"] - t_key for e in after[:i_shown]
                  if e["t"] - t_key > delay_s + tolerance_s]
    if late_shown:
        problems.append(f"{layout} d={delay_s}: {late_shown[-1]:.3f} s after the key the delayed "
                        f"tool had not moved, not {delay_s} s")
    return problems


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    sarpd = sys.argv[1]
    if not os.environ.get("DISPLAY"):
        print("no DISPLAY: run under xvfb-run")
        return 1
    problems = []
    with tempfile.TemporaryDirectory() as workdir:
        problems += run_case(sarpd, 1.0, "side-by-side", "d", "right", workdir)
        problems += run_case(sarpd, 0.5, "anaglyph", "s", "down", workdir)
    for p in problems:
        print("FAIL:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
