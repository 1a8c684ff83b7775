"""run, check, sweep, compare and their results."""

import csv
import io
import json
import math
import os
import re

import numpy as np

from . import _core
from ._errors import InputError, RunError
from ._source import as_source, relocate, located, warn


def _call(src, fn, *args):
    try:
        return fn(*args)
    except InputError as e:
        raise relocate(e, src) from None


def _opt(x, kind):
    return None if x is None else kind(x)


class Result:
    """One run.

    ``columns``: dict column name -> numpy float64 array, in the CLI's CSV order, with exactly its numbers
    (``Us_m_s``/``up_m_s`` are NaN off the shock rows, where the CSV cell is empty); ``names``: the column
    names; ``final``: dict name -> float, the last row; ``provenance``: the CLI's provenance JSON as a dict
    (``output_csv`` is "" until ``write``); ``stats``: integrator statistics, invariant residuals, notes and
    the physics decisions; ``warnings``: the input's warnings as (where, message); ``ok``/``failure``.
    ``r["T_K"]`` is ``r.columns["T_K"]``; ``len(r)`` the row count; ``to_pandas()``; ``csv()`` the CSV text
    the CLI writes; ``write(file)`` writes it and its provenance sidecar as ``mgdriver run -o file`` does.
    """

    __slots__ = ("_h", "_columns", "_prov", "_src")

    def __init__(self, handle, src=None):
        self._h = handle
        self._columns = None
        self._prov = None
        self._src = src

    @property
    def ok(self):
        return self._h.ok

    @property
    def failure(self):
        return self._h.failure

    @property
    def names(self):
        return list(self._h.names)

    @property
    def columns(self):
        if self._columns is None:
            m = self._h.matrix()
            t = np.ascontiguousarray(m.T)  # one contiguous array per column
            self._columns = {n: t[i] for i, n in enumerate(self._h.names)}
        return self._columns

    def __getitem__(self, name):
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError("no column %r; the run has %s" % (name, ", ".join(self._h.names))) from None

    def __len__(self):
        return self._h.rows

    @property
    def final(self):
        return {n: float(a[-1]) for n, a in self.columns.items()} if len(self) else {}

    @property
    def provenance(self):
        if self._prov is None:
            self._prov = json.loads(self._h.provenance_json(""))
        return self._prov

    @property
    def stats(self):
        return self._h.stats()

    @property
    def warnings(self):
        out = []
        for file, line, msg in self._h.warnings():
            file, line = located(self._src, file, line)
            out.append((("%s:%d: " % (file, line)) if file and line else ("%s: " % file if file else ""), msg))
        return out

    def csv(self):
        """The CSV text ``mgdriver run`` writes for this run."""
        return self._h.csv()

    def write(self, file):
        """Write the CSV and its provenance sidecar (FILE.provenance.json), each written aside and renamed."""
        self._h.write(os.fspath(file))

    def to_pandas(self):
        """The columns as a pandas DataFrame (needs pandas)."""
        import pandas as pd  # optional dependency
        return pd.DataFrame(self.columns)

    def __repr__(self):
        st = "ok" if self.ok else "failed"
        return "<mgdriver.Result %s, %d rows, %d columns>" % (st, len(self), len(self._h.names))


_TIME = re.compile(r"\bt = ([-+0-9.eE]+) s")
_SEGMENT = re.compile(r"\bsegment (\d+)")


def _run_error(h, src):
    msg = h.failure
    if src is not None and src.origins is not None:  # "(Ramp, line 12)" of generated text -> the Python line
        msg = re.sub(r"\bline (\d+)\)", lambda m: "%s:%d)" % located(src, src.name, int(m.group(1))), msg)
    t = _TIME.search(msg)
    s = _SEGMENT.search(msg)
    res = Result(h, src)
    time = float(t.group(1)) if t else None
    segment = int(s.group(1)) if s else h.last_segment()
    return RunError("run failed: " + msg, time, segment, res)


