"""Type stubs of the extension module `gearhbm._gearhbm` (re-exported by `gearhbm`).

Units are SI: m, N, kg, s, N/m; speeds in rpm, frequencies in Hz, phases in rad.
Harmonic `q` of every series is `q × fundamental_hz` (the mesh frequency divided by the
subharmonic index ν; with ν = 1 harmonic q is mesh order q).
"""

import os
from typing import Any, Callable, Literal, Mapping, TypedDict, Union, final

from typing_extensions import Unpack

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "CaseError",
    "NUMERIC_KEYS",
    "Case",
    "Response",
    "Contact",
    "Series",
    "Sweep",
    "Branch",
    "Attractors",
    "Attractor",
    "StabilityMap",
    "Tongue",
    "Modes",
    "CriticalSpeeds",
    "resolve_key",
]

__version__: str

NUMERIC_KEYS: tuple[str, ...]
"""The numeric keys of the case file by dotted name (`"mesh.friction_coefficient"`)."""

_Method = Literal["fixed", "galerkin", "collocation", "time"]
_Coefficients = Literal["exact", "truncated"]
_Model = Literal["sdof", "6dof"]
_Order = Union[int, Literal["auto"]]
_FloatArray = npt.NDArray[np.float64]
_ComplexArray = npt.NDArray[np.complex128]
_IntArray = npt.NDArray[np.int64]
_BoolArray = npt.NDArray[np.bool_]
_Int8Array = npt.NDArray[np.int8]
_MaskedFloatArray = np.ma.MaskedArray[Any, np.dtype[np.float64]]
_MaskedBoolArray = np.ma.MaskedArray[Any, np.dtype[np.bool_]]
_Impact = Literal["none", "single-sided", "double-sided"]

class _Solver(TypedDict, total=False):
    """Overrides of `[solver]` for one call (None or absent: the case's value)."""

    method: _Method | None
    order: _Order | None
    """N ≥ 1, or "auto" (galerkin only)."""
    coefficients: _Coefficients | None
    points: int | None
    """Collocation points M ≥ 2N + 1 (0: 8(2N + 1))."""
    subharmonic: int | None
    """ν ≥ 1: the fundamental is the mesh frequency / ν."""
    tolerance: float | None
    """Of the automatic order, relative to |δ_1|."""
    max_order: int | None
    """Largest automatic order, ≥ 16."""

class CaseError(ValueError):
    """A case, a value or a solve was refused. The message is the library's (it names
    the file and the key)."""

    key: str | None
    """The dotted case-file key (`"mesh.friction_coefficient"`) or the argument
    (`"harmonics"`) the error names; None when only the message names it (a TOML syntax
    error, a missing section)."""

def resolve_key(key: str) -> str:
    """The dotted case-file key a name stands for (`"friction_coefficient"` →
    `"mesh.friction_coefficient"`). Raises CaseError for an unknown or ambiguous name."""

@final
class Series:
    """`x(τ) = mean + Σ_{q=1..H} (cos[q-1] cos 2πqτ + sin[q-1] sin 2πqτ)`, `τ` the
    dimensionless time over one period of the fundamental. Unit: m for the DTE and
    bearing displacements, N for loads and friction forces."""

    mean: float
    """`A_0`."""
    cos: _FloatArray
    """`A_1 … A_H`, shape `(H,)`."""
    sin: _FloatArray
    """`B_1 … B_H`, shape `(H,)`."""
    amplitude: _FloatArray
    """`|x_q| = sqrt(A_q² + B_q²)`, shape `(H,)`."""
    phase: _FloatArray
    """`φ_q = arg(A_q − i B_q)`, rad: the term is `|x_q| cos(2πqτ + φ_q)`."""
    phasor: _ComplexArray
    """`A_q − i B_q`, shape `(H,)`: `x(τ) = mean + Re Σ_q phasor_q e^{i2πqτ}`."""
    @property
    def harmonics(self) -> int:
        """`H`."""
    def eval(self, tau: float | npt.ArrayLike) -> Any:
        """`x(τ)` at dimensionless times `tau` (float → float, array → float64 array)."""
    def __len__(self) -> int: ...

