#!/usr/bin/env python3
"""Fails when a test suite has fewer tests than its floor in tests/test_floors.txt.

A suite is one test executable (the tests gtest_discover_tests registers from it), or, for a test
added with add_test, its LABELS property (e.g. gui_window_smoke). The tests are those ctest would
run: `ctest --show-only=json-v1` in the build folder, so a suite that was not built, whose
discovery broke, or that lost test cases is caught even when every remaining test passes.

usage:
  check_test_floors.py --floors tests/test_floors.txt --build-dir build
  check_test_floors.py --floors FILE --listing ctest.json [--gui-built ON|OFF]   (the self-test)
  check_test_floors.py --build-dir build --suggest    (counts, as lines for the floors file)

Floors file: one suite a line, `NAME FLOOR [gui]`, `#` starts a comment. `gui` marks a suite that
exists only when gui/ was built (MAPSTATION_GUI_BUILT in CMakeCache.txt); when it was not (a
machine without the GUI packages, and MAPSTATION_REQUIRE_GUI off), those floors are not checked.
Every suite in the listing must have a floor, so a new suite is protected from its first commit.
Exit 0 when every floor holds, 1 otherwise (each failure named on stderr), 2 on bad usage or input.
"""
import argparse
import json
import os
import subprocess
import sys

# A floor sits this far below the count it was set from: removing one or two tests in a cleanup
# needs no floor change, a suite shrinking by more does (in the same commit, saying why).
SLACK = 2
# A floor this far below the count is reported (not failed) so that floors follow a growing suite.
STALE = 10


class InputError(Exception):
    pass


def read_floors(path):
    floors = {}
    try:
        lines = open(path, encoding="utf-8").read().splitlines()
    except OSError as error:
        raise InputError(f"{path}: cannot read the floors file: {error.strerror}")
    for number, line in enumerate(lines, 1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if len(words) not in (2, 3) or not words[1].isdigit() or (len(words) == 3 and words[2] != "gui"):
            raise InputError(f"{path}:{number}: expected `SUITE FLOOR [gui]`, got: {line.strip()}")
        if words[0] in floors:
            raise InputError(f"{path}:{number}: suite {words[0]} listed twice")
        floors[words[0]] = (int(words[1]), len(words) == 3)
    return floors


def suite_of(test):
    for prop in test.get("properties", []):
        if prop.get("name") == "LABELS" and prop.get("value"):
            return prop["value"][0]
    command = test.get("command")
    if not command:
        # A test whose executable is gone (a stale gtest listing): its name is not a suite's.
        raise InputError(f"test {test['name']}: no command: its executable is missing (not built?)")
    return os.path.basename(command[0])


def is_disabled(test):
    return any(p.get("name") == "DISABLED" and p.get("value") for p in test.get("properties", []))


def count_tests(listing):
    """Tests per suite. gtest_discover_tests stands in a test named <target>_NOT_BUILT for an
    executable that does not exist yet: such a suite counts 0 tests."""
    counts = {}
    for test in listing.get("tests", []):
        if is_disabled(test):
            continue
        if test["name"].endswith("_NOT_BUILT") and not test.get("command"):
            counts.setdefault(test["name"][: -len("_NOT_BUILT")], 0)
            continue
        suite = suite_of(test)
        counts[suite] = counts.get(suite, 0) + 1
    return counts


def ctest_listing(build_dir):
    try:
        run = subprocess.run(["ctest", "--show-only=json-v1"], cwd=build_dir, capture_output=True, text=True)
    except OSError as error:
        raise InputError(f"cannot run ctest in {build_dir}: {error.strerror}")
    if run.returncode != 0:
        raise InputError(f"ctest --show-only=json-v1 failed in {build_dir}: {run.stderr.strip()}")
    return json.loads(run.stdout)


def cache_value(build_dir, name):
    path = os.path.join(build_dir, "CMakeCache.txt")
    try:
        for line in open(path, encoding="utf-8"):
            if line.startswith(name + ":"):
                return line.split("=", 1)[1].strip()
    except OSError as error:
        raise InputError(f"{path}: cannot read the CMake cache: {error.strerror}")
    return None


def check(floors, counts, gui_built, floors_path):
    """Returns (failures, notes), one line each."""
    failures, notes = [], []
    for suite, (floor, needs_gui) in sorted(floors.items()):
        count = counts.get(suite, 0)
        if needs_gui and not gui_built:
            notes.append(f"{suite}: not checked, gui/ was not built (MAPSTATION_REQUIRE_GUI=1 makes that an error)")
            continue
        if count == 0 and suite in counts:
            failures.append(f"{suite}: not built, ctest has only its placeholder {suite}_NOT_BUILT "
                            f"(floor {floor} in {floors_path}): build every target before the check")
        elif count == 0:
            failures.append(f"{suite}: missing, ctest has no test of it (floor {floor} in {floors_path}): "
                            "the suite was not built, its test discovery failed, or it was removed "
                            "without removing its floor")
        elif count < floor:
            failures.append(f"{suite}: {count} tests, below its floor of {floor} ({floors_path}): restore the "
                            "lost tests, or lower the floor in the commit that removes them and say why")
        elif count - floor > STALE:
            notes.append(f"{suite}: {count} tests, floor {floor}: raise the floor to {count - SLACK}")
    for suite in sorted(s for s in set(counts) - set(floors) if counts[s] > 0):
        failures.append(f"{suite}: {counts[suite]} tests and no floor: add `{suite} {max(1, counts[suite] - SLACK)}` "
                        f"to {floors_path}")
    return failures, notes


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--floors")
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--build-dir")
    source.add_argument("--listing", help="a saved `ctest --show-only=json-v1` output")
    parser.add_argument("--gui-built", choices=["ON", "OFF"], help="with --listing (default ON)")
    parser.add_argument("--suggest", action="store_true", help="print the counts as floors file lines")
    args = parser.parse_args(argv)
    try:
        if args.listing:
            try:
                listing = json.load(open(args.listing, encoding="utf-8"))
            except (OSError, ValueError) as error:
                raise InputError(f"{args.listing}: not a ctest json-v1 listing: {error}")
            gui_built = (args.gui_built or "ON") == "ON"
        else:
            listing = ctest_listing(args.build_dir)
            gui_built = cache_value(args.build_dir, "MAPSTATION_GUI_BUILT") == "ON"
        counts = count_tests(listing)
        if args.suggest:
            for suite, count in sorted(counts.items()):
                if count == 0:
                    print(f"# {suite}: not built")
                    continue
                print(f"{suite} {max(1, count - SLACK)}{' gui' if suite.startswith('gui_') else ''}")
            return 0
        if not args.floors:
            parser.error("--floors is needed (unless --suggest)")
        floors = read_floors(args.floors)
    except InputError as error:
        print(f"check_test_floors: {error}", file=sys.stderr)
        return 2
    failures, notes = check(floors, counts, gui_built, args.floors)
    for note in notes:
        print(f"test floors: note: {note}")
    for failure in failures:
        print(f"test floors: FAIL: {failure}", file=sys.stderr)
    total = sum(counts.values())
    if failures:
        print(f"test floors: {len(failures)} suite(s) failed their floor ({total} tests in {len(counts)} suites)",
              file=sys.stderr)
        return 1
    print(f"test floors: ok, {total} tests in {len(counts)} suites, every suite at or above its floor")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
