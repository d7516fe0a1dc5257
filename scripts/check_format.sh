#!/usr/bin/env bash
# Checks that the C++ sources follow .clang-format (changes nothing):
#   bash scripts/check_format.sh                 every .cc / .h under lib/ apps/ tests/ bench/ examples/ fuzz/
#   bash scripts/check_format.sh --changed BASE  only those this branch changed since it left BASE (e.g. main)
# Fails (exit 1) listing each file clang-format would change; to fix one:
# clang-format -i FILE.
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format || true)}
[ -n "$CLANG_FORMAT" ] || { echo "check_format.sh: clang-format not found (scripts/install-deps.sh installs it)" >&2; exit 1; }
dirs=(lib apps tests bench examples fuzz)
pattern='\.(cc|h)$'
if [ "${1:-}" = "--changed" ]; then
  base=${2:?"usage: check_format.sh --changed BASE"}
  # Changed on this branch since it left BASE (committed or not), not what BASE did since.
  fork=$(git merge-base "$base" HEAD)
  mapfile -t files < <(git diff --name-only --diff-filter=d "$fork" -- "${dirs[@]}" | grep -E "$pattern" || true)
else
  mapfile -t files < <(git ls-files -- "${dirs[@]}" | grep -E "$pattern" || true)
fi
if [ "${#files[@]}" -eq 0 ]; then
  echo "check_format.sh: no C++ files to check"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  "$CLANG_FORMAT" --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if [ "${#bad[@]}" -gt 0 ]; then
  printf '  %s\n' "${bad[@]}" >&2
  echo "check_format.sh: ${#bad[@]} of ${#files[@]} files are not formatted as .clang-format says (clang-format -i FILE)" >&2
  exit 1
fi
echo "check_format.sh: ${#files[@]} files formatted"
