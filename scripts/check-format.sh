#!/usr/bin/env bash
# The format check that `make test` runs (ctest format.check): every C++ file of ours laid out
# as .clang-format says, by Debian bookworm's clang-format 14, the version this check pins (a
# newer clang-format lays some constructs out differently, so its verdict would not be ours).
#
#   scripts/check-format.sh          check; lists each file that differs, exit 1 if any
#   scripts/check-format.sh --fix    rewrite the files in place (`make format`)
set -euo pipefail
cd "$(dirname "$0")/.."

CLANG_FORMAT=${CLANG_FORMAT:-clang-format-14}
if ! command -v "$CLANG_FORMAT" >/dev/null; then
  echo "check-format: $CLANG_FORMAT not found (scripts/install-deps.sh installs clang-format-14)" >&2
  exit 1
fi
version=$("$CLANG_FORMAT" --version)
if [[ $version != *"version 14."* ]]; then
  echo "check-format: $CLANG_FORMAT is '$version'; this check pins clang-format 14" >&2
  exit 1
fi

# Our sources: not the build trees, not third-party code.
mapfile -t files < <(find base core server client bench tests \
  \( -name '*.h' -o -name '*.cc' \) -not -path '*/third_party/*' | sort)

if [[ ${1:-} == --fix ]]; then
  "$CLANG_FORMAT" -i "${files[@]}"
  echo "check-format: formatted ${#files[@]} files"
  exit 0
fi

bad=()
for f in "${files[@]}"; do
  if ! "$CLANG_FORMAT" --dry-run --Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done
if [[ ${#bad[@]} -gt 0 ]]; then
  echo "check-format: ${#bad[@]} of ${#files[@]} files differ from .clang-format:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "check-format: run 'make format' (scripts/check-format.sh --fix), or see the first diff:" >&2
  "$CLANG_FORMAT" --dry-run "${bad[0]}" 2>&1 | head -20 >&2
  exit 1
fi
echo "check-format: ${#files[@]} files as .clang-format says ($version)"