def run(path, *, integrator=None, rtol=None, atol=None, steps=None, columns=None, no_skip=False):
    """Run a scene as ``mgdriver run`` does and return its Result.

    path: a path file, path text (a str with a newline) or a ``mgdriver.Path``.
    integrator: cvode-bdf (default), cvode-adams, arkode-erk, arkode-dirk or incremental; rtol, atol: the
    error-controlled integrators' tolerances (default 1e-10, 1e-3 rtol); steps: incremental's step count
    (implies incremental unless an integrator is named); columns: a list of output columns (default all);
    no_skip: integrate every part of the physics.
    Raises InputError (file, line, keyword) on bad input, RunError (time, segment, partial result) when
    the integration stops.  The GIL is released while the library works.
    """
    src = as_source(path)
    cols = [] if columns is None else ([columns] if isinstance(columns, str) else list(columns))
    h = _call(src, _core.run, src.source, src.name, src.is_text, integrator or "", _opt(rtol, float),
              _opt(atol, float), _opt(steps, int), cols, bool(no_skip))
    w = h.warnings()
    if w:
        warn(src, w)
    if not h.ok:
        raise _run_error(h, src)
    return Result(h, src)


def check(path):
    """Parse and validate a scene as ``mgdriver check`` does (InputError if it is bad); returns its
    warnings as (where, message), also issued as InputWarning."""
    src = as_source(path)
    return warn(src, _call(src, _core.check, src.source, src.name, src.is_text))


def _param_spec(name, v):
    if not isinstance(name, str) or not name:
        raise InputError("'params': a parameter name must be a non-empty string", keyword="params",
                         detail="a parameter name must be a non-empty string")
    if isinstance(v, str):
        spec = "%s=%s" % (name, v)
        try:
            _core.parse_param(spec)  # as --param reads it; the error names the parameter
        except InputError as e:
            raise InputError("params[%r]: %s" % (name, e.detail), keyword=name, detail=e.detail) from None
        return spec
    vals = np.atleast_1d(np.asarray(v, dtype=float))
    if vals.ndim != 1 or vals.size == 0:
        raise InputError("'%s': expected a list of values or 'START:STOP:COUNT'" % name, keyword=name,
                         detail="expected a list of values or 'START:STOP:COUNT'")
    return "%s=%s" % (name, ",".join(repr(float(x)) for x in vals))


class SweepResult:
    """A parameter study: one summary row per member, as ``mgdriver sweep``'s SUMMARY.csv.

    ``columns``: dict name -> numpy array (``member`` int, each parameter and the final-state and peak
    columns float, NaN where the CSV cell is empty; ``status`` and ``reason`` str); ``names``; ``params``
    (the parameter names); ``values`` (members x parameters); ``ok`` (bool mask); ``failed`` (count);
    ``runs`` (with keep_runs: each member's Result, None for a member that did not run); ``csv()`` the
    SUMMARY.csv text; ``to_pandas()``."""

    def __init__(self, header, rows, failed, members, params, runs):
        self._header = header
        self._rows = rows
        self.failed = failed
        self.params = params
        self.values = np.array(members, dtype=float).reshape(len(members), len(params))
        self.runs = [None if h is None else Result(h) for h in runs] if runs else None
        table = list(csv.reader(io.StringIO(header + "\n" + "\n".join(rows) + "\n")))
        self.names = table[0]
        body = table[1:]
        cols = {}
        for j, n in enumerate(self.names):
            cells = [r[j] if j < len(r) else "" for r in body]
            if n == "member":
                cols[n] = np.array([int(c) for c in cells], dtype=np.int64)
            elif n in ("status", "reason"):
                cols[n] = np.array(cells, dtype=str)
            else:
                cols[n] = np.array([float(c) if c else math.nan for c in cells], dtype=float)
        self.columns = cols
        self.ok = cols["status"] == "ok"

    def __getitem__(self, name):
        return self.columns[name]

    def __len__(self):
        return len(self._rows)

    def csv(self):
        return self._header + "\n" + "".join(r + "\n" for r in self._rows)

    def to_pandas(self):
        import pandas as pd  # optional dependency
        return pd.DataFrame(self.columns)

    def __repr__(self):
        return "<mgdriver.SweepResult %d members, %d failed>" % (len(self), self.failed)


