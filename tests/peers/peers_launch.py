"""Runs a peer test with the Python of the Mitsuba virtual environment (tools/install-peers).

run_in_mitsuba_venv(peers_dir): returns when this process already is that Python; otherwise
replaces the process by the same script run by it, or exits 77 ("not installed", a CTest skip)
-- 1 when CI=true, where a missing peer is a failure.
"""
import os
import sys


def missing(peers_dir, why):
    print(f"Mitsuba 3 not installed (tools/install-peers {peers_dir} installs it): {why}")
    sys.exit(1 if os.environ.get("CI") == "true" else 77)


def run_in_mitsuba_venv(peers_dir):
    python = os.path.join(os.path.abspath(peers_dir), "mitsuba-venv", "bin", "python")
    if os.environ.get("CROSSRAY_IN_MITSUBA_VENV") == python:
        try:
            import mitsuba  # noqa: F401
            return
        except ImportError as error:
            missing(peers_dir, f"{python} cannot import mitsuba: {error}")
    if not os.access(python, os.X_OK):
        missing(peers_dir, f"no {python}")
    os.environ["CROSSRAY_IN_MITSUBA_VENV"] = python
    sys.stdout.flush()
    os.execv(python, [python] + sys.argv)
