"""Dask scheduler addresses (``--scheduler ADDR``, ``simulate_many(client="...")``).

:func:`check_scheduler_address` refuses a malformed address with one line before any work (and
before :mod:`distributed` is imported), e.g. ``bogus`` (no port) or ``tcp://host:99999``.
"""

from __future__ import annotations

import re

from cditm.errors import ConfigError

SCHEMES = ("tcp", "tls", "ucx", "ws", "wss")
_HOST_PORT = re.compile(r"(?:(?P<scheme>[a-z]+)://)?(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+)"
                        r":(?P<port>\d{1,5})")
EXAMPLE = "tcp://HOST:8786"


def check_scheduler_address(address: str) -> str:
    """``address`` if it is ``[SCHEME://]HOST:PORT`` (SCHEME one of :data:`SCHEMES`) or
    ``inproc://...``; otherwise a one-line :class:`~cditm.errors.ConfigError`."""
    if not isinstance(address, str):
        raise ConfigError(f"scheduler address {address!r} is not a string; give {EXAMPLE}")
    text = address.strip()
    if text.startswith("inproc://") and len(text) > len("inproc://"):
        return text
    m = _HOST_PORT.fullmatch(text)
    if m is None:
        raise ConfigError(f"scheduler address {address!r} is not of the form "
                          f"[SCHEME://]HOST:PORT; give e.g. {EXAMPLE}")
    if m["scheme"] is not None and m["scheme"] not in SCHEMES:
        raise ConfigError(f"scheduler address {address!r}: unknown scheme {m['scheme']!r}; "
                          f"allowed: {', '.join(SCHEMES)}, inproc")
    if not 1 <= int(m["port"]) <= 65535:
        raise ConfigError(f"scheduler address {address!r}: port {m['port']} is out of range; "
                          "allowed: 1-65535")
    return text
