#!/usr/bin/python3
"""Headless check that rviz draws the hexa vehicle: Xvfb + software OpenGL + rviz with
config/hexa.rviz, a fake hovering paper hexacopter (scripts/fake_vehicle.py: rotor 1 failed,
rotor 2 saturated, an attitude setpoint) and the hexa_rviz/Markers nodelet.

1. starts Xvfb on a free display (-displayfd), a roscore on a free port (unless
   --use-running-master, e.g. inside rostest), the fake vehicle and rviz;
2. once rviz has rendered (its background colour fills the screen) takes a BASELINE
   screenshot: same scene, no markers yet;
3. starts the markers nodelet and takes screenshots (import -window root) until the marker
   colours (failed rotor black, saturated rotor red, speed-coloured rotors, magenta attitude
   ghost, cyan trail) each cover at least --min-pixels more pixels than in the baseline, or
   --timeout passes;
4. stops everything it started and exits 0 only if the vehicle was found.

`--compare BASELINE IMAGE` only runs the pixel analysis on two existing screenshots.
Prints one JSON line with the pixel counts. Needs Xvfb, ImageMagick (import, convert), numpy.
"""
import argparse
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import xmlrpc.client

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.dirname(HERE)
BACKGROUND = (48, 48, 48)  # Global Options / Background Color of config/hexa.rviz

# Pixel classes of the marker colours (marker_geometry.h), tolerant to rviz's lighting.
# Each is a function of float arrays r, g, b (0..255) -> bool mask.
CLASSES = {
    "failed_black": lambda r, g, b: np.maximum(np.maximum(r, g), b) < 22,
    "saturated_red": lambda r, g, b: (r > 110) & (r > 3.0 * np.maximum(g, b)),
    "speed_green_yellow": lambda r, g, b: (g > 100) & (b < 0.55 * g) & (g > 0.7 * r),
    "setpoint_magenta": lambda r, g, b: (r > 100) & (b > 100) & (g < 0.6 * np.minimum(r, b)),
    "trail_cyan": lambda r, g, b: (b > 140) & (g > 110) & (r < 0.5 * g),
}
# Minimum extra pixels per class (fractions of --min-pixels: the trail is a thin line).
WEIGHTS = {"failed_black": 1.0, "saturated_red": 1.0, "speed_green_yellow": 1.0,
           "setpoint_magenta": 0.5, "trail_cyan": 0.25}


