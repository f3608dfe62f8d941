"""A progress bar on standard error for long runs (standard output stays parseable)."""

from __future__ import annotations

import sys
import time


class ProgressBar:
    """``bar(done, total, what)`` redraws one line on a terminal; elsewhere (a log, CI) it
    writes a line each tenth of the way, so a log stays short."""

    def __init__(self, label: str, stream=None, width: int = 30):
        self.label = label
        self.stream = stream or sys.stderr
        self.width = width
        self.started = time.perf_counter()
        self.tenth = -1
        self.interactive = hasattr(self.stream, "isatty") and self.stream.isatty()

    def __call__(self, done: int, total: int, what: str = "") -> None:
        share = done / total if total else 1.0
        elapsed = time.perf_counter() - self.started
        left = elapsed / done * (total - done) if done else 0.0
        filled = int(share * self.width)
        line = (f"{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {done}/{total} "
                f"{elapsed:.0f} s, about {left:.0f} s left" + (f" - {what}" if what else ""))
        if self.interactive:
            self.stream.write("\r" + line[:120].ljust(120) + ("\n" if done >= total else ""))
        elif int(share * 10) > self.tenth or done >= total:
            self.tenth = int(share * 10)
            self.stream.write(line + "\n")
        self.stream.flush()
