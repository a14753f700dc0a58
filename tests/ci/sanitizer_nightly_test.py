#!/usr/bin/env python3
"""Self-test of sanitizer_nightly.py: the regular expression it prints excludes exactly the listed
tests, and a listed test the build does not have (renamed, removed, a typo) fails the run."""
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sanitizer_nightly.py")
LISTING = {"tests": [{"name": n} for n in ["A.Long", "A.Short", "B.LongToo", "B.LongTooAndMore", "gui_window_smoke"]]}


def run(list_text):
    with tempfile.TemporaryDirectory() as d:
        lst = os.path.join(d, "list.txt")
        js = os.path.join(d, "listing.json")
        open(lst, "w").write(list_text)
        json.dump(LISTING, open(js, "w"))
        return subprocess.run([sys.executable, SCRIPT, "--list", lst, "--listing", js], capture_output=True, text=True)


class SanitizerNightly(unittest.TestCase):
    def test_the_expression_excludes_exactly_the_listed_tests(self):
        out = run("# comment\nA.Long\nB.LongToo  # why\n")
        self.assertEqual(out.returncode, 0, out.stderr)
        regex = re.compile(out.stdout.strip())
        excluded = [t["name"] for t in LISTING["tests"] if regex.search(t["name"])]
        self.assertEqual(excluded, ["A.Long", "B.LongToo"])  # not B.LongTooAndMore, not A.Short

    def test_a_test_the_build_lacks_fails_naming_it(self):
        out = run("A.Long\nA.Renamed\n")
        self.assertEqual(out.returncode, 1)
        self.assertIn("A.Renamed", out.stderr)

    def test_a_malformed_line_is_bad_input(self):
        out = run("A.Long B.LongToo\n")
        self.assertEqual(out.returncode, 2)
        self.assertIn(":1:", out.stderr)

    def test_an_empty_list_excludes_nothing(self):
        out = run("# nothing yet\n")
        self.assertEqual(out.returncode, 0)
        regex = re.compile(out.stdout.strip())
        self.assertFalse(any(regex.search(t["name"]) for t in LISTING["tests"]))


if __name__ == "__main__":
    unittest.main()
