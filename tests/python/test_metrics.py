"""orientd's Prometheus metrics (--metrics_listen) scraped over HTTP from the real server: known
numbers of samples, rejected samples, calls and streams give exactly these counter values."""

from __future__ import annotations

import re
import subprocess
import time
import urllib.error
import urllib.request

import numpy as np
import pytest

import orient
from conftest import ORIENTD, Orientd, scrape
from orient._proto import convert_pb2

# Every kind of the wire enum, as the metrics' `kind` label spells it (non_finite, …): read
# from the enum itself, so a kind added later is checked too.
SAMPLE_ERROR_KINDS = tuple(
    name[len("SAMPLE_ERROR_CODE_"):].lower()
    for name in convert_pb2.SampleErrorCode.keys()
    if name != "SAMPLE_ERROR_CODE_UNSPECIFIED"
)


@pytest.fixture
def server():
    s = Orientd(["--metrics_listen=127.0.0.1:0"])
    yield s
    s.stop()


def wait_for(server: Orientd, key: str, value: float, timeout: float = 10.0) -> dict:
    """Scrapes until `key` has `value` (a stream's end is counted just after the client sees
    it); returns the last scrape."""
    deadline = time.monotonic() + timeout
    while True:
        m = server.metrics()
        if m.get(key) == value or time.monotonic() > deadline:
            return m
        time.sleep(0.05)


def test_counters_start_at_zero(server):
    m = server.metrics()
    for method in ("Convert", "ConvertStream"):
        assert m[f'orient_samples_total{{method="{method}"}}'] == 0
        assert m[f'orient_batch_samples_count{{method="{method}"}}'] == 0
    for method in ("Convert", "ConvertStream", "Describe"):
        assert m[f'orient_rpcs_total{{code="OK",method="{method}"}}'] == 0
    for kind in SAMPLE_ERROR_KINDS:
        assert m[f'orient_sample_errors_total{{kind="{kind}"}}'] == 0
    assert m["orient_active_streams"] == 0


def test_metric_names_follow_prometheus_conventions(server):
    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    with opener.open(f"http://{server.metrics_address}/metrics", timeout=10) as response:
        text = response.read().decode()
    # prometheus-cpp's HTTP server adds its own exposer_* metrics; ours all start orient_.
    types = {name: kind for name, kind in re.findall(r"^# TYPE (\S+) (\S+)$", text, re.MULTILINE)
             if not name.startswith("exposer_")}
    assert types == {
        "orient_rpcs_total": "counter",
        "orient_samples_total": "counter",
        "orient_sample_errors_total": "counter",
        "orient_derived_outputs_total": "counter",
        "orient_detect_samples_total": "counter",
        "orient_batch_samples": "histogram",
        "orient_rpc_duration_seconds": "histogram",
        "orient_stream_message_duration_seconds": "histogram",
        "orient_active_streams": "gauge",
    }
    for name in types:
        assert re.fullmatch(r"orient_[a-z_]+", name), name
    # Only /metrics is served.
    with pytest.raises(urllib.error.HTTPError):
        opener.open(f"http://{server.metrics_address}/other", timeout=10)


