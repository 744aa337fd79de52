#!/usr/bin/env python3
"""The docs check refuses what it must: tests/docs/broken.md holds one of each kind of mistake.

Usage: check_docs_test.py --fsidoe PATH --fsi-solve PATH
"""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    broken = os.path.join(HERE, "broken.md")
    run = subprocess.run([sys.executable, os.path.join(HERE, "check_docs.py"), *sys.argv[1:], broken],
                         capture_output=True, text=True, timeout=120)
    lines = run.stdout.splitlines()
    expected = [
        f"{broken}:5: `fsidoe serve` has no flag --prot (see `fsidoe serve --help`)",
        f"{broken}:6: `fsidoe stats`: no such subcommand",
        f"{broken}:7: `fsi-solve` has no flag --outdir (see `fsi-solve --help`)",
        f"{broken}:10: `fsidoe run` has no flag --loud (see `fsidoe run --help`)",
        f"{broken}:12: `fsidoe design` refuses the campaign: error: ",
        f"{broken}:21: the link (no-such-file.md) points at nothing",
        "1 files, 6 commands, 1 campaigns: 6 problems",
    ]
    failures = []
    if run.returncode != 1:
        failures.append(f"exit code {run.returncode}, not 1")
    if len(lines) != len(expected):
        failures.append(f"{len(lines)} lines, not {len(expected)}")
    for want, got in zip(expected, lines):
        if not got.startswith(want):
            failures.append(f"expected a line starting {want!r}, got {got!r}")
    if "/variables/1/min" not in run.stdout:
        failures.append("the refused campaign's message does not name /variables/1/min")
    for failure in failures:
        print(failure)
    print(run.stdout, run.stderr, sep="\n")
    print(f"{len(expected) - len(failures)} passed, {len(failures)} failed" if not failures else "FAILED")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
