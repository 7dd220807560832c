#!/usr/bin/python3
"""The seed's collision recipe (Paszun & Dominik 2009, A&A 507, 1023) side by side with ours.

Reads an analysis directory written by `sand analyse RESULTS... -o DIR --compare data/recipe`
(DIR/analysis.json: the b-averaged `points` with bootstrap `interval`s; DIR/tables/*.csv: our
recipe tables) and the seed's tables (data/recipe/*.csv, format "sand-recipe-table 1",
docs/recipe.md), and writes into OUT_DIR:

  global-quantities.png  q, M_r, M_G, sigma_G (vs E/(N E_br)) and phi/phi_ini (vs E/(N E_roll)) of
                         the global branch (equal aggregates); one colour per phi_ini column; ours
                         as points with the bootstrap interval (open markers where the interval is
                         incomplete, e.g. one orientation per b), the seed's table as a line with
                         crosses;
  local-quantities.png   the same for the local branch (a monomer onto the target): the ejected
                         mass / projectile mass (vs E/(N_mu E_br)) and phi/phi_ini (vs E/(N E_roll));
  distro-baver.png       b-averaged F(m) = f(m) m^2 (mass fraction per ln m) vs m/M_tot for each
                         global class at four of the seed's Fig. distro-baver energies: ours as
                         steps, the seed's distribution reconstructed from its tables (q, M_r, M_G,
                         sigma_G) at that energy and phi_ini column as a line;
  remnant.png            the largest fragment / total mass vs E/(N E_br) per column (the seed's
                         Fig. remnant has no table: ours only), global and local branches;
  zscores.png            the fair comparison's z = (sand - seed) / sqrt(s_sand^2 + s_seed^2) of
                         every non-trivial cell (analysis.json "comparison_fair", written with
                         --compare), one panel per table over energy and phi_ini, |z| = 2 marked.

The seed's reconstruction (its section "Distribution of fragment masses", eq. fit-function, and
docs/recipe.md, which this follows exactly): with x = m/M_tot and x0 = m0/M_tot,
    F(x) = A x^q                         on [x0, 1/4], holding M_r/(1+M_r) of the mass,
         + B x exp(-(x - M_G)^2 / (2 sigma_G^2))   on [x0, 1], holding 1/(1+M_r),
i.e. the Gaussian is one in dM/dm (mass per unit mass), so that M_G is the mass-weighted mean of
the seed's eq. mean-gaussian; both parts are normalised analytically (power law) and through erf
(the Gaussian truncated at x0 and at the total mass).

M_tot (the monomer count of the two aggregates) is not in analysis.json: it is read from the
results files the analysis names (N1 + N2 of a record of that class and mass ratio), or given
with --n-total; failing both, the seed's 1000-monomer target is assumed (N = 1000 (1 + ratio)).

Usage: /usr/bin/python3 scripts/reproduction_plots.py ANALYSIS_DIR SEED_RECIPE_DIR OUT_DIR
Run with Debian's python3 (numpy, matplotlib). Prints one line per figure: the file and how many
of our points and of the seed's cells were drawn. Bad input: one line on stderr, exit 1.
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

PROG = "reproduction_plots.py"


class InputError(Exception):
    pass


# --------------------------------------------------------------------------------------------
# "sand-recipe-table 1" (docs/recipe.md)

def read_table(path):
    """Returns dict(meta, row_axis, rows (n), cols (k), values (n x k)); raises InputError."""
    try:
        with open(path, encoding="utf-8") as fh:
            lines = fh.read().splitlines()
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror or e}")
    meta = {}
    header = None
    rows, vals = [], []
    seen_magic = False
    for ln, raw in enumerate(lines, 1):
        s = raw.strip()
        if not s:
            continue
        if not seen_magic:
            if s != "# sand-recipe-table 1":
                raise InputError(f"{path}:{ln}: not a 'sand-recipe-table 1' file")
            seen_magic = True
            continue
        if s.startswith("#"):
            body = s[1:].strip()
            if header is None and ":" in body:
                k, v = body.split(":", 1)
                k = k.strip()
                if k and all(c.isalnum() or c in "_.-" for c in k):
                    meta.setdefault(k, v.strip())
            continue
        cells = [c.strip() for c in s.split(",")]
        if header is None:
            header = cells
            try:
                cols = [float(c) for c in cells[1:]]
            except ValueError:
                raise InputError(f"{path}:{ln}: column axis values must be numbers")
            continue
        if len(cells) != len(header):
            raise InputError(f"{path}:{ln}: {len(cells)} cells, the header has {len(header)}")
        try:
            nums = [float(c) for c in cells]
        except ValueError:
            raise InputError(f"{path}:{ln}: cells must be numbers")
        rows.append(nums[0])
        vals.append(nums[1:])
    if not seen_magic or header is None or not rows:
        raise InputError(f"{path}: empty or incomplete table")
    return {"meta": meta, "row_axis": meta.get("row_axis", header[0]), "rows": np.array(rows),
            "cols": np.array(cols), "values": np.array(vals), "path": path}


def load_tables(d, names, required):
    out = {}
    for n in names:
        p = os.path.join(d, n + ".csv")
        if os.path.isfile(p):
            out[n] = read_table(p)
        elif required:
            print(f"{PROG}: note: {p} missing, that panel has no seed line", file=sys.stderr)
    return out


# --------------------------------------------------------------------------------------------
# helpers

def same(a, b, rel=1e-6):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def near_log(a, b, rel=0.05):
    return a > 0 and b > 0 and abs(math.log(a / b)) <= rel


def finite(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


def draw_point(ax, x, y, lo, hi, marker, c, complete):
    """One of our points: filled where the bootstrap interval is complete, open where not; the
    interval as an error bar unless it is degenerate (lo = hi = y, e.g. one orientation)."""
    yerr = [[max(0.0, y - lo)], [max(0.0, hi - y)]]
    style = dict(color=c, ms=5, mfc=c if complete else "none", mec=c, zorder=3)
    if yerr[0][0] > 0 or yerr[1][0] > 0:
        ax.errorbar([x], [y], yerr=yerr, fmt=marker, capsize=2, lw=1, **style)
    else:
        ax.plot([x], [y], marker, **style)


def column_colours(values):
    cmap = plt.get_cmap("tab10")
    return {v: cmap(i % 10) for i, v in enumerate(sorted(values))}


def colour_of(colours, phi):
    for k, c in colours.items():
        if same(k, phi):
            return c
    return "grey"


AXIS_LABEL = {
    "E_over_N_Ebr": r"$E\,/\,(N E_\mathrm{br})$  [1]",
    "E_over_N_Eroll": r"$E\,/\,(N E_\mathrm{roll})$  [1]",
    "E_over_Nmu_Ebr": r"$E\,/\,(N_\mu E_\mathrm{br})$  [1]",
}
DEFAULT_AXIS = {"q": "E_over_N_Ebr", "M_r": "E_over_N_Ebr", "M_G": "E_over_N_Ebr",
                "sigma_G": "E_over_N_Ebr", "phi_ratio": "E_over_N_Eroll",
                "ejected_mass": "E_over_Nmu_Ebr"}

# (table name, point key, y label, log y, title)
GLOBAL_PANELS = [
    ("global_q", "q", r"$q$  [1]", False, r"power-law slope $q$ ($F \propto m^q$)"),
    ("global_M_r", "M_r", r"$M_\mathrm{r}$  [1]", True, r"mass ratio power law / Gaussian $M_\mathrm{r}$"),
    ("global_M_G", "M_G", r"$M_\mathrm{G}\,/\,(m_1+m_2)$  [1]", False, r"mean mass of the Gaussian $M_\mathrm{G}$"),
    ("global_sigma_G", "sigma_G", r"$\sigma_\mathrm{G}\,/\,(m_1+m_2)$  [1]", False,
     r"width of the Gaussian $\sigma_\mathrm{G}$"),
    ("global_phi_ratio", "phi_ratio", r"$\phi_\sigma\,/\,\phi_\sigma^\mathrm{ini}$  [1]", False,
     r"compaction $\phi_\sigma/\phi_\sigma^\mathrm{ini}$"),
]
LOCAL_PANELS = [
    ("local_ejected_mass", "ejected_mass", r"$m_\mathrm{ej}\,/\,m_\mathrm{proj}$  [1]", True,
     "ejected mass / projectile mass"),
    ("local_phi_ratio", "phi_ratio", r"$\phi_\sigma\,/\,\phi_\sigma^\mathrm{ini}$  [1]", False,
     r"target compaction $\phi_\sigma/\phi_\sigma^\mathrm{ini}$"),
]


def branch_ratio_test(ours, prefix):
    """A predicate on a point's mass ratio for the branch: our tables' `mass_ratio` when they name
    one, else the seed's selection rule (global above 0.1)."""
    for name, t in ours.items():
        if name.startswith(prefix) and "mass_ratio" in t["meta"]:
            try:
                r = float(t["meta"]["mass_ratio"])
                return lambda x, r=r: same(x, r, 1e-3)
            except ValueError:
                pass
    return (lambda x: x > 0.1) if prefix == "global" else (lambda x: x <= 0.1)


