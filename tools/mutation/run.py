#!/usr/bin/env python3
"""Mutation testing of the mgd library (issue 12 item 5).

Applies the curated mutants of tools/mutation/mutants.json to the source tree one at a time, rebuilds
the test targets incrementally in an existing build directory, runs the fast suite, and reports which
mutants the suite kills.  Every mutated file is restored in a try/finally (also on SIGINT/SIGTERM/SIGHUP)
and checked with `git diff --quiet`; a SIGKILL leaves a marker in the build directory from which the
next run restores the file first.  After the last mutant the unmutated tree is rebuilt, so the build
directory is left as it was.

  run.py --all                       every mutant (the equivalent ones too: they must survive)
  run.py --subset 3 --seed 42        3 non-equivalent mutants drawn with seed 42 (CI: seed = day of year)
  run.py --ids jc-ep0-dropped,...    the named ones

Outcomes: killed (a test failed or the suite timed out), survived, invalid (the mutant does not build).
Exit status 1 if a non-equivalent mutant survives, a mutant is invalid, or an "equivalent" one is
killed (its reason is then wrong); 0 otherwise.  Python 3 standard library only.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import random
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
DEFAULT_TREE = HERE.parent.parent
TARGETS = ["mgdriver", "mgd_tests"]
# ctest selection: everything but the slow labels; mgref_reproduces runs the independent Python solver
# only (no library code), so it cannot see a mutant; the python label's module is not among TARGETS (it
# would test the unmutated library against the mutated CLI).
DEFAULT_CTEST = ["-LE", "bench|stress|physics_fuzz|python", "-E", "mgref_reproduces"]
MARKER = "mutation-active.json"


class Interrupted(Exception):
    pass


def on_signal(signum, _frame):
    raise Interrupted(f"signal {signum}")


def load(list_path: Path) -> list[dict]:
    data = json.loads(list_path.read_text())
    mutants = data["mutants"]
    seen = set()
    for m in mutants:
        for key in ("id", "file", "original", "replacement", "description"):
            if not isinstance(m.get(key), str) or not m[key]:
                raise SystemExit(f"mutant {m.get('id', '?')}: missing '{key}'")
        if m["id"] in seen:
            raise SystemExit(f"duplicate mutant id {m['id']}")
        seen.add(m["id"])
    return mutants


def git_clean(tree: Path, rel: str) -> bool:
    return subprocess.run(["git", "-C", str(tree), "diff", "--quiet", "--", rel]).returncode == 0


def restore_from_marker(tree: Path, build: Path) -> None:
    """A previous run was killed while a file was mutated: put the original text back."""
    marker = build / MARKER
    if not marker.exists():
        return
    info = json.loads(marker.read_text())
    path = tree / info["file"]
    path.write_bytes(bytes.fromhex(info["content_hex"]))
    print(f"mutation: restored {info['file']} left mutated by an interrupted run ({info['id']})", flush=True)
    marker.unlink()


def run_group(cmd: list[str], timeout: float, cwd: Path | None = None) -> tuple[int, str]:
    """Run cmd in its own process group; on a timeout or an interruption the whole group is killed."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        return proc.returncode, out
    except BaseException:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.communicate()
        raise


def build_targets(build: Path, jobs: int, timeout: float) -> tuple[bool, str]:
    cmd = ["cmake", "--build", str(build), "-j", str(jobs), "--target", *TARGETS]
    try:
        rc, out = run_group(cmd, timeout)
    except subprocess.TimeoutExpired:
        return False, "build timed out"
    return rc == 0, out[-4000:]


FAILED_LINE = re.compile(r"Test\s+#\d+:\s+(\S+)\s+\.*\s*\**\s*(Failed|Timeout|Exception|Subprocess aborted|Child aborted|Not Run)")
LIST_LINE = re.compile(r"^\s*\d+\s+-\s+(\S+)\s+\((Failed|Timeout|SEGFAULT|Subprocess aborted|Child aborted|Not Run|Exception)")


