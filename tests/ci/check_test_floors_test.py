#!/usr/bin/env python3
"""Self-test of check_test_floors.py: it is fed ctest listings (json-v1, as `ctest
--show-only=json-v1` writes them) with a suite shrunk, missing, new or disabled, and must fail
exactly then, naming the suite, its count and its floor."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

CHECK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "check_test_floors.py")


def gtest(exe, name, disabled=False):
    test = {"name": name, "command": [f"/build/tests/x/{exe}", f"--gtest_filter={name}"],
            "properties": [{"name": "TIMEOUT", "value": 300.0}]}
    if disabled:
        test["properties"].append({"name": "DISABLED", "value": True})
    return test


def labelled(label, script):
    return {"name": label, "command": [script, "arg"], "properties": [{"name": "LABELS", "value": [label]}]}


def listing(suites, extra=()):
    tests = [gtest(exe, f"{exe}.Case{i}") for exe, n in suites.items() for i in range(n)]
    return {"kind": "ctestInfo", "version": {"major": 1, "minor": 0}, "tests": tests + list(extra)}


FLOORS = """# suite floor [gui]
geometry_tests 8
io_tests 3   # a comment
gui_render_tests 2 gui
gui_window_smoke 1 gui
"""
FULL = {"geometry_tests": 10, "io_tests": 5, "gui_render_tests": 4}


class CheckTestFloors(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory(prefix="mapstation_floor_check_")
        self.floors = os.path.join(self.dir.name, "floors.txt")
        self.write(self.floors, FLOORS)

    def tearDown(self):
        self.dir.cleanup()

    def write(self, path, text):
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)

    def run_check(self, content, *extra, floors=None):
        path = os.path.join(self.dir.name, "listing.json")
        self.write(path, json.dumps(content))
        run = subprocess.run([sys.executable, CHECK, "--floors", floors or self.floors, "--listing", path, *extra],
                             capture_output=True, text=True)
        return run.returncode, run.stdout + run.stderr

    def test_every_suite_at_its_floor_passes(self):
        code, out = self.run_check(listing(FULL, [labelled("gui_window_smoke", "window_smoke_test.sh")]))
        self.assertEqual(code, 0, out)
        self.assertIn("20 tests in 4 suites", out)

    def test_a_suite_that_shrank_below_its_floor_fails_naming_count_and_floor(self):
        shrunk = dict(FULL, geometry_tests=7)
        code, out = self.run_check(listing(shrunk, [labelled("gui_window_smoke", "w.sh")]))
        self.assertEqual(code, 1, out)
        self.assertIn("geometry_tests: 7 tests, below its floor of 8", out)
        self.assertNotIn("io_tests", out)

    def test_shrinking_within_the_slack_passes(self):
        code, out = self.run_check(listing(dict(FULL, geometry_tests=8), [labelled("gui_window_smoke", "w.sh")]))
        self.assertEqual(code, 0, out)

    def test_a_missing_suite_fails(self):
        gone = {k: v for k, v in FULL.items() if k != "io_tests"}
        code, out = self.run_check(listing(gone, [labelled("gui_window_smoke", "w.sh")]))
        self.assertEqual(code, 1, out)
        self.assertIn("io_tests: missing, ctest has no test of it (floor 3", out)

    def test_an_executable_not_built_counts_zero_tests(self):
        placeholder = {"name": "io_tests_NOT_BUILT", "properties": [{"name": "WORKING_DIRECTORY", "value": "/b"}]}
        gone = {k: v for k, v in FULL.items() if k != "io_tests"}
        code, out = self.run_check(listing(gone, [placeholder, labelled("gui_window_smoke", "w.sh")]))
        self.assertEqual(code, 1, out)
        self.assertIn("io_tests: not built, ctest has only its placeholder io_tests_NOT_BUILT", out)

    def test_a_missing_labelled_test_fails(self):
        code, out = self.run_check(listing(FULL))
        self.assertEqual(code, 1, out)
        self.assertIn("gui_window_smoke: missing", out)

    def test_disabled_tests_do_not_count(self):
        extra = [labelled("gui_window_smoke", "w.sh")] + [gtest("io_tests", f"io.D{i}", disabled=True) for i in range(5)]
        code, out = self.run_check(listing(dict(FULL, io_tests=2), extra))
        self.assertEqual(code, 1, out)
        self.assertIn("io_tests: 2 tests, below its floor of 3", out)

    def test_a_suite_without_a_floor_fails_with_the_line_to_add(self):
        code, out = self.run_check(listing(dict(FULL, new_tests=6), [labelled("gui_window_smoke", "w.sh")]))
        self.assertEqual(code, 1, out)
        self.assertIn("new_tests: 6 tests and no floor: add `new_tests 4`", out)

    def test_gui_floors_are_not_checked_when_the_gui_was_not_built(self):
        no_gui = {k: v for k, v in FULL.items() if not k.startswith("gui_")}
        code, out = self.run_check(listing(no_gui), "--gui-built", "OFF")
        self.assertEqual(code, 0, out)
        self.assertIn("gui_render_tests: not checked, gui/ was not built", out)
        code, out = self.run_check(listing(no_gui), "--gui-built", "ON")
        self.assertEqual(code, 1, out)
        self.assertIn("gui_render_tests: missing", out)

    def test_an_empty_listing_fails_on_every_suite(self):
        code, out = self.run_check(listing({}))
        self.assertEqual(code, 1, out)
        self.assertIn("4 suite(s) failed", out)

    def test_a_bad_floors_file_is_an_input_error_naming_the_line(self):
        bad = os.path.join(self.dir.name, "bad.txt")
        self.write(bad, "geometry_tests 8\nio_tests many\n")
        code, out = self.run_check(listing(FULL), floors=bad)
        self.assertEqual(code, 2, out)
        self.assertIn("bad.txt:2: expected `SUITE FLOOR [gui]`", out)

    def test_a_listing_that_is_not_json_is_an_input_error(self):
        path = os.path.join(self.dir.name, "listing.json")
        self.write(path, "No tests were found")
        run = subprocess.run([sys.executable, CHECK, "--floors", self.floors, "--listing", path],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 2, run.stderr)
        self.assertIn("not a ctest json-v1 listing", run.stderr)


if __name__ == "__main__":
    unittest.main()