def test_unary_convert_counts_samples_errors_and_calls(server):
    good = np.tile([1.0, 0.0, 0.0, 0.0], (10, 1))
    bad = np.array([[np.nan, 0, 0, 1], [1, np.inf, 0, 0], [0, 0, 0, 0]])
    with orient.Client(server.address, timeout=30) as client:
        client.convert(good, "quat", "ypr:deg")                 # 10 samples, one call
        out = client.convert(np.vstack([good[:4], bad]), "quat", "matrix", on_error="nan")
        assert np.isnan(out[4:]).all() and not np.isnan(out[:4]).any()
        with pytest.raises(orient.InvalidArgumentError):
            client.convert(good, "quat", "euler:ZYQ")            # a bad spec: no batch
        client.describe()
    m = server.metrics()
    assert m['orient_samples_total{method="Convert"}'] == 17
    assert m['orient_sample_errors_total{kind="non_finite"}'] == 2
    assert m['orient_sample_errors_total{kind="quaternion_norm_too_small"}'] == 1
    assert m['orient_sample_errors_total{kind="timestamp_out_of_order"}'] == 0
    assert m['orient_rpcs_total{code="OK",method="Convert"}'] == 2
    assert m['orient_rpcs_total{code="INVALID_ARGUMENT",method="Convert"}'] == 1
    assert m['orient_rpcs_total{code="OK",method="Describe"}'] == 1
    # Two accepted batches, of 10 and 7 samples; every call has a latency.
    assert m['orient_batch_samples_count{method="Convert"}'] == 2
    assert m['orient_batch_samples_sum{method="Convert"}'] == 17
    assert m['orient_batch_samples_bucket{method="Convert",le="4"}'] == 0
    assert m['orient_batch_samples_bucket{method="Convert",le="16"}'] == 2
    assert m['orient_rpc_duration_seconds_count{method="Convert"}'] == 3
    assert m['orient_rpc_duration_seconds_count{method="Describe"}'] == 1
    assert m['orient_rpc_duration_seconds_sum{method="Convert"}'] > 0
    assert m['orient_samples_total{method="ConvertStream"}'] == 0


def test_stream_counts_batches_errors_and_the_open_stream(server):
    scraped_while_open = {}

    def batches():
        yield orient.Batch(np.tile([1.0, 0, 0, 0], (5, 1)), timestamps_ns=np.arange(5) * 10)
        # The generator runs as the stream goes, but gRPC may ask for the second batch before
        # the server has the call (it did under the sanitizers): wait for the gauge, bounded.
        scraped_while_open.update(wait_for(server, "orient_active_streams", 1))
        # One timestamp out of order (40 again after 40).
        yield orient.Batch(np.tile([1.0, 0, 0, 0], (7, 1)),
                           timestamps_ns=np.array([50, 60, 40, 70, 80, 90, 100]))
        yield orient.Batch(np.array([[1.0, 0, 0, 0]]), timestamps_ns=np.array([200]))

    with orient.Client(server.address, timeout=30) as client:
        results = list(client.stream(batches(), "quat", "quat:xyzw"))
    assert [len(r.values) for r in results] == [5, 7, 1]
    assert [len(r.errors) for r in results] == [0, 1, 0]
    assert scraped_while_open["orient_active_streams"] == 1

    # The call is counted and the gauge lowered one after the other: wait for each.
    wait_for(server, 'orient_rpcs_total{code="OK",method="ConvertStream"}', 1)
    m = wait_for(server, "orient_active_streams", 0)
    assert m["orient_active_streams"] == 0
    assert m['orient_rpcs_total{code="OK",method="ConvertStream"}'] == 1
    assert m['orient_samples_total{method="ConvertStream"}'] == 13
    assert m['orient_sample_errors_total{kind="timestamp_out_of_order"}'] == 1
    assert m['orient_batch_samples_count{method="ConvertStream"}'] == 3
    assert m['orient_batch_samples_bucket{method="ConvertStream",le="1"}'] == 1
    assert m['orient_batch_samples_bucket{method="ConvertStream",le="4"}'] == 1
    assert m['orient_batch_samples_bucket{method="ConvertStream",le="16"}'] == 3
    assert m["orient_stream_message_duration_seconds_count"] == 3
    assert m['orient_samples_total{method="Convert"}'] == 0