@final
class Response:
    """The periodic response at one pinion speed (what `gearhbm solve --format json`
    prints)."""

    speed_rpm: float
    """Pinion speed, rpm."""
    model: _Model
    mesh_frequency_hz: float
    """`z_p n / 60`, Hz."""
    fundamental_hz: float
    """`mesh_frequency_hz / subharmonic`, Hz."""
    order: int
    """Harmonic order N (chosen by the automatic order, or given)."""
    method: _Method
    coefficients: _Coefficients | None
    """Coefficient variant of fixed and galerkin, else None."""
    subharmonic: int
    error_estimate: float | None
    """The automatic order's error estimate, relative to |δ_1|; None with a given N."""
    converged: bool | None
    """Whether the automatic order met its tolerance; None with a given N."""
    stable: bool | None
    """Floquet stability (largest multiplier < 1)."""
    max_floquet_multiplier: float | None
    floquet_multipliers: _ComplexArray | None
    contact_ratio: float
    pitch_point: float
    """Pitch point, base pitches from the start of contact."""
    m_e: float
    """Effective mass, kg."""
    f_e: float
    """Effective force, N."""
    dte: Series
    """Dynamic transmission error δ, m (N harmonics)."""
    mesh_load: list[Series]
    """Dynamic normal load per tooth pair, N (2N harmonics)."""
    friction_force: list[Series]
    """Friction force per tooth pair, N (3N harmonics)."""
    xp: Series | None
    """Pinion bearing displacement along the line of action, m (2N); None without
    bearings."""
    yp: Series | None
    """Pinion displacement off the line of action, m (3N)."""
    xg: Series | None
    """Gear displacement along the line of action, m (2N)."""
    yg: Series | None
    """Gear displacement off the line of action, m (3N)."""
    yp_over_xp: list[float | None] | None
    """`|y_p,n| / |x_p,n|` for mesh orders 1..N/ν (None where x_p,n = 0)."""
    contact: Contact
    """How the teeth touch over the period (docs/model.md §11)."""

@final
class Contact:
    """The contact state of a solution; `d = δ − e` is the mesh deflection, m."""

    model: Literal["linear", "backlash"]
    min_deflection: float
    """`min d(τ)`, m; negative: the teeth separate."""
    contact_loss: bool
    """`min_deflection < 0` (for the linear model: not valid at this speed)."""
    drive_fraction: float
    """Share of the period on the drive flanks."""
    separated_fraction: float
    """Share of the period with the teeth apart."""
    back_fraction: float
    """Share of the period on the back flanks."""
    impact: _Impact

@final
class Sweep:
    """One row per speed, in the order of the speeds; S speeds, H DTE harmonics."""

    speed_rpm: _FloatArray
    """`(S,)`, rpm."""
    mesh_frequency_hz: _FloatArray
    """`(S,)`, Hz."""
    fundamental_hz: _FloatArray
    """`(S,)`, Hz; column q-1 of the harmonic arrays is harmonic q of it."""
    order: _IntArray
    """`(S,)`, the harmonic order N of each speed."""
    error_estimate: _FloatArray | None
    """`(S,)`; None with an explicit order."""
    converged: _BoolArray | None
    max_floquet_multiplier: _FloatArray | None
    """`(S,)` with `stability=True`, else None."""
    stable: _BoolArray | None
    dte_mean: _FloatArray
    """`(S,)`, m."""
    dte: _ComplexArray
    """`(S, H)` phasors `A_q − i B_q`, m (zero beyond a speed's order)."""
    dte_amplitude: _FloatArray
    """`(S, H)`, m."""
    dte_phase: _FloatArray
    """`(S, H)`, rad."""
    xp: _ComplexArray | None
    """`(S, 2H)`, m; None without bearings."""
    yp: _ComplexArray | None
    """`(S, 3H)`, m."""
    xg: _ComplexArray | None
    """`(S, 2H)`, m."""
    yg: _ComplexArray | None
    """`(S, 3H)`, m."""
    xp_amplitude: _FloatArray | None
    yp_amplitude: _FloatArray | None
    xg_amplitude: _FloatArray | None
    yg_amplitude: _FloatArray | None
    min_deflection: _FloatArray
    """`(S,)`: `min d(τ)` of each speed's solution (`d = δ − e`), m."""
    contact_loss: _BoolArray
    """`(S,)`: `min_deflection < 0` (for the linear model: its answer does not hold)."""
    drive_fraction: _FloatArray
    """`(S,)`: share of the period on the drive flanks, 0..1."""
    separated_fraction: _FloatArray
    """`(S,)`: share of the period with the teeth apart, 0..1."""
    back_fraction: _FloatArray
    """`(S,)`: share of the period on the back flanks, 0..1."""
    contact_model: Literal["linear", "backlash"]
    harmonics: int
    """H."""
    model: _Model
    method: _Method
    subharmonic: int
    def __len__(self) -> int: ...

