#!/usr/bin/env python3
"""tools/regression-test fails on a wrong reference, leaving its artefacts, and accepts a
matching tagged alternate (<scene>-<pipeline>-<tag>.exr) when the primary does not match.

  test_regression_tool.py CROSSRAY SCRATCH_DIR
"""
import json
import os
import shutil
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
crossray, scratch = sys.argv[1], sys.argv[2]
shutil.rmtree(scratch, ignore_errors=True)
refs_dir = os.path.join(scratch, "reference")
os.makedirs(refs_dir)
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def regression(out):
    r = subprocess.run([sys.executable, os.path.join(root, "tools", "regression-test"),
                        "--crossray", crossray, "--scene", "spot_lights", "--pipeline", "trace",
                        "--out-dir", out, "--reference-dir", refs_dir],
                       capture_output=True, text=True)
    print(f"-> exit {r.returncode}\n{r.stdout}{r.stderr}", end="")
    return r


# No reference at all: a failure that says how to make one.
r = regression(os.path.join(scratch, "none"))
check(r.returncode == 1 and "tools/refs" in r.stdout, "a missing reference did not fail clearly")

# A wrong reference: another scene's image of the same size (160x90, the same channels).
wrong = os.path.join(root, "reference", "cook_torrance-trace.exr")
shutil.copy(wrong, os.path.join(refs_dir, "spot_lights-trace.exr"))
out = os.path.join(scratch, "wrong")
r = regression(out)
check(r.returncode == 1, f"a wrong reference gave exit {r.returncode}, expected 1")
for name in ("render.exr", "diff.exr", "diff.png"):
    path = os.path.join(out, name)
    check(os.path.exists(path), f"the failure did not leave {name}")
    check(path in r.stdout, f"the failure did not print the path of {name}")
entry = json.load(open(os.path.join(out, "report-entry.json"), encoding="utf-8"))
check(entry["status"] == "failure" and entry["title"] == "spot_lights / trace",
      f"the failure's report entry says {entry['status']} / {entry['title']}")
check([i["label"] for i in entry["images"]][0] == "rendered" and len(entry["images"]) == 4
      and entry["images"][3]["kind"] == "log-heat",
      "the failure's report entry does not list the render, the reference and the two heat maps")

# A matching tagged alternate makes it pass, and the failure artefacts of a passing run go.
shutil.copy(os.path.join(root, "reference", "spot_lights-trace.exr"),
            os.path.join(refs_dir, "spot_lights-trace-otherplatform.exr"))
r = regression(out)
check(r.returncode == 0, f"a matching tagged alternate gave exit {r.returncode}, expected 0")
check("PASS: matches " + os.path.join(refs_dir, "spot_lights-trace-otherplatform.exr") in r.stdout,
      "the pass does not name the alternate that matched")
check(not os.path.exists(os.path.join(out, "diff.exr")), "a passing run left a stale difference image")
# The heat map stays, made afresh against the alternate that matched, for the report.
entry = json.load(open(os.path.join(out, "report-entry.json"), encoding="utf-8"))
check(entry["status"] == "pass", f"the pass's report entry says {entry['status']}")
check(any(i["path"].endswith("spot_lights-trace-otherplatform.exr") for i in entry["images"]),
      "the pass's report entry does not show the alternate that matched")
check(os.path.exists(os.path.join(out, "diff.png")), "a passing run left no heat map for the report")

sys.exit(1 if failures else 0)
