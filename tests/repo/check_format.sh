#!/usr/bin/env bash
# Every tracked C++ file is formatted as .clang-format says (clang-format-14, Debian 12's),
# so a diff shows what changed and not how an editor wrapped it. Prints each file that is
# not, and the command that fixes it.
set -euo pipefail
cd "${1:-$(dirname "$0")/../..}"
format=$(command -v clang-format-14 || command -v clang-format)
bad=()
while IFS= read -r -d '' file; do
  "$format" --dry-run --Werror "$file" >/dev/null 2>&1 || bad+=("$file")
done < <(git ls-files -z '*.cpp' '*.hpp')
if (( ${#bad[@]} )); then
  printf 'not formatted: %s\n' "${bad[@]}"
  echo "fix: git ls-files '*.cpp' '*.hpp' | xargs $format -i"
  exit 1
fi
echo "check_format: every C++ file formatted"