@final
class Branch:
    """A branch of periodic solutions of the backlash model in pinion speed (what
    `gearhbm continue` prints): P points in arclength order (the speed turns back at
    each fold), H DTE harmonics per point."""

    method: Literal["galerkin", "time"]
    order: int
    """Harmonic order N of every point."""
    subharmonic: int
    complete: bool
    """Whether the branch reached `to_rpm`."""
    end: Literal["reached", "speed_bound", "point_limit", "corrector_failed", "branch_point", "cancelled"]
    """Why it ended ("point_limit": `max_points` points before `to_rpm`)."""
    error_estimate: float | None
    """Largest per-point estimate of the automatic order, relative to |δ_1|; None with
    an explicit order."""
    converged: bool | None
    folds_rpm: _FloatArray
    """Speeds of the folds (jump speeds), rpm, in branch order."""
    period_doublings_rpm: _FloatArray
    """Speeds where a multiplier passes through −1, rpm."""
    branch_point_rpm: float | None
    """Where the branch met another and stopped, rpm."""
    point: _IntArray
    """`(P,)`: index along the branch."""
    speed_rpm: _FloatArray
    """`(P,)`, rpm."""
    mesh_frequency_hz: _FloatArray
    """`(P,)`, `z_p n / 60`, Hz."""
    fundamental_hz: _FloatArray
    """`(P,)`, `mesh_frequency_hz / subharmonic`, Hz."""
    stable: _MaskedBoolArray
    """`(P,)` masked bool: Floquet stability, masked where it could not be computed."""
    max_floquet_multiplier: _MaskedFloatArray
    """`(P,)` masked float64: largest multiplier modulus, masked where not computed."""
    fold: _BoolArray
    """`(P,)`: True at a located fold."""
    point_order: _IntArray
    """`(P,)`: each point's harmonic order (the automatic order raises it point by point
    where the tolerance needs it)."""
    point_error_estimate: _MaskedFloatArray
    """`(P,)`: each point's error estimate at its own speed (relative to `|δ_1|`, against
    twice its order); masked with an explicit order and at or right next to a fold."""
    dte_mean: _FloatArray
    """`(P,)`, m."""
    dte: _ComplexArray
    """`(P, H)` phasors `A_q − i B_q`, m."""
    dte_amplitude: _FloatArray
    """`(P, H)`, m."""
    dte_phase: _FloatArray
    """`(P, H)`, rad."""
    min_deflection: _FloatArray
    """`(P,)`: `min d(τ)`, m."""
    contact_loss: _BoolArray
    """`(P,)`: `min_deflection < 0`."""
    drive_fraction: _FloatArray
    """`(P,)`: share of the period on the drive flanks, 0..1."""
    separated_fraction: _FloatArray
    """`(P,)`: share of the period with the teeth apart, 0..1."""
    back_fraction: _FloatArray
    """`(P,)`: share of the period on the back flanks, 0..1."""
    impact: list[_Impact]
    """Per point."""
    harmonics: int
    """H."""
    def __len__(self) -> int: ...

@final
class Attractor:
    """A stable periodic orbit of the backlash model and the starts that settle on it."""

    period: int
    """The orbit's shortest period, mesh cycles."""
    fundamental_hz: float
    """`mesh_frequency_hz / period`, Hz: harmonic q of `dte` is q times it."""
    starts: int
    """Starts of the grid that settle on it."""
    share: float
    """`starts` over all starts."""
    stable: bool
    max_floquet_multiplier: float
    """Largest Floquet multiplier modulus over one period."""
    state: _FloatArray
    """`(period, 2)`: the orbit's states `(δ, dδ/dt)` at τ = 0, 1, … mesh cycles, m and m/s."""
    dte: Series
    """The DTE, m, in harmonics of `fundamental_hz`."""
    contact: Contact

@final
class Attractors:
    """The stable periodic orbits at one speed and where the S starts of the grid went
    (what `gearhbm attractors` prints)."""

    speed_rpm: float
    mesh_frequency_hz: float
    starts: _FloatArray
    """`(S, 2)`: the initial states `(δ(0), dδ/dt(0))`, m and m/s."""
    attractor: _IntArray
    """`(S,)`: index into `orbits` of each start's attractor, −1 where none."""
    cycles: _IntArray
    """`(S,)`: mesh cycles until the orbit was accepted, −1 where none."""
    outcome: list[Literal["settled", "unsettled", "failed"]]
    """Per start: settled on an orbit, reached none, or the integration stopped."""
    unsettled: int
    """Starts that reached no stable orbit of period up to `max_period`."""
    failed: int
    """Starts whose integration stopped."""
    orbits: list[Attractor]
    """By period, then by the share of the period on the drive flank (most first)."""
    def __len__(self) -> int: ...

