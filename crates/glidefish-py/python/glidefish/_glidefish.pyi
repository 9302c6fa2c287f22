"""Type stubs of the extension module (PyO3). Numbers are SI; strings carry units."""

from os import PathLike
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Quantity = Union[float, int, str]
ArrayLike = Union[Quantity, Sequence[float], npt.NDArray[np.float64]]
Schedule = Union[Quantity, Sequence[Tuple[Quantity, Quantity]]]

__version__: str

class SolveError(RuntimeError):
    """A computation failed; ``diagnostics`` holds ``kind``, ``message`` and the failure's fields."""

    diagnostics: Dict[str, Any]

class Vehicle:
    """A validated vehicle (SI inside) and the text of its TOML file."""

    @staticmethod
    def builtin(name: str) -> Vehicle: ...
    @staticmethod
    def builtin_names() -> List[str]: ...
    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> Vehicle: ...
    @staticmethod
    def from_toml(text: str, origin: str = "<string>") -> Vehicle: ...
    @staticmethod
    def resolve(name_or_path: str) -> Vehicle: ...
    def to_toml(self) -> str: ...
    def replace(self, **fields: Quantity) -> Vehicle:
        """A validated copy with fields set (key, or path with ``__`` for dots)."""
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def fields(self) -> Dict[str, float]: ...
    @property
    def warnings(self) -> List[str]: ...
    def info(self, name: str) -> Dict[str, Any]: ...
    def __getattr__(self, name: str) -> float: ...
    def glide(
        self,
        *,
        m0: Optional[Quantity] = None,
        r_p1: Optional[Quantity] = None,
        glide_angle: Optional[Quantity] = None,
        speed: Optional[Quantity] = None,
        damping: str = "trust-region",
        max_iterations: Optional[int] = None,
        tolerance: Optional[float] = None,
    ) -> Glide: ...
    def spiral(
        self,
        *,
        m0: Optional[Quantity] = None,
        r_p1: Optional[Quantity] = None,
        tail: Optional[Quantity] = None,
        curvature: Optional[Quantity] = None,
        torsion: Optional[Quantity] = None,
        speed: Optional[Quantity] = None,
        turn: float = 1.0,
        as_printed: bool = False,
        damping: str = "trust-region",
        max_iterations: Optional[int] = None,
        tolerance: Optional[float] = None,
    ) -> Spiral: ...
    def model(self) -> Model: ...

class Glide:
    """A steady glide (§4.1–4.2); every key of ``to_dict()`` is also an attribute."""

    eigenvalues: npt.NDArray[np.complex128]
    m0_kg: float
    r_p1_m: float
    theta_deg: float
    alpha_deg: float
    V_m_s: float
    glide_angle_deg: float
    stable: bool
    def to_dict(self) -> Dict[str, Any]: ...
    def __getattr__(self, name: str) -> Any: ...

class Spiral:
    """A steady spiral (§5.1–5.2) with its helix (§8.1); every key of ``to_dict()`` is also an attribute."""

    eigenvalues: npt.NDArray[np.complex128]
    eigenvalues_as_printed: Optional[npt.NDArray[np.complex128]]
    m0_kg: float
    r_p1_m: float
    tail_deg: float
    theta_deg: float
    phi_deg: float
    w3_rad_s: float
    V_m_s: float
    alpha_deg: float
    beta_deg: float
    curvature_per_m: float
    torsion_per_m: float
    R_m: float
    stable: bool
    iterations: int
    residual_norm: float
    def to_dict(self) -> Dict[str, Any]: ...
    def __getattr__(self, name: str) -> Any: ...

class Model:
    """The 6-DOF model of Chapter 3: state (13,) = position, quaternion, v, ω; u = (m0, r_p1, δ)."""

    def field(self, x: npt.ArrayLike, u: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def jacobian(self, x: npt.ArrayLike, u: npt.ArrayLike) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    @staticmethod
    def state(position: npt.ArrayLike, phi: float, theta: float, psi: float, velocity: npt.ArrayLike, rate: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

class PassivityController:
    def __init__(self, k_c: float = 1.0) -> None: ...
    def step(self, speed: float, glide_angle: float, t: float) -> float: ...
    def reset(self) -> None: ...
    equilibrium: Tuple[float, float, float]
    k_c: float

class PiController:
    def __init__(self, reference: Quantity, k_p: float = 0.5, k_i: float = 0.1, u_max: Optional[Quantity] = None) -> None: ...
    def step(self, speed: float, glide_angle: float, t: float) -> float: ...
    def reset(self) -> None: ...
    integral: float

class Observer:
    def __init__(self, q: Optional[npt.ArrayLike] = None, r: Optional[float] = None, x0: Optional[npt.ArrayLike] = None, max_step: float = 0.005) -> None: ...
    def step(self, t: float, pitch: float, u_applied: float) -> npt.NDArray[np.float64]: ...
    gain: npt.NDArray[np.float64]
    estimate: npt.NDArray[np.float64]

def quantity(field: str, value: Quantity, si_unit: str) -> float: ...
def _values(field: str, value: Any, si_unit: str) -> npt.NDArray[np.float64]: ...
def _simulate(vehicle: Optional[Vehicle] = None, scenario: Optional[str] = None, scenario_text: Optional[str] = None, **kwargs: Any) -> Tuple[Dict[str, npt.NDArray[np.float64]], Optional[Dict[str, Any]]]: ...
def _sweep_spiral(vehicle: Vehicle, m0: Any, r_p1: Any, tail: Any, grid: bool, damping: str = ..., max_iterations: Optional[int] = ..., tolerance: Optional[float] = ...) -> Dict[str, np.ndarray]: ...
def _sweep_glide(vehicle: Vehicle, m0: Any, r_p1: Any, grid: bool, damping: str = ..., max_iterations: Optional[int] = ..., tolerance: Optional[float] = ...) -> Dict[str, np.ndarray]: ...
def _spiral_repair(vehicle: Vehicle, chain_m0: Any, chain_r_p1: Any, chain_tail: Any, next_m0: Any, next_r_p1: Any, next_tail: Any, damping: str = ..., max_iterations: Optional[int] = ..., tolerance: Optional[float] = ...) -> Dict[str, np.ndarray]: ...
def _basin(vehicle: Vehicle, m0: Quantity, r_p1: Quantity, tail: Quantity, vary: Mapping[str, Any], **kwargs: Any) -> Dict[str, np.ndarray]: ...
def _newton_region(vehicle: Vehicle, m0: Quantity, r_p1: Quantity, tail: Quantity, vary: Mapping[str, Any], **kwargs: Any) -> Dict[str, np.ndarray]: ...
def _care(a: Any, b: Any, q: Any, r: Any, s: Any = None, form: str = "control") -> Dict[str, Any]: ...
def _table_5_2() -> Dict[str, Any]: ...
def _table_5_2_rows() -> List[Dict[str, Any]]: ...
