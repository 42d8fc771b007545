#!/usr/bin/python3
"""Unary Convert under an outside HTTP/2 load tool: h2load against orientd and orient_echo.

orient_load is our own client; this is the cross-check with a client that is not ours.
h2load (Debian's nghttp2-client) posts one prebuilt gRPC message — a ConvertRequest of B
quaternions, quat@ned → quat@ros, so that the answer has the request's size — over C
connections with M calls in flight on each, to orientd and to orient_echo (which answers the
same bytes without converting), A B A B over the rounds. Prints calls/s of each, per round and
as medians, and the median of each round's orientd ÷ echo ratio.

    bench/h2load_unary.py [--batch=1,256] [--connections=4] [--in_flight=8] [--calls=200000]
                          [--rounds=3] [--orientd=build/bin/orientd] [--echo=build/bin/orient_echo]

Loopback only; every run is bounded by --calls and h2load's own timeout.
"""

import argparse
import os
import re
import select
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.environ.get("ORIENT_PYTHON_DIR") or os.path.join(REPO, "build", "python"))

import numpy as np  # noqa: E402

from orient._proto import convert_pb2  # noqa: E402

PATH = "/orient.v1.OrientService/Convert"


def start(path, name):
    """Starts a server on 127.0.0.1:0; returns (process, "127.0.0.1:PORT")."""
    process = subprocess.Popen([path, "--listen=127.0.0.1:0"], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL, text=True)
    ready, _, _ = select.select([process.stdout], [], [], 20)
    line = process.stdout.readline() if ready else ""
    prefix = f"{name} listening on "
    if not line.startswith(prefix):
        process.kill()
        sys.exit(f"h2load_unary: {path} did not print its address (got {line!r})")
    return process, line[len(prefix):].strip()


def grpc_body(batch):
    """One length-prefixed, uncompressed gRPC message holding a ConvertRequest."""
    rng = np.random.default_rng(batch)
    q = rng.normal(size=(batch, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    request = convert_pb2.ConvertRequest()
    getattr(request, "from").text = "quat@ned"  # `from` is a Python keyword
    request.to.text = "quat@ros"
    request.batch.values.extend(q.ravel().tolist())
    payload = request.SerializeToString()
    return struct.pack(">BI", 0, len(payload)) + payload


def h2load(address, body_file, args):
    """Runs h2load once; returns calls/s, or exits if any call failed."""
    command = ["h2load", "-n", str(args.calls), "-c", str(args.connections),
               "-m", str(args.in_flight), "-d", body_file,
               "-H", "content-type: application/grpc", "-H", "te: trailers",
               f"http://{address}{PATH}"]
    out = subprocess.run(command, capture_output=True, text=True, timeout=300).stdout
    done = re.search(r"requests: \d+ total, \d+ started, (\d+) done, (\d+) succeeded", out)
    rate = re.search(r"finished in [\d.]+\w+, ([\d.]+) req/s", out)
    if not done or not rate or done.group(1) != done.group(2):
        sys.exit(f"h2load_unary: h2load failed against {address}:\n{out[-2000:]}")
    return float(rate.group(1))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--batch", default="1,256")
    p.add_argument("--connections", type=int, default=4)
    p.add_argument("--in_flight", type=int, default=8)
    p.add_argument("--calls", type=int, default=200000)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--orientd", default=os.path.join(REPO, "build", "bin", "orientd"))
    p.add_argument("--echo", default=os.path.join(REPO, "build", "bin", "orient_echo"))
    args = p.parse_args()
    if shutil.which("h2load") is None:
        sys.exit("h2load_unary: h2load not found (Debian's nghttp2-client; scripts/install-deps.sh)")
    servers = [start(args.orientd, "orientd"), start(args.echo, "orient_echo")]
    try:
        print(f"{'batch':>5} {'round':>5} {'orientd calls/s':>16} {'echo calls/s':>13} {'ratio':>6}")
        for batch in [int(b) for b in args.batch.split(",")]:
            with tempfile.NamedTemporaryFile(suffix=".grpc") as f:
                f.write(grpc_body(batch))
                f.flush()
                ours, echo, ratios = [], [], []
                for r in range(args.rounds):
                    order = [0, 1] if r % 2 == 0 else [1, 0]
                    rate = {}
                    for i in order:
                        rate[i] = h2load(servers[i][1], f.name, args)
                    ours.append(rate[0])
                    echo.append(rate[1])
                    ratios.append(rate[0] / rate[1])
                    print(f"{batch:5d} {r + 1:5d} {rate[0]:16.0f} {rate[1]:13.0f} "
                          f"{ratios[-1]:6.3f}")
                print(f"{batch:5d} {'med':>5} {statistics.median(ours):16.0f} "
                      f"{statistics.median(echo):13.0f} {statistics.median(ratios):6.3f}")
    finally:
        for process, _ in servers:
            process.terminate()
            process.wait(timeout=10)


if __name__ == "__main__":
    main()