@final
class Tongue:
    """An instability tongue of a stability map: four-neighbour connected grid points
    with `max |μ| > 1 + 1e-9`, labelled by the parametric resonance `2 f_n / p`."""

    points: _IntArray
    """`(T, 2)`: grid points `(value index, speed index)`."""
    rpm_range: tuple[float, float]
    """Speeds covered, rpm."""
    value_range: tuple[float, float]
    """Values covered, in the key's unit."""
    peak: float
    """Largest multiplier modulus in it."""
    peak_at: tuple[float, float]
    """`(value, rpm)` of the peak."""
    resonance_order: int | None
    """`p` of the nearest resonance `2 f_n / p` (parity fitting the multiplier's
    sign)."""
    resonance_rpm: float | None
    """Pinion speed of that resonance, rpm."""
    resonance_mesh_hz: float | None
    """`2 f_n / p`, Hz."""
    label: str | None
    """As the plot labels it: `"2f_n"`, `"2f_n/3"`."""
    def __len__(self) -> int: ...

@final
class StabilityMap:
    """`max_k |μ_k|` of the SDOF equation on M values of a key × K speeds (what
    `gearhbm stability-map` computes)."""

    key: str
    """The key varied, dotted (`"mesh.damping_ratio"`)."""
    speed_rpm: _FloatArray
    """`(K,)`, rpm."""
    values: _FloatArray
    """`(M,)`, in the key's case-file unit."""
    max_floquet_multiplier: _FloatArray
    """`(M, K)`: row i is `values[i]`, column j `speed_rpm[j]`; above 1 unstable."""
    sign: _Int8Array
    """`(M, K)`: sign of the dominant multiplier where real (±1), 0 for a complex pair."""
    natural_hz: _FloatArray
    """`(M,)`: SDOF natural frequency per value, Hz."""
    tongues: list[Tongue]
    @property
    def shape(self) -> tuple[int, int]:
        """`(M, K)`."""

@final
class Modes:
    mean_mesh_stiffness: float
    """`k_m = mean(Σ k_i)`, N/m."""
    sdof_hz: float
    """`sqrt(k_m/m_e)/(2π)`, Hz."""
    modes_hz: _FloatArray
    """Line-of-action natural frequencies, Hz, ascending; `(3,)` with bearings, `(0,)`
    without."""

@final
class CriticalSpeeds:
    """One row per (mesh order, mode), by order then mode."""

    order: _IntArray
    """Mesh order n ≥ 1."""
    mode: _IntArray
    """0: the SDOF frequency; j ≥ 1: `modes_hz[j-1]`."""
    speed_rpm: _FloatArray
    """`60 f_j / (n z_p)`, rpm."""
    band_rpm: _FloatArray
    """`(K, 2)`: `speed × (1 ∓ margin)`, rpm."""
    def __len__(self) -> int: ...

