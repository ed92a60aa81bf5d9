"""Real processes for the client tests: `eelab serve` on 127.0.0.1 and an ephemeral port, and
Prism's validating proxy (node_modules/@stoplight/prism-cli) in front of it.

The server binary is $EELAB_BIN (default build/eelab of this repository). Every process started
here is stopped at exit (atexit), and every wait is bounded in time.
"""
from __future__ import annotations

import atexit
import json
import os
import re
import shutil
import socket
import subprocess
import tempfile
import threading
import time
from pathlib import Path
from typing import Dict, List, Mapping, Optional

REPO = Path(__file__).resolve().parents[2]
EELAB_BIN = Path(os.environ.get("EELAB_BIN") or REPO / "build" / "eelab").resolve()
SPEC = REPO / "api" / "openapi.yaml"
PRISM_CLI = REPO / "node_modules" / "@stoplight" / "prism-cli" / "dist" / "index.js"
NODE = os.environ.get("NODE", "node")
PRISM_ERROR = "https://stoplight.io/prism/errors#"

_live: List[subprocess.Popen] = []


def _kill_all() -> None:
    for p in list(_live):
        if p.poll() is None:
            p.kill()
            try:
                p.wait(5)
            except subprocess.TimeoutExpired:
                pass


atexit.register(_kill_all)


class _Tail:
    """Keeps the last `limit` characters of a process's output (read on a thread)."""

    def __init__(self, stream, limit: int = 50000) -> None:
        self.text = ""
        self.limit = limit
        self.lines: List[str] = []
        self._cv = threading.Condition()
        self._t = threading.Thread(target=self._read, args=(stream,), daemon=True)
        self._t.start()

    def _read(self, stream) -> None:
        for line in iter(stream.readline, ""):
            with self._cv:
                self.text = (self.text + line)[-self.limit:]
                self.lines.append(line)
                self._cv.notify_all()
        stream.close()

    def wait_for(self, pattern: str, timeout_s: float, proc: subprocess.Popen) -> Optional[re.Match]:
        deadline = time.monotonic() + timeout_s
        rx = re.compile(pattern)
        with self._cv:
            while True:
                m = rx.search(self.text)
                if m:
                    return m
                left = deadline - time.monotonic()
                if left <= 0 or proc.poll() is not None:
                    return None
                self._cv.wait(min(left, 0.2))


def _stop(p: subprocess.Popen, timeout_s: float = 10.0) -> Optional[int]:
    if p.poll() is None:
        p.terminate()
        try:
            p.wait(timeout_s)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(5)
    if p in _live:
        _live.remove(p)
    return p.returncode


