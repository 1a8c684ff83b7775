#!/usr/bin/env python3
"""The library's layers (README "Layout"), checked on every #include "mgd/..." of include/ and src/:
a file may include its own layer and the layers below it, never one above.

    core  physics, paths, integrators: eos/ hardening/ elasticity/ material/ path/ thermo/ integrate/, tensor.hpp,
          units.hpp, diagnostics.hpp (where an input was written, the InputError)
    io    io/: lexer, parsers and the scene they make, CSV, compare, plot, JSON
    run   run/: runScene (driver), the physics plan, the error estimate, the provenance
    apps  bench, check, sweep, hugoniot, verify, fit and the CLI (src/cli/)

Usage: check_layers.py SOURCE_DIR.  Exit 0 if every include points down or sideways, else 1 with one
file:line per violation.  A file of include/ or src/ that belongs to no layer is a violation too (a new
module must be given its place here)."""
import re
import sys
from pathlib import Path

LAYERS = ["core", "io", "run", "apps"]
CORE_DIRS = {"eos", "hardening", "elasticity", "material", "path", "thermo", "integrate"}
CORE_FILES = {"tensor", "units", "diagnostics"}
APP_FILES = {"bench", "check", "sweep", "hugoniot", "verify", "fit"}


def layer_of(rel):
    """rel: a path below include/mgd/ or src/ (e.g. 'run/driver.hpp'); None if it has no layer."""
    parts = Path(rel).parts
    if len(parts) > 1:
        head = parts[0]
        if head in CORE_DIRS:
            return "core"
        if head in ("io", "run"):
            return head
        if head == "cli":
            return "apps"
        return None
    stem = Path(rel).stem
    if stem in CORE_FILES:
        return "core"
    if stem in APP_FILES:
        return "apps"
    return None


def main():
    root = Path(sys.argv[1])
    include = re.compile(r'^\s*#\s*include\s+"mgd/([^"]+)"')
    problems = []
    files = [(p, p.relative_to(root / "include" / "mgd")) for p in (root / "include" / "mgd").rglob("*.hpp")]
    files += [(p, p.relative_to(root / "src")) for p in (root / "src").rglob("*.cpp")]
    for path, rel in sorted(files):
        mine = layer_of(rel)
        if mine is None:
            problems.append(f"{path}: belongs to no layer (tests/layers/check_layers.py)")
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            m = include.match(line)
            if not m:
                continue
            theirs = layer_of(m.group(1))
            if theirs is None:
                problems.append(f"{path}:{number}: includes mgd/{m.group(1)}, which belongs to no layer")
            elif LAYERS.index(theirs) > LAYERS.index(mine):
                problems.append(f"{path}:{number}: {mine} includes mgd/{m.group(1)} ({theirs}): a layer may "
                                f"include only itself and the layers below ({' < '.join(LAYERS)})")
    for p in problems:
        print(p)
    print(f"check_layers: {len(files)} files, {len(problems)} violation(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
