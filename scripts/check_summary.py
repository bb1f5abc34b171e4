#!/usr/bin/env python3
"""Checks a prunebench summary.json: schema, files beside it, metric bounds.

  check_summary.py SUMMARY.json [--min name=value ...] [--max name=value ...]
Exit 0 when every bound holds, 1 otherwise (each failure printed).
"""
import argparse
import json
import os
import sys


def bound(text):
    name, _, value = text.partition("=")
    return name, float(value)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("summary")
    ap.add_argument("--min", type=bound, action="append", default=[])
    ap.add_argument("--max", type=bound, action="append", default=[])
    args = ap.parse_args()
    with open(args.summary) as f:
        s = json.load(f)
    failures = []
    if s.get("schema") != "prunebench.summary/1":
        failures.append("schema is %r" % s.get("schema"))
    folder = os.path.dirname(args.summary)
    for name in ("config.resolved.yaml", "episodes.csv", "report.md", "timings.csv"):
        if not os.path.isfile(os.path.join(folder, name)):
            failures.append("missing %s" % name)
    m = s.get("metrics", {})
    for name, lo in args.min:
        v = m.get(name)
        if v is None or v < lo:
            failures.append("%s = %s, expected >= %g" % (name, v, lo))
    for name, hi in args.max:
        v = m.get(name)
        if v is None or v > hi:
            failures.append("%s = %s, expected <= %g" % (name, v, hi))
    for f in failures:
        print("check_summary: " + f)
    if failures:
        return 1
    print("check_summary: %s ok (%d episodes)" % (args.summary, s.get("episodes", 0)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
