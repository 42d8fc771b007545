#!/usr/bin/env bash
# The function-size check that `make test` runs (ctest lint.function_size): no function in
# base/, core/, server/ or client/ longer than 100 lines, so that each stays readable at a
# glance. clang-tidy 14's readability-function-size over the build's compile_commands.json.
#
#   scripts/check-function-size.sh BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: scripts/check-function-size.sh BUILD_DIR}
CLANG_TIDY=${CLANG_TIDY:-clang-tidy-14}
if ! command -v "$CLANG_TIDY" >/dev/null; then
  echo "check-function-size: $CLANG_TIDY not found (scripts/install-deps.sh installs clang-tidy-14)" >&2
  exit 1
fi
[[ -f $build/compile_commands.json ]] || { echo "check-function-size: no $build/compile_commands.json" >&2; exit 1; }

config='{Checks: "-*,readability-function-size", CheckOptions: [{key: readability-function-size.LineThreshold, value: 100}]}'
mapfile -t files < <(find base core server client -name '*.cc' | sort)
report=$(printf '%s\n' "${files[@]}" |
  xargs -P "$(nproc)" -I{} "$CLANG_TIDY" -p "$build" --quiet --config="$config" {} 2>/dev/null |
  grep -A1 'exceeds recommended size' || true)
if [[ -n $report ]]; then
  echo "check-function-size: functions over 100 lines (split them):" >&2
  echo "$report" | grep 'warning:' | sed 's/ \[readability-function-size\]//' >&2
  exit 1
fi
echo "check-function-size: ${#files[@]} files, no function over 100 lines"
