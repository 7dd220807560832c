#!/usr/bin/python3
"""The mass-ratio tables as plots against the ratio (issue 26; docs/mass-ratio.md).

usage: mass_ratio_plot.py TABLES OUT.png [QUANTITY ...]
  TABLES: a folder of 'sand-recipe-table 2' files over (mass_ratio, energy, phi), e.g.
          data/recipe/mass-ratio or DIR/tables/mass-ratio from `sand analyse -o DIR`, with their
          intervals in TABLES/interval/<quantity>_lo.csv and _hi.csv where present.
  QUANTITY: default largest_over_target growth_efficiency transferred_mass M_r phi_ratio p_fragmentation
One row of panels per class (table column), one panel per quantity; x is m_p / m_t (log), one
curve per energy row, the 68 % interval as error bars. Needs the built package (PYTHONPATH=build/python).
"""
import os
import sys

DEFAULT = ["largest_over_target", "growth_efficiency", "transferred_mass", "M_r", "phi_ratio", "p_fragmentation"]


def fail(message):
    sys.exit(f"mass_ratio_plot.py: error: {message}")


def load(tables, quantity, read_table):
    path = os.path.join(tables, quantity + ".csv")
    if not os.path.isfile(path):
        fail(f"{path}: no such table")
    t = read_table(path)
    if not t.get("outer"):
        fail(f"{path}: not a table over the mass ratio (sand-recipe-table 2 with an outer axis)")
    band = []
    for side in ("lo", "hi"):
        p = os.path.join(tables, "interval", f"{quantity}_{side}.csv")
        band.append(read_table(p)["values"] if os.path.isfile(p) else None)
    return t, band


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 1
    tables, out, quantities = argv[1], argv[2], argv[3:] or DEFAULT
    if not os.path.isdir(tables):
        fail(f"{tables}: no such folder")
    try:
        import numpy as np
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from sand.recipe import read_table
    except ImportError as e:
        fail(f"{e} (matplotlib: apt install python3-matplotlib; sand: PYTHONPATH=build/python)")
    loaded = {q: load(tables, q, read_table) for q in quantities}
    first = next(iter(loaded.values()))[0]
    cols = list(first["cols"])
    fig, axes = plt.subplots(len(cols), len(quantities), figsize=(3.4 * len(quantities), 2.9 * len(cols)),
                             squeeze=False)
    for j, q in enumerate(quantities):
        t, (lo, hi) = loaded[q]
        ratios = np.asarray(t["outer"][0]["values"], dtype=float)
        rows = np.asarray(t["rows"], dtype=float)
        vals = np.asarray(t["values"], dtype=float)  # (ratio, energy, column)
        cmap = plt.get_cmap("viridis")
        for i, c in enumerate(cols):
            ax = axes[i][j]
            for k, e in enumerate(rows):
                y = vals[:, k, i]
                err = None
                if lo is not None and hi is not None:
                    # a percentile interval need not hold the estimate: clip at 0
                    err = [np.maximum(0, y - np.asarray(lo)[:, k, i]), np.maximum(0, np.asarray(hi)[:, k, i] - y)]
                ax.errorbar(ratios, y, yerr=err, marker="o", ms=3, capsize=2, lw=1,
                            color=cmap(k / max(1, len(rows) - 1)), label=f"{e:.3g}")
            ax.set_xscale("log")
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(f"{q} [{t.get('unit', '1')}]", fontsize=9)
            if i == len(cols) - 1:
                ax.set_xlabel("m_p / m_t")
            if j == 0:
                ax.set_ylabel(f"phi_ini = {float(c):.3g}", fontsize=9)
    axes[0][0].legend(title=first.get("row_axis", "E"), fontsize=6, title_fontsize=6)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"mass_ratio_plot.py: wrote {out} ({len(cols)} classes x {len(quantities)} quantities)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
