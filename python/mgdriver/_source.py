"""What a *path* argument is: a file, path text, or a Path built in Python; and the mapping of the
parser's error locations back to where the user wrote the line."""

import os
import warnings

from ._errors import InputError, InputWarning


class Source:
    """The library's view of a scene: source (file name or text), name (for messages), is_text, and
    for generated text the origin (file, line) of every line."""

    __slots__ = ("source", "name", "is_text", "origins")

    def __init__(self, source, name, is_text, origins=None):
        self.source = source
        self.name = name
        self.is_text = is_text
        self.origins = origins


def as_source(path):
    from ._path import Path  # the builder
    if isinstance(path, Path):
        text, origins = path._render()
        return Source(text, Path.SCENE_NAME, True, origins)
    if isinstance(path, os.PathLike):
        return Source(os.fspath(path), os.fspath(path), False)
    if isinstance(path, str):
        if "\n" in path:
            return Source(path, "<string>", True)
        return Source(path, path, False)
    raise TypeError("path: expected a path file name, path text or a mgdriver.Path, got %s" % type(path).__name__)


def relocate(err, src):
    """An InputError from generated text re-pointed at the line's origin (the user's Python line, or
    the material file's line)."""
    if src is None or src.origins is None or err.file != src.name or not err.line:
        return err
    if not 1 <= err.line <= len(src.origins):
        return err
    file, line = src.origins[err.line - 1]
    kw = "'%s': " % err.keyword if err.keyword else ""
    new = InputError("%s:%s: error: %s%s" % (file, line, kw, err.detail), file, line, err.keyword, err.detail)
    return new


def located(src, file, line):
    """(file, line) of a location in the library's input, re-pointed like relocate."""
    if src is not None and src.origins is not None and file == src.name and line and 1 <= line <= len(src.origins):
        return src.origins[line - 1]
    return file, line


def warn(src, triples, stacklevel=3):
    """The input's warnings, as the CLI prints them, issued as InputWarning; returns (where, message) pairs."""
    out = []
    for file, line, msg in triples:
        file, line = located(src, file, line)
        where = ("%s:%d: " % (file, line)) if file and line else ("%s: " % file if file else "")
        out.append((where, msg))
        warnings.warn(where + "warning: " + msg, InputWarning, stacklevel=stacklevel)
    return out