def test_derived_outputs_are_counted_by_estimate(server):
    """docs/conventions.md §9: a stream's first sample has no rate (unavailable) and its last,
    answered at the end, a one-sided one; so do both sides of a gap."""
    t = np.array([0, 10, 20, 30, 1_000_030, 1_000_040, 1_000_050]) * 1_000_000
    rates = np.linspace(0, 0.6, len(t))
    q = np.column_stack([np.cos(rates / 2), np.zeros(len(t)), np.zeros(len(t)),
                         np.sin(rates / 2)])
    m = server.metrics()
    assert m['orient_derived_outputs_total{estimate="one_sided"}'] == 0
    assert m['orient_derived_outputs_total{estimate="unavailable"}'] == 0
    with orient.Client(server.address, timeout=30) as client:
        results = list(client.stream([orient.Batch(q, timestamps_ns=t)], "quat",
                                     "quat+angvel:body:derived", max_gap_s=0.5))
    statuses = [s for r in results for s in r.derived_status]
    assert statuses.count("one_sided") == 1
    # The first sample, and the two either side of the one-second gap.
    assert statuses.count("unavailable") == 3
    m = wait_for(server, 'orient_derived_outputs_total{estimate="one_sided"}', 1)
    assert m['orient_derived_outputs_total{estimate="one_sided"}'] == 1
    assert m['orient_derived_outputs_total{estimate="unavailable"}'] == 3


def test_detect_calls_are_counted(server):
    """docs/conventions.md §10: an answered Detect counts its samples of each kind and one OK
    call."""
    m = server.metrics()
    assert m['orient_detect_samples_total{kind="orientation"}'] == 0
    t = np.arange(60, dtype=np.int64) * 10_000_000
    angle = np.linspace(0, 1.5, len(t))
    q = np.column_stack([np.cos(angle / 2), np.sin(angle / 2), np.zeros(len(t)), np.zeros(len(t))])
    accel = np.column_stack([np.zeros(len(t)), 9.8 * np.sin(angle), 9.8 * np.cos(angle)])
    with orient.Client(server.address, timeout=30) as client:
        client.detect(q, t, accel[:50], t[:50], representation="quat")
        with pytest.raises(orient.InvalidArgumentError):
            client.detect(q[:, :3], t, accel, t, representation="quat")
    m = wait_for(server, 'orient_rpcs_total{code="OK",method="Detect"}', 1)
    assert m['orient_rpcs_total{code="OK",method="Detect"}'] == 1
    assert m['orient_detect_samples_total{kind="orientation"}'] == 60
    assert m['orient_detect_samples_total{kind="imu"}'] == 50
    assert m['orient_rpc_duration_seconds_count{method="Detect"}'] >= 1


def test_stream_ended_by_a_bad_spec_is_counted_by_its_code(server):
    with orient.Client(server.address, timeout=30) as client:
        with pytest.raises(orient.InvalidArgumentError):
            list(client.stream([np.array([[1.0, 0, 0, 0]])], "quat", "ypr:degs"))
    key = 'orient_rpcs_total{code="INVALID_ARGUMENT",method="ConvertStream"}'
    wait_for(server, key, 1)
    m = wait_for(server, "orient_active_streams", 0)
    assert m["orient_active_streams"] == 0
    assert m[key] == 1
    assert m['orient_samples_total{method="ConvertStream"}'] == 0


def test_metrics_are_off_by_default_and_bad_addresses_are_refused():
    plain = Orientd()
    try:
        assert plain.metrics_address is None
    finally:
        plain.stop()
    r = subprocess.run([ORIENTD, "--listen=127.0.0.1:0", "--metrics_listen=localhost"],
                       capture_output=True, text=True, timeout=30)
    assert r.returncode == 2
    assert "--metrics_listen='localhost': expected IPV4:PORT" in r.stderr
    # A port already taken (another orientd's metrics port): exit 1, saying why.
    first = Orientd(["--metrics_listen=127.0.0.1:0"])
    try:
        r = subprocess.run(
            [ORIENTD, "--listen=127.0.0.1:0", f"--metrics_listen={first.metrics_address}"],
            capture_output=True, text=True, timeout=30)
        assert r.returncode == 1
        assert "cannot listen" in r.stderr
        assert scrape(first.metrics_address)["orient_active_streams"] == 0
    finally:
        first.stop()
