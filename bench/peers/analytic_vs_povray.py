#!/usr/bin/env python3
"""crossray against POV-Ray 3.7 on the analytic Whitted scene (bench/peers/analytic.yaml, in
POV-Ray's SDL through `crossray export`, docs/export.md).

First the coverage check: both render an object-id pass (crossray's id AOV at one sample per
pixel, the pixel centre; POV-Ray the export's id variant, flat colours red = id/255, no
anti-aliasing, exact 16-bit output; tools/peers/) and the two id images are compared pixel by
pixel. If more pixels differ than --tolerance allows, nothing is timed: the two would not be
rendering the same geometry.

Then the timing: the beauty render (9 samples per pixel on a 3 x 3 grid, camera ray + 5
bounces, weight cutoff 1/255 in both) by crossray and by POV-Ray, interleaved in one run, at 2
threads and at 1 thread, --runs times each; medians of wall and CPU (user + system) time.
Prints crossray / POV-Ray ratios and each renderer's 2-thread over 1-thread speed-up.

A benchmark: it measures, it never passes or fails on a time. With --coverage-only it is the
coverage test (exit 1 if the id passes disagree). Exit 77 when POV-Ray is not installed (1
where CI=true).
"""
import argparse
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tools"))
from peers import common, povray  # noqa: E402
SCENE = os.path.join(HERE, "analytic.yaml")
INSTALL_HINT = ("POV-Ray 3.7 not installed (tools/install-peers installs Debian's povray as root; "
                "or pass --povray PATH)")


def run(command, log):
    """Runs a command to completion; returns (wall seconds, CPU seconds of the child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(log, "a", encoding="utf-8") as f:
        f.write(" ".join(command) + "\n" + done.stdout + "\n")
    if done.returncode != 0:
        raise SystemExit(f"failed ({done.returncode}): {' '.join(command)}\n{done.stdout[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stdout


def crossray_command(args, output, threads, extra=()):
    return [args.crossray, "trace", SCENE, "-o", output, "--width", str(args.width), "--height",
            str(args.height), "--threads", str(threads), *extra]


def povray_command(args, pov, output, threads, extra=()):
    return [args.povray, "+I" + pov, "+O" + output, f"+W{args.width}", f"+H{args.height}",
            f"+WT{threads}", "-D", "-V", "-GR", *extra]


def coverage(args, work):
    """Compares the two object-id passes (tools/peers/); returns the number of differing
    pixels."""
    ours = common.crossray_ids(args.crossray, SCENE, args.width, args.height, work,
                               oiiotool=args.oiiotool)
    theirs, names = povray.render_ids(args.crossray, SCENE, args.width, args.height, work)
    result = common.compare_ids(names, ours, theirs, povray.TITLE)
    print(result["text"])
    return len(result["differing"])


def rays_line(output):
    m = re.search(r"rays (.*?), [0-9.]+ Mrays/s", output)
    return m.group(1) if m else "?"


def povray_rays_line(output):
    """POV-Ray's own counts from its statistics (camera samples, shadow tests, secondary rays)."""
    counts = {}
    for key in ("Samples", "Shadow Ray Tests", "Reflected Rays", "Refracted Rays"):
        m = re.search(key + r":\s+([0-9]+)", output)
        counts[key] = m.group(1) if m else "?"
    return (f"{counts['Samples']} samples + {counts['Shadow Ray Tests']} shadow tests + "
            f"{counts['Reflected Rays']} reflected + {counts['Refracted Rays']} refracted")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--crossray", default=os.path.join(REPO, "build", "src", "crossray"))
    parser.add_argument("--povray", default=shutil.which("povray"))
    parser.add_argument("--oiiotool", default=shutil.which("oiiotool"))
    parser.add_argument("--width", type=int, default=1920)
    parser.add_argument("--height", type=int, default=1440)
    parser.add_argument("--quick", action="store_true", help="480x360 (a quarter of each side)")
    parser.add_argument("--runs", type=int, default=3, help="timed runs per renderer and threads")
    parser.add_argument("--threads", default="2,1", help="thread counts to time (default 2,1)")
    parser.add_argument("--tolerance", type=int, default=0,
                        help="differing id pixels allowed before timing is refused (default 0)")
    parser.add_argument("--keep", help="keep the images and the log in this folder")
    parser.add_argument("--coverage-only", action="store_true", help="compare the id passes only")
    args = parser.parse_args()
    if args.quick:
        args.width, args.height = 480, 360
    if not args.povray or not shutil.which(args.povray):
        return common.unavailable(INSTALL_HINT)
    if not args.oiiotool:
        raise SystemExit("oiiotool is not installed: run tools/install-deps")
    if not os.access(args.crossray, os.X_OK):
        raise SystemExit(f"{args.crossray}: no crossray binary (build it, or pass --crossray)")
    threads = [int(t) for t in args.threads.split(",")]

    work = args.keep or tempfile.mkdtemp(prefix="crossray-peers-")
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "log.txt")
    try:
        differing = coverage(args, work)
        if differing > args.tolerance:
            raise SystemExit(f"refusing to time: {differing} id pixels differ (--tolerance "
                             f"{args.tolerance}); the two scenes do not cover the same pixels")
        if args.coverage_only:
            return 0
        pov = povray.export(args.crossray, SCENE, args.width, args.height, work, "beauty")
        print(f"timing {args.width}x{args.height}, 9 spp, depth 5, cutoff 1/255, "
              f"{args.runs} runs each, interleaved")
        times = {}  # (renderer, threads) -> list of (wall, cpu)
        rays = pov_rays = ""
        for _ in range(args.runs):
            for t in threads:
                wall, cpu, out = run(crossray_command(args, os.path.join(work, "crossray.png"), t),
                                     log)
                times.setdefault(("crossray", t), []).append((wall, cpu))
                rays = rays_line(out)
                wall, cpu, out = run(povray_command(args, pov, os.path.join(work, "povray.png"), t,
                                                  ["+A0.0", "+AM1", "+R3", "+FN"]), log)
                times.setdefault(("povray", t), []).append((wall, cpu))
                pov_rays = povray_rays_line(out)
        med = {k: (statistics.median(w for w, _ in v), statistics.median(c for _, c in v))
               for k, v in times.items()}
        print(f"crossray rays (one render): {rays}")
        print(f"POV-Ray rays (one render): {pov_rays}")
        print(f"  {'threads':>7}  {'crossray wall':>13} {'POV-Ray wall':>12} {'crossray CPU':>12} "
              f"{'POV-Ray CPU':>11}  {'wall ratio':>10} {'CPU ratio':>9}")
        for t in threads:
            cw, cc = med[("crossray", t)]
            pw, pc = med[("povray", t)]
            print(f"  {t:>7}  {cw:>12.2f}s {pw:>11.2f}s {cc:>11.2f}s {pc:>10.2f}s  "
                  f"{cw / pw:>10.3f} {cc / pc:>9.3f}")
            print(f"           crossray/POV-Ray at {t} thread(s): wall {cw / pw:.3f} "
                  f"(POV-Ray takes {pw / cw:.2f}x crossray's wall time), CPU {cc / pc:.3f}")
        if 1 in threads and 2 in threads:
            for r in ("crossray", "povray"):
                print(f"{r} 2-thread speed-up over 1 thread: "
                      f"{med[(r, 1)][0] / med[(r, 2)][0]:.3f}x (wall)")
        return 0
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
