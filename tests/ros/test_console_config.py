"""sarpd_console configured for a real dVRK (dvrk.launch's parameters): the rig from
camera_calibration's left.yaml and right.yaml, a hand-eye YAML per arm. It must come up with
them, draw nothing until the robot side speaks, shut down cleanly; and a bad configuration must
stop it with one line naming the parameter or file, and exit code 2."""

import os
import subprocess
import sys
import time

import harness

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "camera")
HANDEYE = """arm: {arm}
T_cam_base: [[0, 1, 0, 0.01], [1, 0, 0, -0.02], [0, 0, -1, 0.12], [0, 0, 0, 1]]
"""


def run_console(stack, name, params, seconds):
    p = stack.node(name, "sarpd_console", *[f"_{k}:={v}" for k, v in params.items()])
    deadline = time.time() + seconds
    while time.time() < deadline and p.poll() is None:
        time.sleep(0.2)
    return p


def main():
    failures = []
    with harness.Stack(sys.argv[1]) as stack:
        stack.roscore()
        files = {}
        for arm in ("PSM1", "PSM2"):
            files[arm] = os.path.join(stack.dir, f"{arm}-handeye.yaml")
            with open(files[arm], "w") as f:
                f.write(HANDEYE.format(arm=arm))
        # dvrk_camera_registration's JSON, and one without its transform.
        registration = os.path.join(stack.dir, "PSM1-registration-open-cv.json")
        with open(registration, "w") as f:
            f.write('{"base-frame": {"reference-frame": "camera", "transform": '
                    '[[0, 1, 0, 0.01], [1, 0, 0, -0.02], [0, 0, -1, 0.12], [0, 0, 0, 1]]}}')
        broken = os.path.join(stack.dir, "PSM1-broken.json")
        with open(broken, "w") as f:
            f.write('{"base_frame": {"reference_frame": "camera"}}')
        good = {
            "arms": "[PSM1, PSM2]",
            "left_camera_info": os.path.join(DATA, "davinci_left.yaml"),
            "right_camera_info": os.path.join(DATA, "davinci_right.yaml"),
            "handeye_files": f"[{files['PSM1']}, {files['PSM2']}]",
            "rig": "jhu_daVinci",
        }
        p = run_console(stack, "console_ok", good, 6)
        harness.check(p.poll() is None, "the console runs with a real dVRK's files", failures)
        harness.check("2 arms, 720 x 576 stereo from 'jhu_daVinci'" in stack.log("console_ok"),
                      "it read the rig and both arms", failures)
        code = stack.stop("console_ok")
        harness.check(code == 0, f"it shuts down cleanly on SIGINT (exit {code})", failures)
        harness.check("0 frames shown" in stack.log("console_ok"),
                      "it says what it did at shutdown", failures)
        p = run_console(stack, "console_json",
                        dict(good, handeye_files=f"[{registration}, {files['PSM2']}]"), 6)
        harness.check(p.poll() is None, "the console runs with a dvrk_camera_registration JSON",
                      failures)
        stack.stop("console_json")

        bad = [
            ("no hand-eyes", {k: v for k, v in good.items() if k != "handeye_files"},
             "~handeye_files"),
            ("a hand-eye of the wrong arm",
             dict(good, handeye_files=f"[{files['PSM2']}, {files['PSM1']}]"), "the hand-eye of"),
            ("a missing camera file", dict(good, left_camera_info="/nonexistent/left.yaml"),
             "/nonexistent/left.yaml"),
            ("an unknown arm model", dict(good, arm_models="PSM-Nope"), "PSM-Nope"),
            ("a registration JSON without its transform",
             dict(good, handeye_files=f"[{broken}, {files['PSM2']}]"),
             f"{broken}: base_frame.transform: missing"),
            ("a wrong tracker", dict(good, tracker="sometimes"), "~tracker"),
        ]
        for i, (what, params, needle) in enumerate(bad):
            name = f"console_bad{i}"
            p = run_console(stack, name, params, 30)
            code = p.poll()
            log = stack.log(name)
            if code is None:
                stack.stop(name)
            fatal = [line for line in log.splitlines() if line.startswith("[FATAL]")]
            harness.check(code == 2 and len(fatal) == 1 and needle in fatal[0],
                          f"{what}: exit {code}, " + (fatal[0].strip() if fatal else "no line"),
                          failures)
        # dvrk.launch gives the console these parameters, with the relays or without.
        args = [f"handeye_psm1:={files['PSM1']}", f"handeye_psm2:={files['PSM2']}",
                f"left_camera_info:={good['left_camera_info']}",
                f"right_camera_info:={good['right_camera_info']}"]
        for delay, relays in (("1.0", True), ("0", False)):
            r = subprocess.run(["roslaunch", "--dump-params", "sarpd", "dvrk.launch",
                                f"delay:={delay}"] + args, env=stack.env, capture_output=True,
                               text=True)
            harness.check(r.returncode == 0 and files["PSM2"] in r.stdout and
                          ("/sarpd_delay_feedback/delay_s: 0.5" in r.stdout) == relays and
                          ("/sarpd_console/feedback_ns: /sarpd/delayed" in r.stdout) == relays,
                          f"dvrk.launch delay:={delay}: the console's files, relays "
                          f"{'on' if relays else 'off'}", failures)
        harness.finish(failures, stack, [])


if __name__ == "__main__":
    main()
