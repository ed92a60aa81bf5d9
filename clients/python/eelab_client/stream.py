"""GET /api/v1/runs/{id}/stream over WebSocket, as a generator of JSON frames.

Uses the websocket-client package (Debian 12: python3-websocket 1.2.3), the one module of this
client outside the standard library; it is imported only when stream() is called.
"""
from __future__ import annotations

import json
import time
from typing import Any, Dict, Iterator, Optional


def stream_frames(url: str, token: Optional[str], timeout_s: float) -> Iterator[Dict[str, Any]]:
    """Yields each frame (a dict with ``type``) until the ``summary`` frame (yielded last) or
    until the server closes; raises TimeoutError when no frame arrives for ``timeout_s``
    seconds or the stream lasts longer than that in total."""
    try:
        import websocket  # websocket-client
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise ImportError("Client.stream() needs websocket-client (Debian: apt-get install python3-websocket; "
                          "pip: pip install 'eelab-client[stream]')") from e
    ws_url = "ws" + url[len("http"):] if url.startswith("http") else url
    header = [f"Authorization: Bearer {token}"] if token else []
    deadline = time.monotonic() + timeout_s
    ws = websocket.create_connection(ws_url, timeout=timeout_s, header=header)
    try:
        while time.monotonic() < deadline:
            try:
                text = ws.recv()
            except websocket.WebSocketTimeoutException as e:
                raise TimeoutError(f"no stream frame for {timeout_s} s from {ws_url}") from e
            except websocket.WebSocketConnectionClosedException:
                return
            if not text:  # a close frame
                return
            frame = json.loads(text)
            yield frame
            if frame.get("type") == "summary":
                return
        raise TimeoutError(f"the stream {ws_url} lasted more than {timeout_s} s")
    finally:
        ws.close()
