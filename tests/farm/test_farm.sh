#!/usr/bin/env bash
# crossray farm on a real Slurm cluster of one node (docs/farm.md):
#   tests/farm/test_farm.sh CROSSRAY SOURCE_DIR OUT_DIR
# 1. without sbatch on PATH, farm frame fails (exit 3) naming it and submits nothing; bad
#    requests (more bands than rows, lossy tiles) are refused (exit 1) before anything is made;
# 2. a frame of 8 tiles through `farm frame --wait` is the local full render bit for bit
#    (every channel at zero tolerance, and the header attributes that describe the image);
# 3. a suite of three scenes through `farm suite --wait` passes and writes the report page,
#    with the renders of the local regression run, bit for bit; its report job exits 1 for a
#    failed test and 2 for one without a result;
# 4. with one array task cancelled (scancel JOB_INDEX) the merge names the missing tile and
#    its pixels, exits 2, and writes no frame.
# Starts munged, slurmctld and slurmd (tests/farm/slurm-cluster.sh) in a temporary folder and
# stops them by pid however the test ends. Exit 0 pass, 1 failure, 77 skipped (not root, or
# Slurm not installed), except with CI=true, where a skip is a failure.
set -euo pipefail

crossray=$1
source_dir=$2
out=$3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

skip() {
  echo "$*"
  if [ "${CI:-}" = true ]; then
    echo "FAIL: CI=true: the farm tests must run" >&2
    exit 1
  fi
  exit 77
}

rm -rf "$out"
mkdir -p "$out"
scene=$source_dir/scenes/showcase.yaml
# Small and quick: 64 x 48 at 2 spp renders in well under a second; 8 bands of 6 rows.
size=(--width 64 --height 48 --spp 2)

# 1. No Slurm client on PATH: a clear error, exit 3, no job and no script.
set +e
PATH=/nonexistent "$crossray" farm frame "$scene" -o "$out/no-slurm.exr" --tiles 2 "${size[@]}" \
  >"$out/no-slurm.log" 2>&1
code=$?
set -e
[ "$code" -eq 3 ] || fail "without sbatch on PATH: exit $code, not 3"
grep -q "sbatch not found on PATH" "$out/no-slurm.log" || fail "without sbatch: $(cat "$out/no-slurm.log")"
[ ! -e "$out/no-slurm.exr.farm/tiles.sbatch" ] || fail "without sbatch: a script was written"
echo "ok: without sbatch on PATH: $(head -1 "$out/no-slurm.log")"

# Bad requests are refused before anything is submitted (usage errors, exit 1): more bands
# than rows, and lossy tiles, which could not merge bit for bit.
refused() {
  local expect=$1 code
  shift
  set +e
  "$crossray" farm frame "$scene" -o "$out/refused.exr" "${size[@]}" "$@" >"$out/refused.log" 2>&1
  code=$?
  set -e
  [ "$code" -eq 1 ] || fail "farm frame $*: exit $code, not 1"
  grep -q -- "$expect" "$out/refused.log" || fail "farm frame $*: $(cat "$out/refused.log")"
  [ ! -e "$out/refused.exr.farm" ] || fail "farm frame $*: the work folder was made"
}
refused "is more than the film's 48 rows" --tiles 49
refused "dwaa is lossy" --tiles 2 --compression dwaa
echo "ok: 49 bands of a 48-row film and lossy tiles are refused before submitting"

if [ "$(id -u)" -ne 0 ]; then
  skip "the one-node Slurm cluster needs root (slurmd runs jobs as their submitter)"
fi
for command in munged mungekey slurmctld slurmd sbatch scontrol scancel sinfo; do
  command -v "$command" >/dev/null || skip "Slurm and MUNGE not installed (tools/install-farm)"
done

source "$here/slurm-cluster.sh"
# A short path: munged's socket must fit in a sockaddr_un.
cluster=$(mktemp -d /tmp/crossray-farm.XXXXXX)
finish() {
  cluster_stop
  rm -rf "$cluster"
}
trap finish EXIT
cluster_start "$cluster"
echo "ok: one-node cluster up ($(sinfo -h -o '%P %D node(s), %c CPUs, %t'))"

# The header attributes that describe the image: everything OIIO's iinfo -v reports except
# what is about the run (when, how long, which command line).
describing() {
  iinfo -v "$1" | tail -n +2 |
    grep -v -E '^ *(DateTime|crossray:commandLine|crossray:renderTime): '
}

# 2. A frame of 8 tiles against the local render. The output folder's name has a space and
# a quote: every path reaches the tasks through the script's quoting.
frame_dir="$out/frame dir's"
mkdir -p "$frame_dir"
"$crossray" trace "$scene" "${size[@]}" --quiet -o "$out/local.exr"
"$crossray" farm frame "$scene" -o "$frame_dir/full.exr" --tiles 8 "${size[@]}" --wait \
  --sbatch-arg=--time=5 | tee "$out/frame.log"
