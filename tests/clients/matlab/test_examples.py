"""The Octave examples (clients/matlab/examples) run to completion in octave-cli against a real
`eelab serve`; their CSVs are checked against the server's stored runs read with a raw request,
and the PNG against its expected size (640 x 480: the figure's position, printed by gnuplot's
pngcairo terminal) read from its IHDR header."""
from __future__ import annotations

import csv
import shutil
import sys
import tempfile
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))
import harness  # noqa: E402
from test_octave import run_octave  # noqa: E402

sys.path.insert(0, str(harness.REPO / "clients" / "python"))
from eelab_client import Client  # noqa: E402

EXAMPLES = harness.REPO / "clients" / "matlab" / "examples"
G = 9.81  # m/s^2, COT = E/(m g d)
# Octave 7's jsondecode (RapidJSON without its full-precision flag) reads a double to within a
# few ulp, not exactly (0.09760030523901345 for ...343): compare to 1e-15 relative (~4.5 ulp).
ULPS = 1e-15
S = None


def setUpModule() -> None:
    global S
    S = harness.Server()


def tearDownModule() -> None:
    if S is not None:
        S.stop()


class TestOctaveExamples(unittest.TestCase):
    def setUp(self) -> None:
        self.tmp = Path(tempfile.mkdtemp(prefix="eelab-octave-examples-"))

    def tearDown(self) -> None:
        shutil.rmtree(self.tmp, ignore_errors=True)

    def run_example(self, name: str, **env: str) -> str:
        r = run_octave(f"run('{EXAMPLES / (name + '.m')}')",
                       {"EELAB_URL": S.base, "EELAB_OUT": str(self.tmp), **env}, self.tmp, timeout_s=240)
        self.assertEqual(r.returncode, 0, r.stdout)
        return r.stdout

    def rows(self, name: str) -> list:
        with open(self.tmp / name, newline="") as f:
            return list(csv.DictReader(f))

    def test_paper_cot_omega(self) -> None:
        out = self.run_example("paper_cot_omega")
        self.assertIn("wrote", out)
        png = self.tmp / "cot_omega_octave.png"
        self.assertEqual(harness.png_size(png), (640, 480))
        self.assertGreater(harness.png_distinct_bytes(png), 16, "the PNG looks blank")
        rows = self.rows("cot_omega_octave.csv")
        self.assertEqual([(r["pattern"], float(r["omega_deg_s"])) for r in rows],
                         [(p, w) for p in ("lateral", "eel") for w in (90.0, 120.0, 150.0, 180.0, 210.0)])
        for r in rows:
            res = harness.json_get(S.base, f"/api/v1/runs/{r['run_id']}")["result"]
            self.assertAlmostEqual(float(r["cot"]), res["cot"], delta=ULPS * abs(res["cot"]))

    def test_snake_vs_rov(self) -> None:
        self.run_example("snake_vs_rov")
        rows = self.rows("snake_vs_rov_octave.csv")
        self.assertEqual(len(rows), 6)
        for r in rows:
            res = harness.json_get(S.base, f"/api/v1/runs/{r['run_id']}")["result"]
            self.assertAlmostEqual(float(r["energy_j"]), res["energy_j"], delta=ULPS * abs(res["energy_j"]))
            self.assertAlmostEqual(res["distance_m"], 4.0, delta=1e-6)
            self.assertAlmostEqual(float(r["cot"]), res["energy_j"] / (res["mass_kg"] * G * res["distance_m"]),
                                   delta=1e-12 * abs(res["cot"]))  # rounding of 3 products

    def test_readme_snippet(self) -> None:
        code = harness.readme_block("matlab").replace("http://127.0.0.1:8080", S.base)
        self.assertEqual(len(code.strip().splitlines()), 5)
        code = code.replace("addpath clients/matlab", f"addpath('{harness.REPO / 'clients' / 'matlab'}')")
        r = run_octave(code + "\nprintf('runs %d\\n', numel(runs));\n", {}, self.tmp, timeout_s=120)
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertRegex(r.stdout, r"COT \d\.\d{4}, energy \d+\.\d{2} J")
        self.assertIn("runs 0", r.stdout)  # nothing tagged thesis on this server yet

    def test_thesis_runs_csv(self) -> None:
        c = Client(S.base)
        tag = "thesis-octave"
        ids = []
        for i in range(3):
            run = c.create_run({"stop": {"distance_m": 0.3}, "output": {"rate_hz": 0}, "gait": {"omega_deg_s": 70 + 5 * i}})
            ids.append(c.patch(run, tags=[tag], note=f'a "quoted" note, {i}')["id"])
            c.wait_run(run, timeout_s=60)
        c.patch(c.create_run({"stop": {"distance_m": 0.3}}), tags=["other"])
        out = self.run_example("thesis_runs_csv", EELAB_TAG=tag, EELAB_PAGE_SIZE="2")  # 2 pages
        self.assertIn("wrote 3 runs", out)
        rows = self.rows("thesis_octave.csv")
        self.assertEqual(sorted(r["id"] for r in rows), sorted(ids))
        raw = {r["id"]: r for r in harness.json_get(S.base, f"/api/v1/runs?tag={tag}&limit=500")["items"]}
        for r in rows:
            self.assertAlmostEqual(float(r["energy_j"]), raw[r["id"]]["energy_j"],
                                   delta=ULPS * abs(raw[r["id"]]["energy_j"]))
            self.assertEqual(r["note"], raw[r["id"]]["note"])  # RFC 4180 quoting read back


if __name__ == "__main__":
    unittest.main()
