# %% [markdown]
# # Fig. 4 from Python: DTE mesh orders 1–4 against speed
#
# He, Rook & Singh (2008), Fig. 4: the amplitude of the dynamic transmission error at
# mesh orders n = 1…4 over the speed range, by harmonic balance (lines) and by the
# time-domain reference (markers). This is the figure `gearhbm figures` draws
# (docs/figures.md), computed here through the Python package: three sweeps, each one
# call into the library, then matplotlib.
#
# Run it as a script (`python examples/python/fig4.py [OUT.png]`) or cell by cell in an
# editor that knows `# %%` cells (VS Code, Spyder, Jupytext).

# %%
import pathlib
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gearhbm  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[2]
case = gearhbm.Case.from_toml(REPO / "examples" / "cases" / "nasa-like.toml")
OUT = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "docs" / "figures" / "python_fig4.png"

# %% [markdown]
# The speed range of the figure: up to 1.25 times the first-order critical speed of the
# SDOF natural frequency (rounded up to 1000 rpm), from a fortieth of that.

# %%
crit = case.critical_speeds(orders=4, margin=0.0)
sdof = crit.mode == 0                        # the SDOF frequency f_NS, mesh orders 1–4
c1 = crit.speed_rpm[sdof & (crit.order == 1)][0]
to_rpm = np.ceil(1.25 * c1 / 1000.0) * 1000.0
from_rpm = max(np.round(to_rpm / 40.0 / 100.0) * 100.0, 100.0)
print(f"f_NS = {case.modes().sdof_hz:.0f} Hz, speeds {from_rpm:.0f}–{to_rpm:.0f} rpm")

# %% [markdown]
# Three sweeps: the default harmonic balance (Galerkin, exact coefficients, automatic
# order), the paper's five-term method (fixed formulas, truncated coefficients, N = 5)
# and the time-domain reference (shooting, reported to N = 8) at fewer speeds.

# %%
lines = np.linspace(from_rpm, to_rpm, 160)
markers = np.linspace(from_rpm, to_rpm, 40)
t = time.perf_counter()
default = case.sweep(lines, harmonics=4)
five = case.sweep(lines, harmonics=4, method="fixed", order=5, coefficients="truncated")
reference = case.sweep(markers, harmonics=4, method="time", order=8)
print(f"{2 * len(lines) + len(markers)} solves in {time.perf_counter() - t:.1f} s")

# %% [markdown]
# The peaks, to compare with the table of docs/figures.md (µm).

# %%
for n in range(1, 5):
    i = np.argmax(default.dte_amplitude[:, n - 1])
    j = np.argmax(reference.dte_amplitude[:, n - 1])
    print(f"n = {n}: harmonic balance {default.dte_amplitude[i, n - 1] * 1e6:.2f} um at "
          f"{lines[i]:.0f} rpm, five-term {five.dte_amplitude[:, n - 1].max() * 1e6:.2f} um, "
          f"time reference {reference.dte_amplitude[j, n - 1] * 1e6:.2f} um at "
          f"{markers[j]:.0f} rpm")

# %% [markdown]
# The figure: one panel per mesh order, grey lines where mesh order n meets f_NS.

# %%
fig, axes = plt.subplots(2, 2, figsize=(13, 9), constrained_layout=True)
for n, ax in enumerate(axes.flat, start=1):
    ax.plot(lines, default.dte_amplitude[:, n - 1] * 1e6, color="tab:blue", lw=2,
            label="galerkin E, N auto")
    ax.plot(lines, five.dte_amplitude[:, n - 1] * 1e6, "k--", lw=1.5,
            label="five-term HBM (fixed T, N = 5)")
    ax.plot(markers, reference.dte_amplitude[:, n - 1] * 1e6, "x", color="tab:red",
            ms=8, mew=1.5, label="time reference")
    top = 1.6 * max(default.dte_amplitude[:, n - 1].max(),
                    reference.dte_amplitude[:, n - 1].max()) * 1e6
    for k, rpm in zip(crit.order[sdof], crit.speed_rpm[sdof]):
        if rpm <= to_rpm:
            ax.axvline(rpm, color="grey", lw=1)
            ax.text(rpm, top * (0.97 if k % 2 else 0.92), f" n = {k}", color="grey",
                    fontsize=8, va="top")
    ax.set_xlim(from_rpm, to_rpm)
    ax.set_ylim(0.0, top)
    ax.set_title(f"({'abcd'[n - 1]}) mesh order n = {n}")
    ax.set_xlabel("pinion speed (rpm)")
    ax.set_ylabel(f"|δ$_{n}$| (µm)")
    ax.grid(alpha=0.3)
fig.legend(*axes.flat[0].get_legend_handles_labels(), loc="outside lower center", ncol=3)
fig.suptitle("nasa-like: Fig. 4, DTE mesh harmonics against speed "
             f"(grey: mesh order n meets f_NS = {case.modes().sdof_hz:.0f} Hz)")
fig.savefig(OUT, dpi=100)
print(f"wrote {OUT}")
