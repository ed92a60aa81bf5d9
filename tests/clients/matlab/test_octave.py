"""Runs tests/clients/matlab/test_eelab_client.m in GNU Octave (octave-cli) against real
`eelab serve` processes behind Prism's validating proxy, and checks from Prism's side that the
client sent nothing the contract forbids (Prism logs each request it refuses)."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
import harness  # noqa: E402

OCTAVE = os.environ.get("OCTAVE", "octave-cli")
TOKEN = "octave-test-token-2b9c"


def run_octave(code: str, env: dict, cwd: Path, timeout_s: float = 300) -> subprocess.CompletedProcess:
    """octave-cli --eval CODE with a bounded run time; stdout and stderr together."""
    if shutil.which(OCTAVE) is None:
        raise FileNotFoundError(f"{OCTAVE} is missing (scripts/install-deps.sh installs octave)")
    return subprocess.run([OCTAVE, "--no-gui", "--norc", "--no-history", "--quiet", "--eval", code],
                          cwd=cwd, env={**os.environ, **env}, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=timeout_s)


class TestOctaveClient(unittest.TestCase):
    def test_octave_suite(self) -> None:
        s = harness.Server()
        t = harness.Server(token=TOKEN, auth_reads=True)
        p = tp = None
        try:
            p = harness.Prism(s.base)
            tp = harness.Prism(t.base)
            env = {"EELAB_PRISM": p.base, "EELAB_DIRECT": s.base, "EELAB_TOKEN_PRISM": tp.base,
                   "EELAB_TOKEN_DIRECT": t.base, "EELAB_TOKEN": TOKEN}
            r = run_octave("test_eelab_client", env, HERE)
            self.assertEqual(r.returncode, 0, r.stdout)
            self.assertIn("6 groups passed", r.stdout, r.stdout)
            for prism in (p, tp):
                refused = [ln for ln in prism.out.lines if "Request terminated with error" in ln]
                self.assertEqual(refused, [], "Prism refused requests of the Octave client")
        finally:
            for proc in (p, tp, s, t):
                if proc is not None:
                    proc.stop()


if __name__ == "__main__":
    unittest.main()
