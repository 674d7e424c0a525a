# SPDX-License-Identifier: GPL-3.0-or-later
# Types of the meshmrf package (docstrings: help(meshmrf.label), docs/python.md).
from os import PathLike
from typing import Any, Callable, Literal, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class Error(ValueError): ...

ProgressCallback = Callable[[str, int, int, float], Any]
Option = Union[str, int, float, bool, None]

class Result:
    """The outcome of a labelling."""
    @property
    def labels(self) -> npt.NDArray[np.int32]: ...
    @property
    def regions(self) -> npt.NDArray[np.int32] | None: ...
    @property
    def report(self) -> dict[str, Any]: ...
    @property
    def confidence(self) -> npt.NDArray[np.float64] | None: ...

def read_mesh(path: str | PathLike[str]) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]: ...
def attribute(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    kind: str = "curvature",
    *,
    measure: str | None = None,
    radius: float | None = None,
    threads: int = 0,
) -> npt.NDArray[np.float64]: ...
def label(
    V: npt.ArrayLike,
    F: npt.ArrayLike,
    attribute: npt.ArrayLike | str,
    k: int | Literal["auto"],
    *,
    sites: Literal["vertex", "face", "edge"] = "vertex",
    seed: int = 1,
    confidence: bool = False,
    progress: ProgressCallback | None = None,
    **options: Option,
) -> Result: ...
def label_graph(
    cliques: npt.ArrayLike | Sequence[npt.ArrayLike],
    observations: npt.ArrayLike,
    k: int | Literal["auto"],
    *,
    seed: int = 1,
    weights: str | npt.ArrayLike | Sequence[npt.ArrayLike] | None = None,
    confidence: bool = False,
    progress: ProgressCallback | None = None,
    **options: Option,
) -> Result: ...
def segment(
    V: npt.ArrayLike, F: npt.ArrayLike, *, progress: ProgressCallback | None = None, **options: Option
) -> tuple[npt.NDArray[np.int32], npt.NDArray[np.int64], dict[str, Any]]: ...
def write_labels(path: str | PathLike[str], labels: npt.ArrayLike) -> None: ...
