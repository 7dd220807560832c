#!/usr/bin/python3
"""The sand pipeline from Python, in one script (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/tutorial.py OUTDIR [--n 40] [--v 20m/s]

1. a material and the contact-model presets,
2. two aggregates generated and measured,
3. one collision of them, with the per-monomer arrays,
4. the fragment mass distribution F(m) of the collision next to the recipe's,
5. the recipe evaluated on a DustPy-like mass grid.

It writes OUTDIR/aggregates.png, collision.png, fragments.png, recipe.png and summary.json.
Units are cgs throughout (cm, g, s, erg, cm/s). --small makes it a few-second check (ctest).
"""
import argparse
import json
import math
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

import sand  # noqa: E402


def draw(ax, x, radius, colours, title):
    """Monomers as circles projected on the x-y plane (the collision axis is x)."""
    order = np.argsort(x[:, 2])  # far ones first
    patches = [Circle((x[i, 0] * 1e4, x[i, 1] * 1e4), radius * 1e4) for i in order]
    pc = PatchCollection(patches, facecolor=np.asarray(colours)[order], edgecolor="k", linewidth=0.3)
    ax.add_collection(pc)
    lo = x.min(axis=0) * 1e4 - 2 * radius * 1e4
    hi = x.max(axis=0) * 1e4 + 2 * radius * 1e4
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [um]")
    ax.set_ylabel("y [um]")
    ax.set_title(title, fontsize=9)


