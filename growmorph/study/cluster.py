"""Run a study on a Dask cluster: connect, check the workers, hand out an executor.

Dask's ``distributed`` is an optional dependency (``pip install
'growmorph[cluster]'``), imported only here and only when a scheduler is
asked for. Everything that can go wrong before the first task (the package
missing, the scheduler unreachable, no workers, workers without growmorph)
is said in one line naming the address and the fix, as a
:class:`ClusterError`.
"""

import re
from contextlib import contextmanager

from .. import __version__
from ..errors import GrowmorphError

__all__ = ["CONNECT_SECONDS", "ClusterError", "check_address", "dask_executor"]

#: Seconds to wait for the scheduler to answer, and then for a first worker.
CONNECT_SECONDS = 10.0
#: Dask's protocols that reach another machine (inproc:// is one process only).
PROTOCOLS = ("tcp", "tls", "ws", "wss", "ucx")
_ADDRESS = re.compile(r"(?:(?P<protocol>[a-z]+)://)?(?P<host>\[[0-9a-fA-F:.]+\]|[^\s:/\[\]]+)"
                      r"(?::(?P<port>\d{1,5}))?")


class ClusterError(GrowmorphError):
    """A Dask cluster cannot run the study: not installed, unreachable, no workers."""


def check_address(text: str) -> str:
    """A scheduler address as Dask takes it: ``[tcp://]host[:port]``.

    Raises
    ------
    ClusterError
        For another protocol, a port out of range, or text that is no address.
    """
    match = _ADDRESS.fullmatch(text.strip())
    if match is None:
        raise ClusterError(f"{text!r} is not a scheduler address; give one like "
                           "tcp://host:8786")
    if match["protocol"] and match["protocol"] not in PROTOCOLS:
        raise ClusterError(f"{text!r}: unknown protocol {match['protocol']}://; use one of "
                           f"{', '.join(p + '://' for p in PROTOCOLS)}")
    if match["port"] and not 0 < int(match["port"]) < 65536:
        raise ClusterError(f"{text!r}: port {match['port']} is out of range (1..65535)")
    return text.strip()


def _version():
    """growmorph's version on a worker (run there by ``client.run``)."""
    from growmorph import __version__ as here

    return here


@contextmanager
def dask_executor(address: str, timeout: float | None = None):
    """``with dask_executor("tcp://host:8786") as ex: compare(..., executor=ex)``.

    Connects a ``distributed.Client``, waits up to ``timeout`` seconds (default
    :data:`CONNECT_SECONDS`) for the scheduler and for one worker, and checks
    that the workers import the same growmorph; the client is closed on exit
    (the cluster stays up).

    Raises
    ------
    ClusterError
        One line naming ``address`` and what to do.
    """
    timeout = CONNECT_SECONDS if timeout is None else timeout
    address = check_address(address)
    try:
        from distributed import Client
    except ImportError as err:
        raise ClusterError("--scheduler runs the study on Dask, whose 'distributed' package "
                           "is not installed; install it with pip install "
                           "'growmorph[cluster]'") from err
    try:
        client = Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError) as err:
        raise ClusterError(f"cannot reach the Dask scheduler at {address} (no answer in "
                           f"{timeout:g} s); check the address, or start it on that machine "
                           f"with 'dask scheduler' and workers with 'dask worker {address}'") \
            from err
    try:
        _check_workers(client, address, timeout)
        yield client.get_executor()
    finally:
        client.close()


def _check_workers(client, address, timeout):
    try:
        client.wait_for_workers(1, timeout=timeout)
    except (OSError, TimeoutError) as err:
        raise ClusterError(f"the Dask scheduler at {address} has no workers (none joined in "
                           f"{timeout:g} s); start some with 'dask worker {address}'") from err
    try:
        versions = client.run(_version)
    except Exception as err:  # the workers cannot unpickle a growmorph function
        raise ClusterError(f"the Dask workers of {address} cannot import growmorph "
                           f"({type(err).__name__}: {err}); install growmorph {__version__} "
                           "where they run") from err
    other = sorted({v for v in versions.values() if v != __version__})
    if other:
        raise ClusterError(f"the Dask workers of {address} run growmorph {', '.join(other)}, "
                           f"this is {__version__}; install the same version on them")
