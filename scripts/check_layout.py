#!/usr/bin/env python3
"""The code's layout limits, as a test: no function in src/core or src/ros over 60 lines
(clang-tidy's readability-function-size on the build's compile_commands.json), no file in
src/ros over 500 lines, and nothing in src/ros that includes a header of src/tools.

    check_layout.py BUILD_DIR [--xml FILE]

Prints one line per breach; writes a JUnit XML file (one case per check) with --xml; exit 1
when anything breaches a limit or clang-tidy cannot read a file.
"""
import argparse
import concurrent.futures
import json
import os
import re
import subprocess
import sys
from xml.sax.saxutils import escape, quoteattr

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MAX_FUNCTION_LINES = 60
MAX_ROS_FILE_LINES = 500
TIDY_CONFIG = ("{Checks: '-*,readability-function-size', CheckOptions: "
               "[{key: readability-function-size.LineThreshold, value: %d}]}" % MAX_FUNCTION_LINES)


def sources(folder):
    path = os.path.join(HERE, folder)
    return sorted(os.path.join(path, f) for f in os.listdir(path) if f.endswith(".cpp"))


def long_functions(build_dir, path):
    """clang-tidy's findings for one file: a list of messages ('' when none)."""
    run = subprocess.run(["clang-tidy", "-p", build_dir, "--quiet", "--config=" + TIDY_CONFIG,
                          "--header-filter=" + re.escape(HERE) + "/src/(core|ros)/", path],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True)
    found = [l for l in run.stdout.splitlines() if "readability-function-size" in l]
    if run.returncode != 0 and not found:
        return ["clang-tidy failed on %s:\n%s" % (path, run.stdout[-2000:])]
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build_dir")
    ap.add_argument("--xml")
    args = ap.parse_args()
    build_dir = os.path.abspath(args.build_dir)
    with open(os.path.join(build_dir, "compile_commands.json")) as f:
        compiled = {os.path.realpath(e["file"]) for e in json.load(f)}
    cases = []  # (name, failure text or "")

    files = [p for p in sources("src/core") + sources("src/ros") if os.path.realpath(p) in compiled]
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        for path, found in zip(files, pool.map(lambda p: long_functions(build_dir, p), files)):
            cases.append(("functions<=%d:%s" % (MAX_FUNCTION_LINES, os.path.relpath(path, HERE)),
                          "\n".join(found)))

    tools_headers = {f for f in os.listdir(os.path.join(HERE, "src/tools")) if f.endswith(".hpp")}
    ros = os.path.join(HERE, "src/ros")
    for name in sorted(os.listdir(ros)):
        path = os.path.join(ros, name)
        text = open(path, encoding="utf-8").read()
        lines = text.count("\n")
        cases.append(("lines<=%d:src/ros/%s" % (MAX_ROS_FILE_LINES, name),
                      "" if lines <= MAX_ROS_FILE_LINES else "%d lines" % lines))
        includes = re.findall(r'#include\s+"([^"]+)"', text)
        bad = [i for i in includes if "tools/" in i or os.path.basename(i) in tools_headers]
        cases.append(("no-tools-include:src/ros/%s" % name,
                      "" if not bad else "includes " + ", ".join(bad)))

    failed = [c for c in cases if c[1]]
    for name, text in failed:
        print("FAILED %s: %s" % (name, text))
    print("check_layout: %d checks, %d failed" % (len(cases), len(failed)))
    if args.xml:
        os.makedirs(os.path.dirname(os.path.abspath(args.xml)), exist_ok=True)
        with open(args.xml, "w") as f:
            f.write('<testsuite name="layout" tests="%d" failures="%d">\n' % (len(cases), len(failed)))
            for name, text in cases:
                f.write('  <testcase classname="layout" name=%s>' % quoteattr(name))
                if text:
                    f.write('<failure message="limit breached">%s</failure>' % escape(text))
                f.write("</testcase>\n")
            f.write("</testsuite>\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
