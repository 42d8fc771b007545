#!/usr/bin/env bash
# An installation, used from outside (ctest install.consumer):
#   1. `cmake --install BUILD_DIR --prefix TMP` lays out what cmake/install.cmake says;
#   2. none of our build flags (warnings, -ffp-contract, sanitizers) is in the CMake or
#      pkg-config package, and no private header is installed;
#   3. an out-of-tree consumer (consumer/) is built against it with find_package(Orient) and
#      again with pkg-config, each with -Wall -Wextra -Werror of its own; each converts a
#      sample with the core and calls the installed orientd, started on a free loopback port,
#      with the client; the installed Python package calls it too.
#
#   tests/install/install_test.sh BUILD_DIR
set -euo pipefail
build_dir=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
orientd_pid=
cleanup() {
  if [[ -n $orientd_pid ]]; then kill "$orientd_pid" 2>/dev/null || true; wait "$orientd_pid" || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }
prefix=$tmp/prefix

cmake --install "$build_dir" --prefix "$prefix" > "$tmp/install.log" \
  || { cat "$tmp/install.log"; fail "cmake --install failed"; }
# On a /usr prefix GNUInstallDirs adds the multiarch triplet; elsewhere it is lib/.
libdir=$prefix/lib
for f in bin/orientd bin/orient include/orient/core/orient.h include/orient/base/status_macros.h \
         include/orient/client/orient_client.h include/orient/v1/orient_service.grpc.pb.h \
         include/orient/v1/convert.pb.h include/orient/grpc_health/grpc/health/v1/health.pb.h \
         lib/liborient_core.a lib/liborient_base.a lib/liborient_proto.a lib/liborient_client.a \
         lib/cmake/Orient/OrientConfig.cmake lib/cmake/Orient/OrientConfigVersion.cmake \
         lib/pkgconfig/orient-core.pc lib/pkgconfig/orient-client.pc \
         lib/python3/dist-packages/orient/__init__.py \
         lib/python3/dist-packages/orient/_proto/orient_service_pb2.py \
         share/doc/orient/README.md share/doc/orient/deploy.md; do
  [[ -e $prefix/$f ]] || fail "not installed: $f"
done
echo "install_test: layout ok"
internal=$(find "$prefix/include" -path '*internal*' -o -name '*_flags.h' | head -1)
[[ -z $internal ]] || fail "a private header is installed: $internal"

# Our flags stay ours.
leaked=$(grep -rnoE -- '-W[a-z=-]+|-ffp-contract[=a-z]*|-fsanitize[=a-z,-]*|-O3|orient_warnings' \
           "$libdir/cmake/Orient" "$libdir/pkgconfig" || true)
[[ -z $leaked ]] || fail "build flags in the installed packages: $leaked"

"$prefix/bin/orientd" --listen=127.0.0.1:0 --shutdown_grace=1s > "$tmp/orientd.out" \
  2> "$tmp/orientd.err" &
orientd_pid=$!
address=
for _ in $(seq 100); do
  address=$(sed -n 's/^orientd listening on //p' "$tmp/orientd.out")
  [[ -n $address ]] && break
  kill -0 "$orientd_pid" 2>/dev/null || { cat "$tmp/orientd.err"; fail "installed orientd exited"; }
  sleep 0.1
done
[[ -n $address ]] || fail "installed orientd printed no address"
echo "install_test: installed orientd on $address"

expect_output() {  # $1: what ran, then the output
  local want=$'core 90,0,0\nclient 90,0,0\nhealth SERVING'
  [[ $2 == "$want" ]] || fail "$1 printed '$2', not '$want'"
}

# CMake consumer.
cmake -S "$here/consumer" -B "$tmp/cmake-consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-Wall -Wextra -Werror" \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > "$tmp/consumer-configure.log" 2>&1 \
  || { cat "$tmp/consumer-configure.log"; fail "find_package(Orient) consumer: configure failed"; }
cmake --build "$tmp/cmake-consumer" > "$tmp/consumer-build.log" 2>&1 \
  || { cat "$tmp/consumer-build.log"; fail "find_package(Orient) consumer: build failed"; }
flags=$(grep -oE -- '-ffp-contract[=a-z]*|-fsanitize[=a-z,-]*|-Wshadow|-Wpedantic|-Werror=switch' \
          "$tmp/cmake-consumer/compile_commands.json" || true)
[[ -z $flags ]] || fail "the CMake consumer compiles with our flags: $flags"
grep -q -- "-isystem $prefix/include" "$tmp/cmake-consumer/compile_commands.json" \
  || fail "the CMake consumer does not include $prefix/include"
expect_output "the find_package(Orient) consumer" "$("$tmp/cmake-consumer/orient_consumer" "$address")"
echo "install_test: find_package(Orient) consumer ok"

# pkg-config consumer (the client's libraries first: static archives link in order).
export PKG_CONFIG_PATH=$libdir/pkgconfig
pc_flags=$(pkg-config --cflags --libs orient-client orient-core) || fail "pkg-config failed"
# shellcheck disable=SC2086  # the flags are words
c++ -std=c++17 -Wall -Wextra -Werror -o "$tmp/pc-consumer" "$here/consumer/consumer.cc" $pc_flags \
  2> "$tmp/pc-build.log" || { cat "$tmp/pc-build.log"; fail "pkg-config consumer: build failed"; }
expect_output "the pkg-config consumer" "$("$tmp/pc-consumer" "$address")"
echo "install_test: pkg-config consumer ok ($(pkg-config --modversion orient-core))"

# The installed Python package.
got=$(PYTHONPATH=$prefix/lib/python3/dist-packages PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 -c '
import sys, orient
assert orient.__file__.startswith(sys.argv[2]), orient.__file__
with orient.Client(sys.argv[1]) as c:
    print(c.convert([[1, 0, 0, 0]], "quat@ned", "ypr:deg@ros").round(9).tolist())
' "$address" "$prefix") || fail "the installed Python package failed"
[[ $got == "[[90.0, 0.0, 0.0]]" ]] || fail "the installed Python package printed $got"
echo "install_test: Python package ok"

kill -TERM "$orientd_pid"
wait "$orientd_pid" || fail "installed orientd exited $? on SIGTERM"
orientd_pid=
echo "install_test: passed"
