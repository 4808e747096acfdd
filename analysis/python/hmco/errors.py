"""The exceptions of running studies from Python (hmco.Study, hmco.run), with `hmco run`'s messages.

UsageError (a ValueError): what `hmco run` refuses with exit status 2 before or instead of any
    work — an existing output without overwrite=True, resume=True without a journal, a study over
    the machine's memory or disk bound, an option out of range. The message is the CLI's.
ConfigError (a UsageError): the study config is invalid. `.key` is the key path the CLI names
    ("learning.gamma"), str(e) the CLI's message ("config: learning.gamma = 1.5 is out of range:
    allowed [0, 1)").
RunError (a RuntimeError): the run failed (exit status 1 of `hmco run`: out of memory, a full
    disk); the message says which finished runs are safe and how to resume.

They are plain Python, so `except hmco.ConfigError` works whether or not the native module is built.
FormatError and CellIndexError are hmco.load's (hmco.io).
"""


class UsageError(ValueError):
    pass


class ConfigError(UsageError):
    def __init__(self, message: str, key: str = ""):
        super().__init__(message)
        self.key = key


class RunError(RuntimeError):
    pass


class FormatError(ValueError):
    """A file is not a readable hmco result file of a supported schema version (hmco.load); the
    message starts with the path and names the problem."""


class CellIndexError(IndexError):
    """A cell index outside 0..n_cells-1 (the message names the allowed range)."""
