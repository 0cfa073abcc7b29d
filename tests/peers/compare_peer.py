#!/usr/bin/env python3
"""tools/compare-peer with every peer (label peers): scenes/three_spheres.yaml at 80 x 60 against
POV-Ray and against Mitsuba 3 must exit 0 and write a report page whose coverage table has a
row per object with the pixel counts below, for crossray and for the peer.

  compare_peer.py --crossray CROSSRAY --output-dir DIR

Exit 77 (1 when CI=true) when a peer is missing (tools/install-peers installs both).
"""
import argparse
import html
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tools"))
from peers import PEERS, common  # noqa: E402

SCENE = os.path.join(REPO, "scenes", "three_spheres.yaml")
WIDTH, HEIGHT = 80, 60
# Pixels per object at 80 x 60, one ray per pixel centre (measured: crossray and both peers
# agree on every pixel).
COVERAGE = [("background", 1650), ("floor", 1758), ("clay ball", 430), ("mirror ball", 560),
            ("glass ball", 402)]
# A pixel centre within rounding of a silhouette may fall on either side in another build or
# CPU: each count may move by what compare-peer allows to differ, 0.1% of the 4800 pixels.
SLACK = int(0.001 * WIDTH * HEIGHT)


def check(args, peer):
    page = os.path.join(args.output_dir, f"three_spheres_{peer.NAME}.html")
    if os.path.exists(page):
        os.remove(page)
    done = subprocess.run([sys.executable, os.path.join(REPO, "tools", "compare-peer"), SCENE,
                           "--peer", peer.NAME, "--width", str(WIDTH), "--height", str(HEIGHT),
                           "--crossray", args.crossray, "-o", page],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(f"== compare-peer --peer {peer.NAME}: exit {done.returncode}\n{done.stdout.rstrip()}")
    if done.returncode != 0 or not os.path.isfile(page):
        print(f"FAIL {peer.NAME}: exit {done.returncode}, page {page} "
              f"{'written' if os.path.isfile(page) else 'missing'}")
        return False
    with open(page, encoding="utf-8") as f:
        text = html.unescape(f.read())
    ok = True
    title = re.escape(peer.TITLE)
    for i, (name, expected) in enumerate(COVERAGE):
        row = re.search(rf"id {i}: {re.escape(name)}</td><td>crossray (\d+), {title} (\d+), "
                        rf"differ (\d+)<", text)
        if not row:
            print(f"FAIL {peer.NAME}: no coverage row 'id {i}: {name}' in {page}")
            ok = False
            continue
        mine, theirs, differ = (int(g) for g in row.groups())
        if abs(mine - expected) > SLACK or abs(theirs - expected) > SLACK or differ > SLACK:
            print(f"FAIL {peer.NAME}: {name}: crossray {mine}, {peer.TITLE} {theirs}, differ "
                  f"{differ}; expected {expected} +- {SLACK}")
            ok = False
    return ok


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--crossray", default=common.DEFAULT_CROSSRAY)
    parser.add_argument("--output-dir", required=True)
    args = parser.parse_args()
    for peer in PEERS.values():
        if peer.missing():
            return common.unavailable(peer.missing())
    os.makedirs(args.output_dir, exist_ok=True)
    results = [check(args, peer) for peer in PEERS.values()]
    print("compare-peer: " + ("every peer's page is right" if all(results) else "FAILED"))
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
