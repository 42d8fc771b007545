"""The Python client's TLS, mutual TLS and token options against the real orientd on
loopback, with throwaway certificates made at test time (tests/security/make_test_certs.sh)."""

from __future__ import annotations

import pathlib
import subprocess
from typing import Iterator, List

import grpc
import numpy as np
import pytest

import orient
from conftest import REPO, Orientd

TOKEN = "py-token-0123456789"
IDENTITY = [[1.0, 0.0, 0.0, 0.0]]
# quat@ned identity to ypr:deg@ros: facing north in NED is yaw 90 in ROS (README).
EXPECTED = np.array([[90.0, 0.0, 0.0]])


@pytest.fixture(scope="module")
def certs(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    directory = tmp_path_factory.mktemp("certs")
    subprocess.run(
        ["/bin/bash", str(REPO / "tests" / "security" / "make_test_certs.sh"), str(directory)],
        check=True,
        timeout=60,
    )
    (directory / "tokens").write_text(f"# test tokens\n{TOKEN}\n\nsecond-token\n")
    return directory


def start(flags: List[str]) -> Iterator[str]:
    server = Orientd(flags)
    try:
        yield server.address
    finally:
        server.stop()


@pytest.fixture(scope="module")
def mtls_server(certs: pathlib.Path) -> Iterator[str]:
    """orientd with mutual TLS and tokens."""
    yield from start([
        f"--tls_cert={certs / 'server.crt'}",
        f"--tls_key={certs / 'server.key'}",
        f"--tls_client_ca={certs / 'ca.crt'}",
        f"--auth_token_file={certs / 'tokens'}",
    ])


@pytest.fixture(scope="module")
def token_server(certs: pathlib.Path) -> Iterator[str]:
    """orientd on plaintext loopback with tokens."""
    yield from start([f"--auth_token_file={certs / 'tokens'}"])


def good_tls(certs: pathlib.Path) -> dict:
    return dict(tls_ca=certs / "ca.crt", tls_cert=certs / "client.crt",
                tls_key=str(certs / "client.key"))


def test_mutual_tls_with_token_converts(certs: pathlib.Path, mtls_server: str) -> None:
    with orient.Client(mtls_server, timeout=30, token=TOKEN, **good_tls(certs)) as c:
        np.testing.assert_allclose(c.convert(IDENTITY, "quat@ned", "ypr:deg@ros"), EXPECTED,
                                   atol=1e-9)
        results = list(c.stream([IDENTITY, IDENTITY], "quat@ned", "ypr:deg@ros"))
        assert [r.sequence for r in results] == [1, 2]
        np.testing.assert_allclose(results[1].values, EXPECTED, atol=1e-9)


def test_pem_bytes_and_server_name(certs: pathlib.Path, mtls_server: str) -> None:
    with orient.Client(
        mtls_server,
        timeout=30,
        token="second-token",
        tls_ca=(certs / "ca.crt").read_bytes(),
        tls_cert=(certs / "client.crt").read_bytes(),
        tls_key=(certs / "client.key").read_bytes(),
        tls_server_name="localhost",
    ) as c:
        assert c.describe().limits.max_batch_samples > 0


def test_missing_or_wrong_token_is_unauthenticated(certs: pathlib.Path, mtls_server: str) -> None:
    for token in (None, "wrong-token", TOKEN + "x"):
        with orient.Client(mtls_server, timeout=30, token=token, **good_tls(certs)) as c:
            with pytest.raises(orient.UnauthenticatedError) as e:
                c.convert(IDENTITY, "quat@ned", "ypr:deg@ros")
            assert e.value.code is grpc.StatusCode.UNAUTHENTICATED
            assert TOKEN not in e.value.message
            with pytest.raises(orient.UnauthenticatedError):
                list(c.stream([IDENTITY], "quat", "rpy"))
            # Health stays open to probes.
            assert c.health() == "SERVING"


@pytest.mark.parametrize(
    "tls",
    [
        {},  # plaintext against a TLS server
        {"tls_ca": "ca.crt"},  # no client certificate
        {"tls_ca": "ca.crt", "tls_cert": "other-client.crt", "tls_key": "other-client.key"},
        {"tls_ca": "other-ca.crt", "tls_cert": "client.crt", "tls_key": "client.key"},
    ],
    ids=["plaintext", "no-client-cert", "client-cert-of-other-ca", "untrusted-server"],
)
def test_failed_handshake_is_unavailable_and_server_keeps_serving(
    certs: pathlib.Path, mtls_server: str, tls: dict
) -> None:
    kwargs = {k: certs / v for k, v in tls.items()}
    with orient.Client(mtls_server, timeout=30, token=TOKEN, **kwargs) as c:
        with pytest.raises(orient.UnavailableError):
            c.convert(IDENTITY, "quat@ned", "ypr:deg@ros")
    with orient.Client(mtls_server, timeout=30, token=TOKEN, **good_tls(certs)) as c:
        np.testing.assert_allclose(c.convert(IDENTITY, "quat@ned", "ypr:deg@ros"), EXPECTED,
                                   atol=1e-9)


def test_token_over_plaintext_loopback(token_server: str) -> None:
    with orient.Client(token_server, timeout=30, token=TOKEN) as c:
        np.testing.assert_allclose(c.convert(IDENTITY, "quat@ned", "ypr:deg@ros"), EXPECTED,
                                   atol=1e-9)
    with orient.Client(token_server, timeout=30) as c:
        with pytest.raises(orient.UnauthenticatedError):
            c.describe()
        assert c.health() == "SERVING"


def test_bad_options_are_refused_before_any_call(certs: pathlib.Path) -> None:
    with pytest.raises(orient.InvalidArgumentError, match="tls_cert and tls_key"):
        orient.Client("127.0.0.1:1", tls_cert=certs / "client.crt")
    with pytest.raises(orient.InvalidArgumentError, match="tls_ca='.*no-such': cannot read"):
        orient.Client("127.0.0.1:1", tls_ca=str(certs / "no-such"))
    with pytest.raises(orient.InvalidArgumentError, match="needs TLS"):
        orient.Client("127.0.0.1:1", tls_server_name="localhost")
    for token in ("", "two words", "line\nbreak"):
        with pytest.raises(orient.InvalidArgumentError, match="token"):
            orient.Client("127.0.0.1:1", token=token)
