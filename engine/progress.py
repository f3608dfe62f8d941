"""Progress on standard error for long runs (standard output stays parseable), and ``--quiet``.

On a terminal the bar is tqdm's (the terminal's width, a smoothed estimate of the time left);
elsewhere (a log, CI) one plain line each tenth of the way, so a two-hour run's log shows where
it is and stays short (docs/decisions.md); with ``--quiet`` (:func:`set_quiet`) nothing, and
no notices either (:func:`notice`). Warnings and errors are never silenced.
"""

from __future__ import annotations

import sys
import time

_QUIET = False


def set_quiet(quiet: bool) -> None:
    """Silence (or not) progress and notices for the rest of the command."""
    global _QUIET
    _QUIET = bool(quiet)


def notice(message: str) -> None:
    """A line for the user on standard error (``manip: ...``), unless ``--quiet``."""
    if not _QUIET:
        print(f"manip: {message}", file=sys.stderr, flush=True)


class ProgressBar:
    """``bar(done, total, what)``: tqdm's bar on a terminal; elsewhere a line each tenth of the
    way; nothing with ``--quiet``."""

    def __init__(self, label: str, stream=None, width: int = 30):
        self.label = label
        self.stream = stream or sys.stderr
        self.width = width
        self.started = time.perf_counter()
        self.first = None   # (time, done) of the first report: the rate is measured from it
        self.tenth = -1
        self.interactive = hasattr(self.stream, "isatty") and self.stream.isatty()
        self._bar = None

    def __call__(self, done: int, total: int, what: str = "") -> None:
        if _QUIET:
            return
        if self.interactive:
            self._terminal(done, total, what)
            return
        now = time.perf_counter()
        if self.first is None:
            self.first = (now, done)
        share = done / total if total else 1.0
        if int(share * 10) > self.tenth or done >= total:
            self.tenth = int(share * 10)
            elapsed = now - self.started
            filled = int(share * self.width)
            self.stream.write(f"{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {done}/{total} "
                              f"{elapsed:.0f} s, {self._left(now, done, total)}" + (f" - {what}" if what else "") + "\n")
            self.stream.flush()

    def _left(self, now: float, done: int, total: int) -> str:
        """The time left at the rate since the first report: what came before it (a cluster
        starting, the knowledge base loading, the first job) says nothing of the rate, and an
        estimate from the first job alone was 70 hours for a run of 20 minutes."""
        since, done_then = self.first
        if done >= total:
            return "done"
        if done <= done_then or now <= since:
            return "time left not known yet"
        return f"about {(now - since) / (done - done_then) * (total - done):.0f} s left"

    def _terminal(self, done: int, total: int, what: str) -> None:
        from tqdm import tqdm

        if self._bar is None:
            self._bar = tqdm(total=total, desc=self.label, file=self.stream, dynamic_ncols=True, smoothing=0.1)
        self._bar.total = total
        self._bar.update(done - self._bar.n)
        if what:
            self._bar.set_postfix_str(what, refresh=False)
        if done >= total:
            self._bar.close()
