#!/usr/bin/env python3
"""Validate the reports of `mgdriver compare`: the JSON against docs/compare/report.schema.json and the
JUnit XML against the structure CI systems read, and the two against each other.

    check_reports.py REPORT.xml REPORT.json [--exit N] [--scenes a,b,...] [--status pass|fail|error]

--exit: the exit code the JSON must record; --scenes: the suite names expected, in order; --status: the
status every file must have.  Prints "reports: OK (...)" or the problems, and exits 1 on any.
"""
import argparse
import json
import os
import re
import sys
import xml.etree.ElementTree as ET

SCHEMA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "compare", "report.schema.json")
TIMESTAMP = re.compile(r"^\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z$")
TYPES = {"string": str, "boolean": bool, "object": dict, "array": list, "null": type(None)}


def type_ok(value, name):
    if name == "integer":
        return isinstance(value, int) and not isinstance(value, bool)
    if name == "number":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    return isinstance(value, TYPES[name])


def validate(value, schema, where, problems):
    """The subset of JSON Schema the report schema uses: type, enum, required, properties,
    additionalProperties false, items, minimum, minLength, pattern."""
    if "enum" in schema and value not in schema["enum"]:
        problems.append(f"{where}: {value!r} is not one of {schema['enum']}")
        return
    if "type" in schema:
        names = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(type_ok(value, n) for n in names):
            problems.append(f"{where}: {value!r} is not of type {names}")
            return
    if value is None:
        return
    if isinstance(value, dict):
        for r in schema.get("required", []):
            if r not in value:
                problems.append(f"{where}: missing '{r}'")
        props = schema.get("properties", {})
        for k, v in value.items():
            if k in props:
                validate(v, props[k], f"{where}.{k}", problems)
            elif schema.get("additionalProperties", True) is False:
                problems.append(f"{where}: unexpected '{k}'")
    if isinstance(value, list) and "items" in schema:
        for i, v in enumerate(value):
            validate(v, schema["items"], f"{where}[{i}]", problems)
    if isinstance(value, (int, float)) and not isinstance(value, bool) and "minimum" in schema:
        if value < schema["minimum"]:
            problems.append(f"{where}: {value} < {schema['minimum']}")
    if isinstance(value, str):
        if len(value) < schema.get("minLength", 0):
            problems.append(f"{where}: shorter than {schema['minLength']}")
        if "pattern" in schema and not re.search(schema["pattern"], value):
            problems.append(f"{where}: {value!r} does not match {schema['pattern']}")


def check_junit(path, problems):
    """[(suite name, tests, failures, errors)] after checking the structure."""
    root = ET.parse(path).getroot()
    if root.tag != "testsuites":
        problems.append(f"{path}: root is <{root.tag}>, expected <testsuites>")
        return []
    suites = []
    totals = [0, 0, 0]
    for s in root.findall("testsuite"):
        name = s.get("name", "")
        for a in ("name", "tests", "failures", "errors", "skipped", "time", "timestamp"):
            if s.get(a) is None:
                problems.append(f"suite {name!r}: no {a} attribute")
        if not TIMESTAMP.match(s.get("timestamp", "")):
            problems.append(f"suite {name!r}: timestamp {s.get('timestamp')!r} is not ISO 8601 UTC")
        if float(s.get("time", "-1")) < 0:
            problems.append(f"suite {name!r}: bad time {s.get('time')!r}")
        props = {p.get("name"): p.get("value") for p in s.findall("properties/property")}
        for p in ("run", "reference"):
            if p not in props:
                problems.append(f"suite {name!r}: no property {p}")
        cases = s.findall("testcase")
        nf = ne = 0
        for c in cases:
            if c.get("classname") != "mgdriver.compare." + name:
                problems.append(f"suite {name!r}: testcase {c.get('name')!r} has classname {c.get('classname')!r}")
            if not c.get("name") or c.get("time") is None or float(c.get("time")) < 0:
                problems.append(f"suite {name!r}: testcase without name or time")
            for tag in ("failure", "error"):
                for el in c.findall(tag):
                    if not el.get("message") or not el.get("type"):
                        problems.append(f"suite {name!r}, {c.get('name')!r}: <{tag}> without message or type")
            nf += len(c.findall("failure"))
            ne += len(c.findall("error"))
        counts = (int(s.get("tests", -1)), int(s.get("failures", -1)), int(s.get("errors", -1)))
        if counts != (len(cases), nf, ne):
            problems.append(f"suite {name!r}: tests/failures/errors {counts} but holds {(len(cases), nf, ne)}")
        suites.append((name, len(cases), nf, ne))
        for i, v in enumerate((len(cases), nf, ne)):
            totals[i] += v
    names = [s[0] for s in suites]
    if len(set(names)) != len(names):
        problems.append("suite names repeat")
    root_counts = [int(root.get(a, -1)) for a in ("tests", "failures", "errors")]
    if root_counts != totals:
        problems.append(f"<testsuites> counts {root_counts}, the suites sum to {totals}")
    return suites


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("junit")
    ap.add_argument("json")
    ap.add_argument("--exit", type=int)
    ap.add_argument("--scenes")
    ap.add_argument("--status")
    args = ap.parse_args()
    problems = []
    suites = check_junit(args.junit, problems)
    with open(args.json) as f:
        report = json.load(f)
    with open(SCHEMA) as f:
        validate(report, json.load(f), "json", problems)
    files = report.get("files", [])
    if [f.get("scene") for f in files] != [s[0] for s in suites]:
        problems.append("the JSON's files and the JUnit's suites differ")
    for f, s in zip(files, suites):
        failed_cols = sum(c["status"] == "fail" for c in f.get("columns", []))
        junit_fail = s[2] > 0 or s[3] > 0
        if (f["status"] != "pass") != junit_fail:
            problems.append(f"{f['scene']}: JSON status {f['status']}, JUnit failures {s[2]} errors {s[3]}")
        if f.get("columns") is not None and failed_cols > s[2]:
            problems.append(f"{f['scene']}: {failed_cols} failing columns in the JSON, {s[2]} JUnit failures")
    summary = report.get("summary", {})
    if summary.get("files") != len(files) or summary.get("passed", 0) + summary.get("failed", 0) + summary.get(
            "errors", 0) != len(files):
        problems.append(f"summary {summary} does not add up to {len(files)} files")
    if args.exit is not None and report.get("exit_code") != args.exit:
        problems.append(f"exit_code {report.get('exit_code')}, expected {args.exit}")
    if args.scenes is not None and [f.get("scene") for f in files] != args.scenes.split(","):
        problems.append(f"scenes {[f.get('scene') for f in files]}, expected {args.scenes.split(',')}")
    if args.status is not None:
        for f in files:
            if f.get("status") != args.status:
                problems.append(f"{f.get('scene')}: status {f.get('status')}, expected {args.status}")
    for p in problems:
        print("reports: " + p)
    if problems:
        return 1
    print(f"reports: OK ({len(suites)} suites, {sum(s[1] for s in suites)} testcases, "
          f"{sum(s[2] for s in suites)} failures, {sum(s[3] for s in suites)} errors)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
