"""Figures of a free-wake solution (``aeroelastic.trim.solve(..., inflow="free-wake")``).

Each function takes the solution Dataset and returns a :class:`matplotlib.figure.Figure`
(not attached to pyplot, so it can be saved or embedded by the caller).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from aeroelastic.app.paper import paper_hub_vibration


def _tip_vortices(ds, psi_index=0):
    """Free and far tip-vortex lines of every blade at one wake time, shape (blade, n, 3), R."""
    free = ds.wake_geometry.isel(wake_psi=psi_index).transpose("blade", "wake_zeta", "xyz")
    far = ds.wake_far_geometry.isel(wake_psi=psi_index).transpose("blade", "wake_zeta_far", "xyz")
    return np.concatenate([free.values, far.values], axis=1)


def plot_wake_geometry(ds, psi_index=0):
    """Tip-vortex geometry seen from above (x aft, y starboard) and from the side (x, z).

    Parameters
    ----------
    ds : xarray.Dataset
        A free-wake solution.
    psi_index : int
        Wake time (index of ``wake_psi``) at which the wake is drawn.
    """
    lines = _tip_vortices(ds, psi_index)
    psi = float(ds.wake_psi[psi_index])
    fig = Figure(figsize=(11.0, 4.2), layout="constrained")
    top, side = fig.subplots(1, 2)
    circle = np.linspace(0.0, 2.0 * np.pi, 181)
    top.plot(np.cos(circle), np.sin(circle), color="0.6", lw=0.8, ls="--", label="disk")
    for b, line in enumerate(lines):
        top.plot(line[:, 0], line[:, 1], lw=0.9, label=f"blade {b}")
        side.plot(line[:, 0], line[:, 2], lw=0.9)
        blade_psi = psi + 2.0 * np.pi * b / lines.shape[0]
        top.plot([0.0, np.cos(blade_psi)], [0.0, np.sin(blade_psi)], color="k", lw=2.0)
    side.plot([-1.0, 1.0], [0.0, 0.0], color="k", lw=2.0, label="disk")
    top.set(xlabel="x / R (aft)", ylabel="y / R (starboard)", title="top view", aspect="equal")
    side.set(xlabel="x / R (aft)", ylabel="z / R (up)", title="side view")
    top.legend(fontsize=7, loc="upper left")
    fig.suptitle(
        f"tip-vortex free wake, mu = {ds.attrs['mu']}, psi = {np.rad2deg(psi):.0f} deg "
        f"(wind from -x, advancing side y > 0)"
    )
    return fig


def plot_inflow_map(ds):
    """Induced inflow λ_i(r, ψ) of the wake on the disk (polar, ψ = 0 aft, seen from above)."""
    lam = ds.lambda_induced.transpose("wake_psi_blade", "wake_r")
    psi = np.append(lam.wake_psi_blade.values, 2.0 * np.pi)
    values = np.vstack([lam.values, lam.values[:1]])
    fig = Figure(figsize=(6.2, 5.2), layout="constrained")
    ax = fig.add_subplot(projection="polar")
    ax.set_theta_zero_location("S")  # ψ = 0 over the tail, drawn at the bottom
    ax.set_theta_direction(1)  # counter-clockwise seen from above
    limit = float(np.max(np.abs(values)))
    mesh = ax.pcolormesh(
        psi, lam.wake_r.values, values.T, shading="gouraud", cmap="RdBu_r", vmin=-limit, vmax=limit
    )
    fig.colorbar(mesh, ax=ax, label=r"induced inflow ratio $\lambda_i$ (down > 0)")
    ax.set_title(f"free-wake induced inflow, μ = {ds.attrs['mu']} (front at the top)")
    return fig


def plot_hub_vibration_beside_paper(ds):
    """N_b/rev hub loads (% of Fz0 / Mz0) as bars, beside the paper's where it gives them."""
    components = [str(c) for c in ds.component.values]
    x = np.arange(len(components))
    paper = paper_hub_vibration(ds.attrs["mu"], ds.attrs["inflow_model"])
    width = 0.4 if paper else 0.6
    fig = Figure(figsize=(7.0, 3.8), layout="constrained")
    ax = fig.subplots()
    ax.bar(x - (width / 2 if paper else 0.0), ds.hub_vibration.values, width, label="rotorvib")
    if paper:
        values = [paper["percent"][c] for c in components]
        ax.bar(x + width / 2, values, width, hatch="//", alpha=0.6, label=f"paper {paper['table']}")
    ax.set_xticks(x, components)
    ax.set(ylabel=r"$N_b$/rev amplitude, % of $F_z^0$ / $M_z^0$")
    ax.set_title(f"hub vibration, μ = {ds.attrs['mu']}, {ds.attrs['inflow_model']} inflow")
    ax.legend()
    return fig
