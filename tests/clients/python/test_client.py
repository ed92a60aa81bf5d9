"""eelab_client.Client against a real `eelab serve` (ephemeral port, fresh SQLite file), every
request and answer through Prism's validating proxy unless a test says why not.

Expected numbers come from the server itself through a separate raw request (harness.json_get,
plain urllib), from the paper, or from the definitions (COT = E/(m g d), g = 9.81 m/s^2 as in
sim/run_result.hpp and the paper's eq. (28)).
"""
from __future__ import annotations

import json
import math
import sys
import time
import unittest
import urllib.error
import urllib.request
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
import harness  # noqa: E402

sys.path.insert(0, str(harness.REPO / "clients" / "python"))
from eelab_client import Client, EelabError, FINAL_RUN_STATUSES  # noqa: E402

G = 9.81  # m/s^2, the g of COT = E/(m g d)
# A short snake run: n = 10 (the paper's), 0.5 m instead of 4 m so that a test takes well under a
# second of simulation; 10 Hz samples.
SHORT = {"robot": "snake", "stop": {"distance_m": 0.5}, "output": {"rate_hz": 10},
         "solver": {"rtol": 1e-6, "atol": 1e-6}}

S = P = T = TP = None  # the open server and its Prism; the token server and its Prism
TOKEN = "client-test-token-7f3a"


def setUpModule() -> None:
    global S, P, T, TP
    S = harness.Server()
    P = harness.Prism(S.base)
    T = harness.Server(token=TOKEN, auth_reads=True)
    TP = harness.Prism(T.base)


def tearDownModule() -> None:
    for proc in (P, TP, S, T):
        if proc is not None:
            proc.stop()


def raw_post(base: str, path: str, body: object) -> tuple:
    """A raw POST with urllib (not the client): (status, parsed body)."""
    req = urllib.request.Request(base + path, data=json.dumps(body).encode(), method="POST",
                                 headers={"Content-Type": "application/json"})
    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    try:
        with opener.open(req, timeout=30) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


class ThroughPrism(unittest.TestCase):
    """Each test gets self.c, a Client through Prism whose every answer is checked for violations."""

    def setUp(self) -> None:
        self.verdicts = harness.PrismVerdicts()
        self.c = Client(P.base, on_response=self.verdicts)

    def tearDown(self) -> None:
        self.assertEqual(self.verdicts.violations, [], "Prism found answers or requests outside the contract")

    def assertNotPrismOwn(self, e: EelabError) -> None:
        self.assertFalse(e.type.startswith(harness.PRISM_ERROR), f"Prism answered itself: {e.problem}")


