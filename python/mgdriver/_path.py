"""Path: a deformation path built in Python, written as path-language text (paths/README.md) and read by
the library's parser, so it means exactly what the same lines in a path file mean.  Each line remembers
the Python line that made it: an error in it names your file and line."""

import contextlib
import numbers
import os
import sys

from ._errors import InputError
from ._material import Material


def _num(x, what):
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise TypeError("%s: expected a number, got %r" % (what, x))
    if isinstance(x, numbers.Integral):
        return str(int(x))
    return repr(float(x))  # the shortest text that reads back as the same double


def _thermal(clause):
    """'adiabatic', 'isothermal', ('temperature', T), ('heating', Q), ('heatrate', W), or 'temperature 600'."""
    if clause is None:
        return ""
    if isinstance(clause, str):
        return " thermal " + clause
    if isinstance(clause, (tuple, list)) and len(clause) == 2 and isinstance(clause[0], str):
        return " thermal %s %s" % (clause[0], _num(clause[1], "thermal " + clause[0]))
    raise TypeError("thermal: expected 'adiabatic', 'isothermal', ('temperature', T), ('heating', Q) or "
                    "('heatrate', W), got %r" % (clause,))


def _caller():
    """(file, line) of the user's call: the first frame outside this package."""
    f = sys._getframe(1)
    here = os.path.dirname(os.path.abspath(__file__))
    while f is not None and os.path.dirname(os.path.abspath(f.f_code.co_filename)) == here:
        f = f.f_back
    if f is None:
        return ("<unknown>", 0)
    return (f.f_code.co_filename, f.f_lineno)


def _caller_past_contextlib():
    f = sys._getframe(1)
    here = os.path.dirname(os.path.abspath(__file__))
    while f is not None and (os.path.dirname(os.path.abspath(f.f_code.co_filename)) == here
                             or f.f_code.co_filename == contextlib.__file__):
        f = f.f_back
    return (f.f_code.co_filename, f.f_lineno) if f is not None else ("<unknown>", 0)


