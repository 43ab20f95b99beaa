"""The ROS integration tests' harness: a roscore of their own on a free port, nodes and launch
files started as a lab starts them (the package in <build>/ros, found through ROS_PACKAGE_PATH),
their output kept in files, and rospy in this process to watch the topics.

Run by CTest as: /usr/bin/python3 tests/ros/test_<name>.py <build>/ros
"""

import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

SKIP = 77  # CTest's SKIP_RETURN_CODE for these tests


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Stack:
    """Processes on one roscore; everything is stopped on exit, the roscore last."""

    def __init__(self, package_root, master_host="127.0.0.1"):
        self.package_root = os.path.abspath(package_root)
        self.bin = os.path.join(self.package_root, "sarpd", "bin")
        self.port = free_port()
        self.dir = tempfile.mkdtemp(prefix="sarpd-ros-test-")
        self.env = dict(os.environ)
        self.env.update({
            "ROS_MASTER_URI": f"http://{master_host}:{self.port}",
            "ROS_IP": master_host,
            "ROS_PACKAGE_PATH": self.package_root,
            "ROS_HOME": self.dir,
            "ROS_LOG_DIR": os.path.join(self.dir, "log"),
            "ROSCONSOLE_STDOUT_LINE_BUFFERED": "1",
        })
        self.env.pop("ROS_HOSTNAME", None)
        self.procs = {}
        os.environ.update({k: self.env[k] for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME",
                                                    "ROS_LOG_DIR")})

    def log_path(self, name):
        return os.path.join(self.dir, name + ".log")

    def start(self, name, argv, prefix=()):
        log = open(self.log_path(name), "w")
        p = subprocess.Popen(list(prefix) + list(argv), env=self.env, stdout=log,
                             stderr=subprocess.STDOUT, start_new_session=True)
        self.procs[name] = p
        return p

    def roscore(self, prefix=()):
        self.start("roscore", ["roscore", "-p", str(self.port)], prefix)
        deadline = time.time() + 30
        while time.time() < deadline:
            r = subprocess.run(prefix + ("rosparam", "get", "/rosdistro"), env=self.env,
                               capture_output=True)
            if r.returncode == 0:
                return
            time.sleep(0.3)
        raise SystemExit("roscore did not come up in 30 s:\n" + self.log("roscore"))

    def launch(self, name, launch_file, *args, prefix=()):
        return self.start(name, ["roslaunch", "--wait", "sarpd", launch_file] + list(args),
                          prefix)

    def node(self, name, program, *args, prefix=()):
        return self.start(name, [os.path.join(self.bin, program), f"__name:={name}"] +
                          list(args), prefix)

    def stop(self, name, sig=signal.SIGINT, wait=15):
        p = self.procs.pop(name)
        if p.poll() is None:
            os.killpg(p.pid, sig)
            try:
                p.wait(wait)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        return p.returncode

    def alive(self, name):
        return self.procs[name].poll() is None

    def log(self, name):
        with open(self.log_path(name), errors="replace") as f:
            return f.read()

    def wait_for_log(self, name, needles, timeout):
        """Polls node `name`'s log until each of `needles` is in it or `timeout` seconds pass;
        returns the log as it was then."""
        deadline = time.monotonic() + timeout
        while True:
            log = self.log(name)
            if all(n in log for n in needles) or time.monotonic() > deadline:
                return log
            time.sleep(0.1)

    def close(self, keep_files=False):
        for name in [n for n in self.procs if n != "roscore"]:
            self.stop(name)
        if "roscore" in self.procs:
            self.stop("roscore")
        if keep_files:
            print(f"(the run's logs and files are in {self.dir})")
        else:
            shutil.rmtree(self.dir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, *exc):
        self.close(keep_files=exc_type is not None and exc_type is not SystemExit)


class Recorder:
    """Arrival times (monotonic) and stamps of every message on a topic. msg_type None: the
    message is not deserialised (images: Python would spend the cores the stack needs), its
    stamp read from the header at the front of its bytes."""

    def __init__(self, topic, msg_type, keep=None):
        import rospy
        self.lock = threading.Lock()
        self.arrivals = []  # (arrival monotonic s, header stamp ns, extra)
        self.keep = keep
        self.raw = msg_type is None
        self.sub = rospy.Subscriber(topic, rospy.AnyMsg if self.raw else msg_type, self._cb,
                                    queue_size=50, tcp_nodelay=True)

    def _cb(self, msg):
        t = time.monotonic()
        if self.raw:
            _, sec, nsec = struct.unpack_from("<III", msg._buff, 0)
            stamp = sec * 1_000_000_000 + nsec
        else:
            stamp = msg.header.stamp.to_nsec() if hasattr(msg, "header") else None
        with self.lock:
            self.arrivals.append((t, stamp, self.keep(msg) if self.keep else None))

    def snapshot(self):
        with self.lock:
            return list(self.arrivals)

    def count_since(self, t0):
        return sum(1 for a in self.snapshot() if a[0] >= t0)

    def wait_for(self, n, timeout, since=0.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.count_since(since) >= n:
                return True
            time.sleep(0.05)
        return False


def init_rospy(name):
    import rospy
    rospy.init_node(name, anonymous=True, disable_signals=True)
    return rospy


# How many times slower than a release build the programs under test run: the sanitizer presets
# set SARPD_TEST_SLOWDOWN (ThreadSanitizer: 5, docs/hardening.md). Only counts that measure speed
# (frames in a time, a rate) are divided by it; what must happen still must.
SLOWDOWN = max(1.0, float(os.environ.get("SARPD_TEST_SLOWDOWN", "1")))


def at_least(n):
    """The count `n` a release build must reach, for a build SLOWDOWN times slower (at least 1)."""
    return max(1, int(n / SLOWDOWN))


def check(condition, message, failures):
    print(("ok   " if condition else "FAIL ") + message, flush=True)
    if not condition:
        failures.append(message)


def finish(failures, stack=None, logs=()):
    if failures and stack:
        for name in logs:
            try:
                print(f"----- {name} log (last 60 lines) -----")
                print("\n".join(stack.log(name).splitlines()[-60:]))
            except OSError:
                pass
    sys.exit(1 if failures else 0)
