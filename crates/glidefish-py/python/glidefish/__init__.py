"""glidefish: gliding robotic fish from Python.

Steady glides and spirals with their stability, sweeps over numpy arrays, 6-DOF simulation,
basin-of-attraction and Newton-region maps, the model's vector field and Jacobians, the
Riccati solver and the Chapter 6 flight code, after F. Zhang's dissertation *Modeling, Design
and Control of Gliding Robotic Fish*. Every computation is the Rust library's
(crates/glidefish); this package converts arguments and results.

Units: numbers are SI (kg, m, s, rad); strings carry a unit exactly as on the command line
(``"30g"``, ``"0.5cm"``, ``"45deg"``, ``"120s"``) and, for array arguments, lists and ranges
(``"10g..40g:5g"``, ``"-80deg..80deg:21"``). Result keys name their unit (``theta_deg``,
``V_m_s``). Bad input raises ``ValueError`` with the library's message naming the field; a
failed computation raises :class:`SolveError`, whose ``diagnostics`` dict says what the
library reported.

>>> import glidefish as gf
>>> v = gf.Vehicle.builtin("miniature-glider")
>>> s = v.spiral(m0="30g", r_p1="0.5cm", tail="45deg")
>>> round(s.theta_deg, 2), bool(s.stable)
(-42.12, True)
"""

from __future__ import annotations

from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Union

import numpy as np

from . import _glidefish
from ._glidefish import Glide, Model, SolveError, Spiral, Vehicle, quantity

__all__ = [
    "Vehicle",
    "Glide",
    "Spiral",
    "Model",
    "SolveError",
    "quantity",
    "values",
    "sweep_spiral",
    "sweep_glide",
    "simulate",
    "basin",
    "newton_region",
    "table_5_2",
    "lti",
    "control",
    "CSV_COLUMNS",
]
__version__ = _glidefish.__version__

#: The columns of a simulation, in the order of the CLI's CSV (``glidefish simulate --out``).
CSV_COLUMNS = (
    "t_s", "x_m", "y_m", "z_m", "phi_deg", "theta_deg", "psi_deg", "v1_m_s", "v2_m_s", "v3_m_s",
    "w1_rad_s", "w2_rad_s", "w3_rad_s", "alpha_deg", "beta_deg", "V_m_s", "glide_angle_deg",
    "depth_rate_m_s", "yaw_rate_rad_s", "m0_kg", "r_p1_m", "tail_deg", "m0_cmd_kg", "r_p1_cmd_m",
    "tail_cmd_deg", "q0", "q1", "q2", "q3",
)

VehicleLike = Union[Vehicle, str]


def _vehicle(v: VehicleLike) -> Vehicle:
    if isinstance(v, Vehicle):
        return v
    if isinstance(v, str):
        return Vehicle.resolve(v)
    raise ValueError(f"vehicle: expected a glidefish.Vehicle or a built-in name or file path, got {type(v).__name__}")


def values(field: str, value: Any, si_unit: str) -> np.ndarray:
    """Values of an array argument in SI: a string with units (``"30g"``, ``"10g,20g"``,
    ``"10g..40g:5g"``) or numbers (SI, any shape). ``si_unit`` names the dimension
    (``"kg"``, ``"m"``, ``"rad"``, ``"m/s"``, ``"1/m"``, ``"s"``)."""
    return _glidefish._values(field, value, si_unit)


def _frame(d: Mapping[str, np.ndarray]):
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("as_frame=True needs pandas (pip install pandas)") from e
    return pd.DataFrame({k: np.ravel(v) for k, v in d.items()})


def _sweep_inputs(names: Sequence[str], arrays: Sequence[Any], units: Sequence[str], grid: bool):
    vals = [values(n, a, u) for n, a, u in zip(names, arrays, units)]
    if grid:
        for n, v in zip(names, vals):
            if v.ndim > 1:
                raise ValueError(f"{n}: a Cartesian sweep takes 1-D arrays (or scalars), got shape {v.shape}")
        flat = [np.atleast_1d(v) for v in vals]
        return flat, tuple(len(v) for v in flat)
    try:
        b = np.broadcast_arrays(*vals)
    except ValueError:
        shapes = ", ".join(f"{n} {v.shape}" for n, v in zip(names, vals))
        raise ValueError(f"{', '.join(names)}: shapes {shapes} cannot be broadcast together (use grid=True for the Cartesian product)") from None
    shape = b[0].shape
    return [np.ascontiguousarray(x).ravel() for x in b], shape


