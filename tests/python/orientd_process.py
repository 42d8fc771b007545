"""The real orientd on a free loopback port, for the Python tests: the standard library only,
so that a test that must know nothing of Orient (tests/reflection) can use it too."""

from __future__ import annotations

import os
import pathlib
import select
import signal
import subprocess
import time
import urllib.request
from typing import IO, Dict, List, Optional

REPO = pathlib.Path(__file__).resolve().parents[2]
ORIENTD = os.environ.get("ORIENTD") or str(REPO / "build" / "bin" / "orientd")


class Orientd:
    """The real orientd, listening on 127.0.0.1 at a port the kernel picked."""

    def __init__(self, flags: Optional[List[str]] = None, timeout: float = 20.0,
                 stderr: Optional[IO[str]] = None) -> None:
        """``stderr``: a file for the server's logs (default: the test's own stderr)."""
        self._terminated = False
        self.process = subprocess.Popen(
            [ORIENTD, "--listen=127.0.0.1:0", "--worker_threads=2", "--shutdown_grace=2s"]
            + list(flags or []),
            stdout=subprocess.PIPE,
            stdin=subprocess.DEVNULL,
            stderr=stderr,
            text=True,
        )
        deadline = time.monotonic() + timeout
        prefix = "orientd listening on "
        line = self._read_line(deadline)
        if not line.startswith(prefix):
            self.stop()
            raise RuntimeError(f"{ORIENTD} did not print its address (got {line!r})")
        self.address = line[len(prefix):].strip()
        # With --metrics_listen, the next line is the metrics address.
        self.metrics_address: Optional[str] = None
        if any(f.startswith("--metrics_listen=") and f != "--metrics_listen=" for f in flags or []):
            prefix = "orientd metrics on "
            # Printed and flushed with the first line, so it is already buffered (select would
            # not see it): a plain readline.
            assert self.process.stdout is not None
            line = self.process.stdout.readline()
            if not line.startswith(prefix):
                self.stop()
                raise RuntimeError(f"{ORIENTD} did not print its metrics address (got {line!r})")
            self.metrics_address = line[len(prefix):].strip()

    def _read_line(self, deadline: float) -> str:
        line = ""
        assert self.process.stdout is not None
        while time.monotonic() < deadline and not line.endswith("\n"):
            ready, _, _ = select.select([self.process.stdout], [], [], 0.1)
            if ready:
                chunk = self.process.stdout.readline()
                if not chunk:
                    break
                line += chunk
        return line

    def metrics(self) -> Dict[str, float]:
        """Scrapes GET /metrics: every sample, by its name and labels as written
        (``orient_samples_total{method="Convert"}``)."""
        assert self.metrics_address, "start orientd with --metrics_listen=127.0.0.1:0"
        return scrape(self.metrics_address)

    def terminate(self) -> None:
        """SIGTERM without waiting (stop() then waits without a second signal, which would
        force an immediate exit): several servers shut down side by side."""
        if self.process.poll() is None and not self._terminated:
            self._terminated = True
            self.process.send_signal(signal.SIGTERM)

    def stop(self) -> None:
        if self.process.poll() is None:
            self.terminate()
            try:
                self.process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=5)
        if self.process.stdout:
            self.process.stdout.close()


def scrape(address: str, timeout: float = 10.0) -> Dict[str, float]:
    """GET http://ADDRESS/metrics, parsed: {'name{labels}': value}, comments skipped."""
    # No proxy: the server is on loopback, whatever http_proxy says.
    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    with opener.open(f"http://{address}/metrics", timeout=timeout) as response:
        assert response.status == 200
        assert response.headers.get("Content-Type", "").startswith("text/plain")
        text = response.read().decode()
    samples: Dict[str, float] = {}
    for line in text.splitlines():
        if not line or line.startswith("#"):
            continue
        key, value = line.rsplit(" ", 1)
        samples[key] = float(value)
    return samples
