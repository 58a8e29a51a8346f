"""SIGINT and SIGTERM as an orderly stop of the node process (no rclpy here).

The node's ``main`` initialises rclpy without its signal handlers and installs
:data:`STOP_SIGNALS` instead, so a stop at any moment ends the same way -- the spin loop
returns, the node is destroyed, the context shut down, exit status 0:

* during the imports and ``rclpy.init``: the request is only noted, ``main`` then stops before
  building anything;
* while the node is built (ocean, hull, the kernel's compile or cache load: seconds):
  :class:`KeyboardInterrupt` is raised in the main thread, inside :meth:`StopSignals.interruptible`
  only, and the half-built node destroys itself;
* while spinning (running, paused, in a service call): the request is noted and the spin loop,
  which waits at most :data:`POLL_PERIOD` at a time, returns after the callback under way.

Signals blocked by whoever started the process are unblocked once the handlers are in place,
so a stop sent before Python even ran is honoured too.
"""
from __future__ import annotations

from contextlib import contextmanager
import signal
import threading
from typing import Any, Iterator

STOP_SIGNALS_HANDLED = (signal.SIGINT, signal.SIGTERM)
# s, longest wait of the spin loop between two looks at a stop request
POLL_PERIOD = 0.1


class StopSignals:
    """SIGINT/SIGTERM handlers that turn a signal into a stop request."""

    def __init__(self) -> None:
        self.requested = False     # a stop signal arrived
        self.signal_name = ''      # its name, e.g. 'SIGTERM'
        self._interruptible = False
        self._installed = False

    def install(self) -> None:
        """Handle SIGINT and SIGTERM from now on (main thread only; idempotent)."""
        if self._installed or threading.current_thread() is not threading.main_thread():
            return
        for number in STOP_SIGNALS_HANDLED:
            signal.signal(number, self._on_signal)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS_HANDLED)
        self._installed = True

    def _on_signal(self, number: int, frame: Any) -> None:
        self.requested = True
        self.signal_name = signal.Signals(number).name
        if self._interruptible:
            self._interruptible = False   # one KeyboardInterrupt per stop
            raise KeyboardInterrupt

    @contextmanager
    def interruptible(self) -> Iterator[None]:
        """A block a stop signal interrupts with KeyboardInterrupt (also one that came before)."""
        if self.requested:
            raise KeyboardInterrupt
        self._interruptible = True
        try:
            yield
        finally:
            self._interruptible = False


# The process' one set of handlers (signal handlers are per process).
STOP_SIGNALS = StopSignals()