class Server:
    """`eelab serve --host 127.0.0.1 --port 0` on a fresh SQLite file in a temporary folder."""

    def __init__(self, *, token: Optional[str] = None, auth_reads: bool = False, workers: int = 2,
                 args: Optional[List[str]] = None, start_timeout_s: float = 20.0) -> None:
        if not EELAB_BIN.exists():
            raise FileNotFoundError(f"{EELAB_BIN} does not exist: build it (scripts/build.sh) or set EELAB_BIN")
        self.dir = Path(tempfile.mkdtemp(prefix="eelab-clients-"))
        self.db = self.dir / "runs.db"
        self.token = token
        argv = [str(EELAB_BIN), "serve", "--host", "127.0.0.1", "--port", "0", "--db", str(self.db),
                "--workers", str(workers)]
        if token is not None:
            tf = self.dir / "token"
            tf.write_text(token + "\n")
            tf.chmod(0o600)
            argv += ["--auth-token-file", str(tf)]
            if auth_reads:
                argv.append("--auth-reads")
        argv += args or []
        self.proc = subprocess.Popen(argv, cwd=self.dir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, encoding="utf-8", errors="replace")
        _live.append(self.proc)
        self.out = _Tail(self.proc.stdout)
        m = self.out.wait_for(r"listening on http://127\.0\.0\.1:(\d+)", start_timeout_s, self.proc)
        if not m:
            self.stop()
            raise RuntimeError(f"eelab serve did not start: {' '.join(argv)}\n{self.out.text}")
        self.port = int(m.group(1))
        self.base = f"http://127.0.0.1:{self.port}"

    def stop(self) -> Optional[int]:
        code = _stop(self.proc)
        shutil.rmtree(self.dir, ignore_errors=True)
        return code


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Prism:
    """prism proxy api/openapi.yaml UPSTREAM --errors: refuses (422) a request the contract does
    not allow, replaces (500 VIOLATIONS) an answer that violates it, and lists every violation,
    warnings included, in the sl-violations header and in its log."""

    def __init__(self, upstream: str, *, start_timeout_s: float = 60.0) -> None:
        if not PRISM_CLI.exists():
            raise FileNotFoundError(f"{PRISM_CLI} is missing: run npm ci (scripts/install-deps.sh does)")
        last = ""
        for _ in range(3):  # the port was free a moment ago; another process may take it
            port = free_port()
            argv = [NODE, str(PRISM_CLI), "proxy", str(SPEC), upstream, "--errors", "--host", "127.0.0.1",
                    "--port", str(port)]
            self.proc = subprocess.Popen(argv, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                         text=True, encoding="utf-8", errors="replace")
            _live.append(self.proc)
            self.out = _Tail(self.proc.stdout)
            if self._ready(port, start_timeout_s):
                self.port = port
                self.base = f"http://127.0.0.1:{port}"
                return
            last = self.out.text
            _stop(self.proc)
        raise RuntimeError(f"Prism did not start:\n{last}")

    def _ready(self, port: int, timeout_s: float) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and self.proc.poll() is None:
            try:
                with socket.create_connection(("127.0.0.1", port), timeout=1):
                    return True
            except OSError:
                time.sleep(0.1)
        return False

    def violations_logged(self) -> List[str]:
        """Lines of Prism's log that report a violation of the contract (request or response)."""
        return [ln.rstrip() for ln in self.out.lines if re.search(r"[Vv]iolation", ln)]

    def stop(self) -> None:
        _stop(self.proc)


class PrismVerdicts:
    """An on_response hook for eelab_client.Client: records every answer that came through Prism
    with a violation (the sl-violations header) so a test can assert there was none."""

    def __init__(self) -> None:
        self.seen = 0
        self.violations: List[str] = []

    def __call__(self, method: str, url: str, status: int, headers: Mapping[str, str]) -> None:
        self.seen += 1
        v = headers.get("sl-violations")
        if v:
            self.violations.append(f"{method} {url} -> {status}: {v[:2000]}")


def json_get(base: str, path: str, token: Optional[str] = None) -> Dict:
    """A raw GET with urllib (not the client): the independent reading the tests compare with."""
    import urllib.request
    req = urllib.request.Request(base + path, headers={"Accept": "application/json",
                                                        **({"Authorization": f"Bearer {token}"} if token else {})})
    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    with opener.open(req, timeout=30) as r:
        return json.loads(r.read().decode("utf-8"))


def png_size(path: Path) -> tuple:
    """(width, height) in pixels from a PNG's IHDR chunk; raises ValueError if it is not a PNG."""
    data = Path(path).read_bytes()[:33]
    if len(data) < 33 or data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        raise ValueError(f"{path} is not a PNG")
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def png_distinct_bytes(path: Path) -> int:
    """How many distinct byte values the PNG's decompressed image data (IDAT) holds: 1 or 2 for
    a blank image of one colour (a filter byte and the colour), dozens for a drawn plot."""
    import zlib
    data = Path(path).read_bytes()
    pos, idat = 8, b""
    while pos + 8 <= len(data):
        length = int.from_bytes(data[pos:pos + 4], "big")
        kind = data[pos + 4:pos + 8]
        if kind == b"IDAT":
            idat += data[pos + 8:pos + 8 + length]
        pos += 12 + length
    return len(set(zlib.decompress(idat)))


def readme_block(language: str) -> str:
    """The first ```LANGUAGE block of README.md's "Scripting" section (tests run it as written,
    with the server's URL put in for http://127.0.0.1:8080)."""
    text = (REPO / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Scripting"):]
    section = section[:section.index("\n## ", 3)]
    start = section.index(f"```{language}\n") + len(language) + 4
    return section[start:section.index("```", start)]
