"""How a project is to be loaded and run, as one value: the command line builds a `LoadOptions` and a
`Target` once, and every command, comparison and study takes them as they are (nothing re-derives
them from the arguments, nothing changes them on the way).

- `LoadOptions`: the -D defines, --lenient, --strict, --allow-outside folders, --allow-scripts and
  the lints the caller adds; `load(path)` loads a project with them.
- `Target`: a project file and the pipeline to run (None: the project's active one), parsed once from
  `PROJECT.xml#PIPELINE` and/or `--pipeline`.

Frozen and picklable (the studies send them to their worker processes). No OpenGL here."""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable, Iterable

from ..errors import NauscatError


@dataclass(frozen=True)
class LoadOptions:
    defines: tuple[tuple[str, float], ...] = ()
    lenient: bool = False
    strict: bool = False
    allow_outside: tuple[str, ...] = ()
    allow_scripts: bool = False
    lints: tuple[Callable, ...] = field(default=(), compare=False)

    @classmethod
    def of(cls, defines: Iterable[tuple[str, float]] | dict = (), lenient: bool = False, strict: bool = False,
           allow_outside: Iterable[str] = (), allow_scripts: bool = False, lints: Iterable[Callable] = ()):
        items = defines.items() if isinstance(defines, dict) else defines
        return cls(tuple((str(k), float(v)) for k, v in dict(items).items()), bool(lenient), bool(strict),
                   tuple(allow_outside), bool(allow_scripts), tuple(lints))

    def with_defines(self, defines: dict[str, float], replace_own: bool = False) -> "LoadOptions":
        """These options with `defines` on top of the own ones (or instead of them)."""
        base = {} if replace_own else dict(self.defines)
        return replace(self, defines=tuple({**base, **{k: float(v) for k, v in defines.items()}}.items()))

    def load(self, path: str, defines: dict[str, float] | None = None, only_defined: bool = False):
        """The project at `path` with these options and `defines` on top. With `only_defined`, the
        options' own defines apply where the project defines the constant (the studies load the
        methods of a folder, which need not all have every constant the user sets)."""
        from .loader import load

        own = dict(self.defines)
        if only_defined and own:
            declared = load(path, lenient=self.lenient, strict=self.strict, allow_outside=self.allow_outside)
            own = {k: v for k, v in own.items() if k in declared.constants}
        return load(path, defines={**own, **(defines or {})}, lenient=self.lenient, strict=self.strict,
                    lints=self.lints, allow_outside=self.allow_outside)


@dataclass(frozen=True)
class Target:
    path: str
    pipeline: str | None = None

    @classmethod
    def parse(cls, source: str, pipeline: str | None = None) -> "Target":
        """`PROJECT.xml#PIPELINE` (or any other path, as it is) and the --pipeline option; the two must agree."""
        from .loader import split_pipeline

        path, named = split_pipeline(str(source))
        if named and pipeline and named != pipeline:
            raise NauscatError(f"{source} names pipeline '{named}' but --pipeline says '{pipeline}': give one")
        return cls(path, named or pipeline)

    @property
    def is_project(self) -> bool:
        return self.path.lower().endswith(".xml")

    def with_pipeline(self, pipeline: str | None) -> "Target":
        return replace(self, pipeline=pipeline)

    def load(self, options: LoadOptions | None = None, defines: dict[str, float] | None = None):
        """The project, with its pipeline checked."""
        project = (options or LoadOptions()).load(self.path, defines)
        self.check(project)
        return project

    def check(self, project) -> None:
        if self.pipeline and self.pipeline not in [p.name for p in project.pipelines]:
            names = ", ".join(p.name for p in project.pipelines)
            raise NauscatError(f"pipeline '{self.pipeline}' is not defined; pipelines: {names}")

    def __str__(self) -> str:
        return self.path + (f"#{self.pipeline}" if self.pipeline else "")
