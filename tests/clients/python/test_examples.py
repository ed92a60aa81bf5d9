"""The Python examples (clients/python/examples) run to completion against a real `eelab serve`,
and `pip install clients/python` works in a fresh virtual environment.

Each example's output file is checked against the server's own stored runs read with a raw
request (harness.json_get), and the PNG against its expected size (640 x 480: figsize 6.4 x 4.8
in at 100 dpi) read from its IHDR header.
"""
from __future__ import annotations

import csv
import os
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
import harness  # noqa: E402

PKG = harness.REPO / "clients" / "python"
EXAMPLES = PKG / "examples"
sys.path.insert(0, str(PKG))
from eelab_client import Client  # noqa: E402

PYTHON = os.environ.get("PYTHON", "/usr/bin/python3")  # Debian's, with python3-matplotlib
G = 9.81  # m/s^2, COT = E/(m g d)

S = None


def setUpModule() -> None:
    global S
    S = harness.Server()


def tearDownModule() -> None:
    if S is not None:
        S.stop()


def run_example(python: str, script: Path, *args: str, env: dict = None, timeout_s: float = 180) -> str:
    r = subprocess.run([python, str(script), "--url", S.base, *args], cwd=tempfile.gettempdir(),
                       env={**os.environ, **(env or {})}, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=timeout_s)
    if r.returncode != 0:
        raise AssertionError(f"{script.name} exited {r.returncode}:\n{r.stdout}")
    return r.stdout


def read_csv(path: Path) -> list:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class TestExamples(unittest.TestCase):
    def setUp(self) -> None:
        self.tmp = Path(tempfile.mkdtemp(prefix="eelab-examples-"))
        self.env = {"PYTHONPATH": str(PKG)}

    def tearDown(self) -> None:
        import shutil
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_paper_cot_omega_png(self) -> None:
        png = self.tmp / "cot_omega.png"
        out = run_example(PYTHON, EXAMPLES / "paper_cot_omega.py", "--out", str(png), env=self.env)
        self.assertIn("wrote", out)
        self.assertEqual(harness.png_size(png), (640, 480))
        self.assertGreater(harness.png_distinct_bytes(png), 16, "the PNG looks blank")
        rows = read_csv(self.tmp / "cot_omega.csv")
        # The grid: 2 patterns x omega = 90..210 deg/s in 5 steps (the paper's Fig. 4b/6b range).
        self.assertEqual([(r["pattern"], float(r["omega_deg_s"])) for r in rows],
                         [(p, w) for p in ("lateral", "eel") for w in (90.0, 120.0, 150.0, 180.0, 210.0)])
        for r in rows:
            run = harness.json_get(S.base, f"/api/v1/runs/{r['run_id']}")
            self.assertEqual(run["normalized_request"]["snake"]["links"], 10)
            self.assertEqual(run["normalized_request"]["gait"]["pattern"], r["pattern"])
            self.assertEqual(float(r["cot"]), run["result"]["cot"])

    def test_snake_vs_rov_csv(self) -> None:
        path = self.tmp / "svr.csv"
        run_example(PYTHON, EXAMPLES / "snake_vs_rov.py", "--out", str(path), env=self.env)
        rows = read_csv(path)
        self.assertEqual([r["robot"] for r in rows], ["snake"] * 2 + ["rov"] * 4)
        for r in rows:
            res = harness.json_get(S.base, f"/api/v1/runs/{r['run_id']}")["result"]
            self.assertEqual(float(r["cot"]), res["cot"])
            # Over the paper's 4 m (stop.distance_m; the solver stops on the event within 1e-6 m).
            self.assertAlmostEqual(res["distance_m"], 4.0, delta=1e-6)
            # COT = E/(m g d) recomputed from the stored fields (rounding only).
            self.assertAlmostEqual(res["cot"], res["energy_j"] / (res["mass_kg"] * G * res["distance_m"]),
                                   delta=1e-12 * abs(res["cot"]))
        # The masses are the paper's: snake 10 x 0.6597 kg, ROV 3184 kg (sect. 5.1, 5.2).
        self.assertEqual({round(float(r["mass_kg"]), 6) for r in rows}, {6.597, 3184.0})

    def test_thesis_runs_csv_over_pages(self) -> None:
        c = Client(S.base)
        short = {"stop": {"distance_m": 0.3}, "output": {"rate_hz": 0}}
        thesis = []
        for i in range(5):
            run = c.create_run({**short, "gait": {"omega_deg_s": 60 + 10 * i}})
            thesis.append(c.patch(run, tags=["thesis"], note=f"chapter {i}")["id"])
        other = c.patch(c.create_run(short), tags=["not-thesis"])["id"]
        for rid in thesis:
            c.wait_run(rid, timeout_s=60)
        path = self.tmp / "thesis.csv"
        out = run_example(PYTHON, EXAMPLES / "thesis_runs_csv.py", "--out", str(path), "--page-size", "2",
                          env=self.env)
        self.assertIn("wrote 5 runs", out)
        rows = read_csv(path)
        self.assertEqual(sorted(r["id"] for r in rows), sorted(thesis))
        self.assertNotIn(other, [r["id"] for r in rows])
        raw = {r["id"]: r for r in harness.json_get(S.base, "/api/v1/runs?tag=thesis&limit=500")["items"]}
        for r in rows:
            self.assertEqual(float(r["energy_j"]), raw[r["id"]]["energy_j"])
            self.assertEqual(float(r["omega_deg_s"]), raw[r["id"]]["omega_deg_s"])