def _reshape(d: Dict[str, np.ndarray], shape) -> Dict[str, np.ndarray]:
    return {k: v.reshape(shape) for k, v in d.items()}


def sweep_spiral(
    vehicle: VehicleLike,
    m0: Any,
    r_p1: Any,
    tail: Any,
    *,
    grid: bool = False,
    as_frame: bool = False,
    damping: str = "trust-region",
    max_iterations: Optional[int] = None,
    tolerance: Optional[float] = None,
):
    """Steady spirals over arrays of controls, on all cores with the GIL released.

    ``grid=False`` broadcasts ``m0``, ``r_p1``, ``tail`` against each other (numpy rules) and
    solves each point, in C order, continuing from its predecessor
    (``equilibrium::sweep::spiral_list``); ``grid=True`` takes 1-D arrays and solves their
    Cartesian product (``spiral_grid``: snake order, chains of 1,024 points), the result
    shaped (len(m0), len(r_p1), len(tail)). Returns a dict of arrays (``m0_kg``, ``r_p1_m``,
    ``tail_rad``, ``theta_deg``, ``phi_deg``, ``w3_rad_s``, ``V_m_s``, ``alpha_deg``,
    ``beta_deg``, ``V_vertical_m_s``, ``R_m``, ``curvature_per_m``, ``torsion_per_m``, ...,
    ``stable``, ``converged``, ``error``), NaN where a point was not solved; a pandas
    DataFrame (flattened) with ``as_frame=True``.
    """
    v = _vehicle(vehicle)
    (a, b, c), shape = _sweep_inputs(("m0", "r_p1", "tail"), (m0, r_p1, tail), ("kg", "m", "rad"), grid)
    d = _glidefish._sweep_spiral(v, a, b, c, grid, damping=damping, max_iterations=max_iterations, tolerance=tolerance)
    d = _reshape(d, shape)
    return _frame(d) if as_frame else d


def sweep_glide(
    vehicle: VehicleLike,
    m0: Any,
    r_p1: Any,
    *,
    grid: bool = False,
    as_frame: bool = False,
    damping: str = "trust-region",
    max_iterations: Optional[int] = None,
    tolerance: Optional[float] = None,
):
    """Steady glides over arrays of (m0, r_p1); as :func:`sweep_spiral` (``grid`` shapes the
    result (len(m0), len(r_p1))). Keys: ``m0_kg``, ``r_p1_m``, ``V_m_s``, ``alpha_deg``,
    ``theta_deg``, ``glide_angle_deg``, ``V_h_m_s``, ``V_v_m_s``, ..., ``stable``,
    ``converged``, ``error``."""
    v = _vehicle(vehicle)
    (a, b), shape = _sweep_inputs(("m0", "r_p1"), (m0, r_p1), ("kg", "m"), grid)
    d = _glidefish._sweep_glide(v, a, b, grid, damping=damping, max_iterations=max_iterations, tolerance=tolerance)
    d = _reshape(d, shape)
    return _frame(d) if as_frame else d


def simulate(
    vehicle: Optional[VehicleLike] = None,
    scenario: Optional[str] = None,
    *,
    scenario_text: Optional[str] = None,
    m0: Any = None,
    r_p1: Any = None,
    tail: Any = None,
    duration: Any = None,
    sample: Any = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    theta0: Any = None,
    phi0: Any = None,
    speed0: Any = None,
    yaw_rate0: Any = None,
    depth_limit: Any = None,
    stop_at_surface: bool = False,
    as_frame: bool = False,
    summary: bool = False,
):
    """Simulate the 6-DOF model, as ``glidefish simulate`` does.

    ``scenario`` is a scenario file (docs/scenario-file.md: schedules, initial state,
    tolerances, stop rules, currents, a yaw moment), or give its text as ``scenario_text``;
    the keywords override it as the CLI's flags do. Without either, the run starts from the
    dissertation's spiral initial state at m0 = 30 g, r_p1 = 0.5 cm, tail 45° for 120 s. A
    control is a quantity or a schedule ``[(t, value), ...]`` (piecewise linear, e.g.
    ``tail=[("0s", "0deg"), ("30s", "45deg")]``).

    Returns a dict of arrays keyed like the CSV columns (:data:`CSV_COLUMNS`), or a pandas
    DataFrame with ``as_frame=True``; with ``summary=True`` a pair (data, summary) where
    summary is the CLI's ``--format json`` summary (final sample, stop reason, steps, the
    long-time motion).
    """
    v = None if vehicle is None else _vehicle(vehicle)
    d, s = _glidefish._simulate(
        v, scenario, scenario_text, m0=m0, r_p1=r_p1, tail=tail, duration=duration, sample=sample,
        rtol=rtol, atol=atol, theta0=theta0, phi0=phi0, speed0=speed0, yaw_rate0=yaw_rate0,
        depth_limit=depth_limit, stop_at_surface=stop_at_surface, summary=summary,
    )
    out = _frame(d) if as_frame else d
    return (out, s) if summary else out