class TestRuns(ThroughPrism):
    def test_simulate_waits_and_returns_the_stored_result(self) -> None:
        run = self.c.simulate(SHORT)
        self.assertEqual(run["status"], "completed")
        res = run["result"]
        # The same document as a raw GET straight to the server (not through Prism or the client).
        self.assertEqual(res, harness.json_get(S.base, f"/api/v1/runs/{run['id']}")["result"])
        # COT = E/(m g d) from the returned fields (tolerance: rounding of three products).
        cot = res["energy_j"] / (res["mass_kg"] * G * res["distance_m"])
        self.assertAlmostEqual(res["cot"], cot, delta=1e-12 * abs(cot))
        # The stop distance was reached (stop.distance_m = 0.5 m; the solver stops on the event,
        # within 1e-6 m).
        self.assertTrue(res["reached"])
        self.assertAlmostEqual(res["distance_m"], 0.5, delta=1e-6)
        # The paper's snake mass: n links of 0.6597 kg (sect. 5.1 / the request's default).
        self.assertAlmostEqual(res["mass_kg"], 10 * 0.6597, delta=1e-12)

    def test_simulate_without_wait_then_wait_run(self) -> None:
        doc = self.c.simulate(SHORT, wait=False)
        self.assertIn(doc["status"], {"queued", "running", "completed"})
        if doc["status"] != "completed":
            self.assertIsNone(doc["result"])
        done = self.c.wait_run(doc, timeout_s=60)
        self.assertIn(done["status"], FINAL_RUN_STATUSES)
        self.assertEqual(done["id"], doc["id"])

    def test_idempotency_key_returns_the_first_run(self) -> None:
        a = self.c.create_run(SHORT, idempotency_key="clients-idem-1")
        b = self.c.create_run(SHORT, idempotency_key="clients-idem-1")
        self.assertEqual(a["id"], b["id"])

    def test_samples_json_and_csv_are_the_same_rows(self) -> None:
        run = self.c.simulate(SHORT)
        rows = self.c.samples(run)
        self.assertEqual(rows, self.c.samples(run, format="csv"))
        # Rows at 10 Hz from t = 0 to the stop time: floor(time_s * 10) + 1 regular samples plus
        # the final one (when the stop falls between two), i.e. ceil(...) + 1 or floor + 1.
        t_end = run["result"]["time_s"]
        self.assertIn(len(rows), {math.floor(t_end * 10) + 1, math.floor(t_end * 10) + 2})
        self.assertEqual(rows[0]["t_s"], 0.0)
        self.assertEqual(rows[-1]["t_s"], t_end)
        # The last sample's cumulative energy and distance are the result's (same numbers).
        self.assertEqual(rows[-1]["energy_j"], run["result"]["energy_j"])
        self.assertEqual(rows[-1]["distance_m"], run["result"]["distance_m"])
        # every=3 keeps rows 0, 3, 6, ... and the last one.
        thin = self.c.samples(run, every=3)
        want = rows[::3] + ([rows[-1]] if (len(rows) - 1) % 3 else [])
        self.assertEqual(thin, want)

    def test_samples_of_an_unfinished_run_is_409(self) -> None:
        doc = self.c.create_run({"robot": "snake", "stop": {"distance_m": 500, "max_time_s": 5000},
                                 "output": {"rate_hz": 0}})
        try:
            with self.assertRaises(EelabError) as cm:
                self.c.samples(doc)
            self.assertEqual(cm.exception.status, 409)
            self.assertNotPrismOwn(cm.exception)
        finally:
            cancelled = self.c.cancel(doc)
            self.assertIn(cancelled["status"], {"cancelled", "running", "queued"})
        final = self.c.wait_run(doc, timeout_s=60)
        self.assertEqual(final["status"], "cancelled")
        self.c.purge(doc)
        with self.assertRaises(EelabError) as cm:
            self.c.run(doc)
        self.assertEqual(cm.exception.status, 404)

    def test_runs_iterates_every_page(self) -> None:
        tag = f"pages-{time.monotonic_ns()}"
        made = []
        for i in range(7):
            run = self.c.create_run({**SHORT, "stop": {"distance_m": 0.2 + 0.01 * i}})
            made.append(self.c.patch(run, tags=[tag, "page-test"], note=f"run {i}")["id"])
        seen_urls = []  # the GETs of /api/v1/runs, counted through the hook
        hook = self.c.on_response

        def counting(method, url, status, headers):
            hook(method, url, status, headers)
            if method == "GET" and "/api/v1/runs?" in url:
                seen_urls.append(url)
        self.c.on_response = counting
        got = [r["id"] for r in self.c.runs(page_size=3, tag=tag, sort="id")]
        # 7 runs in pages of 3: 3 requests, each after the first with the previous next_cursor.
        self.assertEqual(len(seen_urls), 3)
        self.assertTrue(all("cursor=" in u for u in seen_urls[1:]))
        self.assertEqual(got, sorted(made))  # sort=id ascending, every run once
        self.assertEqual(harness.json_get(S.base, f"/api/v1/runs?tag={tag}&limit=1")["total"], 7)
        # A filter on a result field: the same runs as the raw listing with the same filter.
        cut = sorted(self.c.run(r)["result"]["cot"] or 0 for r in made)[3]
        mine = {r["id"] for r in self.c.runs(page_size=2, tag=tag, cot_max=cut)}
        raw = {r["id"] for r in harness.json_get(S.base, f"/api/v1/runs?tag={tag}&cot_max={cut!r}&limit=500")["items"]}
        self.assertEqual(mine, raw)
        self.assertEqual(len(mine), 4)  # cut is the 4th smallest COT of 7 distinct runs
        # The export has a header and one row per run.
        csv_text = self.c.export(tag=tag)
        lines = [ln for ln in csv_text.splitlines() if ln]
        self.assertEqual(len(lines), 1 + 7)

    def test_unknown_filter_is_refused_before_sending(self) -> None:
        with self.assertRaises(ValueError):
            list(self.c.runs(colour="red"))
        self.assertEqual(self.verdicts.seen, 0)