# --------------------------------------------------------------------------------------------
# quantity panels (figures 1 and 2)

def quantity_panel(ax, seed_t, our_t, key, ylabel, logy, title, pts, colours, counts):
    axis = (seed_t or our_t or {}).get("row_axis", DEFAULT_AXIS[key])
    drawn_seed = 0
    if seed_t is not None:
        for j, phi in enumerate(seed_t["cols"]):
            x, y = seed_t["rows"], seed_t["values"][:, j]
            ok = np.isfinite(y) & (y > 0 if logy else True)
            drawn_seed += int(ok.sum())
            ax.plot(x[ok], y[ok], "-x", color=colour_of(colours, phi), lw=1.0, ms=6, mew=1.2, alpha=0.8)
    drawn = skipped = 0
    by_phi = {}
    for p in pts:
        by_phi.setdefault(p["phi_axis"], []).append(p)
    for phi, ps in sorted(by_phi.items()):
        ps.sort(key=lambda p: p.get(axis, 0.0))
        c = colour_of(colours, phi)
        for p in ps:
            x, y = p.get(axis), p.get(key)
            if not (finite(x) and finite(y)) or x <= 0 or (logy and y <= 0):
                skipped += 1
                continue
            iv = (p.get("interval") or {}).get(key)
            lo, hi = (iv if isinstance(iv, list) and len(iv) == 2 and finite(iv[0]) and finite(iv[1])
                      else (y, y))
            if logy:
                lo = max(lo, y * 1e-3)
            complete = bool(p.get("interval_complete", False))
            marker = "o"
            if key == "q" and not p.get("q_fitted", True):
                marker = "s"
            draw_point(ax, x, y, lo, hi, marker, c, complete)
            drawn += 1
    ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(AXIS_LABEL.get(axis, axis))
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.25, which="both", lw=0.5)
    if drawn == 0 and drawn_seed == 0:
        ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center", va="center", color="grey")
    counts["ours"] += drawn
    counts["seed"] += drawn_seed
    counts["skipped"] += skipped