[ "$(ls "$frame_dir/full.exr.farm/tiles" | wc -l)" -eq 8 ] || fail "not 8 tiles written"
# Zero tolerance on every channel: the merged frame is the local render, bit for bit.
"$crossray" diff "$out/local.exr" "$frame_dir/full.exr" --fail 0 --warn 0 --quiet >/dev/null ||
  fail "the merged frame differs from the local render"
diff <(describing "$out/local.exr") <(describing "$frame_dir/full.exr") ||
  fail "the merged frame's header differs from the local render's"
grep -q "^  0) exec .*'--crop' '0,0,64,6'" "$frame_dir/full.exr.farm/tiles.sbatch" ||
  fail "tile 0 is not the band of rows 0-5"
echo "ok: 8 tiles through Slurm merge to the local render bit for bit, header included"

# 3. A suite of three scenes, both pipelines: six tasks, then the report, as the local
# regression run renders and compares them.
suite=()
for name in three_spheres checker_plane ortho_ellipsoids; do suite+=("$source_dir/scenes/$name.yaml"); done
set +e
"$crossray" farm suite "${suite[@]}" --out "$out/suite" --wait | tee "$out/suite.log"
code=${PIPESTATUS[0]}
set -e
[ "$code" -eq 0 ] || fail "farm suite exited $code; $(cat "$out/suite/logs/report.out")"
grep -q "^report: .*report.html (6 entries)" "$out/suite/logs/report.out" ||
  fail "the report job did not write a page of 6 entries: $(cat "$out/suite/logs/report.out")"
grep -q "6 passed, 0 failed, 0 without a result" "$out/suite/logs/report.out" ||
  fail "not every test passed: $(cat "$out/suite/logs/report.out")"
python3 "$source_dir/tools/regression-test" --crossray "$crossray" --scene checker_plane \
  --pipeline trace --out-dir "$out/local-regression" >/dev/null
"$crossray" diff "$out/local-regression/render.exr" "$out/suite/checker_plane/trace/render.exr" \
  --fail 0 --warn 0 --quiet >/dev/null || fail "the farm's regression render differs from the local one"
echo "ok: a suite of 3 scenes x 2 pipelines through Slurm passes, report page written"

# The report job's verdicts, by running its script again by hand (docs/farm.md, "The work
# folder") over doctored results: a failed test is exit 1, a test without a result exit 2.
report_again() {
  set +e
  (cd "$out/suite" && bash report.sbatch) >"$out/report-again.log" 2>&1
  code=$?
  set -e
}
echo 1 >"$out/suite/checker_plane/trace/exit-status"
report_again
[ "$code" -eq 1 ] || fail "with a failed test the report job exits $code, not 1"
grep -q "failed: checker_plane / trace" "$out/report-again.log" || fail "$(cat "$out/report-again.log")"
rm "$out/suite/ortho_ellipsoids/raster/exit-status"
report_again
[ "$code" -eq 2 ] || fail "with a test without a result the report job exits $code, not 2"
grep -q "no result: ortho_ellipsoids / raster" "$out/report-again.log" ||
  fail "$(cat "$out/report-again.log")"
grep -q "4 passed, 1 failed, 1 without a result" "$out/report-again.log" ||
  fail "$(cat "$out/report-again.log")"
echo "ok: the report job exits 1 for a failed test, 2 for a test without a result"

# 4. One task cancelled: the merge must report its tile missing and fail. The jobs are
# submitted held (sbatch --hold, after --), so task 3 is cancelled before any task runs.
log="$out/cancel.log"
"$crossray" farm frame "$scene" -o "$out/cancelled.exr" --tiles 8 "${size[@]}" --wait \
  -- --hold >"$log" 2>&1 &
farm=$!
for i in $(seq 100); do grep -q "merge job" "$log" && break; sleep 0.1; done
ids=$(sed -n 's/.*array job \([0-9]*\) .*, merge job \([0-9]*\);.*/\1 \2/p' "$log")
[ -n "$ids" ] || { kill "$farm"; fail "no job ids from farm frame: $(cat "$log")"; }
read -r array merge <<<"$ids"
scancel "${array}_3"
scontrol release "$array"
scontrol release "$merge"
set +e
wait "$farm"
code=$?
set -e
cat "$log"
[ "$code" -eq 2 ] || fail "with task 3 cancelled, farm frame --wait exited $code, not 2"
merge_log="$out/cancelled.exr.farm/logs/merge.out"
cat "$merge_log"
grep -q "missing tile .*tile-3.exr: task 3 " "$merge_log" || fail "the merge does not name tile 3: $(cat "$merge_log")"
# Tile 3 is the band of rows 18-23: the merge lists it as x0,y0,x1,y1.
grep -q "0,18,64,24" "$merge_log" || fail "the merge does not list pixels 0,18,64,24: $(cat "$merge_log")"
[ ! -e "$out/cancelled.exr" ] || fail "a frame was written with a tile missing"
echo "ok: with task ${array}_3 cancelled the merge names tile 3 and its pixels and exits 2"
echo "PASS"
