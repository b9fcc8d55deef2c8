"""Type stubs of the `peristome` extension module (python/src/lib.rs); maturin installs them
with a py.typed marker. The keys of every dict are those of the CLI's --json output, listed
with units in docs/outputs.md. `python/tests/test_stubs.py` checks that these stubs name
exactly what the module defines."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class Error(ValueError):
    """A mistake in a config, a model or an argument, with the CLI's message
    (file:line:column included)."""

class Surface:
    """A model config loaded with its model and checked, ready to study."""

    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def model(self) -> str: ...
    @property
    def config_text(self) -> str: ...
    @property
    def model_hash(self) -> str: ...
    @property
    def config_hash(self) -> str: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def s_range(self) -> Tuple[float, float]: ...
    def edges(self, s: float) -> Tuple[float, float]:
        """The edges (theta1, theta2) at s."""
    def measures(self) -> Dict[str, float]:
        """The `measures` of `peristome surface --json`: length, min_width, s_min_width,
        max_width, s_max_width, tilt, rib_height, relative_width, flaring, rib_prominence."""
    def area(self) -> float:
        """The area A, as `peristome surface --json` reports it."""
    def area_estimate(self) -> Dict[str, float]:
        """`area` and its error estimate `area_error`."""
    def probe(
        self, s: float, theta: float, sdot: float = 0.0, thetadot: float = 0.0
    ) -> Dict[str, Any]:
        """The keys of `peristome probe --json`."""
    def seeds(self, delta: float = 0.05, valleys: str = "true") -> npt.NDArray[np.float64]:
        """The (n, 2) seeds (s, theta) of a capture with spacing delta."""
    def capture(
        self,
        delta: float = 0.05,
        seeds: Optional[Union[npt.ArrayLike, Sequence[Sequence[float]]]] = None,
        valleys: str = "true",
    ) -> "Capture": ...
    def trajectory(
        self,
        s: float,
        theta: float,
        sdot: float = 0.0,
        thetadot: float = 0.0,
        dt: Optional[float] = None,
    ) -> Dict[str, Any]:
        """Arrays t, s, theta, sdot, thetadot, x, y, z, energy beside the keys of
        `peristome trajectory --json`."""
    def stability(
        self, mu: Optional[float] = None, grid: Tuple[int, int] = (121, 41)
    ) -> Dict[str, Any]:
        """The keys of `peristome stability --json` and the grid's arrays."""
    def mesh(
        self, grid: Tuple[int, int] = (121, 41), mu: Optional[float] = None
    ) -> Tuple[
        npt.NDArray[np.float64], npt.NDArray[np.int64], Dict[str, npt.NDArray[Any]]
    ]:
        """(vertices (n, 3), faces (m, 3), per-vertex fields)."""
    def with_changes(
        self,
        tilt: Optional[float] = None,
        flaring: Optional[float] = None,
        ribs: Optional[Mapping[str, float]] = None,
        constants: Optional[Mapping[str, float]] = None,
        parameters: Optional[Mapping[str, Sequence[float]]] = None,
    ) -> "Surface": ...
    def settings_dict(self) -> Dict[str, float]:
        """rtol, atol, t_max, max_reflections, max_steps of the config's [dynamics]."""

class Capture:
    """A finished capture: the summary (the keys of `peristome capture --json`) and one entry
    per seed in each array."""

    summary: Dict[str, Any]
    index: npt.NDArray[np.int64]
    s: npt.NDArray[np.float64]
    theta: npt.NDArray[np.float64]
    outcome: npt.NDArray[Any]
    reason: npt.NDArray[Any]
    time: npt.NDArray[np.float64]
    end: npt.NDArray[np.float64]
    end_point: npt.NDArray[np.float64]
    reflections: npt.NDArray[np.int64]
    seconds: float
    def __len__(self) -> int: ...

def load(path_or_preset_name: Optional[Union[str, PathLike[str]]] = None) -> Surface: ...
def loads(toml_text: str, file: str = "<string>") -> Surface: ...
def models() -> List[Dict[str, Any]]: ...
def presets() -> List[str]: ...
def prey(alpha: float = ..., rho: Optional[float] = None, mu: float = 0.1) -> Dict[str, Any]:
    """The keys of `peristome prey --json` (but `files`); alpha defaults to pi/4."""
