"""Checks of the command line's values before anything is computed.

- :func:`jobs` and :func:`port`: argparse ``type=`` functions for ``--jobs`` and ``--port``
  (their errors name the option through argparse);
- :func:`output_file` and :func:`output_dir`: every ``--out``, ``--plot``, ``--critical``
  and ``--checkpoint`` is checked to be writable before the computation starts, so a bad
  path fails at once with one line instead of after the whole run;
- :func:`one_line`: an exception as the one line ``bikestab: error: ...`` prints.
"""

from __future__ import annotations

import argparse
import errno
import math
import os
import tempfile
from pathlib import Path

#: Upper bound of ``--jobs`` (threads): far above any machine, far below an overflow.
MAX_JOBS = 4096


def _integer(text: str, what: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text[:40]!r} is not an integer ({what})") from None


def jobs(text: str) -> int:
    """``--jobs``: a thread count in 1..:data:`MAX_JOBS`.

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    int
        The number of threads.

    Examples
    --------
    >>> jobs("4")
    4
    >>> jobs("0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: 0 threads: must be 1..4096
    """
    n = _integer(text, f"threads, 1..{MAX_JOBS}")
    if not 1 <= n <= MAX_JOBS:
        shown = text if len(text) <= 24 else text[:21] + "..."
        raise argparse.ArgumentTypeError(f"{shown} threads: must be 1..{MAX_JOBS}")
    return n


def finite(text: str) -> float:
    """A finite real number (``--c-delta``, ``--speed``, ``--dt``, ...): not nan, inf or a
    value beyond the float range.

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    float
        The number.

    Examples
    --------
    >>> finite("1.5")
    1.5
    >>> finite("1e400")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: '1e400' is not a finite number
    """
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text[:40]!r} is not a number") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"{text[:40]!r} is not a finite number")
    return x


def port(text: str) -> int:
    """``--port``: a TCP port in 1..65535.

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    int
        The port.

    Examples
    --------
    >>> port("8050")
    8050
    >>> port("70000")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: 70000 is not a TCP port: must be 1..65535
    """
    n = _integer(text, "a TCP port, 1..65535")
    if not 1 <= n <= 65535:
        shown = text if len(text) <= 24 else text[:21] + "..."
        raise argparse.ArgumentTypeError(f"{shown} is not a TCP port: must be 1..65535")
    return n


def listen_address(host: str, port: int) -> None:
    """Check that a server can listen on ``host:port`` (the name resolves, the port is free
    and allowed), by binding a socket and closing it again.

    Parameters
    ----------
    host : str
        Address or host name (``--host``).
    port : int
        TCP port (``--port``).

    Returns
    -------
    None

    Raises
    ------
    ValueError
        One line naming the option and the reason.

    Examples
    --------
    >>> listen_address("no such host.invalid", 8050)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: --host 'no such host.invalid': not an address of this machine (...)
    """
    import socket

    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except (OSError, UnicodeError) as e:
        raise ValueError(f"--host {host!r}: not an address of this machine ({one_line(e)})") from None
    family, kind, proto, _, address = infos[0]
    with socket.socket(family, kind, proto) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(address)
        except OSError as e:
            raise ValueError(f"--host {host} --port {port}: cannot listen there ({e.strerror})") from None


def _writable_dir(d: Path, option: str, target: Path) -> None:
    """``d`` is a folder in which a file can be created: tried (a temporary file, removed),
    since permission bits do not tell for root, read-only mounts or pseudo file systems."""
    if not d.exists():
        raise ValueError(f"{option} {target}: folder {d} does not exist")
    if not d.is_dir():
        raise ValueError(f"{option} {target}: {d} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(dir=d, prefix=".bikestab-probe-")
    except OSError as e:
        raise ValueError(f"{option} {target}: folder {d} is not writable ({e.strerror})") from None
    os.close(fd)
    os.unlink(probe)


def output_file(path: str | os.PathLike[str] | None, option: str) -> None:
    """Check that ``path`` can be written as a file (the value of ``option``); None passes.

    The target must not be a folder; an existing file must be writable; otherwise its
    parent folder must exist and be writable.

    Parameters
    ----------
    path : str or path-like or None
        The option's value.
    option : str
        The option's name (``--out``), for the message.

    Returns
    -------
    None

    Raises
    ------
    ValueError
        One line naming the option, the path and what is wrong.

    Examples
    --------
    >>> output_file(None, "--out")
    >>> output_file("/nonexistent/x.csv", "--out")
    Traceback (most recent call last):
    ...
    ValueError: --out /nonexistent/x.csv: folder /nonexistent does not exist
    """
    if path is None:
        return
    p = Path(path)
    if str(path) == "" or p.is_dir():
        raise ValueError(f"{option} {str(path)!r}: is a folder, need a file name")
    if p.exists():
        try:
            with open(p, "ab"):  # opened for appending, nothing written: the file is unchanged
                pass
        except OSError as e:
            raise ValueError(f"{option} {p}: file is not writable ({e.strerror})") from None
        return
    _writable_dir(p.parent if str(p.parent) else Path("."), option, p)


def output_dir(path: str | os.PathLike[str] | None, option: str) -> None:
    """Check that ``path`` is, or can be created as, a writable folder; None passes.

    Parameters
    ----------
    path : str or path-like or None
        The option's value.
    option : str
        The option's name (``--checkpoint``), for the message.

    Returns
    -------
    None

    Raises
    ------
    ValueError
        One line naming the option, the path and what is wrong.

    Examples
    --------
    >>> output_dir("/dev/null", "--out")
    Traceback (most recent call last):
    ...
    ValueError: --out /dev/null: exists and is not a folder
    """
    if path is None:
        return
    p = Path(path)
    if p.exists():
        if not p.is_dir():
            raise ValueError(f"{option} {p}: exists and is not a folder")
        _writable_dir(p, option, p)
        return
    parent = p.absolute().parent
    while not parent.exists():
        parent = parent.parent
    _writable_dir(parent, option, p)


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8) to ``path``; an OSError names the file (a failed write on a
    full device says only "No space left on device" otherwise).

    Parameters
    ----------
    path : str or path-like
        The file.
    text : str
        Its content.

    Returns
    -------
    None

    Examples
    --------
    >>> write_text("/dev/full", "x")
    Traceback (most recent call last):
    ...
    OSError: [Errno 28] No space left on device: '/dev/full'
    """
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as e:
        if e.filename is not None:
            raise
        raise OSError(e.errno, e.strerror, str(path)) from None


def one_line(err: BaseException) -> str:
    """The message of ``err`` on one line (an OSError as its reason and file name).

    Parameters
    ----------
    err : BaseException
        The exception.

    Returns
    -------
    str
        Without line breaks.

    Examples
    --------
    >>> one_line(OSError(28, "No space left on device", "/dev/full"))
    '/dev/full: No space left on device'
    >>> one_line(ValueError("a\\nb"))
    'a; b'
    """
    if isinstance(err, OSError) and err.strerror:
        where = err.filename if err.filename is not None else ""
        text = f"{where}: {err.strerror}" if where else err.strerror
        if err.errno == errno.ENOSPC and not where:
            text = "no space left on the output device"
    else:
        text = str(err) or type(err).__name__
    return "; ".join(line.strip() for line in text.splitlines() if line.strip())