def read_image(path):
    """PNG -> HxWx3 float array, through ImageMagick's binary PPM (no PIL needed)."""
    ppm = subprocess.run(["convert", path, "-depth", "8", "ppm:-"], check=True,
                         stdout=subprocess.PIPE).stdout
    # Header: P6 <w> <h> <max>, whitespace separated, then one whitespace byte.
    fields, pos = [], 0
    while len(fields) < 4:
        while ppm[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not ppm[pos:pos + 1].isspace():
            pos += 1
        fields.append(ppm[start:pos])
    pos += 1
    w, h = int(fields[1]), int(fields[2])
    data = np.frombuffer(ppm, dtype=np.uint8, count=w * h * 3, offset=pos)
    return data.reshape(h, w, 3).astype(np.float64)


def count_classes(img):
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    counts = {name: int(np.count_nonzero(f(r, g, b))) for name, f in CLASSES.items()}
    bg = np.all(np.abs(img - np.array(BACKGROUND)) <= 8, axis=2)
    counts["background_fraction"] = float(np.count_nonzero(bg)) / bg.size
    return counts


def compare(baseline_png, image_png, min_pixels):
    """Returns (ok, report): every marker class must gain min_pixels * weight over baseline."""
    base = count_classes(read_image(baseline_png))
    img = count_classes(read_image(image_png))
    report = {"baseline": base, "image": img, "gain": {}, "missing": []}
    if base["background_fraction"] < 0.15:
        report["missing"].append("baseline is not an rviz view (background colour %.0f %%)"
                                 % (100 * base["background_fraction"]))
    for name in CLASSES:
        gain = img[name] - base[name]
        report["gain"][name] = gain
        if gain < WEIGHTS[name] * min_pixels:
            report["missing"].append(name)
    return not report["missing"], report


class Processes:
    """Everything this script starts, each in its own process group; stopped in reverse."""

    def __init__(self, log_dir):
        self.log_dir = log_dir
        self.procs = []

    def start(self, name, argv, env=None, **kw):
        log = open(os.path.join(self.log_dir, name + ".log"), "wb")
        p = subprocess.Popen(argv, env=env, stdout=log, stderr=subprocess.STDOUT,
                             start_new_session=True, **kw)
        self.procs.append((name, p, log))
        return p

    def stop_all(self):
        for name, p, log in reversed(self.procs):
            if p.poll() is None:
                for sig, wait in ((signal.SIGINT, 10.0), (signal.SIGTERM, 5.0),
                                  (signal.SIGKILL, 5.0)):
                    try:
                        os.killpg(p.pid, sig)
                    except ProcessLookupError:
                        break
                    try:
                        p.wait(wait)
                        break
                    except subprocess.TimeoutExpired:
                        continue
            log.close()
        self.procs = []


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_master(uri, timeout):
    deadline = time.time() + timeout
    while time.time() < deadline:
        try:
            code, _, _ = xmlrpc.client.ServerProxy(uri).getPid("/rviz_screenshot")
            if code == 1:
                return True
        except (OSError, xmlrpc.client.Error):
            pass
        time.sleep(0.5)
    return False


def start_xvfb(procs, size):
    read_fd, write_fd = os.pipe()
    procs.start("xvfb", ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", size + "x24",
                         "-nolisten", "tcp", "-noreset"], pass_fds=(write_fd,))
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        display = f.readline().strip()  # blocks until Xvfb is ready
    if not display:
        raise RuntimeError("Xvfb did not start (see xvfb.log)")
    return ":" + display


def screenshot(env, path):
    subprocess.run(["import", "-window", "root", path], env=env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60)


def package_path(name, fallback):
    """Where a package's share files are (source or install space), else `fallback`."""
    try:
        import rospkg
        return rospkg.RosPack().get_path(name)
    except Exception:  # rospkg missing or package not on ROS_PACKAGE_PATH
        return fallback


def default_vehicle_file():
    description = package_path("hexa_description", os.path.join(PKG, "..", "hexa_description"))
    return os.path.normpath(os.path.join(description, "config", "hexa_x_paper.yaml"))


def default_config():
    return os.path.join(package_path("hexa_rviz", PKG), "config", "hexa.rviz")


