"""gearhbm: the periodic vibration of spur gear pairs by harmonic balance
(He, Rook & Singh, ASME J. Mech. Des. 2008), computed by the Rust library.

>>> import numpy as np, gearhbm
>>> case = gearhbm.Case.from_toml("examples/cases/nasa-like.toml")   # doctest: +SKIP
>>> r = case.solve(2000.0)                  # pinion speed, rpm         # doctest: +SKIP
>>> r.dte.amplitude[:4]                     # |delta_1..4|, m           # doctest: +SKIP
>>> s = case.sweep(np.linspace(500, 6000, 100), harmonics=8)          # doctest: +SKIP
>>> s.dte_amplitude.shape                   # (speeds, harmonics)       # doctest: +SKIP

Units are SI (m, N, kg, s) with speeds in rpm and frequencies in Hz. See docs/python.md.
"""

from ._gearhbm import (
    NUMERIC_KEYS,
    Attractor,
    Attractors,
    Branch,
    Case,
    CaseError,
    Contact,
    CriticalSpeeds,
    Modes,
    Response,
    Series,
    StabilityMap,
    Sweep,
    Tongue,
    __version__,
    resolve_key,
)

__all__ = [
    "NUMERIC_KEYS",
    "Attractor",
    "Attractors",
    "Branch",
    "Case",
    "CaseError",
    "Contact",
    "CriticalSpeeds",
    "Modes",
    "Response",
    "Series",
    "StabilityMap",
    "Sweep",
    "Tongue",
    "__version__",
    "resolve_key",
]
