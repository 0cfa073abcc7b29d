#!/usr/bin/env python3
"""Runs one tests/python/test_*.py file under pytest for CTest (label "python", docs/python.md).

usage: run_pytest.py --module-dir DIR TEST_FILE
DIR is the folder of the built module crossray (empty when the build had no pybind11). Without
the module, NumPy or pytest the test is skipped (exit 77) with a line naming what is missing,
or fails (exit 1) when CI=true."""
import argparse
import importlib.util
import os
import sys


def unavailable(what):
    line = f"{what} not installed (tools/install-deps installs it)"
    if os.environ.get("CI") == "true":
        print(f"run_pytest: {line}: a failure under CI=true")
        sys.exit(1)
    print(f"run_pytest: {line}")
    sys.exit(77)


parser = argparse.ArgumentParser()
parser.add_argument("--module-dir", default="")
parser.add_argument("test_file")
args = parser.parse_args()

if not args.module_dir:
    unavailable("pybind11 (pybind11-dev, python3-pybind11)")
for package, debian in (("numpy", "python3-numpy"), ("pytest", "python3-pytest")):
    if importlib.util.find_spec(package) is None:
        unavailable(f"{package} ({debian})")

sys.path.insert(0, args.module_dir)
# Nothing written into the source tree: no __pycache__ (pytest's rewritten test modules
# included) and no .pytest_cache (-p no:cacheprovider).
sys.dont_write_bytecode = True
import pytest  # noqa: E402

sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", args.test_file]))
