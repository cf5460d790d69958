"""Progress reporting of hjtab.build: a tqdm bar when tqdm is installed, else a text line."""
from __future__ import annotations

import sys
import time
from typing import Any, Callable, Optional


class TextProgress:
    """One redrawn line on a terminal, a plain line every few seconds otherwise (as `hjtab build`)."""

    def __init__(self, stream: Any = None, every: float = 5.0) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.every = 0.1 if self.tty else every
        self.last = 0.0
        self.start = time.monotonic()

    def sweep(self, situation: int, total: int, iteration: int, residual: float) -> None:
        now = time.monotonic()
        if now - self.last < self.every:
            return
        self.last = now
        line = (f"situation {situation + 1}/{total}: iteration {iteration}, residual {residual:.3e}, "
                f"{now - self.start:.1f} s")
        self.stream.write(("\r\033[K" + line) if self.tty else line + "\n")
        self.stream.flush()

    def done(self, situation: int, total: int, summary: dict) -> None:
        if self.tty:
            self.stream.write("\r\033[K")
        self.stream.write(f"situation {situation + 1}/{total}: {summary.get('termination', '')} after "
                          f"{summary.get('iterations', 0)} iterations, {summary.get('wall_seconds', 0.0):.2f} s\n")
        self.stream.flush()

    def close(self) -> None:
        pass


class TqdmProgress:
    """A tqdm bar over the situations, the current iteration and residual as its postfix."""

    def __init__(self, tqdm: Callable[..., Any]) -> None:
        self.tqdm = tqdm
        self.bar: Optional[Any] = None

    def sweep(self, situation: int, total: int, iteration: int, residual: float) -> None:
        if self.bar is None:
            self.bar = self.tqdm(total=total, desc="hjtab build", unit="situation")
        self.bar.set_postfix(iteration=iteration, residual=f"{residual:.2e}", refresh=False)
        self.bar.refresh()

    def done(self, situation: int, total: int, summary: dict) -> None:
        if self.bar is None:
            self.bar = self.tqdm(total=total, desc="hjtab build", unit="situation")
        self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def default_progress() -> Any:
    try:
        from tqdm.auto import tqdm  # type: ignore[import]
    except ImportError:
        return TextProgress()
    return TqdmProgress(tqdm)
