"""A session recorded with rosbag and played back (issue 8): sim.launch record:=true for a few
seconds, then replay.launch on the bag: the console draws the recorded robot side, delayed, and
follows the recorded masters. Then bag_to_dataset.launch converts the bag into a dataset (issue
30: read with rosbag's C++ API, every stereo pair a frame, the same dataset twice), and
`sarpd replay` runs the console side on it: video and metrics, no accuracy metric (a bag has no
ground truth)."""

import json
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
        # A speed check like the harness's others: 30 frames from a release build, SLOWDOWN times
        # fewer from a sanitizer's (the bag's 12.6 s bound how many the console can show).
        shown = ar.wait_for(harness.at_least(30), 60, since=started)
        n = ar.count_since(started)
        print(f"measured: {n} AR frames from the played-back session")
        harness.check(shown, "the console draws the played-back session", failures)
        log = stack.log("replay")
        harness.check("first frame from the robot side" in log, "the console got its frames",
                      failures)
        stack.stop("replay")

        # The bag into a dataset (the recorded session's delay: sim.launch's default 1 s round
        # trip), twice, and the console side replayed on it.
        # A pair is a frame once every arm's joints and jaw are in the bag too: rosbag subscribes
        # to the topics one by one, so under a slow build (TSan) the first pairs may come before
        # an arm's joints or jaw, which the assembler drops (frame_assembler.hpp).
        needed = ("/endoscope/left/image_raw", "/PSM1/measured_js", "/PSM2/measured_js",
                  "/PSM1/jaw/measured_js", "/PSM2/jaw/measured_js")
        counts = {}
        for line in info.stdout.splitlines():
            words = line.split()
            for topic in needed:
                if topic in words and "msgs" in words:
                    counts[topic] = int(words[words.index("msgs") - 1])
        pairs = min(counts.values()) if len(counts) == len(needed) else 0
        print(f"in the bag: {counts}")
        datasets = []
        for run in ("convert", "convert_again"):
            dataset = os.path.join(stack.dir, run)
            convert = stack.launch(run, "bag_to_dataset.launch", f"bag:={bag}",
                                   f"out:={dataset}", "recorded_delay:=0.5", *SIZE)
            try:
                convert.wait(120)
            except subprocess.TimeoutExpired:
                harness.check(False, f"{run}: the conversion ends (120 s)", failures)
            log = stack.log(run)
            print("\n".join(line for line in log.splitlines() if "sarpd_bag_to_dataset:" in line))
            datasets.append(dataset)
        dataset = datasets[0]
        same = all(open(os.path.join(datasets[0], f), "rb").read() ==
                   open(os.path.join(datasets[1], f), "rb").read()
                   for f in ("index.json", "robot.json", "commands.json")
                   if os.path.isfile(os.path.join(datasets[0], f)))
        harness.check(same, "the same bag gives the same dataset twice", failures)
        index_file = os.path.join(dataset, "index.json")
        harness.check(os.path.isfile(index_file), "the bag became a dataset", failures)
        if os.path.isfile(index_file):
            with open(index_file) as f:
                index = json.load(f)
            print(f"measured: {index['frame_count']} frames (and the rest frame) of {pairs} "
                  f"stereo pairs in the bag, {index['command_count']} commands, "
                  f"{index['duration_ns'] / 1e9:.2f} s")
            harness.check(index["scenario"] == "recorded" and "ground_truth" not in index,
                          "a recorded dataset without ground truth", failures)
            # Every pair of the bag with its joints a frame (the last may lack the joints after
            # it).
            harness.check(pairs > 30 and index["frame_count"] + 1 >= pairs - 1,
                          f"no frame dropped: {index['frame_count'] + 1} of {pairs} pairs with "
                          f"their joints and jaws", failures)
            harness.check(index["command_count"] >= 300,
                          f"{index['command_count']} commands >= 300", failures)
            sarpd = os.path.join(os.path.dirname(stack.package_root), "sarpd")
            out = os.path.join(stack.dir, "replay-out")
            r = subprocess.run([sarpd, "replay", dataset, "--out", out, "--delay", "1.0",
                                "--no-tracking"], capture_output=True, text=True, timeout=600)
            print(r.stdout[-1500:], r.stderr[-1500:])
            harness.check(r.returncode == 0, "sarpd replay runs on the converted bag", failures)
            metrics_file = os.path.join(out, "metrics.json")
            if r.returncode == 0 and os.path.isfile(metrics_file):
                with open(metrics_file) as f:
                    metrics = json.load(f)
                text = json.dumps(metrics)
                print("metrics.json:", text[:600])
                harness.check(os.path.isfile(os.path.join(out, "demo.mp4")), "a video",
                              failures)
                harness.check(metrics.get("scenario") == "recorded", "the run says it is a "
                              "recording", failures)
                prediction = metrics["prediction"]
                harness.check(prediction["iou_count"] == 0 and prediction["iou_mean"] is None,
                              "no prediction IoU without ground truth", failures)
                harness.check(prediction["opacity_count"] > 0,
                              f"the overlay's opacity in {prediction['opacity_count']} frames",
                              failures)
        harness.finish(failures, stack, ["convert", "convert_again", "replay", "record"])


if __name__ == "__main__":
    main()