class TestErrors(ThroughPrism):
    def test_422_direct_carries_every_field(self) -> None:
        # Straight to the server: Prism would refuse this request itself (test below), and the
        # point here is the server's own problem document.
        c = Client(S.base)
        bad = {"robot": "snake", "snake": {"links": 1}, "gait": {"alpha_deg": 500}}
        with self.assertRaises(EelabError) as cm:
            c.simulate(bad)
        e = cm.exception
        status, raw = raw_post(S.base, "/api/v1/runs", bad)
        self.assertEqual((e.status, status), (422, 422))
        self.assertEqual(e.problem, raw)  # the document, as the server sent it
        self.assertEqual(e.type, raw["type"])
        self.assertEqual(e.title, raw["title"])
        self.assertEqual(sorted(e.fields()), ["gait.alpha_deg", "snake.links"])
        by_field = {x["field"]: x for x in e.errors}
        self.assertEqual(by_field["gait.alpha_deg"]["value"], 500)
        self.assertEqual(by_field["snake.links"]["value"], 1)
        self.assertTrue(all(x["limit"] for x in e.errors))
        self.assertIn("gait.alpha_deg", str(e))

    def test_422_through_prism_for_what_only_the_server_checks(self) -> None:
        # gait.profile must have snake.links - 1 values: beyond the schema (RunRequest's
        # description), so Prism forwards it and the server answers 422.
        with self.assertRaises(EelabError) as cm:
            self.c.simulate({"robot": "snake", "snake": {"links": 5},
                             "gait": {"pattern": "custom", "profile": [1, 1]}})
        e = cm.exception
        self.assertNotPrismOwn(e)
        self.assertEqual(e.status, 422)
        self.assertEqual(e.fields(), ["gait.profile"])
        # A range filter with _min above _max: 422 naming the parameter.
        with self.assertRaises(EelabError) as cm:
            list(self.c.runs(cot_min=2, cot_max=1))
        self.assertNotPrismOwn(cm.exception)
        self.assertEqual(cm.exception.status, 422)
        self.assertTrue(any("cot" in f for f in cm.exception.fields()), cm.exception.problem)

    def test_prism_refuses_what_the_contract_forbids_as_the_same_exception(self) -> None:
        with self.assertRaises(EelabError) as cm:
            self.c.simulate({"gait": {"alpha_deg": 500}})
        self.assertEqual(cm.exception.status, 422)
        self.assertEqual(cm.exception.type, harness.PRISM_ERROR + "UNPROCESSABLE_ENTITY")

    def test_404_is_a_problem(self) -> None:
        with self.assertRaises(EelabError) as cm:
            self.c.run("no-such-run")
        self.assertEqual(cm.exception.status, 404)
        self.assertNotPrismOwn(cm.exception)


class TestToken(unittest.TestCase):
    """The server with --auth-token-file and --auth-reads, through its Prism."""

    def setUp(self) -> None:
        self.verdicts = harness.PrismVerdicts()

    def tearDown(self) -> None:
        self.assertEqual(self.verdicts.violations, [])

    def test_token_required_and_accepted(self) -> None:
        anon = Client(TP.base, on_response=self.verdicts)
        wrong = Client(TP.base, token="not-the-token", on_response=self.verdicts)
        good = Client(TP.base, token=TOKEN, on_response=self.verdicts)
        for c in (anon, wrong):
            with self.assertRaises(EelabError) as cm:
                c.simulate(SHORT)
            self.assertEqual(cm.exception.status, 401)
            self.assertFalse(cm.exception.type.startswith(harness.PRISM_ERROR))
            with self.assertRaises(EelabError) as cm:
                next(c.runs())
            self.assertEqual(cm.exception.status, 401)
        self.assertEqual(anon.health()["status"], "ok")  # never needs a token
        run = good.simulate(SHORT)
        self.assertEqual(run["status"], "completed")
        self.assertEqual([r["id"] for r in good.runs()], [run["id"]])
        self.assertEqual(run["result"], harness.json_get(T.base, f"/api/v1/runs/{run['id']}", TOKEN)["result"])
        if _has_websocket():
            frames = list(Client(T.base, token=TOKEN).stream(run, since=-1, timeout_s=30))
            self.assertEqual(frames[-1]["type"], "summary")