class TestReadme(unittest.TestCase):
    def test_scripting_snippet_runs(self) -> None:
        code = harness.readme_block("python").replace("http://127.0.0.1:8080", S.base)
        self.assertEqual(len(code.strip().splitlines()), 5)
        code += "\nprint('run', run['id'], 'rows', len(rows), 'cot', repr(run['result']['cot']))\n"
        r = subprocess.run([PYTHON, "-c", code], env={**os.environ, "PYTHONPATH": str(PKG)},
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout)
        rid = re.search(r"^run (\S+) ", r.stdout, re.M).group(1)
        doc = harness.json_get(S.base, f"/api/v1/runs/{rid}")
        self.assertEqual(doc["normalized_request"]["gait"]["pattern"], "eel")
        self.assertIn(f"rows 3 cot {doc['result']['cot']!r}", r.stdout)


class TestFreshVenv(unittest.TestCase):
    def test_pip_install_in_a_fresh_venv(self) -> None:
        tmp = Path(tempfile.mkdtemp(prefix="eelab-venv-"))
        try:
            subprocess.run([PYTHON, "-m", "venv", str(tmp / "venv")], check=True, timeout=120)
            py = str(tmp / "venv" / "bin" / "python")
            # A plain `pip install clients/python`: the in-tree build backend needs nothing from
            # PyPI, so this works offline (--no-index makes sure nothing is downloaded).
            r = subprocess.run([py, "-m", "pip", "install", "--no-index", "--disable-pip-version-check",
                                "-q", str(PKG)],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=180,
                               cwd=tmp)
            self.assertEqual(r.returncode, 0, r.stdout)
            # Imported from the venv's site-packages (cwd is elsewhere, no PYTHONPATH).
            where = subprocess.run([py, "-c", "import eelab_client, sys; print(eelab_client.__file__)"],
                                   stdout=subprocess.PIPE, text=True, check=True, cwd=tmp,
                                   env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
            self.assertIn(str(tmp / "venv"), where.stdout)
            path = tmp / "svr.csv"
            env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
            r = subprocess.run([py, str(EXAMPLES / "snake_vs_rov.py"), "--url", S.base, "--out", str(path)],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=180, env=env)
            self.assertEqual(r.returncode, 0, r.stdout)
            self.assertEqual(len(read_csv(path)), 6)
            # The plotting example from a venv that sees Debian's python3-matplotlib.
            subprocess.run([PYTHON, "-m", "venv", "--system-site-packages", str(tmp / "venv2")], check=True,
                           timeout=120)
            py2 = str(tmp / "venv2" / "bin" / "python")
            subprocess.run([py2, "-m", "pip", "install", "--no-index", "--disable-pip-version-check", "-q",
                            str(PKG)], check=True, timeout=180, cwd=tmp)
            png = tmp / "cot.png"
            r = subprocess.run([py2, str(EXAMPLES / "paper_cot_omega.py"), "--url", S.base, "--out", str(png)],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=180, env=env)
            self.assertEqual(r.returncode, 0, r.stdout)
            self.assertEqual(harness.png_size(png), (640, 480))
        finally:
            import shutil
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
