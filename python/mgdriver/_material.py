"""Material: one NairnMPM material block, read and validated by the library's parser.

The block is kept as text: setting a property rewrites (or adds) its line and the block is parsed
again, so a value is accepted exactly when the parser accepts it in a file, and ``m.text`` is what a
path file would hold."""

import os
import sys

from . import _core
from ._errors import InputError

_ALIASES = {"s0": "s1", "cp": "cv"}  # the parser's aliases (SPEC §2)


def _canon(word):
    w = word.lower()
    return _ALIASES.get(w, w)


def _caller():
    """(file, line) of the user's call: the first frame outside this package."""
    f = sys._getframe(1)
    here = os.path.dirname(os.path.abspath(__file__))
    while f is not None and os.path.dirname(os.path.abspath(f.f_code.co_filename)) == here:
        f = f.f_back
    if f is None:
        return ("<unknown>", 0)
    return (f.f_code.co_filename, f.f_lineno)


class Material:
    """A material block: ``Material.from_file(file, id=None)``, ``Material.from_text(text, id=None)``
    (the first or the named block; a file may hold a path too).

    ``m["S1"] = 1.45`` sets a property by its input keyword in input units (``m["hardening"] =
    "JohnsonCook"`` the law); a bad keyword or value raises InputError at once (file = your Python file,
    line = the assignment) and leaves the material unchanged.  ``m["S1"]`` reads a value set in the block
    (KeyError if the block leaves it at its default); ``m.keys()``; ``m.id``, ``m.type``; ``m.text``; ``m.copy()``.
    """

    def __init__(self, lines, origins, name):
        self._lines = list(lines)      # the block, Material line to Done line
        self._origins = list(origins)  # (file, line) each line came from
        self._name = name
        self._info = None
        self._parse()

    # -------------------------------------------------------------- construction
    @classmethod
    def from_text(cls, text, id=None, *, _file="<material text>"):
        blocks, _ = _core.materials(text, _file)
        if not blocks:
            raise InputError("%s: error: 'Material': the text defines no material" % _file, _file, None, "Material",
                             "the text defines no material")
        if id is None:
            b = blocks[0]
        else:
            found = [x for x in blocks if x["id"] == id]
            if not found:
                ids = ", ".join("'%s'" % x["id"] for x in blocks)
                raise InputError("%s: error: 'Material': no material with id '%s' (it has %s)" % (_file, id, ids),
                                 _file, None, "Material", "no material with id '%s' (it has %s)" % (id, ids))
            b = found[0]
        all_lines = text.split("\n")
        lines = all_lines[b["first"] - 1:b["last"]]
        origins = [(_file, n) for n in range(b["first"], b["last"] + 1)]
        return cls(lines, origins, _file)

    @classmethod
    def from_file(cls, file, id=None):
        file = os.fspath(file)
        try:
            with open(file, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise InputError("%s: error: cannot read the file: %s" % (file, e.strerror), file, None, None,
                             "cannot read the file: %s" % e.strerror) from None
        return cls.from_text(text, id, _file=file)

    def copy(self):
        return Material(self._lines, self._origins, self._name)

    # -------------------------------------------------------------- the parser's view
    def _parse(self):
        """Parse the block alone; an error is re-pointed at the origin of its line."""
        try:
            blocks, warnings = _core.materials(self.text, "<material>")
        except InputError as e:
            if e.line and 1 <= e.line <= len(self._origins):
                file, line = self._origins[e.line - 1]
            else:
                file, line = self._origins[0]
            kw = "'%s': " % e.keyword if e.keyword else ""
            raise InputError("%s:%s: error: %s%s" % (file, line, kw, e.detail), file, line, e.keyword,
                             e.detail) from None
        self._info = blocks[0]
        self._warnings = []
        for _, line, msg in warnings:  # (file, line, message) of the block alone -> the line's origin
            file, n = self._origins[line - 1] if 1 <= line <= len(self._origins) else self._origins[0]
            self._warnings.append(("%s:%d: " % (file, n), msg))

    @property
    def text(self):
        return "\n".join(self._lines) + "\n"

    def _origin_lines(self):
        return list(self._origins)

    @property
    def id(self):
        return self._info["id"]

    @property
    def type(self):
        return self._info["type"]

    @property
    def warnings(self):
        """The parser's warnings about the block, as (where, message); a run issues them as InputWarning."""
        return list(self._warnings)

    def _commands(self, key):
        k = _canon(key)
        return [(kw, line, args) for kw, line, args in self._info["commands"] if _canon(kw) == k]

    def keys(self):
        skip = {"material", "done"}
        return [kw for kw, _, _ in self._info["commands"] if kw.lower() not in skip]

    def __contains__(self, key):
        return bool(self._commands(key))

    def __getitem__(self, key):
        cmds = self._commands(key)
        if not cmds:
            raise KeyError("%r is not set in material '%s' (its default applies)" % (key, self.id))
        args = cmds[-1][2]
        if key.lower() == "hardening":
            return args[0] if args else None
        try:
            return float(args[0])
        except (ValueError, IndexError):
            return args[0] if args else None

    def __setitem__(self, key, value):
        if not isinstance(key, str) or not key or any(c.isspace() for c in key):
            raise TypeError("a material property is named by its input keyword, e.g. m['S1']")
        origin = _caller()
        if isinstance(value, str):
            text = '"%s"' % value if key.lower() == "hardening" else value
        else:
            try:
                text = repr(float(value))
            except (TypeError, ValueError):
                raise TypeError("material property %r: expected a number, got %r" % (key, value)) from None
        new_line = "  %s %s" % (key, text)
        old_lines, old_origins = list(self._lines), list(self._origins)
        cmds = self._commands(key)
        if cmds:
            for _, line, _ in cmds:  # rewrite every line setting it (S0 and S1 alike)
                self._lines[line - 1] = new_line
                self._origins[line - 1] = origin
            for _, line, _ in reversed(cmds[:-1]):  # keep one
                del self._lines[line - 1]
                del self._origins[line - 1]
        else:  # before Done (after a hardening line, where the law's properties belong)
            self._lines.insert(len(self._lines) - 1, new_line)
            self._origins.insert(len(self._origins) - 1, origin)
        try:
            self._parse()
        except InputError:
            self._lines, self._origins = old_lines, old_origins
            self._parse()
            raise

    def __repr__(self):
        return "<mgdriver.Material '%s' (%s)>" % (self.id, self.type)