def mass_fraction_per_ln_m(masses, total, edges):
    """F(m) = dM/dln m / M_total on log bins (the seed's F)."""
    h, _ = np.histogram(masses, bins=edges, weights=masses)
    return h / total / np.diff(np.log(edges))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir", help="folder for the figures and summary.json")
    ap.add_argument("--n", type=int, default=40, help="monomers per aggregate (default 40)")
    ap.add_argument("--v", default="5m/s", help="collision velocity (cgs cm/s or with a unit; default 5m/s)")
    ap.add_argument("--small", action="store_true", help="a few-second check: 2 x 20 monomers")
    args = ap.parse_args()
    n = 20 if args.small else args.n
    os.makedirs(args.outdir, exist_ok=True)
    t0 = time.perf_counter()

    # 1. material and contact models ------------------------------------------------------------
    quartz = sand.Material.quartz()
    print(f"{quartz}\n  m0 = {quartz.m0:.4g} g, F_c = {quartz.F_c:.4g} dyn, E_roll = {quartz.E_roll:.4g} erg, "
          f"E_br = {quartz.E_br:.4g} erg")
    for m in sand.contact_models():
        print(f"  model {m['name']:<20} {'(pd09, default)' if m['default'] else ''}")

    # 2. two aggregates ---------------------------------------------------------------------------
    a = sand.generate("tpca", n, seed=11, df=1.8, kf=1.3)
    b = sand.generate("tpca", n, seed=12, df=1.8, kf=1.3)
    ma, mb = sand.measure(a), sand.measure(b)
    for name, m in (("projectile", ma), ("target", mb)):
        print(f"{name}: N = {m['n']}, phi_sigma = {m['phi_sigma']:.3f}, R_sigma = {m['r_sigma'] * 1e4:.3f} um, "
              f"R_out = {m['r_out'] * 1e4:.3f} um, R_g = {m['r_g'] * 1e4:.3f} um, coordination = {m['coordination']:.2f}")
    fig, axes = plt.subplots(1, 2, figsize=(8, 4))
    for ax, agg, m, name in zip(axes, (a, b), (ma, mb), ("projectile", "target")):
        x = agg.positions - agg.centre_of_mass()
        draw(ax, x, agg.radius, ["tab:orange" if name == "projectile" else "tab:blue"] * len(agg),
             f"{name}: N = {m['n']}, phi_sigma = {m['phi_sigma']:.2f}")
        ax.add_patch(Circle((0, 0), m["r_sigma"] * 1e4, fill=False, ls="--", color="gray"))
    fig.tight_layout()
    fig.savefig(os.path.join(args.outdir, "aggregates.png"), dpi=110)
    plt.close(fig)

    # 3. the collision ----------------------------------------------------------------------------
    steps = []
    rec = sand.collide(a, b, v=args.v, b_frac=0.2, seed=3, progress=lambda t, tmax: steps.append(t) or True)
    sizes = [f["n"] for f in rec["fragments"]]
    print(f"collision at v = {rec['inputs']['velocity']:.4g} cm/s: E = {rec['E']:.3g} erg = {rec['E_over_N_Ebr']:.3g} N E_br;"
          f" {rec['classification']}, {rec['n_fragments']} fragment(s) {sizes[:8]}{'...' if len(sizes) > 8 else ''};"
          f" {rec['settle_reason']} ({rec['timing']['wall_seconds']:.2f} s wall, {len(steps)} progress calls)")
    assert sum(sizes) == 2 * n and rec["positions"].shape == (2 * n, 3)

    cmap = plt.get_cmap("tab10")
    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    x0 = rec["initial_positions"]
    draw(axes[0], x0, quartz.radius, [("tab:orange", "tab:blue")[o] for o in rec["origin"]], "before (start of approach)")
    draw(axes[1], rec["positions"], quartz.radius, [cmap(f % 10) for f in rec["fragment"]],
         f"after: {rec['n_fragments']} fragments (colour = fragment)")
    fig.tight_layout()
    fig.savefig(os.path.join(args.outdir, "collision.png"), dpi=110)
    plt.close(fig)

    # 4. F(m): the collision and the recipe -------------------------------------------------------
    m0 = quartz.m0
    edges = m0 * np.logspace(-0.25, math.log10(2 * n) + 0.25, 12)
    masses = np.array([f["mass"] for f in rec["fragments"]])
    total = masses.sum()
    r = sand.recipe.Recipe()
    phi = 0.5 * (ma["phi_sigma"] + mb["phi_sigma"])
    # the recipe's distribution for the same pair, sampled over many seeds, then averaged
    sampled = np.concatenate([r.sample(n * m0, n * m0, phi, phi, rec["inputs"]["velocity"], seed=s)["monomers"]
                              for s in range(1, 201)]) * m0
    centres = np.sqrt(edges[1:] * edges[:-1]) / m0
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.step(centres, mass_fraction_per_ln_m(masses, total, edges), where="mid", label="this collision (sand)")
    ax.step(centres, mass_fraction_per_ln_m(sampled, 200 * 2 * n * m0, edges), where="mid", ls="--",
            label="the recipe (200 samples)")
    ax.set_xscale("log")
    ax.set_xlabel("fragment mass m / m0")
    ax.set_ylabel("F(m) = dM / dln m / M")
    ax.set_title(f"N = 2 x {n}, v = {rec['inputs']['velocity'] / 100:.3g} m/s", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.outdir, "fragments.png"), dpi=110)
    plt.close(fig)

    # 5. the recipe on a DustPy-like grid ---------------------------------------------------------
    # DustPy's grid: logarithmic masses, a few bins per decade (here 7 per decade, m0 .. 1e6 m0).
    grid = m0 * np.logspace(0, 6, 43)
    v = 100.0 * np.sqrt(np.add.outer(np.log10(grid / m0), np.log10(grid / m0)) / 12 + 0.01)  # a toy v(m1, m2) [cm/s]
    out = r.evaluate(grid[:, None], grid[None, :], 0.15, 0.15, v)
    K, branch, in_domain = r.kernel(grid, 0.15, v)
    largest = K.max(axis=2) / (grid[:, None] + grid[None, :])
    assert np.allclose(K.sum(axis=2), grid[:, None] + grid[None, :], rtol=1e-10)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    ext = [0, 6, 0, 6]
    nb = len(sand.recipe.BRANCHES)  # hit-and-stick, local, global and (with tables over the mass ratio) mass-ratio
    im = axes[0].imshow(out["branch"], origin="lower", extent=ext, cmap=plt.get_cmap("viridis", nb), vmin=-0.5,
                        vmax=nb - 0.5)
    cb = fig.colorbar(im, ax=axes[0], ticks=list(range(nb)))
    cb.ax.set_yticklabels(sand.recipe.BRANCHES)
    axes[0].set_title("recipe branch", fontsize=9)
    im = axes[1].imshow(largest, origin="lower", extent=ext, vmin=0, vmax=1)
    fig.colorbar(im, ax=axes[1], label="largest bin's share of the mass")
    axes[1].set_title("kernel K[i, j, k]: mass kept in one bin", fontsize=9)
    for ax in axes:
        ax.set_xlabel("log10 m2 / m0")
        ax.set_ylabel("log10 m1 / m0")
    fig.tight_layout()
    fig.savefig(os.path.join(args.outdir, "recipe.png"), dpi=110)
    plt.close(fig)

    summary = {"n": n, "projectile": ma, "target": mb,
               "collision": {k: rec[k] for k in ("E", "E_over_N_Ebr", "classification", "n_fragments", "settle_reason")},
               "fragment_sizes": sizes, "recipe_branch_counts": np.bincount(out["branch"].ravel(), minlength=len(sand.recipe.BRANCHES)).tolist(),
               "program": sand.program_info(), "seconds": time.perf_counter() - t0}
    with open(os.path.join(args.outdir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    print(f"wrote {args.outdir}/aggregates.png, collision.png, fragments.png, recipe.png, summary.json "
          f"in {summary['seconds']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
