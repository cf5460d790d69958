# Type stubs of hjtab.plot.
import os
from typing import Any, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
from matplotlib.figure import Figure

def value_slice(table: Any, axes: Tuple[int, int] = ..., at: Optional[Sequence[float]] = ..., *,
                state: Optional[Sequence[float]] = ..., controller: Any = ..., level: float = ...,
                levels: int = ..., ax: Any = ..., cmap: str = ..., title: Optional[str] = ...) -> Figure: ...
def trajectories(paths: Union[Mapping[str, Any], Sequence[Any]], obstacles: Iterable[Sequence[float]] = ..., *,
                 safety_distance: float = ..., targets: Iterable[Sequence[float]] = ..., ax: Any = ...,
                 title: str = ...) -> Figure: ...
def simulation(folder: Union[str, "os.PathLike[str]"], ax: Any = ...) -> Figure: ...
