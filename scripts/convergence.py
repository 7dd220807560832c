#!/usr/bin/python3
"""N convergence of the outcome at fixed E / (N E_br) (issue 25, part 2; docs/convergence.md).

usage: convergence.py OUT RESULTS.jsonl [MORE.jsonl ...]   (env SAND, default build/sand; BOOTSTRAP, default 400)

The classes of the convergence studies are named <family>-n<N> (tpca-df2-n250, ...). Per impact
parameter the records are analysed on their own (`sand analyse --json` on the records of that b,
so that the bootstrap over realisations gives each point its interval), and per (family, energy,
b) the quantities M_G, largest_fraction, M_r, q and phi_ratio are tabulated against N.
Writes OUT/convergence.md (the tables, and per quantity the change from the smallest to the
largest N in units of its combined interval) and OUT/convergence.png (each quantity against N).
"""
import collections
import json
import math
import os
import re
import subprocess
import sys
import tempfile

QUANTITIES = ["M_G", "largest_fraction", "M_r", "q", "phi_ratio"]


def analyse(sand, records, bootstrap):
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "r.jsonl")
        with open(path, "w") as f:
            for r in records:
                f.write(json.dumps(r) + "\n")
        out = subprocess.run([sand, "analyse", path, "--json", "--bootstrap", str(bootstrap), "--allow-mixed-versions"],
                             capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit("convergence.py: error: sand analyse: " + out.stderr.strip())
        return json.loads(out.stdout)


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 1
    out_dir, files = argv[1], argv[2:]
    sand = os.environ.get("SAND", "build/sand")
    bootstrap = int(os.environ.get("BOOTSTRAP", "400"))
    by_b = collections.defaultdict(list)
    for f in files:
        if not os.path.isfile(f):
            sys.exit(f"convergence.py: error: {f}: no such results file")
        with open(f) as fh:
            for line in fh:
                if line.strip():
                    r = json.loads(line)
                    by_b[r["task"]["b_frac"]].append(r)
    rows = []  # (family, N, E, b, point)
    for b, recs in sorted(by_b.items()):
        a = analyse(sand, recs, bootstrap)
        for p in a["points"]:
            m = re.fullmatch(r"(.+)-n(\d+)", p["class"])
            if not m:
                sys.exit(f"convergence.py: error: class '{p['class']}' is not named <family>-n<N>")
            rows.append((m.group(1), int(m.group(2)), p["E_over_N_Ebr"], b, p))
    os.makedirs(out_dir, exist_ok=True)
    groups = collections.defaultdict(list)
    for fam, n, e, b, p in rows:
        groups[(fam, round(e, 2), b)].append((n, p))
    lines = ["| class | E/(N E_br) | b | N | runs | " + " | ".join(QUANTITIES) + " |",
             "|---|---|---|---|---|" + "---|" * len(QUANTITIES)]
    drift = ["| class | E/(N E_br) | b | " + " | ".join(f"{q}: change (z)" for q in QUANTITIES) + " |",
             "|---|---|---|" + "---|" * len(QUANTITIES)]

    def cell(p, q):
        v = p.get(q)
        iv = p.get("interval", {}).get(q)
        if v is None:
            return "-"
        return f"{v:.3g} [{iv[0]:.3g}, {iv[1]:.3g}]" if iv else f"{v:.3g}"

    for key in sorted(groups):
        pts = sorted(groups[key])
        for n, p in pts:
            lines.append(f"| {key[0]} | {key[1]:.3g} | {key[2]:g} | {n} | {p['collisions']} | " +
                         " | ".join(cell(p, q) for q in QUANTITIES) + " |")
        (n0, p0), (n1, p1) = pts[0], pts[-1]
        cells = []
        if n0 == n1:  # one N so far (a study still running): no change to give
            drift.append(f"| {key[0]} | {key[1]:.3g} | {key[2]:g} | " + " | ".join("-" for _ in QUANTITIES) + " |")
            continue
        for q in QUANTITIES:
            a, b = p0.get(q), p1.get(q)
            ia, ib = p0.get("interval", {}).get(q), p1.get("interval", {}).get(q)
            if a is None or b is None:
                cells.append("-")
                continue
            s = math.hypot((ia[1] - ia[0]) / 2 if ia else 0, (ib[1] - ib[0]) / 2 if ib else 0)
            z = (b - a) / s if s > 0 else float("nan")
            cells.append(f"{b - a:+.3g} ({z:+.1f})")
        drift.append(f"| {key[0]} | {key[1]:.3g} | {key[2]:g} | " + " | ".join(cells) + f" |")
    with open(os.path.join(out_dir, "convergence.md"), "w") as fh:
        fh.write("Per point: value [68 % bootstrap interval over realisations].\n\n" + "\n".join(lines) + "\n\n"
                 "From the smallest to the largest N: the change and z = change / (half-widths added in quadrature).\n\n" +
                 "\n".join(drift) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("convergence.py: error: matplotlib is missing (apt install python3-matplotlib)")
    fig, axes = plt.subplots(1, len(QUANTITIES), figsize=(4.2 * len(QUANTITIES), 3.8))
    for ax, q in zip(axes, QUANTITIES):
        for i, key in enumerate(sorted(groups)):
            pts = sorted(groups[key])
            ns = [n for n, _ in pts]
            vs = [p.get(q) if p.get(q) is not None else math.nan for _, p in pts]
            # a percentile interval need not hold the estimate (a skewed spread): clip at 0
            lo = [max(0.0, v - p.get("interval", {}).get(q, [v, v])[0]) for v, (_, p) in zip(vs, pts)]
            hi = [max(0.0, p.get("interval", {}).get(q, [v, v])[1] - v) for v, (_, p) in zip(vs, pts)]
            ax.errorbar(ns, vs, yerr=[lo, hi], marker="o", ms=3, capsize=2,
                        ls="-" if key[0].endswith("2") else "--", label=f"{key[0]} E={key[1]:.3g} b={key[2]:g}")
        ax.set_xscale("log")
        ax.set_xlabel("N per aggregate")
        ax.set_title(q, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "convergence.png"), dpi=110)
    print("\n".join(lines))
    print()
    print("\n".join(drift))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
