"""The LTI toolkit from Python: the continuous algebraic Riccati equation."""

from __future__ import annotations

from typing import Any, Dict, Optional

from . import _glidefish


def care(A: Any, B: Any, Q: Any, R: Any, S: Optional[Any] = None, *, form: str = "control") -> Dict[str, Any]:
    """Stabilising solution of the CARE, as ``glidefish lti care``.

    ``form="control"``: AᵀP + PA − (PB+S)R⁻¹(BᵀP+Sᵀ) + Q = 0, returns ``P``, the gain
    ``K`` = R⁻¹(BᵀP+Sᵀ) (closed loop A − BK). ``form="filter"`` (B is C): AP + PAᵀ −
    PCᵀR⁻¹CP + Q = 0 (6.36), returns ``P`` and ``H`` = PCᵀR⁻¹ (6.37). Also
    ``closed_loop_eigenvalues`` (complex), ``residual_frobenius``, ``residual_relative``,
    ``sign_iterations``, ``newton_steps``. Bad matrices (shapes, symmetry, definiteness)
    raise ``ValueError``; a solve that fails raises ``glidefish.SolveError``."""
    return _glidefish._care(A, B, Q, R, S, form=form)
