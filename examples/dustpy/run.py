#!/usr/bin/env python3
"""DustPy on sand's recipe beside DustPy's own vFrag = 1 m/s, at three radii, to 1e5 yr.

    PYTHONPATH=build/python /work/venv-dustpy/bin/python examples/dustpy/run.py [OUT] [--quick]

(any interpreter that imports dustpy and sand; OUT defaults to docs/dustpy). Three runs of the
same disk (DustPy's standard MMSN-like disk, alpha = 1e-3, quartz monomers rhoMonomer = 2.65
g/cm^3 in all three): DustPy's own collision model (vFrag = 1 m/s, fill 1), and sand's recipe
with a fluffy (phi = 0.12) and a compact (phi = 0.25, the top of the seed's tables) filling
factor. Each run has five radial cells, 1 to 100 au; the three interior cells (about 2.5, 10
and 40 au) are local annuli: radial drift, diffusion and gas evolution are off (the relative
velocities, drift included, are computed once from the initial disk and kept), so that only
collisions change Sigma and the size distributions can be compared cell by cell. Writes
sizes.png (dSigma/dlog m at 1e2, 1e3, 1e4, 1e5 yr per radius and model), summary.png (mean
mass over time) and summary.json (run times, mass conservation, the numbers in docs/dustpy.md).
"""
import json
import os
import sys
import time

import numpy as np

import dustpy
import sand
import sand.dustpy as sd

AU = 1.495978707e13
YR = 3.15576e7
TIMES = np.array([1e2, 1e3, 1e4, 1e5]) * YR


def make_sim(vfrag=100.0):
    s = dustpy.Simulation()
    s.ini.grid.Nr = 5
    s.ini.grid.rmin = 1.0 * AU
    s.ini.grid.rmax = 100.0 * AU
    s.ini.dust.rhoMonomer = 2.65  # quartz, the recipe's material (sand.dustpy refuses another)
    s.ini.dust.vFrag = vfrag
    s.initialize()
    s.writer = None
    s.verbosity = 0
    return s


def make_local(s):
    """Freeze the relative velocities and switch transport and gas evolution off."""
    s.update()
    s.dust.v.rel.tot.updater = None
    s.dust.v.rad[...] = 0.0
    s.dust.v.rad.updater = None
    s.dust.D[...] = 0.0
    s.dust.D.updater = None
    s.integrator.instructions = [i for i in s.integrator.instructions if "Gas" not in i.description]
    s.update()


def run(s, label):
    m = np.asarray(s.grid.m)
    snaps = []
    mass0 = np.asarray(s.dust.Sigma)[1:-1].sum(axis=1)
    t0 = time.time()
    steps0 = int(s.t.N) if hasattr(s.t, "N") else 0
    for t in TIMES:
        s.t.snapshots = [t]
        s.run()
        snaps.append(np.array(s.dust.Sigma))
        print(f"  {label}: t = {t / YR:8.0f} yr, {time.time() - t0:6.1f} s", flush=True)
    wall = time.time() - t0
    mass1 = np.asarray(s.dust.Sigma)[1:-1].sum(axis=1)
    return {"label": label, "wall_s": wall, "Sigma": np.array(snaps), "m": m, "r_au": np.asarray(s.grid.r) / AU,
            "mass_change": (mass1 / mass0 - 1.0).tolist()}


def mean_mass(m, S):
    """Mass-weighted mean mass [g] of a distribution Sigma over bins."""
    return float((S * m).sum() / S.sum())


def describe(m, S):
    """Numbers of one size distribution: mass-weighted mean mass, the peak bin's mass, the mass
    fraction above 1e-3 g and above 1 g, and in bins at or below 1e-9 g (about 400 monomers)."""
    tot = S.sum()
    return {"mean_mass_g": mean_mass(m, S), "peak_mass_g": float(m[np.argmax(S)]),
            "frac_above_1mg": float(S[m > 1e-3].sum() / tot), "frac_above_1g": float(S[m > 1.0].sum() / tot),
            "frac_below_1e-9g": float(S[m <= 1e-9].sum() / tot)}