def sweep(path, params, *, sample="grid", count=None, seed=1, jobs=None, integrator=None, rtol=None, atol=None,
          steps=None, keep_runs=False, each=None):
    """Run one scene for many parameter sets, as ``mgdriver sweep`` does, members on ``jobs`` threads
    (default: all cores) with the GIL released.

    params: dict NAME -> values (a list or array) or 'START:STOP:COUNT'; NAME is a material property by
    its input keyword in input units (S1, Ajc, ...), Temperature, or segK.duration / segK.Fij /
    segK.sij / segK.shock.  sample: 'grid' (the product, last parameter fastest) or 'lhs' (a seeded Latin
    hypercube of ``count`` members over the ranges).  keep_runs: also keep every member's Result
    (``.runs``); each: a folder for every member's CSV (as --each).  Returns a SweepResult; a failing
    member never stops the others (its status is 'failed', its reason the message).
    """
    src = as_source(path)
    if not isinstance(params, dict) or not params:
        raise InputError("'params': expected a dict NAME -> values", keyword="params",
                         detail="expected a dict NAME -> values")
    specs = [_param_spec(k, v) for k, v in params.items()]
    out = _call(src, _core.sweep, src.source, src.name, src.is_text, specs, sample, int(count or 0), int(seed),
                int(jobs or 0), integrator or "", _opt(rtol, float), _opt(atol, float), _opt(steps, int),
                bool(keep_runs), os.fspath(each) if each else "")
    header, rows, failed, members, runs = out
    return SweepResult(header, rows, failed, members, list(params.keys()), runs if keep_runs else None)


class CompareResult:
    """A comparison, as ``mgdriver compare`` reports it: ``passed`` (also ``bool(result)``), ``columns``
    (a list of dicts per column: name, passed, points, max_abs_error, scaled_error, err_over_tol, rtol,
    atol, tolerance_from, worst point, first_fail_key, ...), ``coverage``, ``notes``, ``report`` (the
    CLI's text), ``json`` (the --json report, parsed)."""

    def __init__(self, d):
        self.__dict__.update(d)
        self.json = json.loads(d["json"])

    def __bool__(self):
        return bool(self.passed)

    def column(self, name):
        for c in self.columns:
            if c["name"] == name:
                return c
        raise KeyError(name)

    def __repr__(self):
        bad = sum(1 for c in self.columns if not c["passed"])
        return "<mgdriver.CompareResult %s: %d columns, %d failed>" % (self.scene, len(self.columns), bad)


def compare(run, reference, *, key="t_s", rtol=None, atol=None, columns=None, tolerances=None, tol=None,
            key_tol=1e-9, same_grid=False, scene=None):
    """Compare a run with a reference as ``mgdriver compare`` does (README "Comparing curves").

    run, reference: a CSV file or a Result.  key: the monotone column both are interpolated in; rtol,
    atol: replace every column's per-unit default; tolerances: a tolerance file (e.g.
    reference/tolerances.txt); tol: dict COLUMN-pattern -> rtol or (rtol, atol), applied last; columns:
    only these; key_tol, same_grid: as --key-tol, --same-grid; scene: the name tolerance lines match
    (default: the reference file's stem).  Returns a CompareResult (truthy when every column passes).
    """
    def arg(x):
        if isinstance(x, Result):
            return x._h
        if isinstance(x, (str, os.PathLike)):
            return os.fspath(x)
        raise TypeError("compare: expected a CSV file name or a mgdriver.Result, got %s" % type(x).__name__)
    entries = []
    for name, v in (tol or {}).items():
        if isinstance(v, (tuple, list)):
            r, a = (float(v[0]), float(v[1]) if len(v) > 1 else None)
        else:
            r, a = float(v), None
        entries.append((name, r, a))
    cols = [] if columns is None else ([columns] if isinstance(columns, str) else list(columns))
    d = _core.compare(arg(run), arg(reference), key, _opt(rtol, float), _opt(atol, float), cols,
                      os.fspath(tolerances) if tolerances else "", entries, float(key_tol), bool(same_grid),
                      scene or "")
    return CompareResult(d)
