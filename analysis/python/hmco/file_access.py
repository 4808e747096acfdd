"""Opening a result file and checking its HMCO-RESULT block, before libhdf5 parses a byte of it
(step 1 of hmco.io's checks), and the file's identity that ties every later open to this one.

The block (analysis/results/file_checksum.hpp): HDF5's data start after a 512-byte user block which,
once the file is complete, holds the ASCII text

    HMCO-RESULT\\n
    crc32 <8 lower-case hex digits>\\n
    size <file size in bytes, decimal>\\n

and NUL bytes up to 512; the CRC is zlib.crc32 of bytes [512, size). An unfinished run leaves
`OUT.h5.partial`, a journal starting with b"HMCOJRNL" and no HDF5 at all.

Identity: device, inode, size and modification time of the open descriptor. hmco.load opens the
file three times (the checksum here, the reader process's checks, the lazy Dataset); each open
compares its descriptor's identity with the first, so a file replaced or rewritten between them
is refused, never read unchecked (the C++ readers: analysis/results/file_identity.hpp).
"""
from __future__ import annotations

import os
import re
import stat
import zlib
from typing import NamedTuple

from .errors import FormatError
from .schema import OLDEST_SCHEMA_VERSION

USER_BLOCK_BYTES = 512
USER_BLOCK_MAGIC = b"HMCO-RESULT\n"
JOURNAL_MAGIC = b"HMCOJRNL"
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
_CRC_PIECE_BYTES = 1 << 20
_BLOCK_TEXT = re.compile(rb"HMCO-RESULT\ncrc32 ([0-9a-f]{8})\nsize (0|[1-9][0-9]{0,18})\n")


class Identity(NamedTuple):
    device: int
    inode: int
    size: int
    mtime_ns: int

    @classmethod
    def of_fd(cls, fd: int) -> "Identity":
        st = os.fstat(fd)
        return cls(st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)


def check_identity(path: str, fd: int, expected: Identity) -> None:
    """FormatError unless descriptor `fd` is the file that was checked (`expected`)."""
    try:
        now = Identity.of_fd(fd)
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
    if now != expected:
        what = "replaced by another file" if now[:2] != expected[:2] else "modified"
        raise FormatError(f"{path}: the file was {what} while it was being read (checked {expected}, "
                          f"now {now}); load it again")


def open_regular(path: str):
    """The file opened for reading; FormatError if it is missing or not a regular file."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise FormatError(f"{path}: no such file") from None
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
    if not stat.S_ISREG(st.st_mode):
        raise FormatError(f"{path}: not a regular file")
    try:  # O_NONBLOCK: never wait on a FIFO swapped in after the stat
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
    f = os.fdopen(fd, "rb")
    if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
        f.close()
        raise FormatError(f"{path}: not a regular file")
    return f


def journal_error(path: str) -> FormatError:
    return FormatError(f"{path}: the journal of an unfinished `hmco run` (HMCOJRNL), not a result file: "
                       "`hmco summarize` reads it as it is; finish the run with `hmco run ... --resume`")


def _no_block_error(path: str, head: bytes, size: int) -> FormatError:
    if head.startswith(JOURNAL_MAGIC):
        return journal_error(path)
    if head.startswith(HDF5_SIGNATURE) or head[USER_BLOCK_BYTES:].startswith(HDF5_SIGNATURE):
        return FormatError(f"{path}: an HDF5 file without hmco's HMCO-RESULT checksum block: not an hmco result "
                           f"file of schema {OLDEST_SCHEMA_VERSION} or later (written by another program, or by an "
                           f"hmco older than result schema {OLDEST_SCHEMA_VERSION})")
    if 0 < size < USER_BLOCK_BYTES and (head.startswith(USER_BLOCK_MAGIC) or USER_BLOCK_MAGIC.startswith(head)):
        return FormatError(f"{path}: the file has {size} bytes, fewer than its {USER_BLOCK_BYTES}-byte "
                           "HMCO-RESULT block (truncated)")
    if size == 0:
        return FormatError(f"{path}: empty file, not an hmco result file")
    return FormatError(f"{path}: not an hmco result file (it starts with neither the HMCO-RESULT block nor an "
                       "HDF5 signature; not an HDF5 file)")


def _read(path: str, f, n: int) -> bytes:
    try:
        return f.read(n)
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e


def check_open_file(path: str, f) -> None:
    """The HMCO-RESULT block of the open file `f` and the CRC it states; FormatError."""
    size = os.fstat(f.fileno()).st_size
    head = _read(path, f, USER_BLOCK_BYTES + len(HDF5_SIGNATURE))
    block = head[:USER_BLOCK_BYTES]
    if len(block) < USER_BLOCK_BYTES or not block.startswith(USER_BLOCK_MAGIC):
        raise _no_block_error(path, head, size)
    m = _BLOCK_TEXT.fullmatch(block.split(b"\0", 1)[0])
    if m is None:
        raise FormatError(f"{path}: the HMCO-RESULT block at the file's start is damaged")
    crc_stored, size_stored = int(m[1], 16), int(m[2])
    if size_stored != size:
        raise FormatError(f"{path}: the file has {size} bytes but was written with {size_stored} "
                          "(truncated or appended to)")
    crc, at = 0, USER_BLOCK_BYTES
    try:
        f.seek(at)
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
    while at < size:
        piece = _read(path, f, min(_CRC_PIECE_BYTES, size - at))
        if not piece:
            raise FormatError(f"{path}: the file ended while its checksum was computed (truncated?)")
        crc = zlib.crc32(piece, crc)
        at += len(piece)
    if crc != crc_stored:
        raise FormatError(f"{path}: checksum mismatch (crc32 {crc:08x}, written as {crc_stored:08x}): the file was "
                          "damaged or modified after hmco wrote it")


def check_file_checksum(path) -> None:
    """Checks the HMCO-RESULT user block of `path` (see the module docstring); raises FormatError."""
    path = os.fspath(path)
    with open_regular(path) as f:
        check_open_file(path, f)


def refuse_journal(path: str, f) -> None:
    """Without the checksum: still name a journal clearly."""
    if _read(path, f, len(JOURNAL_MAGIC)) == JOURNAL_MAGIC:
        raise journal_error(path)


def checked_identity(path: str, verify_checksum: bool = True) -> Identity:
    """Step 1 of hmco.io's checks on one open of `path`; the identity of what was checked."""
    with open_regular(path) as f:
        first = Identity.of_fd(f.fileno())
        if verify_checksum:
            check_open_file(path, f)
        else:
            refuse_journal(path, f)
        check_identity(path, f.fileno(), first)  # not rewritten while it was read
        return first
