"""mgdriver's exceptions: a bad input (the CLI's exit code 2) and a run that stopped (exit code 1)."""


class InputError(ValueError):
    """A bad input: the file (or "<string>", or your Python file for a Path or a Material property set
    in Python), the line (None when not from a line) and the keyword involved, as the CLI reports them.

    Attributes: ``file``, ``line``, ``keyword``, ``detail`` (the message without its location)."""

    def __init__(self, message, file=None, line=None, keyword=None, detail=None):
        super().__init__(message)
        self.file = file
        self.line = line
        self.keyword = keyword
        self.detail = detail if detail is not None else message


class InputWarning(UserWarning):
    """A warning about the input that does not stop a run (the CLI prints it on stderr), e.g. the
    deprecated alias S0, or E, nu, alpha that the material ignores.  Issued with warnings.warn."""


class RunError(RuntimeError):
    """The integration stopped (the CLI's exit code 1).

    Attributes: ``time`` (s, where it stopped, None if the message gives none), ``segment`` (1-based,
    None if unknown), ``result`` (the partial Result: the rows computed until then, as the CLI's
    OUT.partial.csv), ``detail`` (the library's message)."""

    def __init__(self, message, time=None, segment=None, result=None):
        super().__init__(message)
        self.time = time
        self.segment = segment
        self.result = result
        self.detail = message
