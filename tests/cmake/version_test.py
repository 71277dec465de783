#!/usr/bin/env python3
"""cmake/Version.cmake in a scratch git repository: '-dirty' is a change to the build's sources,
not to docs/, campaigns/ or Markdown (the campaign's snapshots rewrite docs/results/ as it runs).

Usage: version_test.py --cmake CMAKE --script cmake/Version.cmake"""
import argparse
import os
import pathlib
import re
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cmake", required=True)
    ap.add_argument("--script", required=True)
    args = ap.parse_args()
    failures = []
    # The scratch repository alone: no repository around TMPDIR, no user or system git config
    # (commit signing, hooks) for its commits or for the script's git calls.
    os.environ.update({"GIT_CONFIG_GLOBAL": "/dev/null", "GIT_CONFIG_NOSYSTEM": "1"})
    with tempfile.TemporaryDirectory(prefix="jamsweep-version-") as tmp:
        os.environ["GIT_CEILING_DIRECTORIES"] = tmp
        repo = pathlib.Path(tmp) / "repo"
        out = pathlib.Path(tmp) / "version.hpp"

        def version():
            subprocess.run([args.cmake, f"-DSOURCE_DIR={repo}", f"-DOUTPUT={out}", "-P",
                            args.script], check=True)
            m = re.search(r'#define JAMSWEEP_VERSION "([^"]*)"', out.read_text())
            if not m:
                sys.exit(f"no JAMSWEEP_VERSION in {out}: {out.read_text()!r}")
            return m.group(1)

        def git(*a):
            subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *a], cwd=repo,
                           check=True, stdout=subprocess.DEVNULL)

        def expect(what, want_dirty):
            v = version()
            dirty = v.endswith("-dirty")
            print(f"{what}: {v}")
            if dirty != want_dirty or v.startswith("unknown"):
                failures.append(f"{what}: got {v}, wanted {'a dirty' if want_dirty else 'a clean'}"
                                " commit version")

        repo.mkdir()
        if version() != "unknown":
            failures.append("not a git repository: wanted 'unknown'")
        for f, text in {"engine/Box.cpp": "int a;\n", "docs/results/r.csv": "1\n",
                        "campaigns/c.toml": "x = 1\n", "README.md": "# r\n",
                        "CMakeLists.txt": "project(x)\n"}.items():
            (repo / f).parent.mkdir(parents=True, exist_ok=True)
            (repo / f).write_text(text)
        git("init", "-q")
        git("add", ".")
        git("commit", "-qm", "one")
        expect("clean", False)
        (repo / "docs/results/r.csv").write_text("2\n")
        (repo / "campaigns/c.toml").write_text("x = 2\n")
        (repo / "README.md").write_text("# r2\n")
        expect("docs, campaigns and Markdown changed", False)
        (repo / "engine/new.cpp").write_text("int b;\n")
        expect("an untracked new file", False)
        (repo / "engine/Box.cpp").write_text("int a2;\n")
        expect("a source changed", True)
        git("checkout", "-q", "engine/Box.cpp")
        git("add", "CMakeLists.txt")
        (repo / "CMakeLists.txt").write_text("project(y)\n")
        git("add", "CMakeLists.txt")
        expect("a staged change to the build", True)
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