def run_tests(build: Path, ctest_args: list[str], jobs: int, timeout: float, per_test_timeout: float) -> tuple[str, list[str], float]:
    cmd = ["ctest", "-j", str(jobs), "--stop-on-failure", "--timeout", str(per_test_timeout), *ctest_args]
    t0 = time.monotonic()
    try:
        rc, out = run_group(cmd, timeout, cwd=build)
    except subprocess.TimeoutExpired:
        return "killed", ["(suite timeout)"], time.monotonic() - t0
    elapsed = time.monotonic() - t0
    failed: list[str] = []
    for line in out.splitlines():
        m = FAILED_LINE.search(line) or LIST_LINE.search(line)
        if m and m.group(1) not in failed:
            failed.append(m.group(1))
    if rc == 0:
        return "survived", [], elapsed
    if not failed:
        failed = [f"(ctest exit {rc})"]
    return "killed", failed, elapsed


def select(mutants: list[dict], args) -> list[dict]:
    if args.ids:
        want = [s.strip() for s in args.ids.split(",") if s.strip()]
        by_id = {m["id"]: m for m in mutants}
        missing = [w for w in want if w not in by_id]
        if missing:
            raise SystemExit(f"unknown mutant ids: {', '.join(missing)}")
        return [by_id[w] for w in want]
    if args.subset is not None:
        pool = sorted((m for m in mutants if "equivalent" not in m), key=lambda m: m["id"])
        picked = random.Random(args.seed).sample(pool, min(args.subset, len(pool)))
        return sorted(picked, key=lambda m: (m["file"], m["id"]))
    return sorted(mutants, key=lambda m: (m["file"], mutants.index(m)))  # grouped by file: fewer rebuilds


def apply_and_test(m: dict, tree: Path, build: Path, args) -> dict:
    rel = m["file"]
    path = tree / rel
    if not git_clean(tree, rel):
        raise SystemExit(f"{rel} has uncommitted changes: refusing to mutate it")
    original = path.read_bytes()
    text = original.decode()
    count = text.count(m["original"])
    result = {"id": m["id"], "file": rel, "description": m["description"], "equivalent": m.get("equivalent", ""),
              "outcome": "", "tests": [], "build_s": 0.0, "test_s": 0.0}
    if count != 1:
        result["outcome"] = "invalid"
        result["tests"] = [f"original text found {count} times"]
        return result
    marker = build / MARKER
    try:
        marker.write_text(json.dumps({"id": m["id"], "file": rel, "content_hex": original.hex()}))
        path.write_bytes(text.replace(m["original"], m["replacement"], 1).encode())
        t0 = time.monotonic()
        ok, log = build_targets(build, args.jobs, args.build_timeout)
        result["build_s"] = time.monotonic() - t0
        if not ok:
            result["outcome"] = "invalid"
            result["tests"] = ["(does not build)"]
            if args.verbose:
                print(log, flush=True)
        else:
            outcome, failed, elapsed = run_tests(build, args.ctest_args, args.jobs, args.timeout, args.test_timeout)
            result["outcome"], result["tests"], result["test_s"] = outcome, failed, elapsed
    finally:
        path.write_bytes(original)
        if marker.exists():
            marker.unlink()
        if not git_clean(tree, rel):
            print(f"mutation: ERROR: {rel} differs from git after restoring", file=sys.stderr, flush=True)
            sys.exit(2)
    return result


def verdict(r: dict) -> str:
    if r["equivalent"]:
        return "equivalent (survived)" if r["outcome"] == "survived" else f"equivalent but {r['outcome']}"
    return r["outcome"]