class Path:
    """A path for ``material`` (a Material, or the id of one of ``materials``), as a Path block:

        p = mgdriver.Path(copper, temperature=298, output=201)       # Output rows 201
        p.ramp(1e-4, F11=0.9)                                        # Ramp 1e-4 F11 0.9
        p.ramp(1e-4, F11=0.9, syy=0, szz=0)                          # mixed control (MPa)
        p.hold(1e-3, sxx=0, syy=0, szz=0, thermal=("temperature", 600))
        p.velgrad(1e-4, L12=1e4); p.shock(up=1000, rise=1e-9); p.table("history.csv"); p.reset(1e-8)
        with p.repeat(3):                                            # Repeat 3 ... End
            p.ramp(1e-5, F11=1.01); p.ramp(1e-5, F11=0.99)
        mgdriver.run(p)

    Settings: temperature (K), thermal ('adiabatic' | 'isothermal'), steps (incremental's count),
    output ('every', a row count, or a list of times), rotation (rate in rad/s, or (rate, 'x'|'y'|'z')).
    Segment thermal clauses: thermal='adiabatic' | 'isothermal' | ('temperature', T) | ('heating', Q) |
    ('heatrate', W).  Methods return the path (chainable).  ``p.text`` is the path file; ``p.write(file)``.
    """

    SCENE_NAME = "<mgdriver.Path>"

    def __init__(self, material, *, temperature=None, thermal=None, steps=None, output=None, rotation=None,
                 materials=()):
        origin = _caller()
        mats = list(materials)
        if isinstance(material, Material):
            if all(m is not material for m in mats):
                mats.insert(0, material)
            mid = material.id
        elif isinstance(material, str):
            mid = material
        else:
            raise TypeError("Path: material must be a mgdriver.Material or the id of one of materials=")
        for m in mats:
            if not isinstance(m, Material):
                raise TypeError("Path: materials= holds mgdriver.Material objects")
        self._materials = mats
        self._lines = [('Path "%s"' % mid, origin)]
        if temperature is not None:
            self._lines.append(("  Temperature " + _num(temperature, "temperature"), origin))
        if thermal is not None:
            self._lines.append(("  Thermal " + str(thermal), origin))
        if steps is not None:
            self._lines.append(("  Steps " + _num(steps, "steps"), origin))
        if output is not None:
            if isinstance(output, str):
                spec = output
            elif isinstance(output, numbers.Integral):
                spec = "rows %d" % output
            else:
                spec = "times " + " ".join(_num(t, "output times") for t in output)
            self._lines.append(("  Output " + spec, origin))
        if rotation is not None:
            if isinstance(rotation, (tuple, list)):
                self._lines.append(("  Rotation %s axis %s" % (_num(rotation[0], "rotation"), rotation[1]), origin))
            else:
                self._lines.append(("  Rotation " + _num(rotation, "rotation"), origin))
        self._depth = 1

    def _add(self, text):
        self._lines.append(("  " * self._depth + text, _caller()))
        return self

    @staticmethod
    def _targets(kw, what):
        return "".join(" %s %s" % (k, _num(v, "%s %s" % (what, k))) for k, v in kw.items())

    def ramp(self, duration, thermal=None, **targets):
        """Ramp DURATION {Fij VALUE | sij VALUE (MPa)} [thermal]."""
        return self._add("Ramp %s%s%s" % (_num(duration, "ramp duration"), self._targets(targets, "ramp"),
                                          _thermal(thermal)))

    def hold(self, duration, thermal=None, **stress):
        """Hold DURATION {sij VALUE (MPa)} [thermal]."""
        return self._add("Hold %s%s%s" % (_num(duration, "hold duration"), self._targets(stress, "hold"),
                                          _thermal(thermal)))

    def velgrad(self, duration, thermal=None, **L):
        """Velgrad DURATION Lij VALUE {Lij VALUE} (1/s) [thermal]."""
        return self._add("Velgrad %s%s%s" % (_num(duration, "velgrad duration"), self._targets(L, "velgrad"),
                                             _thermal(thermal)))

    def shock(self, eta=None, up=None, stress=None, rise=None):
        """Shock eta X | up X (m/s) | stress X (MPa) [rise T]: exactly one target."""
        given = [(k, v) for k, v in (("eta", eta), ("up", up), ("stress", stress)) if v is not None]
        if len(given) != 1:
            f, line = _caller()
            raise InputError("%s:%d: error: 'Shock': give exactly one of eta=, up=, stress=" % (f, line), f, line,
                             "Shock", "give exactly one of eta=, up=, stress=")
        k, v = given[0]
        text = "Shock %s %s" % (k, _num(v, "shock " + k))
        if rise is not None:
            text += " rise " + _num(rise, "shock rise")
        return self._add(text)

    def table(self, file, thermal=None):
        """Table FILE.csv [thermal] (a relative FILE is relative to the current folder)."""
        return self._add('Table "%s"%s' % (os.fspath(file), _thermal(thermal)))

    def reset(self, duration):
        """Reset DURATION: a fresh sample, then a hold."""
        return self._add("Reset " + _num(duration, "reset duration"))

    @contextlib.contextmanager
    def repeat(self, n):
        """``with p.repeat(N):`` the segments added inside, N times (Repeat N ... End)."""
        origin = _caller_past_contextlib()
        self._lines.append(("  " * self._depth + "Repeat " + _num(n, "repeat count"), origin))
        self._depth += 1
        try:
            yield self
        finally:
            self._depth -= 1
            self._lines.append(("  " * self._depth + "End", origin))

    # -------------------------------------------------------------- text
    def _render(self):
        lines, origins = [], []
        for m in self._materials:
            for text, org in zip(m._lines, m._origin_lines()):
                lines.append(text)
                origins.append(org)
            lines.append("")
            origins.append(origins[-1])
        for text, org in self._lines:
            lines.append(text)
            origins.append(org)
        lines.append("Done")
        origins.append(self._lines[-1][1])
        return "\n".join(lines) + "\n", origins

    @property
    def text(self):
        """The path file this path is: the materials' blocks and the Path block."""
        return self._render()[0]

    def write(self, file):
        with open(os.fspath(file), "w", encoding="utf-8") as f:
            f.write(self.text)

    def __repr__(self):
        return "<mgdriver.Path, %d lines>" % (len(self._lines) - 1)
