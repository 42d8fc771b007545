#!/usr/bin/env bash
# make image-test: builds every image of docker/Dockerfile with a container engine that works
# (docker, else podman) and runs them for real, checking from outside the container:
#   1. the orientd image, host networking, on a free loopback port (metrics on another): gRPC
#      health SERVING, a conversion, the metrics endpoint, the image's own HEALTHCHECK command
#      run in the container;
#   2. the game-stream image against it (exit 0, every sample back, its check line);
#   3. a graceful stop with a stream open: SIGTERM, the stream ended UNAVAILABLE after the
#      grace, exit status 0, inside the grace plus the backstop.
# Only loopback addresses. Prints each image's size and the time taken. Needs the host build
# (build/bin/orient, Makefile's image-test target builds it) and /usr/bin/python3.
#
#   scripts/image-test.sh [BUILD_DIR]      ENGINE=docker|podman to choose; JOBS=N for the build
#
# This sandbox has no Docker engine; podman works once ../shared/tools/container-runtime.sh has
# set it up (as root, once). See docs/deploy.md, "Building and running the images".
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
cli=$build_dir/bin/orient
started=$(date +%s)
say() { echo "image-test: $*"; }
fail() { echo "image-test: FAIL: $*" >&2; exit 1; }
[[ -x $cli ]] || fail "$cli is not built (make build)"

# --- the engine: the first whose daemon answers ----------------------------------------------
engine=${ENGINE:-}
if [[ -z $engine ]]; then
  if command -v docker >/dev/null && docker info >/dev/null 2>&1; then
    engine=docker
  elif command -v podman >/dev/null && podman info >/dev/null 2>&1; then
    engine=podman
  fi
fi
if [[ -z $engine ]]; then
  {
    echo "image-test: no container engine works here:"
    if command -v docker >/dev/null; then
      echo "  docker: 'docker info' fails (a client without a running engine)"
    else
      echo "  docker: not installed"
    fi
    if command -v podman >/dev/null; then
      echo "  podman: 'podman info' fails"
    else
      echo "  podman: not installed"
    fi
    echo "Install Docker or podman. On the project's sandbox machines, as root, once:"
    echo "  bash ../shared/tools/container-runtime.sh"
  } >&2
  exit 1
fi
build_flags=()
if [[ $engine == podman ]]; then
  # OCI images drop HEALTHCHECK. Host networking and chroot isolation are what podman can use
  # on the sandbox machines (no bridge, cgroups of their own); they work elsewhere too.
  build_flags+=(--format docker --isolation chroot --network host)
fi
say "engine: $engine ($($engine --version))"

# --- build every image the Dockerfile ends in (stages no other stage copies from) -----------
mapfile -t stages < <(sed -n 's/^FROM .* AS \([a-z0-9_-]*\)$/\1/ip' docker/Dockerfile)
mapfile -t intermediate < <(sed -n 's/^COPY --from=\([a-z0-9_-]*\) .*/\1/p' docker/Dockerfile | sort -u)
images=()
for stage in "${stages[@]}"; do
  printf '%s\n' "${intermediate[@]}" | grep -qx "$stage" || images+=("$stage")
done
[[ " ${images[*]} " == *" orientd "* && " ${images[*]} " == *" game-stream "* ]] ||
  fail "docker/Dockerfile's final stages are '${images[*]}', not orientd and game-stream"
for stage in "${images[@]}"; do
  t0=$(date +%s)
  say "building $stage (orient/$stage:dev)"
  $engine build "${build_flags[@]}" --build-arg "JOBS=${JOBS:-2}" -f docker/Dockerfile \
    --target "$stage" -t "orient/$stage:dev" . > "$build_dir/image-test-$stage.log" 2>&1 ||
    { tail -40 "$build_dir/image-test-$stage.log"; fail "building $stage failed (log: $build_dir/image-test-$stage.log)"; }
  say "built orient/$stage:dev in $(($(date +%s) - t0)) s"
done
for stage in "${images[@]}"; do
  bytes=$($engine image inspect --format '{{.Size}}' "orient/$stage:dev")
  say "size of orient/$stage:dev: $((bytes / 1000000)) MB"
done
healthcheck=$($engine image inspect --format '{{json .Config.Healthcheck}}' orient/orientd:dev)
[[ $healthcheck == *'"orient","health"'* ]] ||
  fail "orient/orientd:dev has no HEALTHCHECK ($healthcheck): built as OCI?"

# --- run orientd on free loopback ports --------------------------------------------------------
read -r port metrics_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
grace=4
tmp=$(mktemp -d)
container=
stream_pid=
cleanup() {
  exec 3>&- 2>/dev/null || true
  [[ -n $stream_pid ]] && kill "$stream_pid" 2>/dev/null || true
  [[ -n $container ]] && $engine rm -f "$container" >/dev/null 2>&1 || true
  rm -rf "$tmp"
}
trap cleanup EXIT
run_flags=(--network host)
# No systemd here to run podman's health-check timer; the check itself is run below. (podman
# still complains about the timer on stderr: kept in engine.err, shown only on a failure.)
[[ $engine == podman ]] && run_flags+=(--health-interval=disable)
container=$($engine run -d "${run_flags[@]}" orient/orientd:dev \
  "--listen=127.0.0.1:$port" "--metrics_listen=127.0.0.1:$metrics_port" \
  "--shutdown_grace=${grace}s" 2> "$tmp/engine.err") ||
  { cat "$tmp/engine.err" >&2; fail "$engine run failed"; }