def write_reports(results: list[dict], md: Path, csv_path: Path, seconds: float) -> tuple[int, int]:
    target = [r for r in results if not r["equivalent"]]
    killed = sum(r["outcome"] == "killed" for r in target)
    md.parent.mkdir(parents=True, exist_ok=True)
    with csv_path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["id", "file", "outcome", "equivalent", "tests", "build_s", "test_s", "description"])
        for r in results:
            w.writerow([r["id"], r["file"], r["outcome"], r["equivalent"], " ".join(r["tests"]),
                        f"{r['build_s']:.1f}", f"{r['test_s']:.1f}", r["description"]])
    lines = ["| id | file | description | result | killed by / reason |", "|---|---|---|---|---|"]
    for r in results:
        why = r["equivalent"] if r["equivalent"] else ", ".join(r["tests"][:3])
        lines.append(f"| {r['id']} | {r['file']} | {r['description']} | {verdict(r)} | {why} |")
    n_eq = sum(bool(r["equivalent"]) for r in results)
    lines += ["", f"Killed {killed} of {len(target)} non-equivalent mutants "
              f"({100.0 * killed / max(len(target), 1):.0f} %); {n_eq} equivalent; {seconds:.0f} s."]
    md.write_text("\n".join(lines) + "\n")
    return killed, len(target)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    how = ap.add_mutually_exclusive_group(required=True)
    how.add_argument("--all", action="store_true", help="every mutant in the list")
    how.add_argument("--subset", type=int, help="this many non-equivalent mutants, drawn with --seed")
    how.add_argument("--ids", help="comma-separated mutant ids")
    ap.add_argument("--seed", type=int, default=0, help="seed of --subset (CI: the day of the year)")
    ap.add_argument("--tree", type=Path, default=DEFAULT_TREE, help="source tree (a git work tree)")
    ap.add_argument("--build", type=Path, help="configured build directory (default TREE/build)")
    ap.add_argument("--list", type=Path, default=HERE / "mutants.json")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds for one mutant's test run")
    ap.add_argument("--test-timeout", type=float, default=300.0, help="ctest per-test timeout")
    ap.add_argument("--build-timeout", type=float, default=1200.0)
    ap.add_argument("--report", type=Path, help="markdown report (default BUILD/mutation/report.md; CSV beside it)")
    ap.add_argument("--no-final-rebuild", action="store_true", help="leave the build dir built from the last mutant's restore")
    ap.add_argument("--verbose", action="store_true")
    ap.add_argument("ctest_args", nargs="*", help="ctest selection (after --); default: " + " ".join(DEFAULT_CTEST))
    args = ap.parse_args()
    tree = args.tree.resolve()
    build = (args.build or tree / "build").resolve()
    args.ctest_args = args.ctest_args or DEFAULT_CTEST
    if not (build / "CMakeCache.txt").exists():
        raise SystemExit(f"{build} is not a configured build directory")
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, on_signal)

    restore_from_marker(tree, build)
    chosen = select(load(args.list), args)
    report = args.report or build / "mutation" / "report.md"
    t_start = time.monotonic()
    results = []
    rc = 0
    try:
        for i, m in enumerate(chosen, 1):
            print(f"[{i}/{len(chosen)}] {m['id']} ({m['file']}) ...", end=" ", flush=True)
            r = apply_and_test(m, tree, build, args)
            results.append(r)
            extra = f" by {', '.join(r['tests'][:3])}" if r["outcome"] == "killed" else ""
            print(f"{verdict(r)}{extra}  [build {r['build_s']:.0f} s, tests {r['test_s']:.0f} s]", flush=True)
    except Interrupted as e:
        print(f"\nmutation: interrupted ({e}); the tree is restored", file=sys.stderr, flush=True)
        rc = 130
    finally:
        if not args.no_final_rebuild:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            ok, log = build_targets(build, args.jobs, args.build_timeout)
            if not ok:
                print("mutation: ERROR: the unmutated tree does not rebuild\n" + log, file=sys.stderr)
                rc = rc or 2
    seconds = time.monotonic() - t_start
    killed, total = write_reports(results, report, report.with_suffix(".csv"), seconds)
    print(f"mutation: killed {killed}/{total} non-equivalent mutants "
          f"({100.0 * killed / max(total, 1):.0f} %) in {seconds:.0f} s; report {report}")
    bad = [r["id"] for r in results if verdict(r) not in ("killed", "equivalent (survived)")]
    if bad:
        print("mutation: FAIL: " + ", ".join(f"{r['id']} {verdict(r)}" for r in results if r["id"] in bad))
        rc = rc or 1
    return rc


if __name__ == "__main__":
    sys.exit(main())
