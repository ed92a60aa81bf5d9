"""Client: eelab's REST API (api/openapi.yaml) over urllib, JSON in and out.

Units are the API's: SI, angles in degrees; every field name carries its unit (``energy_j`` in J,
``cot`` dimensionless = E/(m g d), ``omega_deg_s`` in deg/s, ``time_s`` in s of simulated time).
Every wait (``simulate``, ``sweep``, ``paper``, ``wait_run``, ``wait_sweep``) is bounded by
``timeout_s`` seconds of wall-clock time and raises ``TimeoutError`` when it runs out.
"""
from __future__ import annotations

import json
import math
import time
import urllib.error
import urllib.parse
import urllib.request
from dataclasses import dataclass
from typing import (Any, Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Union)

from .errors import EelabError
from .samples import Row, parse_samples_csv, parse_samples_json

Json = Any
ResponseHook = Callable[[str, str, int, Mapping[str, str]], None]
ProgressCallback = Callable[[Dict[str, Any]], None]

#: Run statuses after which a run no longer changes.
FINAL_RUN_STATUSES = frozenset({"completed", "time_limit", "diverged", "failed", "cancelled"})
#: Sweep statuses after which a sweep no longer changes.
FINAL_SWEEP_STATUSES = frozenset({"completed", "cancelled", "failed"})

_RANGE_FIELDS = ("links", "alpha_deg", "omega_deg_s", "delta_deg", "gamma_deg", "tau_x_n", "rtol",
                 "distance_m", "time_s", "energy_j", "cot", "mean_power_w", "mean_speed_m_s",
                 "energy_balance_residual")
#: The filters of GET /api/v1/runs and /runs/export (api/openapi.yaml), besides limit and cursor.
RUN_FILTERS = frozenset(
    {"robot", "status", "links", "pattern", "solver_method", "sweep_id", "tag", "q",
     "created_after", "created_before", "sort"}
    | {f"{f}_min" for f in _RANGE_FIELDS} | {f"{f}_max" for f in _RANGE_FIELDS})


@dataclass
class Response:
    """One HTTP answer: status, headers (lower-case names), body bytes and its media type."""
    status: int
    headers: Dict[str, str]
    body: bytes

    @property
    def media_type(self) -> str:
        return self.headers.get("content-type", "").split(";")[0].strip().lower()

    def json(self) -> Json:
        return json.loads(self.body.decode("utf-8")) if self.body else None

    def text(self) -> str:
        return self.body.decode("utf-8")


def _query_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"a query value must be finite, got {v}")
        return repr(v)
    return str(v)


def axes_list(axes: Union[Sequence[Mapping[str, Any]], Mapping[str, Any]]) -> List[Dict[str, Any]]:
    """Sweep axes in the API's form, ``[{"path": ..., "values": [...]} | {"path": ..., "range": {...}}]``.

    Also takes a mapping ``{path: values}``, where values is a list (``"values"``), a dict with
    ``from``/``to`` and ``step`` or ``count`` (``"range"``), or a string in the command-line
    syntax (``"90:210#5"``); the first axis varies slowest.
    """
    if isinstance(axes, Mapping):
        out = []
        for path, spec in axes.items():
            if isinstance(spec, Mapping):
                out.append({"path": path, "range": dict(spec)})
            elif isinstance(spec, (list, tuple)):
                out.append({"path": path, "values": list(spec)})
            elif isinstance(spec, str):
                out.append({"path": path, "values": spec})
            else:
                raise TypeError(f"axis {path}: values must be a list, a range dict or a string")
        return out
    return [dict(a) for a in axes]


