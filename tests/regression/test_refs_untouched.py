#!/usr/bin/env python3
"""tools/refs never overwrites an existing reference without --update.

  test_refs_untouched.py CROSSRAY SCRATCH_DIR

1. A sentinel file (not even an image) at a reference's path survives `tools/refs`
   byte for byte and with its modification time, and the run says it was left untouched.
2. A missing reference next to it is written (so the run did render) and is a half-float EXR
   that passes the regression comparison.
3. With --update the sentinel is replaced and the run prints what changed (the old file is
   unreadable, so the diff reports a file error).
4. A second --update, whose render has the same pixels, keeps the file (when the work tree is
   clean, as in CI; in a dirty tree the run needs --allow-dirty, records it in crossray:note
   and therefore replaces the file).
5. A crossray built from another commit than HEAD is refused without --allow-dirty, and
   nothing is written.
"""
import os
import shutil
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
crossray, scratch = sys.argv[1], sys.argv[2]
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


sys.path.insert(0, os.path.join(root, "tools"))
import refs_settings  # noqa: E402

# tools/refs refuses a dirty work tree (item 5); a developer's tree may be dirty, CI's is not.
dirty = subprocess.run(["git", "-C", root, "status", "--porcelain", "--untracked-files=no", "--",
                        ".", ":(exclude)reference"], capture_output=True, text=True).stdout.strip()
allow = ["--allow-dirty"] if dirty else []
print("work tree " + ("dirty: the runs pass --allow-dirty" if dirty else "clean"))


def refs(*extra, exe=None):
    r = subprocess.run([sys.executable, os.path.join(root, "tools", "refs"), "--crossray",
                        exe or crossray, "--reference-dir", scratch, "--scene", "spot_lights",
                        *allow, *extra], capture_output=True, text=True)
    print(f"$ tools/refs {' '.join(extra)} -> exit {r.returncode}\n{r.stdout}{r.stderr}", end="")
    return r


sentinel = os.path.join(scratch, "spot_lights-trace.exr")
content = b"sentinel: an existing reference that must survive\n"
with open(sentinel, "wb") as f:
    f.write(content)
os.utime(sentinel, (1_000_000_000, 1_000_000_000))  # a fixed, old time to compare with

r = refs()
check(r.returncode == 0, f"tools/refs exited {r.returncode}, expected 0")
with open(sentinel, "rb") as f:
    check(f.read() == content, "the existing reference was overwritten without --update")
check(os.stat(sentinel).st_mtime == 1_000_000_000, "the existing reference's mtime changed")
check("spot_lights-trace.exr: exists, left untouched" in r.stdout,
      "the run did not say the existing reference was left untouched")
raster = os.path.join(scratch, "spot_lights-raster.exr")
check(os.path.exists(raster), "the missing raster reference was not written")
with open(raster, "rb") as f:
    check(f.read(4) == b"\x76\x2f\x31\x01", "the raster reference is not an OpenEXR file")
check(not [n for n in os.listdir(scratch) if n.startswith(".")], "a temporary file was left behind")

# The written reference matches a fresh render: the settings of tools/refs and of the
# regression test are the same.
t = subprocess.run([sys.executable, os.path.join(root, "tools", "regression-test"), "--crossray",
                    crossray, "--scene", "spot_lights", "--pipeline", "raster", "--out-dir",
                    os.path.join(scratch, "check"), "--reference-dir", scratch],
                   capture_output=True, text=True)
print(t.stdout, end="")
check(t.returncode == 0, "a fresh render does not match the reference tools/refs wrote")

r = refs("--update", "--pipeline", "trace")
check(r.returncode == 0, f"tools/refs --update exited {r.returncode}, expected 0")
with open(sentinel, "rb") as f:
    check(f.read(4) == b"\x76\x2f\x31\x01", "--update did not replace the old reference")
check("spot_lights-trace.exr: updated, old reference unreadable" in r.stdout,
      "--update did not report the comparison with the old reference")

# 4. --update on a reference whose pixels a fresh render reproduces keeps the old file (only
#    the render time in its metadata would differ), so regenerating does not churn git.
os.utime(sentinel, (1_000_000_000, 1_000_000_000))
r = refs("--update", "--pipeline", "trace")
if dirty:
    check("note" in refs_settings.render_metadata(sentinel),
          "--allow-dirty was not recorded in crossray:note")
    check(os.stat(sentinel).st_mtime != 1_000_000_000,
          "--update kept a reference although the new one records a dirty tree")
else:
    check("spot_lights-trace.exr: pixels identical to the old reference, old file kept" in r.stdout,
          "--update did not say the pixels were identical")
    check(os.stat(sentinel).st_mtime == 1_000_000_000, "--update rewrote an identical reference")
    check("note" not in refs_settings.render_metadata(sentinel), "a clean reference has a note")

# 5. A stale build: a crossray whose --version names another commit is refused.
stale = os.path.join(scratch, "stale-crossray")
with open(stale, "w") as f:
    f.write("#!/bin/sh\n[ \"$1\" = --version ] && { echo 'crossray 0.1.0 (000000000000)'; exit 0; }\n"
            f"exec '{crossray}' \"$@\"\n")
os.chmod(stale, 0o755)
os.remove(raster)
allow_saved, allow = allow, []
r = refs(exe=stale)
allow = allow_saved
check(r.returncode == 1 and "not from HEAD" in r.stderr, "a stale build was not refused")
check(not os.path.exists(raster), "a refused run wrote a reference")

# 6. tools/refs --update stopped by SIGTERM at any moment: nothing is left in the reference
#    folder but the reference itself, old or new and whole, and the exit code says so.
import signal  # noqa: E402
import time  # noqa: E402
for delay in (0.3, 0.8, 1.5):
    p = subprocess.Popen([sys.executable, os.path.join(root, "tools", "refs"), "--crossray", crossray,
                          "--reference-dir", scratch, "--scene", "spot_lights", "--pipeline", "trace",
                          "--update", *allow], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    time.sleep(delay)
    p.send_signal(signal.SIGTERM)
    p.communicate()
    # 143 from its handler; -15 when the signal came before Python had installed it (nothing
    # was made yet); 0 when the run was over.
    check(p.returncode in (0, 128 + signal.SIGTERM, -signal.SIGTERM),
          f"SIGTERM after {delay} s: exit {p.returncode}")
    left = [n for n in os.listdir(scratch) if n.startswith(".")]
    check(not left, f"SIGTERM after {delay} s left {left} in the reference folder")
    with open(sentinel, "rb") as f:
        check(f.read(4) == b"\x76\x2f\x31\x01", f"SIGTERM after {delay} s: the reference is not a whole EXR")

sys.exit(1 if failures else 0)
