"""Letting libhdf5 parse an untrusted file only in a child process (hmco.load).

A result file whose whole-file checksum is valid is still untrusted: anyone can change bytes and
recompute the CRC, and libhdf5 (under h5py) does not survive every malformed structure — a changed
byte in the global heap of the variable-length strings can make it segfault or free memory twice,
which kills the Python process; no ``except`` can catch that. So hmco.load reads the file in a
child process, as `hmco summarize` and `hmco merge` do (analysis/results/reader_process.hpp): the
child runs every h5py/xarray step and hands back the finished Dataset; if it dies instead, load
raises FormatError naming the file and how the child ended.

The child is a fork of this process when it has no other thread (the modules are loaded already),
else a fresh interpreter (a fork while another thread holds a lock — h5py's, xarray's — could
hang the child). The answer is a pickle (protocol 5) through a pipe whose arrays travel out of band
in an anonymous file: the child writes their bytes there once, and the arrays of the returned
Dataset are views of that file mapped into this process (no second copy, no allocation here).
Warnings the child raised are raised again here. Ctrl-C is this process's: the child ignores
SIGINT and is killed when the parent stops waiting for it.

Cost, against reading in this process (measured on the CI microVM, where a page fault costs 20-27 µs,
so the fork's first touches and the child's fresh memory dominate; where a fault costs ~1 µs they
are milliseconds): a golden file 0.25 s instead of 0.07 s per load (a fresh interpreter adds 0.6 s);
a 100 MB file of 3000 runs (165 MB of arrays) 1.5 s instead of 0.94 s; the arrays are written once
more (into the anonymous file) and exist twice while they cross.
"""
from __future__ import annotations

import mmap
import os
import pickle
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import warnings

# Signals that end the child from outside (an interrupt, the OOM killer, kill): not the file's fault.
_FROM_OUTSIDE = {signal.SIGKILL, signal.SIGTERM, signal.SIGINT, signal.SIGHUP, signal.SIGQUIT}
_STDERR_SHOWN = 200  # bytes of what the dying child wrote to stderr, for the message
_ALIGN = 64          # of each array's bytes in the data file
_PIECE = 1 << 24     # bytes per write into the data file
_PACKAGE_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_SPAWNED_CHILD = ("import sys; sys.path.insert(0, sys.argv[1]); "
                  "from hmco import reader_process; reader_process._spawned_main()")


def run(path: str, work, *args, fds=()):
    """work(path, *args) in a child process; its return value, or the exception it raised.

    `work` must be a module-level function of the hmco package (a fresh interpreter imports it by
    name); `fds`: descriptors of this process the child keeps under the same numbers (a fork keeps
    them all). FormatError when the child dies without an answer; RuntimeError when it was killed
    from outside."""
    own = []  # the descriptors opened here
    try:
        r, w = os.pipe()
        own += [r, w]
        data = _anonymous_file()
        own.append(data)
        err = _anonymous_file("hmco-reader-stderr")
        own.append(err)
        wait = _start(r, w, data, err, work, path, args, tuple(fds))
        os.close(w)
        own.remove(w)
        try:
            with os.fdopen(r, "rb") as f:
                own.remove(r)
                head = _receive(f)
            status = wait(kill=False)
        except BaseException:
            wait(kill=True)
            raise
        return _outcome(path, _unpickle(head, data), status, err)
    finally:
        for fd in own:
            os.close(fd)


def _start(r, w, data, err, work, path, args, fds=()):
    """Starts the child; returns wait(kill) -> its return code (−signal if a signal ended it)."""
    if can_fork():
        pid = os.fork()
        if pid == 0:  # the child: never returns into the caller's code
            try:
                os.close(r)
                _child(w, data, err, work, path, args)
            finally:
                os._exit(0)
        return _waiter(lambda: os.waitpid(pid, 0)[1], pid)
    proc = subprocess.Popen([sys.executable, "-c", _SPAWNED_CHILD, _PACKAGE_PARENT],
                            stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=err, pass_fds=(w, data, *fds))
    try:
        pickle.dump((w, data, work.__module__, work.__name__, path, args), proc.stdin, protocol=5)
        proc.stdin.close()
    except BrokenPipeError:
        pass
    return _waiter(lambda: (proc.wait(), proc.returncode)[1], proc.pid, encoded=False)


def can_fork() -> bool:
    """True when the child is a fork of this process (no other thread is alive), else it is a fresh
    interpreter."""
    return hasattr(os, "fork") and (threading.active_count() == 1 or not sys.executable)


def _anonymous_file(name: str = "hmco-reader-data") -> int:
    try:
        return os.memfd_create(name, os.MFD_CLOEXEC)
    except (AttributeError, OSError):
        with tempfile.TemporaryFile() as f:  # an unlinked file elsewhere
            return os.dup(f.fileno())


