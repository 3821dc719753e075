"""Progress on stderr for anything slow, drawn by tqdm: one bar per command, shown from the start (or
after `delay` seconds, so quick runs stay quiet), with the elapsed time since the command began and
tqdm's estimate of what is left. A long command makes one bar and moves it through its stages
(`stage`), adding work as it learns of it (`add`, `track`), instead of a new bar per stage. In a log
(stderr not a terminal) it writes a line at most every few seconds.

`Progress.quiet()` is a bar that shows nothing (tests, and callers that pass progress=False)."""
from __future__ import annotations

import sys
import time

FORMAT = "{desc}{percentage:3.0f}%|{bar:24}| {n_fmt}/{total_fmt} [{elapsed} elapsed, ~{remaining} left]{postfix}"


class Progress:
    def __init__(self, total: int | None, label: str = "", stream=None, delay: float = 0.0, show: bool = True,
                 unit: str = "step"):
        self.stream = stream if stream is not None else sys.stderr
        self.label, self.unit, self.delay, self.show = label, unit, delay, show
        self.start = time.time()
        self.n, self.total_n, self.desc, self.postfix = 0, int(total or 0), label, ""
        self.bar = None  # the tqdm bar, made once `delay` has passed
        self.stages: dict[str, int] = {}
        self._sync()

    @classmethod
    def quiet(cls) -> "Progress":
        return cls(None, show=False)

    @property
    def done(self) -> int:
        return self.n

    @property
    def total(self) -> int:
        return self.total_n

    def _sync(self, final: bool = False) -> None:
        if not self.show:
            return
        if self.bar is None:
            if not final and time.time() - self.start < self.delay:
                return
            if final and self.delay and time.time() - self.start < self.delay:
                return  # a quick run: nothing to show
            from tqdm import tqdm

            tty = bool(getattr(self.stream, "isatty", lambda: False)())
            self.bar = tqdm(total=self.total_n or None, file=self.stream, leave=True, dynamic_ncols=True,
                            mininterval=0.2 if tty else 5.0, unit=self.unit, ascii=not tty, bar_format=FORMAT,
                            initial=self.n, desc=f"{self.desc}: " if self.desc else "")
            self.bar.start_t = self.start  # the elapsed time is the command's, not the bar's
            self.bar.set_description(self.desc, refresh=False)
        bar = self.bar
        if (bar.total or 0) != self.total_n:
            bar.total = self.total_n or None
        bar.set_description(self.desc, refresh=False)
        bar.set_postfix_str(self.postfix, refresh=False)
        if self.n != bar.n:
            bar.update(self.n - bar.n)
        elif final:
            bar.refresh()

    def add(self, n: int) -> None:
        """More work became known (e.g. the configurations after the planning)."""
        self.total_n += int(n)
        self._sync()

    def stage(self, text: str) -> None:
        """What the command does now (the bar's name stays, the stage follows it)."""
        self.desc = f"{self.label} {text}" if self.label else text
        self._sync()

    def step(self, text: str = "", n: int = 1) -> None:
        if text:
            self.postfix = text[:40]
        self.n += n
        self._sync()

    def update(self, done: int, text: str = "") -> None:
        self.step(text, max(0, done - self.n))

    def track(self, stage: str, done: int, total: int) -> None:
        """A callback's report (stage, done of total): a new stage adds its total to the bar's."""
        if stage not in self.stages:
            self.stages[stage] = 0
            self.total_n += int(total)
            self.stage(stage)
        self.step(n=max(0, done - self.stages[stage]))
        self.stages[stage] = max(self.stages[stage], done)

    def close(self) -> None:
        self._sync(final=True)
        if self.bar is not None:
            self.bar.close()
            self.bar = None
        self.show = False

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def bar_of(progress, total: int | None, label: str) -> Progress:
    """The caller's bar (a Progress), a new one (progress=True), or a quiet one (False/None)."""
    if isinstance(progress, (Progress, _Borrowed)):
        progress.add(total or 0)
        return _Borrowed(progress)
    return Progress(total, label) if progress else Progress.quiet()


class _Borrowed:
    """The caller's bar, lent to a stage: closing it is the caller's business."""

    def __init__(self, owner):
        self.owner = owner.owner if isinstance(owner, _Borrowed) else owner

    def __getattr__(self, name):
        return getattr(self.owner, name)

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        pass
