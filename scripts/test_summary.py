#!/usr/bin/env python3
"""Counts the test cases of every JUnit result file under a catkin build space.

catkin_test_results adds the <testsuites> totals of new gtest versions to those of their
<testsuite> children and so reports twice the real number; this counts <testcase> elements.
A rostest writes a wrapper file (rostest-*.xml) with one case for the whole launch next to the
test node's own results (rosunit-*.xml / gtest-*.xml): the wrapper's case is counted only when it
failed (e.g. the launch itself broke), so every test case is counted once.
Prints one line per failing case, followed by the first lines of its failure message (CI shows
only the end of its log, so the reason must be next to the summary), and a final summary; exits 1
when anything failed or no result exists.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET

MESSAGE_LINES = 25  # of each failure's text; the assertion and the tail of the tool output


def reason(element):
    """The failure's message and text, shortened to its first and last lines."""
    text = "\n".join(t for t in (element.get("message", ""), element.text or "") if t.strip())
    lines = [l for l in text.splitlines() if l.strip()]
    if len(lines) > MESSAGE_LINES:
        lines = lines[:5] + ["..."] + lines[-(MESSAGE_LINES - 6):]
    return "".join("        " + l + "\n" for l in lines)


def main(build_dir):
    files = sorted(pathlib.Path(build_dir).glob("*/test_results/**/*.xml"))
    total = failures = errors = skipped = 0
    broken = []
    for f in files:
        try:
            root = ET.parse(f).getroot()
        except ET.ParseError as e:
            broken.append(f"{f}: unreadable result file ({e})")
            continue
        if root.tag not in ("testsuite", "testsuites"):
            continue
        wrapper = f.name.startswith("rostest-")
        for case in root.iter("testcase"):
            failed = case.find("failure") is not None or case.find("error") is not None
            if wrapper and not failed:
                continue
            total += 1
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            if case.find("failure") is not None:
                failures += 1
                print(f"FAILED  {name}  ({f.name})")
                print(reason(case.find("failure")), end="")
            elif case.find("error") is not None:
                errors += 1
                print(f"ERROR   {name}  ({f.name})")
                print(reason(case.find("error")), end="")
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
        # A rostest whose launch failed reports a suite-level error without test cases.
        if root.tag == "testsuite" and root.find("testcase") is None and int(root.get("errors", "0")) > 0:
            errors += 1
            print(f"ERROR   {f.name}: test suite did not run")
    for b in broken:
        print(b)
    ok = total > 0 and failures == 0 and errors == 0 and not broken
    print(f"{len(files)} result files, {total} tests, {failures} failures, {errors} errors, "
          f"{skipped} skipped")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
