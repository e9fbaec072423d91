"""Print `N passed, N failed` for the JUnit XML files under a directory.

Exit status 0 only when at least one test ran and none failed or errored. A result file
that cannot be read counts as a failure, so a crashed test run cannot pass silently.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def count(path):
    """Return (passed, failed, skipped, failed_names) for one JUnit XML file."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        return 0, 1, 0, [f"{path}: unreadable result file ({exc})"]
    passed = failed = skipped = 0
    names = []
    for case in root.iter("testcase"):
        bad = case.find("failure") is not None or case.find("error") is not None
        if bad:
            failed += 1
            names.append(f"{case.get('classname', '')}.{case.get('name', '')}")
        elif case.find("skipped") is not None:
            skipped += 1
        else:
            passed += 1
    # rostest writes suite-level errors without a testcase when a node dies.
    for suite in [root] + list(root.iter("testsuite")):
        if not list(suite.iter("testcase")) and int(suite.get("errors", 0) or 0):
            failed += int(suite.get("errors"))
            names.append(f"{path.name}: {suite.get('errors')} suite error(s)")
    return passed, failed, skipped, names


def main(argv):
    top = Path(argv[1] if len(argv) > 1 else "build/test_results")
    passed = failed = skipped = 0
    bad = []
    for path in sorted(top.rglob("*.xml")):
        p, f, s, names = count(path)
        passed, failed, skipped = passed + p, failed + f, skipped + s
        bad += [f"{path.relative_to(top)}: {n}" for n in names]
    for line in bad:
        print(f"FAILED {line}")
    extra = f" ({skipped} skipped)" if skipped else ""
    print(f"{passed} passed, {failed} failed{extra}")
    if passed + failed == 0:
        print("no test ran", file=sys.stderr)
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
