"""hjtab: Hamilton-Jacobi value-function tables for attainable-set MPC, from Python.

Tables are numpy-native: ``Table.values`` is a view of the node values (no copy; read-only
when mapped from a .hjt), grids follow numpy ``indexing="ij"``, and queries take (n, ndim)
arrays. See docs/python.md for a walk-through.
"""
from __future__ import annotations

import json
import os
from typing import Any, Callable, Mapping, Optional, Sequence, Union

from ._hjtab import (  # noqa: F401
    Axis,
    Controller,
    ControlStep,
    Error,
    Grid,
    Table,
    TableSet,
    __version__,
    add_cloud,
    codecs,
    compress,
    format_of,
    load,
    save,
    spec_to_toml,
)
from ._hjtab import _build
from ._progress import TextProgress, default_progress

__all__ = [
    "Axis", "add_cloud", "Controller", "ControlStep", "Error", "Grid", "Table", "TableSet", "build", "codecs",
    "compress", "format_of", "load", "save", "spec_to_toml", "__version__",
]

#: Extensions hjtab reads and writes (hjtab.load / hjtab.save), as `hjtab convert`.
FORMATS = (".hjt", ".npy", ".npz", ".h5", ".hdf5", ".mat", ".xml", ".txt", ".bin")

Table.metadata = property(lambda self: json.loads(self.metadata_json),  # type: ignore[attr-defined]
                          doc="The table's metadata (solver summary, units) as a dict")
TableSet.metadata = property(lambda self: json.loads(self.metadata_json),  # type: ignore[attr-defined]
                             doc="The set's metadata (model, solver settings, provenance) as a dict")

ProgressArg = Union[None, bool, Callable[[int, int, int, float], Any]]


def build(spec: Union[str, "os.PathLike[str]", Mapping[str, Any]], *, overrides: Sequence[str] = (),
          threads: Optional[int] = None, progress: ProgressArg = True) -> TableSet:
    """Solves every typified situation of a spec (docs/spec.md) into a TableSet, as `hjtab build`.

    spec: a TOML file path, or a dict with exactly the keys of the TOML spec (None values are
    left out). overrides: "key.path=value" strings, as `--set`. threads: OpenMP threads (results
    do not depend on it). progress: True for a tqdm bar (if tqdm is installed, else a text
    line on stderr), False/None for silence, or a callable f(situation, total, iteration,
    residual) called during each solve. The GIL is released while solving.
    """
    if isinstance(spec, Mapping):
        text, source = spec_to_toml(dict(spec)), "<dict>"
    elif isinstance(spec, (str, os.PathLike)):
        source = os.fspath(spec)
        try:
            with open(source, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise Error(f"{source}: cannot read the spec file ({e.strerror})") from None
    else:
        raise TypeError(f"spec: expected a path or a dict, got {type(spec).__name__}")
    reporter: Any = None
    if progress is True:
        reporter = default_progress()
    elif callable(progress):
        on_sweep, on_done = progress, None
    elif progress not in (False, None):
        raise TypeError("progress: expected True, False, None or a callable")
    if reporter is not None:
        on_sweep = reporter.sweep
        on_done = (lambda k, total, meta: reporter.done(k, total, json.loads(meta)))
    elif not callable(progress):
        on_sweep, on_done = None, None
    try:
        return _build(text, source, list(overrides), int(threads or 0), on_sweep, on_done)
    finally:
        if reporter is not None:
            reporter.close()


def __getattr__(name: str) -> Any:
    if name == "plot":  # matplotlib is imported only when plots are asked for
        import importlib
        return importlib.import_module(".plot", __name__)
    raise AttributeError(f"module 'hjtab' has no attribute '{name}'")


del TextProgress