def _waiter(reap, pid, encoded=True):
    def wait(kill: bool) -> int:
        if kill:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        while True:
            try:
                status = reap()
                break
            except KeyboardInterrupt:  # reaped either way
                continue
            except ChildProcessError:
                return 0
        if not encoded:
            return status
        return -os.WTERMSIG(status) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)
    return wait


def _outcome(path, answer, returncode, err):
    from .errors import FormatError

    if isinstance(answer, tuple) and len(answer) == 3 and answer[0] in ("ok", "raise"):
        kind, value, caught = answer
        for message, category in caught:
            warnings.warn(message, category, stacklevel=3)
        if kind == "ok":
            return value
        raise value
    how = _how_it_ended(returncode, err)
    if returncode < 0 and -returncode in _FROM_OUTSIDE:
        raise RuntimeError(f"{path}: the process reading it was stopped ({how})")
    raise FormatError(f"{path}: libhdf5 failed while parsing the file ({how}): its HDF5 structure is malformed "
                      "although its checksum matches, so it is not a file hmco wrote (it was changed and "
                      "re-stamped, or crafted)")


def _how_it_ended(returncode, err) -> str:
    if returncode < 0:
        number = -returncode
        name = signal.strsignal(number) if hasattr(signal, "strsignal") else None
        how = f"signal {number}" + (f", {name}" if name else "")
    else:
        how = f"exit status {returncode}"
    try:
        said = os.pread(err, _STDERR_SHOWN, 0).decode("utf-8", "replace").split("\n", 1)[0]
    except OSError:
        said = ""
    said = "".join(c if c >= " " else " " for c in said).strip()
    return f"{how}: {said}" if said else how


def _child(w, data, err, work, path, args):
    """The child's side: the answer is ("ok", value, warnings) or ("raise", exception, warnings)."""
    import gc

    gc.disable()  # no finalizer of the parent's garbage (an h5py file open for writing) runs here
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    try:
        import faulthandler
        faulthandler.disable()  # a crash must end the child with its signal, nothing else
    except ImportError:
        pass
    try:
        import resource
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))  # a crafted file leaves no core dump behind
    except (ImportError, ValueError, OSError):
        pass
    os.dup2(err, 2)
    with warnings.catch_warnings(record=True) as caught:
        try:
            answer = ["ok", work(path, *args)]
        except BaseException as e:  # noqa: BLE001 -- every outcome goes back to the parent
            answer = ["raise", e]
    answer.append([(str(c.message), c.category) for c in caught])
    buffers = []
    try:
        head = pickle.dumps(tuple(answer), protocol=5, buffer_callback=buffers.append)
    except (pickle.PicklingError, TypeError, AttributeError, RecursionError):
        e = answer[1]
        buffers = []
        head = pickle.dumps(("raise", RuntimeError(f"{type(e).__name__}: {e}"), answer[2]), protocol=5)
    places = []
    at = 0
    for b in buffers:
        view = b.raw()
        for piece in range(0, view.nbytes, _PIECE):
            os.pwrite(data, view[piece:piece + _PIECE], at + piece)
        places.append((at, view.nbytes))
        at = (at + view.nbytes + _ALIGN - 1) // _ALIGN * _ALIGN
    with os.fdopen(w, "wb") as f:  # written last: a whole answer means the data file is complete
        f.write(struct.pack("<QQ", len(head), len(places)))
        f.write(head)
        f.write(b"".join(struct.pack("<QQ", o, n) for o, n in places))


def _receive(f):
    """(head, places) as the child sent them, or None when the pipe ended first (the child died)."""
    sizes = f.read(16)
    if len(sizes) != 16:
        return None
    head_bytes, count = struct.unpack("<QQ", sizes)
    head = f.read(head_bytes)
    table = f.read(16 * count)
    if len(head) != head_bytes or len(table) != 16 * count:
        return None
    return head, [struct.unpack_from("<QQ", table, 16 * i) for i in range(count)]


def _unpickle(received, data):
    """The answer, its arrays views of the data file mapped here; None if it is not whole."""
    if received is None:
        return None
    head, places = received
    size = os.fstat(data).st_size
    if any(o + n > size for o, n in places):
        return None
    view = memoryview(mmap.mmap(data, size)) if size else memoryview(bytearray())
    try:
        return pickle.loads(head, buffers=[view[o:o + n] for o, n in places])
    except Exception:  # noqa: BLE001 -- a garbled answer is none
        return None


def _spawned_main():
    """A fresh interpreter's side: the request comes on stdin."""
    import importlib

    w, data, module, name, path, args = pickle.load(sys.stdin.buffer)
    work = getattr(importlib.import_module(module), name)
    try:
        _child(w, data, 2, work, path, args)
    finally:
        os._exit(0)
