#!/usr/bin/python3
"""The contact-model calibration table: sand's collisions beside the seed's numbers.

    /usr/bin/python3 scripts/calibration.py RESULTS.jsonl [--sand build/sand] [--out docs/calibration-table.md]
                                            [--plot docs/calibration-largest.png]

For every contact model in the results, runs `sand analyse --model M --json` and prints one
Markdown table per class: per velocity and impact parameter the largest fragment, M_r, M_G and
phi/phi_ini of each model (orientation means, with the spread over orientations), beside the
seed's b-averaged table values (Paszun & Dominik 2009, data/recipe/global_*.csv) and, for
head-on collisions, the seed's own statements (section "Fragment distribution"). Then a score
per model: RMS of log10(M_r) and of M_G and phi/phi_ini against the seed's tables, using our
two-b average (midpoint rings: b = 0 for [0, 0.25], b = 0.5 for [0.25, 1]) -- a rough stand-in
for the seed's six-b average, which gives grazing collisions more weight.
"""
import csv
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def seed_table(name):
    path = os.path.join(ROOT, "data", "recipe", f"global_{name}.csv")
    rows = [r for r in csv.reader(open(path)) if r and not r[0].startswith("#")]
    cols = [float(c) for c in rows[0][1:]]
    table = {}
    for r in rows[1:]:
        e = float(r[0])
        for c, v in zip(cols, r[1:]):
            table[(e, c)] = float(v)
    return table


def lookup(table, e, col):
    best = min(table, key=lambda k: (abs(math.log(k[0] / e)), abs(k[1] - col)))
    if abs(math.log(best[0] / e)) > 0.05 or abs(best[1] - col) > 1e-6:
        return None
    return table[best]