say "orientd container ${container:0:12} on 127.0.0.1:$port, metrics on 127.0.0.1:$metrics_port"
for _ in $(seq 100); do
  "$cli" health "--server=127.0.0.1:$port" --timeout=1s >/dev/null 2>&1 && break
  [[ $($engine inspect --format '{{.State.Running}}' "$container") == true ]] ||
    { $engine logs "$container" >&2; fail "the orientd container exited"; }
  sleep 0.2
done
health=$("$cli" health "--server=127.0.0.1:$port") || fail "health: $health"
[[ $health == SERVING ]] || fail "health says '$health'"
say "health from outside: $health"

got=$(echo 1,0,0,0 | "$cli" convert "--server=127.0.0.1:$port" --from=quat@ned --to=ypr:deg@ros 2>/dev/null)
[[ $got == "90,0,0" ]] || fail "quat@ned 1,0,0,0 -> ypr:deg@ros gave '$got', not 90,0,0"
say "conversion from outside: 1,0,0,0 quat@ned -> $got ypr:deg@ros"

metric() {  # the value of one sample line of /metrics
  /usr/bin/python3 -c '
import sys, urllib.request
opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
text = opener.open(f"http://127.0.0.1:{sys.argv[1]}/metrics", timeout=10).read().decode()
print(next((l.rsplit(" ", 1)[1] for l in text.splitlines() if l.startswith(sys.argv[2] + " ")), "missing"))
' "$metrics_port" "$1"
}
samples=$(metric 'orient_samples_total{method="ConvertStream"}')
[[ $samples == 1 ]] || fail "metrics: orient_samples_total{method=\"ConvertStream\"} is $samples, not 1"
say "metrics from outside: orient_samples_total{method=\"ConvertStream\"} $samples"

# The image's own HEALTHCHECK command, in the container, moved to our port.
mapfile -t check < <(/usr/bin/python3 -c '
import json, sys
test = json.loads(sys.argv[1])["Test"]
assert test[0] == "CMD", test
print("\n".join(a.replace("127.0.0.1:50051", "127.0.0.1:" + sys.argv[2]) for a in test[1:]))
' "$healthcheck" "$port")
inside=$($engine exec "$container" "${check[@]}") || fail "HEALTHCHECK ${check[*]} failed: $inside"
[[ $inside == SERVING ]] || fail "HEALTHCHECK ${check[*]} printed '$inside'"
say "HEALTHCHECK (${check[*]}) in the container: $inside"

# --- the game-stream image against it ------------------------------------------------------------
game=$($engine run --rm --network host orient/game-stream:dev "--server=127.0.0.1:$port" --output=) ||
  fail "the game-stream container failed: $game"
echo "$game" | sed 's/^/  | /'
[[ $game == *"game stream: 2160 samples at 72 Hz"*"0 rejected"* && $game == *"max deviation"* ]] ||
  fail "the game-stream container printed no summary of 2160 samples"
samples=$(metric 'orient_samples_total{method="ConvertStream"}')
[[ $samples == 2161 ]] || fail "after the game stream the server counted $samples stream samples, not 2161"
say "game-stream container: exit 0, the server counted its 2160 samples"

# --- graceful stop with a stream open ----------------------------------------------------------
mkfifo "$tmp/rows"
"$cli" convert "--server=127.0.0.1:$port" --from=quat --to=quat --batch_size=1 < "$tmp/rows" \
  > "$tmp/stream.out" 2> "$tmp/stream.err" &
stream_pid=$!
exec 3> "$tmp/rows"
echo 1,0,0,0 >&3
for _ in $(seq 50); do
  [[ $(metric 'orient_samples_total{method="ConvertStream"}') == 2162 ]] && break
  sleep 0.1
done
[[ $(metric orient_active_streams) == 1 ]] || fail "the CLI's stream is not open on the server"
[[ $(metric 'orient_samples_total{method="ConvertStream"}') == 2162 ]] ||
  fail "the open stream's first row was not converted"
t0=$(date +%s.%N)
$engine stop -t 20 "$container" > /dev/null 2>> "$tmp/engine.err" ||
  { cat "$tmp/engine.err" >&2; fail "$engine stop failed"; }
stop_s=$(/usr/bin/python3 -c "import sys; print(round($(date +%s.%N) - $t0, 1))")
exit_code=$($engine inspect --format '{{.State.ExitCode}}' "$container")
exec 3>&-
wait "$stream_pid" && stream_rc=0 || stream_rc=$?
stream_pid=
logs=$($engine logs "$container" 2>&1)
[[ $exit_code == 0 ]] || { echo "$logs" >&2; fail "orientd exited $exit_code on SIGTERM, not 0"; }
[[ $logs == *"event=shutdown_start signal=SIGTERM open_streams=1"* ]] ||
  fail "no shutdown_start on SIGTERM with one open stream in the logs"
[[ $logs == *"event=grace_over streams_ended=1 status=UNAVAILABLE"* && $logs == *"event=stopped"* ]] ||
  fail "the open stream was not ended at the grace's end"
[[ $(cat "$tmp/stream.out") == "1,0,0,0" ]] || fail "the CLI wrote '$(cat "$tmp/stream.out")'"
[[ $stream_rc == 3 ]] && grep -q UNAVAILABLE "$tmp/stream.err" ||
  fail "the CLI's open stream ended with status $stream_rc: $(cat "$tmp/stream.err")"
/usr/bin/python3 -c "import sys; sys.exit(not ($grace - 0.5 <= $stop_s < $grace + 5))" ||
  fail "the stop took ${stop_s} s: not the ${grace} s grace (+ the 5 s backstop at most)"
say "graceful stop: SIGTERM, the open stream ended UNAVAILABLE at the ${grace} s grace, exit 0, in ${stop_s} s"
say "passed in $(($(date +%s) - started)) s"