def legend_handles(colours, seed_cols, our_cols, with_q_note):
    h = []
    for phi in sorted(colours):
        tag = []
        if any(same(phi, s) for s in our_cols):
            tag.append("ours")
        if any(same(phi, s) for s in seed_cols):
            tag.append("seed")
        h.append(Line2D([], [], color=colours[phi], marker="o", lw=0,
                        label=rf"$\phi_\sigma^\mathrm{{ini}}$ = {phi:g}  ({' + '.join(tag) or '-'})"))
    h.append(Line2D([], [], color="k", marker="o", lw=0, label="sand (b-averaged), 68% bootstrap interval"))
    h.append(Line2D([], [], color="k", marker="o", mfc="none", lw=0,
                    label="sand, interval incomplete (too few orientations)"))
    if with_q_note:
        h.append(Line2D([], [], color="k", marker="s", mfc="none", lw=0, label="q not fitted (0, as the seed's 0.00)"))
    h.append(Line2D([], [], color="k", marker="x", lw=1, label="seed (Paszun & Dominik 2009, table)"))
    return h


def quantity_figure(path, panels, seed, ours, pts, title, ncols):
    seed_cols = sorted({float(c) for t in seed.values() for c in t["cols"]})
    our_cols = sorted({p["phi_axis"] for p in pts})
    allc = list(seed_cols)
    for c in our_cols:
        if not any(same(c, s) for s in allc):
            allc.append(c)
    colours = column_colours(allc)
    n = len(panels) + 1  # one more for the legend
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.7 * nrows), squeeze=False)
    counts = {"ours": 0, "seed": 0, "skipped": 0}
    flat = axes.ravel()
    for ax, (tname, key, ylabel, logy, ttl) in zip(flat, panels):
        quantity_panel(ax, seed.get(tname), ours.get(tname), key, ylabel, logy, ttl, pts, colours, counts)
    for ax in flat[len(panels):]:
        ax.axis("off")
    flat[len(panels)].legend(handles=legend_handles(colours, seed_cols, our_cols, any(k == "q" for _, k, *_ in panels)),
                             loc="center", fontsize=8, frameon=False, title="columns and symbols",
                             title_fontsize=9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return counts


# --------------------------------------------------------------------------------------------
# the seed's reconstruction (figure 3)

def seed_F(x, q, M_r, M_G, sigma_G, x0):
    """F(x) = dM/dln m / M_tot on x = m/M_tot (see the module docstring)."""
    x = np.asarray(x, dtype=float)
    F = np.zeros_like(x)
    Mr = max(M_r, 0.0)
    pl_mass, g_mass = Mr / (1.0 + Mr), 1.0 / (1.0 + Mr)
    hi = 0.25
    if pl_mass > 0 and hi > x0:
        lb = math.log(hi / x0)
        norm = lb if q == 0 else x0 ** q * math.expm1(q * lb) / q
        sel = (x >= x0) & (x <= hi)
        F[sel] += pl_mass / norm * x[sel] ** q
    if g_mass > 0 and sigma_G > 0:
        cdf = lambda v: 0.5 * (1.0 + math.erf((v - M_G) / (sigma_G * math.sqrt(2.0))))  # noqa: E731
        span = cdf(1.0) - cdf(x0)
        if span > 0:
            sel = (x >= x0) & (x <= 1.0)
            z = (x[sel] - M_G) / sigma_G
            F[sel] += x[sel] * g_mass / span * np.exp(-0.5 * z * z) / (sigma_G * math.sqrt(2.0 * math.pi))
    return F


def table_cell(t, energy, phi):
    """The seed's value at the row nearest `energy` (within 5% in ln) and column `phi`, or None."""
    if t is None:
        return None
    j = [k for k, c in enumerate(t["cols"]) if same(float(c), phi)]
    if not j:
        return None
    i = int(np.argmin(np.abs(np.log(t["rows"] / energy))))
    if not near_log(float(t["rows"][i]), energy):
        return None
    return float(t["values"][i, j[0]])


def log_edges(c, per_decade=5):
    """Bin edges around log-spaced centres; one centre gets the analysis's bin width
    (bins_per_decade), e.g. hit-and-stick, all the mass in the largest bin."""
    c = np.asarray(c, dtype=float)
    if len(c) == 1:
        w = 10.0 ** (0.5 / per_decade)
        return np.array([c[0] / w, c[0] * w])
    e = np.empty(len(c) + 1)
    e[1:-1] = np.sqrt(c[:-1] * c[1:])
    e[0] = c[0] ** 2 / e[1]
    e[-1] = c[-1] ** 2 / e[-2]
    return e


def find_n_total(data, analysis_path, wanted, override):
    """{(class, mass_ratio): N1 + N2} from the results files the analysis names."""
    out = {}
    if override:
        return {k: override for k in wanted}
    here = os.path.dirname(os.path.abspath(analysis_path))
    roots = [os.getcwd(), here, os.path.dirname(here), os.path.dirname(os.path.dirname(here)),
             os.path.dirname(os.path.dirname(os.path.abspath(__file__)))]
    for r in (data.get("inputs") or {}).get("results", []):
        cands = [r] if os.path.isabs(r) else [os.path.join(root, r) for root in roots]
        f = next((c for c in cands if os.path.isfile(c)), None)
        if f is None:
            continue
        try:
            with open(f, encoding="utf-8") as fh:
                for line in fh:
                    if len(out) == len(wanted):
                        break
                    try:
                        rec = json.loads(line)
                        task = rec.get("task") or {}
                        k = (task.get("class"), float(task.get("mass_ratio")))
                        n = int(rec["N1"]) + int(rec["N2"])
                    except (ValueError, KeyError, TypeError, AttributeError):
                        continue
                    for w in wanted:
                        if w not in out and w[0] == k[0] and same(w[1], k[1], 1e-6):
                            out[w] = n
        except OSError:
            continue
    for w in wanted:
        if w not in out:
            out[w] = round(1000 * (1 + w[1]))
            print(f"{PROG}: note: monomer count of class {w[0]} (ratio {w[1]:g}) not found in the results; "
                  f"assuming N = {out[w]} (use --n-total)", file=sys.stderr)
    return out


DISTRO_ENERGIES = [5.72e-4, 1.29e-1, 9.15e-1, 1.46e1]  # seed Fig. distro-baver A, C, D, F


def distro_figure(path, seed, pts, n_total, per_decade=5):
    classes = sorted({(p["phi_axis"], p["class"]) for p in pts})
    gcols = {float(c) for k, t in seed.items() if k.startswith("global") for c in t["cols"]}
    colours = column_colours(gcols | {c[0] for c in classes if not any(same(c[0], g) for g in gcols)})
    nr, nc = max(1, len(classes)), len(DISTRO_ENERGIES)
    fig, axes = plt.subplots(nr, nc, figsize=(3.6 * nc, 3.0 * nr + 0.6), squeeze=False, sharex=True, sharey=True)
    n_ours = n_seed = 0
    legend_done = False
    for i, (phi, cls) in enumerate(classes):
        N = n_total[(cls, next(p["mass_ratio"] for p in pts if p["class"] == cls and same(p["phi_axis"], phi)))]
        x0 = 1.0 / N
        c = colour_of(colours, phi)
        for j, E in enumerate(DISTRO_ENERGIES):
            ax = axes[i][j]
            cand = [p for p in pts if p["class"] == cls and same(p["phi_axis"], phi) and near_log(p["E_over_N_Ebr"], E)]
            info = []
            if cand:
                p = cand[0]
                m = np.asarray(p.get("F_m_over_m0") or [], dtype=float)
                F = np.asarray(p.get("F") or [], dtype=float)
                if len(m) >= 1 and len(m) == len(F):
                    e = log_edges(m, per_decade) / N
                    Fp = np.where(F > 0, F, 1e-12)
                    ax.stairs(Fp, e, color=c, lw=1.6, baseline=1e-12,
                              label="sand" + ("" if p.get("interval_complete") else " (interval incomplete)"))
                    n_ours += 1
                    info.append(f"sand: q={p['q']:.2f}{'' if p.get('q_fitted') else '*'} "
                                f"M_r={p['M_r']:.2g} M_G={p['M_G']:.2f} $\\sigma$={p['sigma_G']:.2f}")
            vals = [table_cell(seed.get("global_" + k), E, phi) for k in ("q", "M_r", "M_G", "sigma_G")]
            if all(v is not None and math.isfinite(v) for v in vals):
                q, Mr, MG, sG = vals
                x = np.logspace(math.log10(x0), 0, 600)
                x = np.unique(np.concatenate([x, [0.25, 0.25 * (1 - 1e-9), 1.0]]))
                Fs = seed_F(x, q, Mr, MG, sG, x0)
                ax.plot(x, np.where(Fs > 0, Fs, 1e-12), "k--", lw=1.2, label="seed, reconstructed")
                n_seed += 1
                info.append(f"seed: q={q:.2f} M_r={Mr:.2g} M_G={MG:.2f} $\\sigma$={sG:.2f}")
            if not info:
                ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center", va="center", color="grey")
            ax.text(0.03, 0.97, "\n".join(info), transform=ax.transAxes, ha="left", va="top", fontsize=6.5)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_ylim(1e-4, 30)
            ax.set_xlim(0.5 / N, 1.5)
            ax.grid(alpha=0.25, which="major", lw=0.5)
            if i == 0:
                ax.set_title(rf"$E = {E:.3g}\,N E_\mathrm{{br}}$", fontsize=9)
            if i == nr - 1:
                ax.set_xlabel(r"$m\,/\,M_\mathrm{tot}$  [1]")
            if j == 0:
                ax.set_ylabel(f"{cls}, " + r"$\phi_\sigma^\mathrm{ini}$" + f" = {phi:g}\n"
                              + r"$F(m) = f(m)\,m^2$  [mass fraction / ln m]", fontsize=8)
            if ax.get_legend_handles_labels()[0] and not legend_done:
                ax.legend(fontsize=7, loc="lower right")
                legend_done = True
    if not classes:
        axes[0][0].text(0.5, 0.5, "no global points", transform=axes[0][0].transAxes, ha="center")
    fig.suptitle("b-averaged fragment mass distributions (seed Fig. distro-baver): sand (steps) and the seed's "
                 "recipe reconstructed from its tables (dashed); * = q not fitted", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return n_ours, n_seed


def remnant_figure(path, gpts, lpts, seed):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    n = 0
    for ax, pts, ttl in ((axes[0], gpts, "global (equal aggregates)"),
                         (axes[1], lpts, "local (monomer onto the target)")):
        branch = "global" if ax is axes[0] else "local"
        sc = {float(c) for k, t in seed.items() if k.startswith(branch) for c in t["cols"]}
        cols = column_colours(sc | {p["phi_axis"] for p in pts if not any(same(p["phi_axis"], v) for v in sc)})
        groups = {}
        for p in pts:
            groups.setdefault((p["phi_axis"], p["class"]), []).append(p)
        for (phi, cls), ps in sorted(groups.items()):
            ps.sort(key=lambda p: p["E_over_N_Ebr"])
            c = colour_of(cols, phi)
            xs, ys = [], []
            for p in ps:
                x, y = p.get("E_over_N_Ebr"), p.get("largest_fraction")
                if not (finite(x) and finite(y)) or x <= 0:
                    continue
                iv = (p.get("interval") or {}).get("largest_fraction")
                lo, hi = (iv if isinstance(iv, list) and len(iv) == 2 and finite(iv[0]) and finite(iv[1]) else (y, y))
                draw_point(ax, x, y, lo, hi, "o", c, bool(p.get("interval_complete", False)))
                xs.append(x)
                ys.append(y)
                n += 1
            ax.plot(xs, ys, "-", color=c, lw=0.8, alpha=0.6,
                    label=rf"{cls}, $\phi_\sigma^\mathrm{{ini}}$ = {phi:g}")
        ax.set_xscale("log")
        ax.set_xlabel(AXIS_LABEL["E_over_N_Ebr"])
        ax.set_ylabel(r"$m_\mathrm{largest}\,/\,(m_1+m_2)$  [1]")
        ax.set_title(ttl, fontsize=9)
        ax.grid(alpha=0.25, which="both", lw=0.5)
        if pts:
            ax.legend(fontsize=7, title="open: interval incomplete", title_fontsize=7)
        else:
            ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center", va="center", color="grey")
    fig.suptitle("largest fragment, b-averaged, 68% bootstrap intervals (seed Fig. remnant; the seed gives no table)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return n


# --------------------------------------------------------------------------------------------

def zscore_figure(path, data):
    """One panel per table: z of each cell against its energy, a colour per phi_ini column."""
    fair = data.get("comparison_fair") or {}
    cells = [c for c in fair.get("cells", []) if isinstance(c, dict) and c.get("z") is not None]
    if not cells:
        return 0
    tables = sorted({c["table"] for c in cells}, key=lambda t: (not t.startswith("global"), t))
    ncols = 4
    nrows = (len(tables) + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.2 * nrows), squeeze=False)
    for ax in axes.flat[len(tables):]:
        ax.set_visible(False)
    summaries = {(s["table"], s["range"]): s for s in fair.get("summaries", [])}
    for ax, t in zip(axes.flat, tables):
        cs = [c for c in cells if c["table"] == t]
        phis = sorted({c["phi_ini"] for c in cs})
        colours = column_colours(phis)
        for phi in phis:
            pts = sorted((c["energy"], max(-8.0, min(8.0, c["z"]))) for c in cs if c["phi_ini"] == phi)
            ax.plot([e for e, _ in pts], [z for _, z in pts], "o-", color=colour_of(colours, phi), ms=4, lw=0.8,
                    label=f"{phi:g}")
        ax.axhspan(-2, 2, color="0.9", zorder=0)
        ax.axhline(0, color="0.5", lw=0.6)
        ax.set_xscale("log")
        ax.set_ylim(-8.5, 8.5)
        s = summaries.get((t, "all"), {})
        share = s.get("share_within_2")
        bias = s.get("bias")
        ax.set_title(f"{t}: |z|<2 in {100 * share:.0f} %, bias {bias:+.3g}" if share is not None and bias is not None
                     else t, fontsize=9)
        axis = {"local_ejected_mass": "E / (N_mu E_br)", "global_phi_ratio": "E / (N E_roll)",
                "local_phi_ratio": "E / (N E_roll)"}.get(t, "E / (N E_br)")
        ax.set_xlabel(axis)
        ax.set_ylabel("z (clipped at +-8)")
        ax.legend(fontsize=7, title="phi_ini", title_fontsize=7)
    fig.suptitle("sand vs Paszun & Dominik 2009: z per cell (grey band |z| < 2)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return len(cells)


def run(a):
    ap_path = a.analysis
    if os.path.isdir(ap_path):
        ap_path = os.path.join(ap_path, "analysis.json")
    if not os.path.isfile(ap_path):
        raise InputError(f"{ap_path}: no such file (expected the analysis.json written by `sand analyse -o DIR`)")
    try:
        with open(ap_path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, ValueError) as e:
        raise InputError(f"{ap_path}: cannot read the analysis JSON: {e}")
    if not isinstance(data, dict) or not isinstance(data.get("points"), list):
        raise InputError(f"{ap_path}: no 'points' list (not a `sand analyse` analysis.json)")
    if not os.path.isdir(a.seed):
        raise InputError(f"{a.seed}: no such directory (the seed's recipe tables, e.g. data/recipe)")
    gnames = [t for t, *_ in GLOBAL_PANELS]
    lnames = [t for t, *_ in LOCAL_PANELS]
    seed = load_tables(a.seed, gnames + lnames, required=True)
    if not seed:
        raise InputError(f"{a.seed}: none of the seed's recipe tables ({', '.join(gnames + lnames)}.csv) found")
    tdir = os.path.join(os.path.dirname(ap_path), "tables")
    ours = load_tables(tdir, gnames + lnames, required=False) if os.path.isdir(tdir) else {}

    pts = [p for p in data["points"] if isinstance(p, dict) and "phi_axis" in p and "mass_ratio" in p]
    is_g, is_l = branch_ratio_test(ours, "global"), branch_ratio_test(ours, "local")
    gpts = [p for p in pts if is_g(p["mass_ratio"])]
    lpts = [p for p in pts if is_l(p["mass_ratio"]) and not is_g(p["mass_ratio"])]
    try:
        os.makedirs(a.outdir, exist_ok=True)
    except OSError as e:
        raise InputError(f"{a.outdir}: cannot create the output folder: {e.strerror or e}")
    title = (f"sand ({data.get('model', '')}, {data.get('material', '')}; {data.get('collisions', '?')} collisions) "
             "vs Paszun & Dominik 2009")
    lines = []

    f = os.path.join(a.outdir, "global-quantities.png")
    c = quantity_figure(f, GLOBAL_PANELS, {k: v for k, v in seed.items() if k in gnames},
                        {k: v for k, v in ours.items() if k in gnames}, gpts,
                        "global branch (equal aggregates, b-averaged): " + title, 3)
    lines.append(f"{f}: {c['ours']} of our points ({len(gpts)} global points x 5 quantities; "
                 f"{c['skipped']} not drawable), {c['seed']} seed cells")
    f = os.path.join(a.outdir, "local-quantities.png")
    c = quantity_figure(f, LOCAL_PANELS, {k: v for k, v in seed.items() if k in lnames},
                        {k: v for k, v in ours.items() if k in lnames}, lpts,
                        "local branch (monomer onto the target): " + title, 3)
    lines.append(f"{f}: {c['ours']} of our points ({len(lpts)} local points x 2 quantities; "
                 f"{c['skipped']} not drawable, e.g. 0 on a log axis), {c['seed']} seed cells")
    f = os.path.join(a.outdir, "distro-baver.png")
    wanted = sorted({(p["class"], p["mass_ratio"]) for p in gpts})
    n_ours, n_seed = distro_figure(f, seed, gpts, find_n_total(data, ap_path, wanted, a.n_total),
                                  (data.get("inputs") or {}).get("bins_per_decade", 5))
    n_classes = len({(p['phi_axis'], p['class']) for p in gpts})
    lines.append(f"{f}: {n_ours} of our distributions, {n_seed} seed reconstructions "
                 f"({n_classes} class(es) x {len(DISTRO_ENERGIES)} energies)")
    f = os.path.join(a.outdir, "remnant.png")
    n = remnant_figure(f, gpts, lpts, seed)
    lines.append(f"{f}: {n} of our points, 0 seed cells (the seed has no table)")
    f = os.path.join(a.outdir, "zscores.png")
    n = zscore_figure(f, data)
    lines.append(f"{f}: {n} cells" if n else f"{f}: not written (no comparison_fair in the analysis: run analyse with --compare)")
    for ln in lines:
        print(ln)


def main():
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("analysis", help="analysis directory (or its analysis.json) from `sand analyse -o DIR`")
    ap.add_argument("seed", help="the seed's recipe tables (data/recipe)")
    ap.add_argument("outdir", help="folder for the PNG files")
    ap.add_argument("--n-total", type=int, default=None,
                    help="monomers in the two aggregates of a global collision (default: from the results files)")
    a = ap.parse_args()
    if a.n_total is not None and a.n_total < 2:
        ap.error("--n-total must be >= 2")
    try:
        run(a)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
