#!/usr/bin/env bash
# Installs the Debian (bookworm) packages Orient needs to build, test and run.
# This file is the single home of the package lists: the Makefile and docker/Dockerfile call it.
# Idempotent: when everything is installed it only checks and exits 0.
# As root it uses apt-get; otherwise it prints the exact command to run and exits 1.
#
#   scripts/install-deps.sh                   build, test and samples (what `make deps` installs)
#   scripts/install-deps.sh --build           only what the CMake build needs (docker build stage)
#   scripts/install-deps.sh --runtime         only the shared libraries orientd and orient load
#                                             (docker runtime stage)
#   scripts/install-deps.sh --python-runtime  only what the Python client package needs to run
#                                             (docker game-stream stage)
#   scripts/install-deps.sh [MODE] --list     print that list, one package a line
set -euo pipefail

# Compiles orientd, orient and the Python stubs (grpc_python_plugin is in protobuf-compiler-grpc).
BUILD_PACKAGES=(
  # toolchain
  build-essential cmake pkg-config
  # libraries
  libabsl-dev libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc
  # gRPC's own .proto files: grpc.health.v1, which orientd serves and the clients call, and
  # grpc.reflection.v1alpha for the reflection test
  grpc-proto
  # orientd's Prometheus metrics (--metrics_listen)
  prometheus-cpp-dev
)

# Everything `make test`, `make bench` and `make demo` need beyond the build.
TEST_PACKAGES=(
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev libeigen3-dev
  # the Python client and its tests (run with /usr/bin/python3)
  python3 python3-grpcio python3-protobuf python3-numpy python3-pytest
  # the Python game-stream sample's plot
  python3-matplotlib
  # the security tests make throwaway certificates (tests/security/make_test_certs.sh)
  openssl
  # tests/deploy reads the compose and Kubernetes YAML
  python3-yaml
  # make bench compares the core with scipy's Rotation (bench/scipy_compare.py)
  python3-scipy
  # the format check of make test (scripts/check-format.sh pins clang-format 14)
  clang-format-14
  # the function-size check of make test (scripts/check-function-size.sh)
  clang-tidy-14
  # make bench's outside HTTP/2 load tool, h2load (bench/h2load_unary.py)
  nghttp2-client
  # make package: dpkg-shlibdeps computes the .deb's Depends (cmake/package.cmake)
  dpkg-dev
  # tests/package checks orientd.service with systemd-analyze verify
  systemd
)

# The packages owning every shared library build/bin/orientd and build/bin/orient link
# directly (readelf -d ... NEEDED, then dpkg -S); apt pulls in what those load in turn
# (libssl3, libre2-9, libc-ares2, zlib1g, libcivetweb1). tests/deploy checks this list against
# the binaries.
RUNTIME_PACKAGES=(
  libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 libstdc++6 libgcc-s1 libc6
  libprometheus-cpp-core1.0 libprometheus-cpp-pull1.0
)

# The orient Python package (assembled by the build in build/python) and its samples, without
# the plot (python3-matplotlib) or the tests.
PYTHON_RUNTIME_PACKAGES=(
  python3 python3-grpcio python3-protobuf python3-numpy
)

mode=all
list=0
for arg in "$@"; do
  case "$arg" in
    --list) list=1 ;;
    --build) mode=build ;;
    --runtime) mode=runtime ;;
    --python-runtime) mode=python-runtime ;;
    *) echo "install-deps: unknown argument '$arg'" \
            "(use --build, --runtime, --python-runtime and/or --list)" >&2
       exit 2 ;;
  esac
done

case "$mode" in
  all) PACKAGES=("${BUILD_PACKAGES[@]}" "${TEST_PACKAGES[@]}") ;;
  build) PACKAGES=("${BUILD_PACKAGES[@]}") ;;
  runtime) PACKAGES=("${RUNTIME_PACKAGES[@]}") ;;
  python-runtime) PACKAGES=("${PYTHON_RUNTIME_PACKAGES[@]}") ;;
esac

if [[ $list -eq 1 ]]; then
  printf '%s\n' "${PACKAGES[@]}"
  exit 0
fi

missing=()
for pkg in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

echo "install-deps: missing Debian packages: ${missing[*]}" >&2
if [[ $(id -u) -ne 0 ]]; then
  echo "install-deps: not root; run:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${#missing[@]} package(s)" >&2
