"""A long C++ call (a batch, a frequency sweep, one long run) in a worker thread, the GIL
released: the caller's thread shows progress and turns Ctrl-C into a cancel (a single run,
which reports no progress and cannot be cancelled, shows its elapsed time). The one place
for both."""

from __future__ import annotations

import sys
import threading
from typing import Callable, Generic, List, Optional, TypeVar

from . import _core

_T = TypeVar("_T")


def show_progress(progress: Optional[bool]) -> bool:
    """``progress``: True, False, or None (the default everywhere): a bar only when stderr
    is a terminal, so a log file or CI output gets none of its redraws."""
    if progress is None:
        isatty = getattr(sys.stderr, "isatty", None)
        return bool(isatty and isatty())
    if not isinstance(progress, bool):
        raise ValueError(f"progress: expected True, False or None (a bar on a terminal only), got {progress!r}")
    return progress


def run_with_activity(call: Callable[[], _T], *, desc: str, progress: Optional[bool]) -> _T:
    """``call()``, one C++ run that reports no progress: with ``progress`` (see
    :func:`show_progress`) in a worker thread under a bar of the elapsed time, else right
    here. Ctrl-C waits for the run to end (it cannot be cancelled), then raises."""
    if not show_progress(progress):
        return call()
    return run_cancellable(call, None, total=None, desc=desc, unit="s", progress=True, name="hydrolink-run")


class Background(Generic[_T]):
    """``call()`` started now in a daemon thread (a C++ call that releases the GIL): the
    caller goes on meanwhile and collects it with :meth:`wait` and :meth:`result`."""

    def __init__(self, call: Callable[[], _T], name: str) -> None:
        self._out: List[_T] = []
        self._err: List[BaseException] = []
        # Set by the worker when the C++ call has returned. Not Thread.join/is_alive: a
        # KeyboardInterrupt landing inside Thread.join() makes CPython (3.11) mark a running
        # thread as stopped (the bpo-45274 handling releases the thread's own lock), so the
        # call went on after Ctrl-C and the interpreter aborted at exit ("terminate called
        # without an active exception") when that daemon thread tried to retake the GIL.
        self.finished = threading.Event()

        def run() -> None:
            try:
                self._out.append(call())
            except BaseException as e:  # re-raised in the caller's thread
                self._err.append(e)
            finally:
                self.finished.set()

        self._thread = threading.Thread(target=run, name=name, daemon=True)
        self._thread.start()

    def wait(self, timeout: float) -> bool:
        """True once the call has returned (waits at most ``timeout`` s)."""
        return self.finished.wait(timeout)

    def stop(self, control: Optional[_core.SweepControl]) -> None:
        """Cancel the call (``control``: the SweepControl it reports to) and wait for it to
        return, however often Ctrl-C is pressed meanwhile."""
        if control is not None:
            control.cancel()  # each C++ worker stops at its next step boundary
        _wait_uninterrupted(self.finished)

    def result(self) -> _T:
        """What the call returned (it has: :meth:`wait` was True); raises what it raised."""
        self._thread.join()  # the C++ call has returned: only the thread's Python epilogue is left
        if self._err:
            raise self._err[0]
        return self._out[0]


def run_cancellable(call: Callable[[], _T], control: Optional[_core.SweepControl], *, total: Optional[int],
                    desc: str, unit: str, progress: Optional[bool], name: str) -> _T:
    """``call()`` in a daemon thread; ``control`` is the core's SweepControl (``done``,
    ``cancel()``) the call reports to (None: a call that reports nothing, under a bar of the
    elapsed time). Returns what the call returned, raises what it raised; Ctrl-C cancels it,
    waits for it to return, and raises KeyboardInterrupt."""
    worker = Background(call, name)
    bar = None
    if show_progress(progress):
        from tqdm.auto import tqdm

        bar = (tqdm(total=total, desc=desc, unit=unit, leave=False) if control is not None
               else tqdm(desc=desc, leave=False, bar_format="{desc}: {elapsed} elapsed"))
    try:
        while not worker.wait(0.05):
            if bar is not None:
                if control is not None:
                    bar.n = control.done
                bar.refresh()
    except KeyboardInterrupt:
        worker.stop(control)
        raise
    finally:
        if bar is not None:
            if control is not None:
                bar.n = control.done
            bar.close()
    return worker.result()


def _wait_uninterrupted(event: threading.Event) -> None:
    """Wait for a cancelled call to return, however often Ctrl-C is pressed meanwhile: a
    call left running in C++ would crash the interpreter at exit."""
    while True:
        try:
            if event.wait(0.05):
                return
        except KeyboardInterrupt:
            continue
