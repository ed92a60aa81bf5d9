"""The one exception type of the client: an error answer of the server, with its problem document."""
from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional


class EelabError(Exception):
    """An error answer (HTTP status >= 400) of an eelab server.

    Every error of the server is an RFC 9457 problem document (``application/problem+json``);
    its members are here as attributes:

    - ``status``: the HTTP status (e.g. 422 for invalid fields, 401 for a missing token);
    - ``title``, ``type``, ``detail``: the problem's text and its type URI;
    - ``errors``: every bad field, each ``{"field": ..., "value": ..., "limit": ...}``
      (e.g. ``{"field": "gait.alpha_deg", "value": 500, "limit": "-180 <= alpha_deg <= 180"}``);
    - ``problem``: the whole document as a dict;
    - ``method``, ``url``: the request that got it; ``headers``: the answer's headers
      (lower-case names; ``retry-after`` for 429/503).

    An answer that is not a problem document (e.g. from a proxy in between) gets a problem
    document made from its status and the start of its body.
    Transport failures (no server, connection reset) are not EelabError but the standard
    ``OSError`` (``urllib.error.URLError``); a wait that runs out raises ``TimeoutError``.
    """

    def __init__(self, problem: Mapping[str, Any], *, method: str = "", url: str = "",
                 headers: Optional[Mapping[str, str]] = None) -> None:
        self.problem: Dict[str, Any] = dict(problem)
        self.status: int = int(self.problem.get("status", 0) or 0)
        self.title: str = str(self.problem.get("title", ""))
        self.type: str = str(self.problem.get("type", "about:blank"))
        self.detail: str = str(self.problem.get("detail", ""))
        errs = self.problem.get("errors", [])
        self.errors: List[Dict[str, Any]] = [dict(e) for e in errs] if isinstance(errs, list) else []
        self.method = method
        self.url = url
        self.headers: Dict[str, str] = dict(headers or {})
        super().__init__(self._message())

    def fields(self) -> List[str]:
        """The names of the bad fields (``errors[].field``), in the server's order."""
        return [str(e.get("field", "")) for e in self.errors]

    def _message(self) -> str:
        head = f"{self.status} {self.title}".strip()
        where = f" ({self.method} {self.url})" if self.url else ""
        text = f"{head}{where}: {self.detail}" if self.detail else f"{head}{where}"
        for e in self.errors:
            text += f"\n  {e.get('field')} = {e.get('value')!r}: {e.get('limit')}"
        return text