def plot(per, path):
    """Largest fragment against E/(N E_br), per model, head-on and at b = 0.5, both classes."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    styles = {"jkr": "k:", "first-contact": "b--", "first-contact-every": "r-", "break-scaled": "g-."}
    for ax, cls in zip(axes, ["tpca-df2", "pca"]):
        for m, d in per.items():
            for b, marker in ((0.0, "o"), (0.5, "s")):
                pts = sorted((pt["E_over_N_Ebr"], pt["largest_fraction"]) for pt in d["per_b"]
                             if pt["class"] == cls and pt["b_frac"] == b)
                if not pts:
                    continue
                ax.plot([p[0] for p in pts], [p[1] for p in pts], styles.get(m, "-"), marker=marker,
                        label=f"{m}, b={b:g}", alpha=1.0 if b == 0 else 0.5)
        if cls == "pca":
            ax.plot([3.66], [0.15], "k*", markersize=14, label="seed: head-on, ~15%")
        ax.axvline(0.1, color="grey", lw=0.5)
        ax.axvline(1.0, color="grey", lw=0.5)
        ax.set_xscale("log")
        ax.set_xlabel("E / (N E_br)")
        ax.set_title(f"{cls}, N = 2 x 1000")
    axes[0].set_ylabel("largest fragment / total mass")
    axes[1].legend(fontsize=6, loc="lower left")
    fig.suptitle("contact-model presets at N = 1000 (grey: the seed's erosion onset and fragmentation)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    results = argv[1]
    sand = os.path.join(ROOT, "build", "sand")
    out = None
    if "--sand" in argv:
        sand = argv[argv.index("--sand") + 1]
    if "--out" in argv:
        out = argv[argv.index("--out") + 1]
    models = sorted({json.loads(l)["task"].get("model", "") for l in open(results) if l.strip()})
    order = ["jkr", "first-contact", "first-contact-every", "break-scaled"]
    models = [m for m in order if m in models] + [m for m in models if m not in order]
    per = {}
    for m in models:
        j = json.loads(subprocess.run([sand, "analyse", results, "--model", m, "--json"], check=True,
                                      capture_output=True, text=True).stdout)
        per[m] = {"per_b": j["per_b"], "avg": j["points"]}
    # Orientation spreads are not in the analysis: take them from the records.
    spread = {}
    for line in open(results):
        if not line.strip():
            continue
        r = json.loads(line)
        t = r["task"]
        key = (t.get("model", ""), t["class"], t["velocity"], t["b_frac"])
        spread.setdefault(key, []).append(r["largest_fraction"])
    seeds = {q: seed_table(q) for q in ("M_r", "M_G", "phi_ratio")}
    text = []
    p = text.append
    classes = sorted({pt["class"] for m in models for pt in per[m]["per_b"]}, key=lambda c: c != "tpca-df2")
    for cls in classes:
        pts = {m: {(pt["velocity"], pt["b_frac"]): pt for pt in per[m]["per_b"] if pt["class"] == cls} for m in models}
        any_pt = next(iter(pts[models[0]].values()))
        col = any_pt["phi_axis"]
        p(f"\n### {cls} (the seed's {col} column; measured phi_ini {any_pt['phi_ini']:.3f})\n")
        p("largest fragment (mean over orientations, min-max), M_r, M_G, phi/phi_ini; last column: the seed's "
          "b-averaged table values M_r / M_G / phi/phi_ini at that energy and column.\n")
        p("| v [m/s] | E/(N E_br) | b/b_max | " + " | ".join(models) + " | seed (b-averaged) |")
        p("|---|---|---|" + "---|" * len(models) + "---|")
        for (v, b) in sorted(pts[models[0]]):
            e = pts[models[0]][(v, b)]["E_over_N_Ebr"]
            cells = []
            for m in models:
                pt = pts[m].get((v, b))
                if not pt:
                    cells.append("-")
                    continue
                lf = spread.get((m, cls, v, b), [])
                rng = f" ({min(lf):.2f}-{max(lf):.2f})" if len(lf) > 1 else ""
                unset = f", {pt['unsettled']} unsettled" if pt["unsettled"] else ""
                cells.append(f"{pt['largest_fraction']:.2f}{rng}; {pt['M_r']:.3g}; {pt['M_G']:.2f}; "
                             f"{pt['phi_ratio']:.2f}{unset}")
            erow = pts[models[0]][(v, b)]["E_over_N_Eroll"]
            sr = lookup(seeds["M_r"], e, col)
            sg = lookup(seeds["M_G"], e, col)
            sp = lookup(seeds["phi_ratio"], erow, col)
            seed = " / ".join("-" if x is None else f"{x:.3g}" for x in (sr, sg, sp))
            p(f"| {v / 100:g} | {e:.3g} | {b:g} | " + " | ".join(cells) + f" | {seed} |")
    # Scores against the seed's tables with our two-b average.
    p("\n### Score against the seed's tables (two-b average; lower is closer)\n")
    p("| model | RMS log10 M_r | RMS M_G | RMS phi/phi_ini | head-on pca at 3.66 N E_br: largest (seed ~0.15), q (seed ~-1) "
      "| head-on pca at 0.229 / 0.915 N E_br: q (seed ~-0.3 up to N E_br) | head-on at 0.129 N E_br: largest tpca / pca (seed: onset of erosion, ~1) |")
    p("|---|---|---|---|---|---|---|")
    for m in models:
        dr, dg, dp = [], [], []
        for pt in per[m]["avg"]:
            col = pt["phi_axis"]
            sr = lookup(seeds["M_r"], pt["E_over_N_Ebr"], col)
            sg = lookup(seeds["M_G"], pt["E_over_N_Ebr"], col)
            sp = lookup(seeds["phi_ratio"], pt["E_over_N_Eroll"], col)
            if sr is not None and sr > 0:
                dr.append(math.log10(max(pt["M_r"], 1e-4) / sr))
            if sg is not None:
                dg.append(pt["M_G"] - sg)
            if sp is not None and pt["phi_ratio"] is not None:
                dp.append(pt["phi_ratio"] - sp)
        rms = lambda xs: math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")
        head = [pt for pt in per[m]["per_b"] if pt["class"] == "pca" and pt["b_frac"] == 0 and abs(pt["velocity"] - 400) < 1]
        hs = f"{head[0]['largest_fraction']:.2f}, {head[0]['q']:.2f}" if head else "-"
        def head_on(cls, v):
            pts = [pt for pt in per[m]["per_b"] if pt["class"] == cls and pt["b_frac"] == 0 and abs(pt["velocity"] - v) < 1]
            return pts[0] if pts else None
        qs = " / ".join(f"{pt['q']:.2f}" if pt else "-" for pt in (head_on("pca", 100), head_on("pca", 200)))
        onset = " / ".join(f"{pt['largest_fraction']:.2f}" if pt else "-" for pt in (head_on("tpca-df2", 75), head_on("pca", 75)))
        p(f"| {m} | {rms(dr):.2f} | {rms(dg):.3f} | {rms(dp):.3f} | {hs} | {qs} | {onset} |")
    if "--plot" in argv:
        plot(per, argv[argv.index("--plot") + 1])
    s = "\n".join(text) + "\n"
    if out:
        open(out, "w").write(s)
    print(s)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
