"""The figures of a shock run and of a sweep, from their CSVs, with
matplotlib (the same panels as the programs' gnuplot figures).

    from graindem.figures import shock_figure, sweep_figure
    shock_figure("out/shock", "shock.png")
    sweep_figure("out/sweep", "sweep.png", paper="data/paper/wave_sweep.csv", bed="L")
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .tables import read_table  # noqa: E402


def _errorbar(a, x, y, e, **kw):
    """Only the measured points (a NaN speed is an unreliable fit, not a point)."""
    ok = np.isfinite(x) & np.isfinite(y)
    a.errorbar(x[ok], y[ok], yerr=np.where(np.isfinite(e), e, 0)[ok], **kw)


def shock_figure(run_dir, out, title=None, margin=None):
    """Four panels: Delta z along the channel (the measurement region
    dashed), arrival time against distance coloured by depth, c_w and c_p
    against depth, and delta_m / delta0 along the channel."""
    dil = read_table(os.path.join(run_dir, "dilation.csv"))
    arr = read_table(os.path.join(run_dir, "arrivals.csv"))
    dep = read_table(os.path.join(run_dir, "depth.csv"))
    pro = read_table(os.path.join(run_dir, "profile.csv"))
    fig, ax = plt.subplots(2, 2, figsize=(14, 10))
    fig.suptitle(title or os.path.basename(os.path.normpath(run_dir)))
    a = ax[0, 0]
    a.plot(dil["y_m"] * 100, dil["dz_m"] * 1e3, "o-", ms=3, label="column $\\Delta z$")
    inside = dil["in_region"] > 0
    if inside.any():
        for y in (dil["y_m"][inside].min(), dil["y_m"][inside].max()):
            a.axvline(y * 100, ls="--", color="#888888")
    a.axhline(0, color="#333333", lw=0.8)
    a.set(xlabel="y [cm]", ylabel="$\\Delta z$ at the end [mm]")
    a.legend()
    a = ax[0, 1]
    sc = a.scatter(arr["y_m"] * 100, arr["arrival_s"] * 1e3, c=arr["depth_m"] * 100, s=6, cmap="viridis")
    fig.colorbar(sc, ax=a, label="depth [cm]")
    a.set(xlabel="y [cm]", ylabel="arrival time [ms]")
    a = ax[1, 0]
    _errorbar(a, dep["depth_m"] * 100, dep["cw_m_s"], dep["cw_error_m_s"], fmt="o", color="#d62728", label="$c_w$")
    _errorbar(a, dep["depth_m"] * 100, dep["cp_m_s"], dep["cp_error_m_s"], fmt="s", color="#2ca02c", label="$c_p$")
    a.set(xlabel="depth [cm]", ylabel="wave speed [m/s]")
    a.legend()
    a = ax[1, 1]
    a.plot(pro["y_m"] * 100, pro["delta_m_over_delta0"], "o-", ms=3, color="#9467bd")
    a.set(xlabel="y [cm]", ylabel="$\\delta_m / \\delta_0$ (mean over depths)")
    for a in ax.flat:
        a.grid(True, alpha=0.4)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def sweep_figure(sweep_dir, out, paper=None, bed="L"):
    """Three panels against v_p: c_w and c_p (with the acoustic prediction),
    v_m and delta_m, and Delta z; the paper's row for `bed` (C, M or L) beside."""
    s = read_table(os.path.join(sweep_dir, "sweep.csv"))
    p = None
    if paper:
        t = read_table(paper)
        keep = np.array([b == bed for b in t["bed"]])
        p = {k: t[k][keep] for k in t.names if k != "bed"}
    v = s["v_p_m_s"]
    fig, ax = plt.subplots(1, 3, figsize=(15, 5))

    def paper_line(a, column, marker, color, label):
        if p is not None:
            a.plot(10 ** p["n"], p[column], marker + "--", mfc="none", color=color, label=f"paper {label} ({bed})")

    a = ax[0]
    _errorbar(a, v, s["cw_mean"], s["cw_sigma"], fmt="o", color="#d62728", label="$c_w$")
    _errorbar(a, v, s["cp_mean"], s["cp_sigma"], fmt="s", color="#2ca02c", label="$c_p$")
    a.plot(v, s["c0_predicted_m_s"], ":", color="#333333", label="$(\\sqrt{3}/2)\\,c_0(\\delta_0)$")
    paper_line(a, "cw_mean", "o", "#ff9896", "$c_w$")
    paper_line(a, "cp_mean", "s", "#98df8a", "$c_p$")
    a.set(xscale="log", xlabel="$v_p$ [m/s]", ylabel="wave speed [m/s]")
    a = ax[1]
    a.plot(v, s["vm_mm_s"], "o-", color="#1f77b4", label="$v_m$ [mm/s]")
    a.plot(v, s["delta_m_um"], "s-", color="#9467bd", label="$\\delta_m$ [$\\mu$m]")
    paper_line(a, "vm_mm_s", "o", "#aec7e8", "$v_m$")
    paper_line(a, "delta_m_um", "s", "#c5b0d5", "$\\delta_m$")
    a.set(xscale="log", yscale="log", xlabel="$v_p$ [m/s]")
    a = ax[2]
    _errorbar(a, v, s["dz_mm"], s["dz_sigma_mm"], fmt="o", color="#8c564b", label="$\\Delta z$")
    paper_line(a, "dz_mm", "o", "#c49c94", "")
    a.axhline(0, color="#333333", lw=0.8)
    a.set(xscale="log", xlabel="$v_p$ [m/s]", ylabel="$\\Delta z$ at the end of the run [mm]")
    for a in ax:
        a.legend(fontsize=8)
    for a in ax:
        a.grid(True, alpha=0.4)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out
