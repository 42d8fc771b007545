#!/usr/bin/python3
"""The Python client's stream() throughput against a raw grpcio loop, on the same orientd.

Starts build/bin/orientd on a free loopback port, then measures A B A B in one run:

- raw: grpcio's own stub streaming prebuilt ConvertStreamRequest messages (B quaternions
  each, built once before timing) and counting the values that come back: the most a Python
  program can get from grpcio here, with no packing or unpacking of arrays;
- client: orient.Client.stream() fed (B, 4) numpy arrays and yielding results whose values
  are (B, 4) numpy arrays, with every answer checked by sequence number.

Prints samples/s of each and their ratio (client ÷ raw). Run with Debian's /usr/bin/python3
after `make build` (the orient package and its stubs are assembled in build/python).

    bench/python_stream.py [--batch=256] [--seconds=3] [--rounds=2] [--json]
"""

import argparse
import json
import os
import select
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.environ.get("ORIENT_PYTHON_DIR") or os.path.join(REPO, "build", "python"))

import grpc  # noqa: E402
import numpy as np  # noqa: E402

import orient  # noqa: E402
from orient._proto import convert_pb2, orient_service_pb2_grpc  # noqa: E402

FROM_SPEC, TO_SPEC = "quat@ned", "quat@ros"  # same bytes both ways, as bench/load.cc


def start_orientd(path):
    """Starts orientd on 127.0.0.1:0; returns (process, address)."""
    process = subprocess.Popen([path, "--listen=127.0.0.1:0"], stdout=subprocess.PIPE,
                               stdin=subprocess.DEVNULL, text=True)
    ready, _, _ = select.select([process.stdout], [], [], 20)
    line = process.stdout.readline() if ready else ""
    prefix = "orientd listening on "
    if not line.startswith(prefix):
        process.kill()
        sys.exit(f"python_stream: {path} did not print its address (got {line!r})")
    return process, line[len(prefix):].strip()


def random_quaternions(n, rng):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def timed_batches(seconds, make):
    """Yields make() until `seconds` have passed since the first one."""
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        yield make()


def run_raw(address, batch, seconds, samples):
    """grpcio alone: prebuilt requests out, values counted in. Returns samples/s."""
    flat = samples.ravel().tolist()
    first = convert_pb2.ConvertStreamRequest(sequence=1)
    getattr(first, "from").text = FROM_SPEC
    first.to.text = TO_SPEC
    first.batch.values.extend(flat)
    later = convert_pb2.ConvertStreamRequest()
    later.batch.values.extend(flat)

    def requests():
        yield first
        sequence = 1
        for _ in timed_batches(seconds, lambda: None):
            sequence += 1
            later.sequence = sequence
            yield later

    with grpc.insecure_channel(address) as channel:
        stub = orient_service_pb2_grpc.OrientServiceStub(channel)
        start = time.perf_counter()
        count = 0
        for response in stub.ConvertStream(requests()):
            count += len(response.result.values) // 4
        elapsed = time.perf_counter() - start
    return count / elapsed


def run_client(address, batch, seconds, samples):
    """orient.Client.stream(): arrays in, arrays out. Returns samples/s."""
    with orient.Client(address) as client:
        start = time.perf_counter()
        count = 0
        for result in client.stream(timed_batches(seconds, lambda: samples), FROM_SPEC,
                                    TO_SPEC):
            count += result.values.shape[0]
        elapsed = time.perf_counter() - start
    return count / elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--orientd", default=os.environ.get("ORIENTD") or
                        os.path.join(REPO, "build", "bin", "orientd"))
    parser.add_argument("--batch", type=int, default=256, help="samples per message")
    parser.add_argument("--seconds", type=float, default=3.0, help="per measurement")
    parser.add_argument("--rounds", type=int, default=2, help="A B rounds; medians reported")
    parser.add_argument("--json", action="store_true", help="one JSON object")
    args = parser.parse_args()
    if args.batch < 1 or args.seconds <= 0 or args.rounds < 1:
        parser.error("--batch, --seconds and --rounds must be positive")

    samples = random_quaternions(args.batch, np.random.default_rng(7))
    process, address = start_orientd(args.orientd)
    try:
        raw, client = [], []
        for _ in range(args.rounds):
            raw.append(run_raw(address, args.batch, args.seconds, samples))
            client.append(run_client(address, args.batch, args.seconds, samples))
    finally:
        process.send_signal(signal.SIGTERM)
        process.wait(timeout=30)
    raw_rate, client_rate = float(np.median(raw)), float(np.median(client))
    report = {"mode": "python_stream", "batch": args.batch, "raw_samples_per_s": raw_rate,
              "client_samples_per_s": client_rate, "ratio": client_rate / raw_rate,
              "rounds": args.rounds, "seconds": args.seconds}
    if args.json:
        print(json.dumps(report))
    else:
        print(f"B={args.batch}: raw grpcio {raw_rate / 1e6:.3f} M samples/s, "
              f"orient.Client.stream() {client_rate / 1e6:.3f} M samples/s, "
              f"ratio {report['ratio']:.2f}")


if __name__ == "__main__":
    main()