class Client:
    """A client of one eelab server.

    ``base_url``: the server, e.g. ``http://127.0.0.1:8080`` (``eelab serve``'s default).
    ``token``: the bearer token of a server run with ``--auth-token-file`` (needed on POST,
    PATCH and DELETE; on GET too with ``--auth-reads``). ``timeout_s``: the socket timeout of
    one HTTP request in seconds. ``on_response``: called as ``on_response(method, url, status,
    headers)`` after every answer (logging; the tests check Prism's verdict with it).
    ``proxies``: urllib's proxy map; None uses the environment's, except for a loopback server,
    which is always reached directly.

    Errors of the server raise ``EelabError`` carrying the problem document.
    """

    def __init__(self, base_url: str = "http://127.0.0.1:8080", token: Optional[str] = None, *,
                 timeout_s: float = 30.0, on_response: Optional[ResponseHook] = None,
                 proxies: Optional[Dict[str, str]] = None) -> None:
        parsed = urllib.parse.urlsplit(base_url)
        if parsed.scheme not in ("http", "https") or not parsed.netloc:
            raise ValueError(f"base_url must be http(s)://host[:port], got {base_url!r}")
        self.base_url = base_url.rstrip("/")
        self.token = token
        self.timeout_s = timeout_s
        self.on_response = on_response
        host = parsed.hostname or ""
        if proxies is None and (host in ("localhost", "::1") or host.startswith("127.")):
            proxies = {}
        handlers = [] if proxies is None else [urllib.request.ProxyHandler(proxies)]
        self._opener = urllib.request.build_opener(*handlers)

    # ---- transport -------------------------------------------------------------------------

    def url(self, path: str, query: Optional[Mapping[str, Any]] = None) -> str:
        """The absolute URL of an API path with its query (None values are left out)."""
        url = self.base_url + path
        if query:
            items = [(k, _query_value(v)) for k, v in query.items() if v is not None]
            if items:
                url += "?" + urllib.parse.urlencode(items, quote_via=urllib.parse.quote)
        return url

    def request(self, method: str, path: str, *, query: Optional[Mapping[str, Any]] = None,
                body: Json = None, has_body: bool = False, accept: str = "application/json",
                headers: Optional[Mapping[str, str]] = None) -> Response:
        """One HTTP request; raises EelabError for an answer with status >= 400.

        ``body`` is sent as JSON (``Content-Type: application/json``) when it is not None or
        when ``has_body`` is true.
        """
        url = self.url(path, query)
        hdrs = {"Accept": accept}
        data = None
        if body is not None or has_body:
            data = json.dumps(body, allow_nan=False, ensure_ascii=False).encode("utf-8")
            hdrs["Content-Type"] = "application/json"
        if self.token:
            hdrs["Authorization"] = f"Bearer {self.token}"
        hdrs.update(headers or {})
        req = urllib.request.Request(url, data=data, method=method, headers=hdrs)
        try:
            with self._opener.open(req, timeout=self.timeout_s) as r:
                res = Response(r.status, {k.lower(): v for k, v in r.headers.items()}, r.read())
        except urllib.error.HTTPError as e:
            res = Response(e.code, {k.lower(): v for k, v in e.headers.items()}, e.read())
            e.close()
        if self.on_response is not None:
            self.on_response(method, url, res.status, res.headers)
        if res.status >= 400:
            raise EelabError(self._problem(res), method=method, url=url, headers=res.headers)
        return res

    @staticmethod
    def _problem(res: Response) -> Dict[str, Any]:
        try:
            doc = res.json()
        except ValueError:
            doc = None
        if isinstance(doc, dict) and "status" in doc and "title" in doc:
            return doc
        return {"type": "about:blank", "title": f"HTTP {res.status}", "status": res.status,
                "detail": res.body[:500].decode("utf-8", "replace")}

    def _json(self, method: str, path: str, **kw: Any) -> Json:
        return self.request(method, path, **kw).json()

    @staticmethod
    def _id(run_or_id: Union[str, Mapping[str, Any]]) -> str:
        rid = run_or_id["id"] if isinstance(run_or_id, Mapping) else run_or_id
        if not isinstance(rid, str) or not rid:
            raise ValueError(f"not a run or sweep id: {run_or_id!r}")
        return urllib.parse.quote(rid, safe="")

    @staticmethod
    def _check_filters(filters: Mapping[str, Any]) -> Dict[str, Any]:
        bad = sorted(set(filters) - RUN_FILTERS)
        if bad:
            raise ValueError(f"unknown run filter(s) {', '.join(bad)}; the filters are {', '.join(sorted(RUN_FILTERS))}")
        return dict(filters)

    # ---- meta ------------------------------------------------------------------------------

    def health(self) -> Dict[str, Any]:
        """``{"status": "ok", "queued": N, "running": N, "workers": N}``."""
        return self._json("GET", "/api/v1/health")

    def version(self) -> Dict[str, Any]:
        """``{"release": "0.1.0", "commit": "..."}`` of the server."""
        return self._json("GET", "/api/v1/version")

    def presets(self) -> Dict[str, Any]:
        """The paper's snake and ROV set-ups as complete run requests: ``{"snake": {...}, "rov": {...}}``."""
        return self._json("GET", "/api/v1/presets")

    # ---- runs ------------------------------------------------------------------------------

    def create_run(self, request: Mapping[str, Any], *, idempotency_key: Optional[str] = None) -> Dict[str, Any]:
        """POST /api/v1/runs: queue a run request (omitted fields take the paper's defaults).

        Returns the run document (``status`` "queued"). With ``idempotency_key``, a repeat of the
        same request returns the first run.
        """
        headers = {"Idempotency-Key": idempotency_key} if idempotency_key else None
        return self._json("POST", "/api/v1/runs", body=dict(request), headers=headers)

    def run(self, run_id: Union[str, Mapping[str, Any]]) -> Dict[str, Any]:
        """GET /api/v1/runs/{id}: the run document; ``result`` once it has finished.

        The result's numbers: ``energy_j`` (J, the paper's signed ∫P dt), ``cot`` (E/(m g d),
        dimensionless), ``time_s`` (s), ``distance_m`` (m), ``mass_kg`` (kg), ``mean_power_w`` (W),
        ``mean_speed_m_s`` (m/s), ``energy_balance_residual`` (relative).
        """
        return self._json("GET", f"/api/v1/runs/{self._id(run_id)}")

    def wait_run(self, run_id: Union[str, Mapping[str, Any]], *, timeout_s: float = 600.0,
                 poll_s: float = 0.05, max_poll_s: float = 0.5) -> Dict[str, Any]:
        """Polls a run until its status is final (FINAL_RUN_STATUSES); returns the run document.

        The poll interval starts at ``poll_s`` seconds and doubles up to ``max_poll_s``; raises
        TimeoutError after ``timeout_s`` seconds.
        """
        deadline = time.monotonic() + timeout_s
        delay = poll_s
        while True:
            doc = self.run(run_id)
            if doc["status"] in FINAL_RUN_STATUSES:
                return doc
            if time.monotonic() + delay > deadline:
                raise TimeoutError(f"run {doc['id']} is still {doc['status']} after {timeout_s} s")
            time.sleep(delay)
            delay = min(delay * 2, max_poll_s)

    def simulate(self, request: Mapping[str, Any], wait: bool = True, *, timeout_s: float = 600.0,
                 idempotency_key: Optional[str] = None) -> Dict[str, Any]:
        """Queues a run and (``wait``) waits for it: returns the run document, with ``result``.

        A run that ends ``diverged`` or ``time_limit`` is an outcome, not an error: check
        ``run["status"]`` (or ``run["result"]["status"]``). Invalid requests raise EelabError
        (422, every bad field in ``errors``).
        """
        doc = self.create_run(request, idempotency_key=idempotency_key)
        return self.wait_run(doc, timeout_s=timeout_s) if wait else doc

    def runs_page(self, *, limit: int = 50, cursor: Optional[str] = None, **filters: Any) -> Dict[str, Any]:
        """One page of GET /api/v1/runs: ``{"items": [...], "total": N, "limit": N, "next_cursor": ...}``."""
        q = self._check_filters(filters)
        q["limit"] = limit
        if cursor is not None:
            q["cursor"] = cursor
        return self._json("GET", "/api/v1/runs", query=q)

    def runs(self, page_size: int = 50, *, max_pages: int = 100000, **filters: Any) -> Iterator[Dict[str, Any]]:
        """Every run summary matching ``filters``, page after page (cursor pagination).

        Filters (AND): ``robot``, ``status``, ``links``, ``pattern``, ``solver_method``,
        ``sweep_id``, ``tag``, ``q`` (text in a note or tag), ``created_after``/``created_before``
        (ISO 8601), ``<field>_min``/``<field>_max`` (inclusive; e.g. ``cot_max=0.1``,
        ``omega_deg_s_min=90``), and ``sort`` (e.g. ``"-cot"``; default newest first).
        ``page_size``: 1..500 runs per request. Summaries carry the request's gait and the
        result's numbers (``energy_j`` J, ``cot``, ``time_s`` s, ...), not the full documents.
        """
        q = self._check_filters(filters)
        cursor: Optional[str] = None
        seen = set()
        for _ in range(max_pages):
            page = self.runs_page(limit=page_size, cursor=cursor, **q)
            yield from page["items"]
            cursor = page.get("next_cursor")
            if not cursor:
                return
            if cursor in seen:
                raise RuntimeError(f"the server repeated the cursor {cursor!r}")
            seen.add(cursor)
        raise RuntimeError(f"more than {max_pages} pages of runs")

    def export(self, format: str = "csv", **filters: Any) -> str:
        """GET /api/v1/runs/export: every matching run in one text, ``csv`` (summary columns,
        then ``request.<path>`` for each request parameter) or ``jsonl``."""
        if format not in ("csv", "jsonl"):
            raise ValueError("format must be csv or jsonl")
        q = self._check_filters(filters)
        q["format"] = format
        accept = "text/csv" if format == "csv" else "application/x-ndjson"
        return self.request("GET", "/api/v1/runs/export", query=q, accept=accept).text()

    def patch(self, run_id: Union[str, Mapping[str, Any]], *, tags: Optional[Sequence[str]] = None,
              note: Optional[str] = None) -> Dict[str, Any]:
        """PATCH /api/v1/runs/{id}: replace the run's tags (each 1..64 bytes) and/or its note."""
        body: Dict[str, Any] = {}
        if tags is not None:
            body["tags"] = list(tags)
        if note is not None:
            body["note"] = note
        if not body:
            raise ValueError("patch needs tags or note")
        return self._json("PATCH", f"/api/v1/runs/{self._id(run_id)}", body=body)

    def cancel(self, run_id: Union[str, Mapping[str, Any]]) -> Dict[str, Any]:
        """DELETE /api/v1/runs/{id}: cancel a queued or running run (409 when it has finished)."""
        return self._json("DELETE", f"/api/v1/runs/{self._id(run_id)}")

    def purge(self, run_id: Union[str, Mapping[str, Any]]) -> None:
        """DELETE /api/v1/runs/{id}?purge=true: delete a finished run with its samples."""
        self.request("DELETE", f"/api/v1/runs/{self._id(run_id)}", query={"purge": "true"})

    def samples(self, run_id: Union[str, Mapping[str, Any]], *, every: int = 1, format: str = "json") -> List[Row]:
        """A finished run's time series as rows, each a dict column -> value.

        Columns: ``t_s`` (s), ``x_m``/``y_m``/``z_m`` (m), ``roll_deg``/``pitch_deg``/``yaw_deg``,
        ``speed_m_s`` (m/s), ``power_w`` (W), ``energy_j`` (J, cumulative), ``distance_m`` (m).
        ``every``: keep every N-th sample (and the last). ``format``: ``json`` or ``csv`` on the
        wire (the rows are the same). 409 (EelabError) while the run has not finished.
        """
        if format not in ("json", "csv"):
            raise ValueError("format must be json or csv")
        q = {"format": format, "every": every if every != 1 else None}
        path = f"/api/v1/runs/{self._id(run_id)}/samples"
        if format == "csv":
            return parse_samples_csv(self.request("GET", path, query=q, accept="text/csv").text())
        return parse_samples_json(self._json("GET", path, query=q))

    def stream(self, run_id: Union[str, Mapping[str, Any]], *, rate_hz: Optional[float] = None,
               fields: Optional[Sequence[str]] = None, since: Optional[int] = None,
               timeout_s: float = 600.0) -> Iterator[Dict[str, Any]]:
        """The run's WebSocket stream as a generator of frames (dicts): ``hello``, ``state``
        (``t`` s, ``energy_j`` J, ``power_w`` W, ...), ``event``, ``lag``, and last ``summary``
        (its ``result`` is the stored result). ``since=-1`` replays a finished run's samples.

        Needs the websocket-client package (Debian: python3-websocket); without it this raises
        ImportError. See docs/streaming.md for the frames.
        """
        from .stream import stream_frames  # the optional dependency is imported only here
        q = {"rate_hz": rate_hz, "fields": ",".join(fields) if fields else None, "since": since}
        return stream_frames(self.url(f"/api/v1/runs/{self._id(run_id)}/stream", q), self.token, timeout_s)

    # ---- sweeps ----------------------------------------------------------------------------

    def create_sweep(self, base: Mapping[str, Any], axes: Union[Sequence[Mapping[str, Any]], Mapping[str, Any]]) -> Dict[str, Any]:
        """POST /api/v1/sweeps: queue the grid ``base`` × ``axes`` (see ``axes_list``); returns the sweep."""
        return self._json("POST", "/api/v1/sweeps", body={"base": dict(base), "axes": axes_list(axes)})

    def sweep_status(self, sweep_id: Union[str, Mapping[str, Any]]) -> Dict[str, Any]:
        """GET /api/v1/sweeps/{id}: ``total``, ``done``, ``failed``, ``progress`` (0..1),
        ``runs_per_s`` (1/s), ``eta_s`` (s)."""
        return self._json("GET", f"/api/v1/sweeps/{self._id(sweep_id)}")

    def sweep_results(self, sweep_id: Union[str, Mapping[str, Any]]) -> Dict[str, Any]:
        """GET /api/v1/sweeps/{id}/results: every finished point, ``rows[]`` each with ``point``
        (axis path -> value), ``run_id``, ``status``, ``energy_j`` (J), ``cot``, ``time_s`` (s), ..."""
        return self._json("GET", f"/api/v1/sweeps/{self._id(sweep_id)}/results")

    def cancel_sweep(self, sweep_id: Union[str, Mapping[str, Any]]) -> Dict[str, Any]:
        """DELETE /api/v1/sweeps/{id}: stop a queued or running sweep (its finished runs stay)."""
        return self._json("DELETE", f"/api/v1/sweeps/{self._id(sweep_id)}")

    def wait_sweep(self, sweep_id: Union[str, Mapping[str, Any]], *, progress: Optional[ProgressCallback] = None,
                   timeout_s: float = 1800.0, poll_s: float = 0.25) -> Dict[str, Any]:
        """Polls a sweep every ``poll_s`` seconds until it is final; ``progress(sweep)`` is called
        with each sweep document seen. Returns the final sweep document."""
        deadline = time.monotonic() + timeout_s
        while True:
            doc = self.sweep_status(sweep_id)
            if progress is not None:
                progress(doc)
            if doc["status"] in FINAL_SWEEP_STATUSES:
                return doc
            if time.monotonic() + poll_s > deadline:
                raise TimeoutError(f"sweep {doc['id']} is still {doc['status']} ({doc['done']}/{doc['total']}) after {timeout_s} s")
            time.sleep(poll_s)

    def sweep(self, base: Mapping[str, Any], axes: Union[Sequence[Mapping[str, Any]], Mapping[str, Any]],
              wait: bool = True, progress: Optional[ProgressCallback] = None, *,
              timeout_s: float = 1800.0) -> Dict[str, Any]:
        """Runs a sweep: every point of ``base`` × ``axes`` (first axis slowest) as a stored run.

        ``axes``: a list of ``{"path": "gait.omega_deg_s", "values": [...]}`` /
        ``{"path": ..., "range": {"from": 90, "to": 210, "count": 5}}``, or a dict path -> values.
        With ``wait``: polls until the sweep is final, calling ``progress(sweep)`` (``done``,
        ``total``, ``progress`` 0..1, ``eta_s`` s) at each poll, and returns its results
        (``sweep_results``: ``rows`` in grid order) with the final sweep document under
        ``"sweep"``. Without: returns the sweep document. An invalid grid point raises
        EelabError (422, the field and the first point that has it) before anything runs.
        """
        doc = self.create_sweep(base, axes)
        if not wait:
            return doc
        final = self.wait_sweep(doc, progress=progress, timeout_s=timeout_s)
        results = self.sweep_results(doc)
        results["sweep"] = final
        return results

    def paper(self, quick: bool = False, wait: bool = True, progress: Optional[ProgressCallback] = None, *,
              timeout_s: float = 3600.0) -> Dict[str, Any]:
        """POST /api/v1/paper: the paper's studies (Tables 2-3, the ROV of Fig. 2) as a sweep.

        ``quick``: 83 runs on coarse grids (a smoke test) instead of 479. With ``wait``: returns
        the report (``tables``, ``rov``, ``claims``, ``snake_runs``, ``markdown``); without, the
        sweep document (its report is at ``paper_report(id)`` once it completes).
        """
        doc = self._json("POST", "/api/v1/paper", body={"quick": bool(quick)})
        if not wait:
            return doc
        final = self.wait_sweep(doc, progress=progress, timeout_s=timeout_s)
        if final["status"] != "completed":
            raise RuntimeError(f"paper study {final['id']} ended {final['status']}: {final.get('message', '')}")
        return self.paper_report(doc)

    def paper_report(self, sweep_id: Union[str, Mapping[str, Any]]) -> Dict[str, Any]:
        """GET /api/v1/sweeps/{id}/report: a completed paper study's report (409 while it runs)."""
        return self._json("GET", f"/api/v1/sweeps/{self._id(sweep_id)}/report")
