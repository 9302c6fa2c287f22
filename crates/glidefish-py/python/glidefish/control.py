"""The Chapter 6 flight code as objects with a ``step`` method, on the sagittal model of
§6.2.3 about its open-loop equilibrium.

- :class:`PassivityController` — the passivity-based law (6.27)–(6.30), gain ``k_c``;
  ``step(speed, glide_angle, t)`` → u_δ (rad).
- :class:`PiController` — the P/PI baseline of §6.4.3 (``k_i=0`` for P), saturation
  ``u_max`` and anti-windup; ``step(speed, glide_angle, t)`` → u_δ (rad).
- :class:`Observer` — the output observer (6.34)–(6.35) with the gain H0 of the filter
  Riccati equation (6.36)–(6.37); ``step(t, pitch, u_applied)`` → the estimate
  (V, θ_g, α, ω2).
"""

from ._glidefish import Observer, PassivityController, PiController

__all__ = ["PassivityController", "PiController", "Observer"]