def run(args):
    work = tempfile.mkdtemp(prefix="hexa_rviz_screenshot_")
    procs = Processes(work)
    result = {"ok": False, "logs": work}

    def on_signal(signum, _frame):
        procs.stop_all()
        sys.exit(128 + signum)

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    try:
        env = dict(os.environ)
        env["LIBGL_ALWAYS_SOFTWARE"] = "1"
        env["ROS_HOME"] = env.get("ROS_HOME", os.path.expanduser("~/.ros"))
        env["DISPLAY"] = start_xvfb(procs, args.size)
        result["display"] = env["DISPLAY"]
        if not args.use_running_master:
            port = free_port()
            env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
            procs.start("roscore", ["roscore", "-p", str(port)], env=env)
        uri = env.get("ROS_MASTER_URI", "http://127.0.0.1:11311")
        if not wait_for_master(uri, 60.0):
            raise RuntimeError("no ROS master at " + uri)
        ns = "/" + args.ns.strip("/")
        procs.start("fake_vehicle", [sys.executable, os.path.join(HERE, "fake_vehicle.py"),
                                     "__ns:=" + ns, "__name:=fake_vehicle",
                                     "_vehicle_file:=" + args.vehicle_file], env=env)
        procs.start("rviz", ["rviz", "-d", args.config, "__ns:=" + ns, "__name:=rviz_screenshot"],
                    env=env)

        # Baseline: rviz rendering the scene (grid, background) before any marker exists.
        baseline = os.path.join(work, "baseline.png")
        deadline = time.time() + args.timeout
        rendered_since = None
        while True:
            if time.time() > deadline:
                raise RuntimeError("rviz did not render within %.0f s (see rviz.log)" % args.timeout)
            time.sleep(2.0)
            screenshot(env, baseline)
            if count_classes(read_image(baseline))["background_fraction"] > 0.15:
                rendered_since = rendered_since or time.time()
                if time.time() - rendered_since >= args.settle:
                    screenshot(env, baseline)
                    break
        result["baseline_png"] = baseline

        procs.start("markers", ["rosrun", "nodelet", "nodelet", "standalone", "hexa_rviz/Markers",
                                "__ns:=" + ns, "__name:=markers",
                                "_vehicle_file:=" + args.vehicle_file], env=env)
        image = os.path.join(work, "screenshot.png")
        deadline = time.time() + args.timeout
        attempts = 0
        ok = False
        while time.time() < deadline and not ok:
            time.sleep(3.0)
            attempts += 1
            screenshot(env, image)
            ok, report = compare(baseline, image, args.min_pixels)
            if ok and args.settle > 0:
                # Let the trail grow a little, then keep a screenshot that passes too.
                time.sleep(args.settle)
                screenshot(env, image)
                ok, report = compare(baseline, image, args.min_pixels)
        result.update(report)
        result["attempts"] = attempts
        result["ok"] = ok
        if args.output:
            out = os.path.abspath(args.output)
            os.makedirs(os.path.dirname(out), exist_ok=True)
            shutil.copyfile(image, out)
            result["screenshot_png"] = out
        if args.baseline:
            shutil.copyfile(baseline, os.path.abspath(args.baseline))
            result["baseline_png"] = os.path.abspath(args.baseline)
    except (RuntimeError, subprocess.SubprocessError, OSError) as e:
        result["error"] = str(e)
    finally:
        procs.stop_all()
    # Logs and screenshots stay for inspection only when something went wrong.
    if result["ok"] and args.output and not args.keep:
        shutil.rmtree(work, ignore_errors=True)
        result.pop("logs")
        if result.get("baseline_png", "").startswith(work):
            result.pop("baseline_png")
    print(json.dumps(result, sort_keys=True))
    return 0 if result["ok"] else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--output", help="where to copy the final screenshot (PNG)")
    ap.add_argument("--baseline", help="where to copy the screenshot without markers (PNG)")
    ap.add_argument("--vehicle-file", default=default_vehicle_file())
    ap.add_argument("--config", default=default_config())
    ap.add_argument("--ns", default="hexa")
    ap.add_argument("--size", default="1024x768", help="screen size WxH")
    ap.add_argument("--timeout", type=float, default=180.0,
                    help="s to wait for rviz, then again for the markers")
    ap.add_argument("--settle", type=float, default=5.0, help="s to let rviz settle")
    ap.add_argument("--min-pixels", type=int, default=300)
    ap.add_argument("--use-running-master", action="store_true",
                    help="use $ROS_MASTER_URI (rostest) instead of starting a roscore")
    ap.add_argument("--keep", action="store_true",
                    help="keep the work folder (logs, screenshots) after a successful run")
    ap.add_argument("--compare", nargs=2, metavar=("BASELINE", "IMAGE"),
                    help="only analyse two existing screenshots")
    args = ap.parse_args()
    if args.compare:
        ok, report = compare(args.compare[0], args.compare[1], args.min_pixels)
        report["ok"] = ok
        print(json.dumps(report, sort_keys=True))
        return 0 if ok else 1
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