def main(out, quick=False):
    """Run the three models and write the pictures and numbers into out; quick: only to 1e3 yr
    (the test's smoke run, seconds)."""
    global TIMES
    if quick:
        TIMES = TIMES[:2]
    os.makedirs(out, exist_ok=True)
    results = []
    print("DustPy vFrag = 1 m/s (DustPy's own model)", flush=True)
    s = make_sim(100.0)
    make_local(s)
    results.append(run(s, "DustPy vFrag = 1 m/s"))
    reports = {}
    for name, phi in (("fluffy", 0.12), ("compact", 0.25)):
        print(f"sand recipe, {name} (phi = {phi})", flush=True)
        s = make_sim(100.0)
        s.dust.fill[...] = phi
        make_local(s)
        t0 = time.time()
        c = sd.attach(s, fill=phi)
        build_s = time.time() - t0
        reports[name + " at t = 0"] = c.report()
        print(reports[name + " at t = 0"], flush=True)
        res = run(s, f"recipe, {name} phi = {phi}")
        reports[name + " at 1e5 yr"] = c.report()
        print(reports[name + " at 1e5 yr"], flush=True)
        res["attach_s"] = build_s
        res["mapping_MiB"] = c.mapping.nbytes / 2**20
        res["builds"] = c.builds
        res["per_pair_mass_balance_max"] = float(max(c.mapping.mass_balance(r).max() for r in range(1, c.mapping.nr - 1)))
        results.append(res)

    m = results[0]["m"]
    r_au = results[0]["r_au"]
    summary = {"dustpy": dustpy.__version__, "sand": sand.__version__, "times_yr": (TIMES / YR).tolist(),
               "radii_au": r_au[1:-1].tolist(), "runs": [], "reports": reports}
    for res in results:
        row = {k: res[k] for k in res if k not in ("Sigma", "m", "r_au")}
        row["at_1e5yr"] = {f"{r_au[ir]:.1f} au": describe(m, res["Sigma"][-1][ir]) for ir in range(1, len(r_au) - 1)}
        row["mean_mass_g"] = {f"{r_au[ir]:.1f} au": [mean_mass(m, S[ir]) for S in res["Sigma"]]
                              for ir in range(1, len(r_au) - 1)}
        summary["runs"].append(row)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    np.savez_compressed(os.path.join(out, "sizes.npz"), m=m, r_au=r_au, times_yr=TIMES / YR,
                        **{f"Sigma_{k}": res["Sigma"] for k, res in enumerate(results)})
    plot(out, results, m, r_au)
    print(json.dumps({r["label"]: {"wall_s": round(r["wall_s"], 1), "mass_change": r["mass_change"]}
                      for r in summary["runs"]}, indent=1))


def plot(out, results, m, r_au):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    dlogm = np.log10(m[1] / m[0])
    cells = range(1, len(r_au) - 1)
    fig, ax = plt.subplots(len(cells), len(results), figsize=(4.2 * len(results), 3.0 * len(cells)),
                           sharex=True, sharey="row", squeeze=False)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(TIMES)))
    for row, ir in enumerate(cells):
        for col, res in enumerate(results):
            a = ax[row, col]
            for k, t in enumerate(TIMES):
                S = res["Sigma"][k][ir] / dlogm
                a.loglog(m, np.maximum(S, 1e-30), color=colors[k], label=f"{t / YR:.0e} yr")
            top = max((res["Sigma"][k][ir] / dlogm).max() for k in range(len(TIMES)) for res in results)
            a.set_ylim(top * 1e-6, top * 3)
            a.axvline(2.398e-12, color="0.7", lw=0.8, ls=":")
            if row == 0:
                a.set_title(res["label"], fontsize=10)
            if col == 0:
                a.set_ylabel(f"r = {r_au[ir]:.1f} au\ndSigma/dlog m [g/cm^2]")
            if row == len(cells) - 1:
                a.set_xlabel("m [g]")
    ax[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sizes.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(1, len(cells), figsize=(4.2 * len(cells), 3.2), squeeze=False)
    for col, ir in enumerate(cells):
        a = ax[0, col]
        for res in results:
            a.loglog(TIMES / YR, [mean_mass(m, S[ir]) for S in res["Sigma"]], "o-", label=res["label"])
        a.set_title(f"r = {r_au[ir]:.1f} au", fontsize=10)
        a.set_xlabel("t [yr]")
        a.set_ylabel("mass-weighted mean mass [g]")
    ax[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "summary.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    args = [a for a in sys.argv[1:] if a != "--quick"]
    main(args[0] if args else os.path.join(here, "..", "..", "docs", "dustpy"), quick="--quick" in sys.argv)
