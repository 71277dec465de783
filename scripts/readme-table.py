#!/usr/bin/env python3
"""The README's table of the paper against jamsweep is the report's, copied, never typed.

    scripts/readme-table.py --write   # replace the README's block with docs/results/report.md's table
    scripts/readme-table.py --check   # exit 1 (saying where) if the README's block differs

The block sits between the two marker lines below in README.md; scripts/reproduce-paper.sh
writes it after every report, and a ctest (docs.ReadmeTableIsTheReports) checks it.
"""
import argparse
import pathlib
import re
import sys

BEGIN = "<!-- report table: begin (scripts/readme-table.py copies it from docs/results/report.md) -->"
END = "<!-- report table: end -->"


def report_block(report: str) -> str:
    """The first table under '## The paper against jamsweep', with the line that dates it."""
    lines = report.splitlines()
    try:
        start = lines.index("## The paper against jamsweep")
    except ValueError:
        sys.exit("readme-table: the report has no '## The paper against jamsweep' section")
    table = []
    for line in lines[start + 1:]:
        if line.startswith("|"):
            table.append(line)
        elif table:
            break
    if not table:
        sys.exit("readme-table: the report's comparison section has no table")
    written = re.search(r"written (\d{4}-\d\d-\d\d \d\d:\d\d UTC) by jamsweep (\S+)\.", report)
    when = f", written {written.group(1)} by jamsweep {written.group(2)}" if written else ""
    source = (f"From [docs/results/report.md](docs/results/report.md){when} (each model's default "
              "window: the slowest two decades of Γ measured):")
    return "\n".join([BEGIN, source, "", *table, "", END])


def split(readme: str):
    if readme.count(BEGIN) != 1 or readme.count(END) != 1:
        sys.exit(f"readme-table: README.md must hold each marker line once:\n  {BEGIN}\n  {END}")
    head, rest = readme.split(BEGIN, 1)
    block, tail = rest.split(END, 1)
    return head, BEGIN + block + END, tail


def main() -> int:
    root = pathlib.Path(__file__).resolve().parent.parent
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--write", action="store_true")
    mode.add_argument("--check", action="store_true")
    parser.add_argument("--readme", type=pathlib.Path, default=root / "README.md")
    parser.add_argument("--report", type=pathlib.Path, default=root / "docs/results/report.md")
    a = parser.parse_args()
    readme = a.readme.read_text(encoding="utf-8")
    wanted = report_block(a.report.read_text(encoding="utf-8"))
    head, block, tail = split(readme)
    if a.check:
        if block == wanted:
            return 0
        have, want = block.splitlines(), wanted.splitlines()
        for i in range(max(len(have), len(want))):
            h = have[i] if i < len(have) else "(missing)"
            w = want[i] if i < len(want) else "(missing)"
            if h != w:
                print(f"readme-table: {a.readme}'s table differs from {a.report}'s at line {i + 1} "
                      f"of the block:\n  README: {h}\n  report: {w}\n"
                      "run scripts/readme-table.py --write", file=sys.stderr)
                return 1
        return 1
    if block != wanted:
        tmp = a.readme.with_name(a.readme.name + ".tmp")
        tmp.write_text(head + wanted + tail, encoding="utf-8")
        tmp.replace(a.readme)
    return 0


if __name__ == "__main__":
    sys.exit(main())
