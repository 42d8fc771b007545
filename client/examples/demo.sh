#!/usr/bin/env bash
# `make demo`: starts orientd on a free loopback port, runs both samples end to end against it,
# and stops it.
#   1. the sensor log: a real PX4 flight (quat@ned) streamed into ROS rpy:deg@ros, by the C++
#      sample and, for its first rows, by the `orient` CLI; then its IMU joined to the attitude
#      as one record, into the ROS world, where the mean specific force is gravity, up;
#   2. the game stream: a Unity head-tracking stream at 72 Hz fed through the Python client's
#      stream() into ROS quaternions, with a PNG plot of the angles before and after.
# Outputs land in BUILD_DIR/demo/.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD_DIR=${1:-build}
OUT=$BUILD_DIR/demo
mkdir -p "$OUT"
: > "$OUT/orientd.out"

"$BUILD_DIR/bin/orientd" --listen=127.0.0.1:0 >"$OUT/orientd.out" 2>"$OUT/orientd.log" &
PID=$!
stop() {
  kill -TERM "$PID" 2>/dev/null || true
  wait "$PID" 2>/dev/null || true
}
trap stop EXIT

ADDR=
for _ in $(seq 1 200); do  # up to 20 s
  ADDR=$(sed -n 's/^orientd listening on //p' "$OUT/orientd.out")
  [[ -n "$ADDR" ]] && break
  kill -0 "$PID" 2>/dev/null || break
  sleep 0.1
done
if [[ -z "$ADDR" ]]; then
  echo "demo: orientd did not start; see $OUT/orientd.log" >&2
  exit 1
fi
echo "== orientd on $ADDR: $("$BUILD_DIR/bin/orient" health --server="$ADDR")"

echo
echo "== 1. Sensor log: a PX4 flight log (NED/FRD) into ROS ENU/FLU roll/pitch/yaw, and its IMU"
"$BUILD_DIR/bin/orient_sensor_log" --server="$ADDR" --output="$OUT/px4_attitude_ros.csv" \
  --imu_output="$OUT/px4_imu_ros.csv"
echo
echo "-- the same log through the CLI (time and quaternion columns, first 5 rows):"
head -n 6 client/examples/data/px4_x21_attitude.csv | cut -d, -f1,5-8 |
  "$BUILD_DIR/bin/orient" convert --server="$ADDR" --from=quat@ned --to=rpy:deg@ros --time_column

echo
echo "== 2. Game stream: Unity head tracking at 72 Hz into ROS quaternions"
PYTHONPATH=$BUILD_DIR/python /usr/bin/python3 client/python/examples/game_stream.py \
  --server="$ADDR" --output="$OUT/game_stream.png"