@final
class Case:
    """One gear pair case, checked like a case file (docs/case-file.md). Immutable;
    pickles as its self-contained TOML text."""

    @staticmethod
    def from_toml(
        source: str | os.PathLike[str], /, *, base: str | os.PathLike[str] | None = None
    ) -> Case:
        """A case file (a path) or TOML text (a str with a line break or an `=`); CSV
        tables (`file = "…"`) are read relative to the file, or to `base` for text."""
    @staticmethod
    def from_dict(
        table: Mapping[str, Any], /, *, base: str | os.PathLike[str] | None = None
    ) -> Case:
        """A case from a dict shaped like the case file (lists or numpy arrays for
        arrays)."""
    def to_toml(self) -> str:
        """The case as self-contained TOML text."""
    def to_dict(self) -> dict[str, Any]:
        """The case as a dict of sections."""
    def get(self, key: str) -> Any:
        """The value of a key (dotted, or its unambiguous last part), None if unset."""
    def replace(self, changes: Mapping[str, Any] | None = None, /, **keys: Any) -> Case:
        """A changed copy: `replace(torque_pinion=31.07)`, or dotted keys in a dict
        (`replace({"mesh.static_error.e": e, "solver.method": "time"})`); checked like
        a case file. Units of the case file (SI)."""
    def at_torque(self, torque: float) -> Case:
        """A copy at pinion torque `torque` (N m); a given torque_gear scales with it,
        and geometry stiffness is recomputed."""
    def solve(
        self,
        speed_rpm: float | None = None,
        *,
        model: _Model = "sdof",
        **solver: Unpack[_Solver],
    ) -> Response:
        """The periodic response at `speed_rpm` (rpm; default `[load] speed_rpm`) with
        stability, loads, friction and bearing motion. Keywords override `[solver]`
        (None keeps the case's); model "6dof" needs bearings, method "time" and an
        explicit order. Releases the GIL while solving."""
    def sweep(
        self,
        speeds: npt.ArrayLike,
        *,
        harmonics: int = 8,
        stability: bool = False,
        model: _Model = "sdof",
        threads: int | None = None,
        **solver: Unpack[_Solver],
    ) -> Sweep:
        """Every speed of `speeds` (rpm), solved in parallel by the library with the GIL
        released; `(S, H)` arrays with `H = harmonics` (no more than an explicit order).
        `threads`: threads for this sweep (default all cores)."""
    def modes(self) -> Modes:
        """Natural frequencies, Hz."""
    def critical_speeds(self, orders: int = 4, margin: float = 0.1) -> CriticalSpeeds:
        """Critical speeds of mesh orders 1..orders, rpm, with ±margin bands."""
    @property
    def origin(self) -> str:
        """The path the case came from, or "case"."""
    @property
    def speed_rpm(self) -> float | None:
        """`[load] speed_rpm`, rpm."""
    @property
    def has_bearings(self) -> bool: ...
    @property
    def pinion_teeth(self) -> int: ...
    @property
    def solver(self) -> dict[str, Any]:
        """Resolved solver options: method, coefficients, order, (tolerance,
        max_order), points, subharmonic."""
    @property
    def contact(self) -> dict[str, Any]:
        """`{"model": "linear"}` or `{"model": "backlash", "backlash": m, "damping":
        "contact" | "always"}`."""
    @staticmethod
    def _from_pickle(text: str, origin: str) -> Case: ...
    def __reduce__(self) -> tuple[Any, tuple[str, str]]: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __copy__(self) -> Case: ...
    def __deepcopy__(self, memo: Any) -> Case: ...

    def continuation(
        self,
        from_rpm: float,
        to_rpm: float,
        *,
        harmonics: int = 8,
        max_points: int = 2000,
        progress: Callable[[float], object] | None = None,
        start: Attractor | None = None,
        **solver: Unpack[_Solver],
    ) -> Branch:
        """The branch of the backlash model from the solution at `from_rpm` (rpm) until
        the speed reaches `to_rpm` (rpm), through its folds, with stability (`gearhbm
        continue`). Method "galerkin" (default) or "time" (needs `order`). At most
        `max_points` points (`Branch.end` is "point_limit" when it stops there). `progress`
        gets the fraction of the way after every point; an exception it raises (or
        Ctrl-C) stops the continuation. `start`, an attractor of `attractors(from_rpm)`,
        starts the branch from that orbit, with its period. Releases the GIL while
        solving."""
    def attractors(
        self,
        speed_rpm: float,
        *,
        grid: int = 15,
        delta: tuple[float, float] | None = None,
        velocity: tuple[float, float] | None = None,
        max_period: int = 4,
        max_cycles: int = 4000,
        harmonics: int = 8,
        progress: Callable[[float], object] | None = None,
    ) -> Attractors:
        """With `[contact] model = "backlash"`: every stable periodic orbit at `speed_rpm`
        and the share of a grid × grid grid of initial states `(δ(0), dδ/dt(0))` (m, m/s;
        `delta`, `velocity` as `(lo, hi)`) whose motion settles on it (`gearhbm
        attractors`). Releases the GIL while it runs; every 50 ms `progress` gets the
        fraction of the starts followed, and an exception it raises (or Ctrl-C) stops
        the census."""
    def stability_map(
        self,
        speeds: npt.ArrayLike,
        key: str,
        values: npt.ArrayLike,
        *,
        threads: int | None = None,
    ) -> StabilityMap:
        """`max |μ|` of the SDOF equation on `values` of `key` (its case-file unit) ×
        `speeds` (rpm), in parallel with the GIL released (`gearhbm stability-map`).
        Keys that cannot change the multipliers are refused."""