def _has_websocket() -> bool:
    try:
        import websocket  # noqa: F401
        return True
    except ImportError:
        return False


class TestSweeps(ThroughPrism):
    def test_sweep_reports_progress_and_results(self) -> None:
        seen = []
        omegas = [60, 90, 120]
        out = self.c.sweep(SHORT, {"gait.omega_deg_s": omegas}, progress=seen.append, timeout_s=120)
        self.assertEqual(out["sweep"]["status"], "completed")
        self.assertEqual([r["point"]["gait.omega_deg_s"] for r in out["rows"]], omegas)
        self.assertTrue(seen and seen[-1]["done"] == seen[-1]["total"] == 3)
        self.assertTrue(all(0 <= s["progress"] <= 1 for s in seen))
        for row in out["rows"]:
            res = harness.json_get(S.base, f"/api/v1/runs/{row['run_id']}")
            self.assertEqual(res["normalized_request"]["gait"]["omega_deg_s"], row["point"]["gait.omega_deg_s"])
            self.assertEqual(row["cot"], res["result"]["cot"])
            self.assertEqual(row["energy_j"], res["result"]["energy_j"])
        # Every point is a stored run under the sweep: the listing by sweep_id has them all.
        ids = {r["id"] for r in self.c.runs(sweep_id=out["sweep_id"])}
        self.assertEqual(ids, {r["run_id"] for r in out["rows"]})

    def test_invalid_sweep_point_is_422(self) -> None:
        # A custom profile of the wrong length for one of the links values: only the server's
        # expansion finds it (Prism forwards), and nothing runs.
        with self.assertRaises(EelabError) as cm:
            self.c.sweep({"robot": "snake", "gait": {"pattern": "custom", "profile": [1, 1, 1, 1]}},
                         [{"path": "snake.links", "values": [5, 6]}])
        self.assertNotPrismOwn(cm.exception)
        self.assertEqual(cm.exception.status, 422)
        self.assertIn("gait.profile", cm.exception.fields())

    def test_paper_quick_report(self) -> None:
        report = self.c.paper(quick=True, timeout_s=300)
        self.assertTrue(report["quick"])
        self.assertEqual(sum(report["statuses"].values()), report["runs"])
        # The paper's printed ROV values (sect. 5.3): 2.2574e5 J, 8.3389e5 J, COT 1.8068, 6.6743.
        paper = report["rov"]["paper"]
        self.assertEqual((paper["energy_min_j"], paper["energy_max_j"]), (2.2574e5, 8.3389e5))
        self.assertEqual((paper["cot_min"], paper["cot_max"]), (1.8068, 6.6743))
        # Table 2's first row (n = 5, Fig. 3a/4a): Max Es 1.1967, Min Es 0.1094.
        t = next(x for x in report["tables"] if x["table"] == 2 and x["links"] == 5 and x["subfigure"] == "a")
        self.assertEqual((t["paper"]["max_es_j"], t["paper"]["min_es_j"]), (1.1967, 0.1094))
        # Every snake run's COT is E/(m g d) over 4 m with m = n * 0.6597 kg.
        for r in report["snake_runs"]:
            self.assertAlmostEqual(r["cot"], r["energy_j"] / (r["links"] * 0.6597 * G * 4.0),
                                   delta=1e-6 * abs(r["cot"]) + 1e-12)


class TestStream(unittest.TestCase):
    """The WebSocket stream, straight to the server (Prism does not carry WebSockets)."""

    def test_replay_of_a_finished_run_matches_its_samples(self) -> None:
        if not _has_websocket():
            self.fail("python3-websocket is missing (scripts/install-deps.sh installs it)")
        c = Client(S.base)
        run = c.simulate(SHORT)
        frames = list(c.stream(run, since=-1, timeout_s=30))
        self.assertEqual(frames[0]["type"], "hello")
        self.assertEqual(frames[-1]["type"], "summary")
        self.assertEqual(frames[-1]["result"], c.run(run)["result"])
        rows = c.samples(run)
        states = [f for f in frames if f["type"] == "state"]
        self.assertTrue(states)
        for f in states:  # seq is the row of the stored samples
            self.assertEqual(f["t"], rows[f["seq"]]["t_s"])
            self.assertEqual(f["energy_j"], rows[f["seq"]]["energy_j"])


if __name__ == "__main__":
    unittest.main()
