#!/usr/bin/env python3
"""The layering of eelab's sources (README "Layout"), checked on every #include:

    models -> sim -> api -> sweep -> optimize -> server -> cli     (db beside them, on its own)

A folder may include its own headers and those of the folders before it; db/ includes only db/;
models/ includes, besides itself, only Eigen and the C++ standard library; nothing includes
cli/. Also the seams of the architecture: sqlite3.h and libpqxx only inside db/ (and there in
the backends and db/internal/, never in a public db header other than the backends' own
sources). Prints every violation with file and line; exit status 1 if there is any.

Usage: check_layers.py [REPO]   (default: the repository this file is in)
"""
import pathlib
import re
import sys

ORDER = ["models", "sim", "api", "sweep", "optimize", "server", "cli"]
ALLOWED = {d: set(ORDER[: i + 1]) | {"eelab"} for i, d in enumerate(ORDER)}  # eelab/: generated version.hpp
ALLOWED["db"] = {"db"}
ALLOWED["cli"] |= {"db"}
ALLOWED["server"] |= {"db"}
ALLOWED["optimize"] |= {"db"}
PROJECT = set(ORDER) | {"db", "eelab"}
STD_OR_EIGEN = re.compile(r"^(Eigen/|unsupported/Eigen/|[a-z_]+$|c[a-z]+$)")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def check(repo: pathlib.Path) -> list[str]:
    problems = []
    for folder in list(ALLOWED):
        root = repo / folder
        if not root.is_dir():
            continue
        for f in sorted(root.rglob("*")):
            if f.suffix not in (".hpp", ".cpp", ".h", ".cc"):
                continue
            rel = f.relative_to(repo)
            for n, line in enumerate(f.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                kind, target = m.groups()
                top = target.split("/")[0]
                where = f"{rel}:{n}: #include {kind}{target}{'>' if kind == '<' else chr(34)}"
                if kind == '"' and top in PROJECT and top not in ALLOWED[folder]:
                    problems.append(f"{where}: {folder}/ may not include {top}/ (allowed: {', '.join(sorted(ALLOWED[folder]))})")
                if folder == "models" and kind == "<" and not STD_OR_EIGEN.match(target):
                    problems.append(f"{where}: models/ includes only Eigen and the standard library")
                if folder == "models" and kind == '"' and top != "models":
                    problems.append(f"{where}: models/ includes only models/, Eigen and the standard library")
                if target in ("sqlite3.h",) or target.startswith("pqxx/"):
                    public_db_header = folder == "db" and f.suffix == ".hpp" and "internal" not in rel.parts
                    if folder != "db" or public_db_header:
                        problems.append(f"{where}: {target} stays private to db/ (its .cpp files and db/internal/)")
    return problems


def self_test() -> int:
    """The checker on a made-up tree with one violation of each rule: each must be reported."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        files = {
            "models/a.hpp": '#include <Eigen/Dense>\n#include <vector>\n#include "models/b.hpp"\n#include <boost/asio.hpp>\n',
            "sim/s.cpp": '#include "models/a.hpp"\n#include "api/x.hpp"\n',
            "db/d.hpp": '#include "db/e.hpp"\n#include "sim/s.hpp"\n#include <sqlite3.h>\n',
            "db/internal/i.hpp": "#include <sqlite3.h>\n#include <pqxx/pqxx>\n",
            "server/v.cpp": '#include "cli/main.hpp"\n#include "db/store.hpp"\n',
            "api/w.cpp": "#include <pqxx/pqxx>\n",
        }
        for name, text in files.items():
            (root / name).parent.mkdir(parents=True, exist_ok=True)
            (root / name).write_text(text)
        found = check(root)
        expected = ["models/a.hpp:4", "sim/s.cpp:2", "db/d.hpp:2", "db/d.hpp:3", "server/v.cpp:1", "api/w.cpp:1"]
        ok = len(found) == len(expected) and all(any(p.startswith(e + ":") for p in found) for e in expected)
        print("\n".join(found))
        print(f"check_layers self-test: {'ok' if ok else 'FAILED'} ({len(found)} found, {len(expected)} expected)")
        return 0 if ok else 1


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    repo = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2]
    problems = check(repo)
    for p in problems:
        print(p)
    print(f"check_layers: {len(problems)} violation(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
