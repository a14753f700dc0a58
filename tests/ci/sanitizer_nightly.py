#!/usr/bin/env python3
"""Prints the ctest -E regular expression for the tests of tests/ci/sanitizer_nightly.txt, after
checking that each listed test exists in the build folder's ctest listing (a renamed or deleted test
would otherwise drop silently out of the list and, worse, a typo would exclude nothing).

usage: sanitizer_nightly.py --list tests/ci/sanitizer_nightly.txt --build-dir build-asan
       sanitizer_nightly.py --list FILE --listing ctest.json     (the self-test)
Exit 0 and the expression on stdout; 1 (each missing test named on stderr) or 2 on bad input.
"""
import argparse
import json
import re
import subprocess
import sys


def read_list(path):
    names = []
    try:
        lines = open(path, encoding="utf-8").read().splitlines()
    except OSError as error:
        print(f"sanitizer_nightly: {path}: cannot read: {error.strerror}", file=sys.stderr)
        sys.exit(2)
    for number, line in enumerate(lines, 1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if len(words) != 1 or not re.fullmatch(r"[A-Za-z0-9_]+\.[A-Za-z0-9_/]+", words[0]):
            print(f"sanitizer_nightly: {path}:{number}: expected one Suite.Test name, got: {line.strip()}",
                  file=sys.stderr)
            sys.exit(2)
        names.append(words[0])
    return names


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--list", required=True)
    ap.add_argument("--build-dir")
    ap.add_argument("--listing")
    args = ap.parse_args()
    if args.listing:
        listing = json.load(open(args.listing, encoding="utf-8"))
    elif args.build_dir:
        out = subprocess.run(["ctest", "--show-only=json-v1"], cwd=args.build_dir, capture_output=True, text=True)
        if out.returncode != 0:
            print(f"sanitizer_nightly: ctest --show-only failed in {args.build_dir}: {out.stderr.strip()}",
                  file=sys.stderr)
            return 2
        listing = json.loads(out.stdout)
    else:
        ap.error("--build-dir or --listing is required")
    known = {t["name"] for t in listing.get("tests", [])}
    names = read_list(args.list)
    missing = [n for n in names if n not in known]
    for n in missing:
        print(f"sanitizer_nightly: {args.list}: no test {n} in the build (renamed or removed? update the list)",
              file=sys.stderr)
    if missing:
        return 1
    if not names:
        print("^$")  # matches no test name
        return 0
    print("^(" + "|".join(re.escape(n) for n in names) + ")$")
    return 0


if __name__ == "__main__":
    sys.exit(main())
