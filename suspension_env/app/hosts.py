"""Whether the address the page listens on is this machine only, and the warning when it is not.

The page has no authentication: anyone who can connect to it can run analyses on this machine's CPU.
Listening on a loopback address (``127.0.0.1``, ``::1``, ``localhost``) keeps it to this machine;
any other address (``0.0.0.0`` is every interface) opens it to the network, which
:func:`exposure_warning` says in so many words.
"""

from __future__ import annotations

import ipaddress
import socket


def is_loopback(host: str) -> bool:
    """Whether ``host`` (an address or a name) means this machine only: a loopback address, ``localhost``,
    or a name every address of which is a loopback address. An empty host means every interface."""
    if not isinstance(host, str):
        raise TypeError(f"host must be a string, got {type(host).__name__} {host!r}")
    name = host.strip().strip("[]")
    if not name:
        return False
    if name.lower().rstrip(".") == "localhost":
        return True
    try:
        return ipaddress.ip_address(name).is_loopback
    except ValueError:
        pass
    try:
        addresses = {str(info[4][0]) for info in socket.getaddrinfo(name, None)}
    except (OSError, UnicodeError):
        return False
    return bool(addresses) and all(ipaddress.ip_address(a.split("%", 1)[0]).is_loopback for a in addresses)


def exposure_warning(host: str, port: int) -> str | None:
    """The warning to print before listening on ``host:port``, or ``None`` for a loopback address."""
    if is_loopback(host):
        return None
    where = "every network interface of this machine" if host.strip() in ("", "0.0.0.0", "::", "[::]") else host
    return (f"WARNING: serving on {where} (--host {host}), port {port}. The page has no authentication: anyone "
            f"who can reach {host or '*'}:{port} can use it and this machine's CPU. Use --host 127.0.0.1 (the "
            "default) unless the network is trusted, or put an authenticating proxy in front.")
