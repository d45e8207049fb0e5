#!/usr/bin/env python3
"""Sums the JUnit XML files under a folder (gtest and rostest results) and prints the failures,
then a last line 'N passed, N failed'. Exit status 1 when anything failed or nothing ran."""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def main() -> int:
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "build/test_results")
    passed = failed = skipped = 0
    for path in sorted(root.rglob("*.xml")):
        try:
            tree = ET.parse(path)
        except ET.ParseError as exc:
            print(f"{path}: unreadable result file ({exc})")
            failed += 1
            continue
        # rostest writes rostest-X.xml (one wrapper case: did the test run?) beside the per-method
        # rosunit-X.xml: count the wrapper only when it fails, so no test is counted twice.
        wrapper = path.name.startswith("rostest-")
        for case in tree.iter("testcase"):
            name = f"{case.get('classname', '')}.{case.get('name', '')}"
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                print(f"FAILED {name} ({path.name})")
            elif wrapper:
                continue
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
            else:
                passed += 1
    line = f"{passed} passed, {failed} failed"
    if skipped:
        line += f", {skipped} skipped"
    print(line)
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
