"""Client-side round_robin over three real orientd on loopback: every server serves (as its
own /metrics counters show), and when one is stopped mid-run (SIGTERM) new calls keep
succeeding on the other two, every sample of every call answered and checked."""

from __future__ import annotations

import threading
import time
from typing import Dict, List

import numpy as np
import pytest

import orient
from conftest import Orientd

SERVERS = 3
BATCH = 50  # samples per unary call


def reference_xyzw(q: np.ndarray) -> np.ndarray:
    """quat (w x y z) -> quat:xyzw as the server writes it: the same rotation, w >= 0."""
    q = q * np.where(q[:, :1] < 0, -1.0, 1.0)
    return q[:, [1, 2, 3, 0]]


def random_quaternions(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def served(m: Dict[str, float]) -> float:
    return (m['orient_samples_total{method="Convert"}']
            + m['orient_samples_total{method="ConvertStream"}'])


def check_convert(client: orient.Client, rng: np.random.Generator) -> int:
    q = random_quaternions(rng, BATCH)
    out = client.convert(q, "quat", "quat:xyzw")
    np.testing.assert_allclose(out, reference_xyzw(q), atol=1e-12)
    return BATCH


def check_stream(client: orient.Client, rng: np.random.Generator, batches: int = 4) -> int:
    sent = [random_quaternions(rng, 25) for _ in range(batches)]
    results = list(client.stream(sent, "quat", "quat:xyzw"))
    assert len(results) == batches
    for q, r in zip(sent, results):
        assert r.ok
        np.testing.assert_allclose(r.values, reference_xyzw(q), atol=1e-12)
    return 25 * batches


@pytest.fixture
def servers():
    started: List[Orientd] = []
    try:
        for _ in range(SERVERS):
            # --shutdown_delay: after SIGTERM, health says NOT_SERVING for a while before calls
            # are refused, so that round_robin (which watches health) moves away first.
            started.append(Orientd(["--metrics_listen=127.0.0.1:0", "--shutdown_delay=3s",
                                   "--shutdown_grace=5s"]))
        yield started
    finally:
        for s in started:  # all wait out their --shutdown_delay together
            s.terminate()
        for s in started:
            s.stop()


def test_lb_must_be_a_known_policy():
    with pytest.raises(orient.InvalidArgumentError, match="'pick_first', 'round_robin'"):
        orient.Client("127.0.0.1:1", lb="least_loaded")


def test_pick_first_sends_every_call_to_one_server(servers):
    target = "ipv4:" + ",".join(s.address for s in servers)
    rng = np.random.default_rng(7)
    with orient.Client(target, timeout=30) as client:
        for _ in range(12):
            check_convert(client, rng)
    counts = [served(s.metrics()) for s in servers]
    assert sorted(counts) == [0, 0, 12 * BATCH], counts


def test_round_robin_spreads_over_three_and_survives_one_stopping(servers):
    target = "ipv4:" + ",".join(s.address for s in servers)
    rng = np.random.default_rng(20261213)
    with orient.Client(target, timeout=30, lb="round_robin") as client:
        # round_robin uses READY connections only, and one is READY once its server's health
        # watch has said SERVING: warm up until every server has answered a call (10 s at most).
        sent = 0
        deadline = time.monotonic() + 10
        while not all(s.metrics()['orient_samples_total{method="Convert"}'] > 0
                      for s in servers):
            assert time.monotonic() < deadline, "a server never became READY"
            sent += check_convert(client, rng)
        warm = [s.metrics()['orient_samples_total{method="Convert"}'] for s in servers]

        # Part 1: unary calls and streams spread over all three.
        for _ in range(30):
            sent += check_convert(client, rng)
        for _ in range(6):
            sent += check_stream(client, rng)
        before = [s.metrics() for s in servers]
        for i, m in enumerate(before):
            assert m['orient_samples_total{method="Convert"}'] > warm[i], \
                f"server {i} got no call"
            assert m['orient_samples_total{method="ConvertStream"}'] > 0, \
                f"server {i} got no stream"
        # Each server counted what it served, and together exactly what was sent.
        assert sum(served(m) for m in before) == sent

        # Part 2: calls run on while server 0 is stopped.
        done_after_exit = 0
        failures: List[BaseException] = []
        calls = 0
        exited = threading.Event()
        stop = threading.Event()

        def run() -> None:
            nonlocal calls, done_after_exit
            worker_rng = np.random.default_rng(99)
            while not stop.is_set():
                try:
                    n = (check_convert(client, worker_rng) if calls % 2 == 0
                         else check_stream(client, worker_rng, batches=2))
                except BaseException as e:  # noqa: B902 (reported by the main thread)
                    failures.append(e)
                    return
                calls += 1
                if exited.is_set():
                    done_after_exit += n

        worker = threading.Thread(target=run)
        worker.start()
        try:
            deadline = time.monotonic() + 30
            while calls < 10 and time.monotonic() < deadline and not failures:
                time.sleep(0.01)
            assert calls >= 10, "the calls did not get going"
            servers[0].stop()  # SIGTERM, and wait until it has exited (exit 0)
            assert servers[0].process.returncode == 0
            exited.set()
            calls_at_exit = calls
            while (calls < calls_at_exit + 20 and time.monotonic() < deadline
                   and not failures):
                time.sleep(0.01)
        finally:
            stop.set()
            worker.join(timeout=60)
        assert not failures, f"a call failed while a server stopped: {failures[0]!r}"
        assert calls >= calls_at_exit + 20
        after = [s.metrics() for s in servers[1:]]
        gained = [served(a) - served(b) for a, b in zip(after, before[1:])]
        # Both survivors took calls, and between them every sample sent after server 0 exited.
        assert all(g > 0 for g in gained), gained
        assert sum(gained) >= done_after_exit > 0
