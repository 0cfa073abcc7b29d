#!/usr/bin/env bash
# Every C++ source of the repository is formatted as .clang-format says (clang-format-14,
# Debian 12's). Prints the files that are not and how to fix them; exits 1 if any.
# usage: check_format.sh SOURCE_DIR [CLANG_FORMAT]
set -euo pipefail
root=$1
clang_format=${2:-clang-format-14}
cd "$root"
mapfile -t files < <(git ls-files -- 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' 'tests/*.hpp' 'bench/*.cpp' 2>/dev/null \
                     || find src tests bench -name '*.cpp' -o -name '*.hpp')
unformatted=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  if ! "$clang_format" --style=file --dry-run -Werror "$f" >/dev/null 2>&1; then
    unformatted+=("$f")
  fi
done
if [ ${#unformatted[@]} -gt 0 ]; then
  printf 'check_format: not formatted as .clang-format says: %s\n' "${unformatted[@]}"
  echo "check_format: run: $clang_format -i ${unformatted[*]}"
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