def basin(
    vehicle: VehicleLike = "miniature-glider",
    *,
    m0: Any = "30g",
    r_p1: Any = "0.5cm",
    tail: Any = "45deg",
    vary: Mapping[str, Any],
    random: Optional[int] = None,
    seed: int = 1,
    max_time: Any = "200s",
    dwell: Any = "5s",
    band: Sequence[Any] = ("0.5deg", "0.005m/s", "0.01rad/s"),
    check_interval: Any = "0.1s",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    block: int = 2048,
    start: int = 0,
    stop: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
    as_frame: bool = False,
):
    """The basin of attraction of the steady spiral at (m0, r_p1, tail) with convergence
    times (§5.2.4, Figs 5.2–5.3), as ``glidefish basin``.

    ``vary`` maps one to three initial-state components (phi, theta, psi, v1, v2, v3, w1, w2,
    w3) to a range string (``"-80deg..80deg:21"``) or SI values; the grid is their Cartesian
    product (last fastest), or ``random`` points drawn in their box. Rows ``start..stop`` only
    if given (rows are a function of their index: the parts of a split map are the whole
    map's rows). ``progress(done, total)`` is called after each block of ``block`` rows; an
    exception in it (or Ctrl-C) stops the run. Returns a dict of arrays under the CSV's
    columns (``index``, ``phi0_deg``, ..., ``converged``, ``ending``, ``time_s``, ``final_*``,
    ``steps``), or a DataFrame.
    """
    d = _glidefish._basin(
        _vehicle(vehicle), m0, r_p1, tail, dict(vary), random=random, seed=seed, max_time=max_time,
        dwell=dwell, band=tuple(band), check_interval=check_interval, rtol=rtol, atol=atol,
        block=block, start=start, stop=stop, progress=progress,
    )
    return _frame(d) if as_frame else d


def newton_region(
    vehicle: VehicleLike = "miniature-glider",
    *,
    m0: Any = "30g",
    r_p1: Any = "0.5cm",
    tail: Any = "45deg",
    vary: Mapping[str, Any],
    method: str = "both",
    max_iterations: int = 50,
    block: int = 2048,
    start: int = 0,
    stop: Optional[int] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
    as_frame: bool = False,
):
    """Newton's convergence region for the steady spiral (§5.2.2, Fig 5.1), as
    ``glidefish newton-region``: ``vary`` maps guess components (theta, phi, w3, V, alpha,
    beta) to ranges; ``method`` is "plain" (eq 5.16), "damped" (trust region) or "both".
    Columns per method: ``*_outcome`` (0 target, 1 other physical root, 2 non-physical, 3
    failed), ``*_reason``, ``*_iterations``, ``*_residual`` and the root found."""
    d = _glidefish._newton_region(
        _vehicle(vehicle), m0, r_p1, tail, dict(vary), method=method, max_iterations=max_iterations,
        block=block, start=start, stop=stop, progress=progress,
    )
    return _frame(d) if as_frame else d


def table_5_2(*, raw: bool = False, as_frame: bool = False):
    """Table 5.2 recomputed (``study::table_5_2``) beside the printed values: one flat record
    per row (the library's ``FlatRow``, which ``glidefish reproduce table-5.2 --format json``
    writes too), keys ``m0_kg``, ``r_p1_m``, ``delta_deg``, ``theta_deg_table``,
    ``theta_deg``, ``dtheta_deg``, ..., ``stable``, ``flagged``. ``raw=True`` gives the
    library's nested result (rows, notes, failures)."""
    if raw:
        return _glidefish._table_5_2()
    rows = _glidefish._table_5_2_rows()
    if as_frame:
        import pandas as pd

        return pd.DataFrame(rows)
    return rows


from . import control, lti  # noqa: E402  (submodules need the names above)
