#!/usr/bin/python3
"""The ends of the mass-ratio axis against the reproduction's own studies (issue 26;
docs/mass-ratio.md, "The ends of the axis").

usage: mass_ratio_ends.py OUT MASS_RATIO.jsonl GLOBAL.jsonl LOCAL.jsonl
       (env SAND, default build/sand; BOOTSTRAP, default 1000)

- ratio 1 of MASS_RATIO (b-averaged with the seed's weights) against the equal-mass study GLOBAL
  (e.g. seed-global-n1000.jsonl), class by class and velocity by velocity, in the global
  quantities M_G, M_r, q, sigma_G and phi_ratio;
- the monomer (the smallest ratio, <= 0.001) of MASS_RATIO at b = 0 against LOCAL (the seed's
  local set-up is central: seed-local-classes.jsonl), in ejected_mass and phi_ratio.
Only classes present on both sides are compared. Each side is analysed by `sand analyse --json
--bootstrap` on its own; per cell z = (ours - reference) / (68 % half-widths added in quadrature).
Two independent estimates of one value give |z| < 1 in about 68 % of cells and a mean z near 0;
a mean z away from 0 over many cells is a bias. Cells where both intervals have zero width and
the values are equal (both stick, or q is not fitted on either side) count as agreeing (z = 0);
the summary says how many cells had any spread.
At the monomer end the per-collision ejecta are also compared directly, cell by cell, with an
exact two-sided rank test (rank_test): the ejecta of a monomer are bimodal (a few monomers, or
hundreds where a weak target splits), and a mean's bootstrap interval over a handful of runs
does not hold that; the rank test does, and asks whether the two samples can come from one
distribution.
Writes OUT/ends.md (the tables and per quantity: cells, share with |z| < 1, mean z) and
OUT/ends.json; prints ends.md.
"""
import collections
import itertools
import json
import math
import os
import subprocess
import sys
import tempfile

GLOBAL_QUANTITIES = ["M_G", "M_r", "q", "sigma_G", "phi_ratio"]
LOCAL_QUANTITIES = ["ejected_mass", "phi_ratio"]
MONOMER_RATIO = 0.001 + 1e-12


def fail(message):
    sys.exit(f"mass_ratio_ends.py: error: {message}")


def analyse(sand, path, bootstrap):
    out = subprocess.run([sand, "analyse", path, "--json", "--bootstrap", str(bootstrap), "--allow-mixed-versions"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        fail(f"sand analyse {path}: {out.stderr.strip()}")
    return json.loads(out.stdout)


def half_width(p, q):
    iv = p.get("interval", {}).get(q)
    return 0.5 * (iv[1] - iv[0]) if iv else 0.0


def z_score(ours, ref, q):
    """(ours - ref) / combined half-width; 0 for equal values without spread, NaN where undefined."""
    a, b = ours.get(q), ref.get(q)
    if a is None or b is None or (isinstance(a, float) and math.isnan(a)) or (isinstance(b, float) and math.isnan(b)):
        return math.nan
    s = math.hypot(half_width(ours, q), half_width(ref, q))
    if s > 0:
        return (a - b) / s
    return 0.0 if a == b else math.copysign(math.inf, a - b)


def compare(ours, refs, quantities):
    """ours, refs: {(class, velocity): point}. Rows for the keys on both sides, and a summary per quantity."""
    rows = []
    for key in sorted(set(ours) & set(refs)):
        rows.append((key, {q: (ours[key].get(q), refs[key].get(q), z_score(ours[key], refs[key], q)) for q in quantities}))
    summary = {}
    for q in quantities:
        zs = [r[1][q][2] for r in rows if not math.isnan(r[1][q][2])]
        finite = [z for z in zs if math.isfinite(z)]
        spread = [r for r in rows if not math.isnan(r[1][q][2]) and
                  math.hypot(half_width(ours[r[0]], q), half_width(refs[r[0]], q)) > 0]
        summary[q] = {"cells": len(zs), "with_spread": len(spread), "within_1": sum(1 for z in zs if abs(z) < 1),
                      "mean_z": sum(finite) / len(finite) if finite else math.nan}
    return rows, summary


def points_by_key(analysis, select, per_b=False):
    out = {}
    for p in analysis["per_b" if per_b else "points"]:
        if select(p):
            out[(p["class"], round(p["velocity"], 6))] = p
    return out


def table(title, rows, summary, quantities):
    lines = [f"### {title}", "", "| class | v [cm/s] | " + " | ".join(f"{q}: ours / ref (z)" for q in quantities) + " |",
             "|---|---|" + "---|" * len(quantities)]
    for (cls, v), cells in rows:
        lines.append(f"| {cls} | {v:g} | " + " | ".join(
            "-" if a is None or b is None else f"{a:.3g} / {b:.3g} ({z:+.1f})" for a, b, z in (cells[q] for q in quantities)) + " |")
    lines += ["", "| quantity | cells (with spread) | share with abs(z) < 1 | mean z |", "|---|---|---|---|"]
    for q in quantities:
        s = summary[q]
        share = s["within_1"] / s["cells"] if s["cells"] else math.nan
        lines.append(f"| {q} | {s['cells']} ({s['with_spread']}) | {share:.2f} | {s['mean_z']:+.2f} |")
    return lines


def midranks(values):
    """Ranks 1..n of values, ties sharing their mean rank."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    ranks = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            ranks[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return ranks


def rank_test(a, b, max_subsets=500000):
    """Two-sided exact permutation p of the rank sum (Wilcoxon-Mann-Whitney, ties as mid-ranks):
    the share of the C(n_a + n_b, n_a) relabellings whose rank sum lies at least as far from its
    mean as the observed one. Per-collision values, so a distribution with rare large events (a
    target that splits) is compared as it is, not through a mean's bootstrap interval. NaN when a
    side is empty or every value is equal."""
    n_a, n_b = len(a), len(b)
    if n_a == 0 or n_b == 0 or len(set(a) | set(b)) < 2:
        return math.nan
    ranks = midranks(list(a) + list(b))
    mean = n_a * (n_a + n_b + 1) / 2
    observed = abs(sum(ranks[:n_a]) - mean)
    if math.comb(n_a + n_b, n_a) > max_subsets:
        raise ValueError(f"rank_test: {n_a} + {n_b} values: too many relabellings to enumerate")
    hits = total = 0
    for subset in itertools.combinations(ranks, n_a):
        total += 1
        if abs(sum(subset) - mean) >= observed - 1e-9:
            hits += 1
    return hits / total


def monomer_ejecta(path):
    """(class, velocity) -> the per-collision ejected mass in projectile masses (all but the
    largest fragment, as the analysis's local ejected_mass) of the head-on monomer records."""
    out = collections.defaultdict(list)
    with open(path) as fh:
        for line in fh:
            if not line.strip():
                continue
            r = json.loads(line)
            t = r["task"]
            n1, n2 = r["N1"], r["N2"]
            if t.get("b_frac", 0.0) != 0.0 or min(n1, n2) / max(n1, n2) > MONOMER_RATIO:
                continue
            largest = max(f["n"] for f in r["fragments"])
            out[(t["class"], round(t["velocity"], 6))].append((n1 + n2 - largest) / min(n1, n2))
    return out


def rank_table(ours, refs):
    lines = ["### the monomer at b = 0, per collision: exact rank test", "",
             "| class | v [cm/s] | runs ours / ref | median ours / ref | p |", "|---|---|---|---|---|"]
    ps = []
    for key in sorted(set(ours) & set(refs)):
        a, b = ours[key], refs[key]
        p = rank_test(a, b)
        if not math.isnan(p):
            ps.append(p)
        med = lambda x: sorted(x)[len(x) // 2] if len(x) % 2 else 0.5 * (sorted(x)[len(x) // 2 - 1] + sorted(x)[len(x) // 2])
        lines.append(f"| {key[0]} | {key[1]:g} | {len(a)} / {len(b)} | {med(a):.3g} / {med(b):.3g} | "
                     + ("-" if math.isnan(p) else f"{p:.3f}") + " |")
    below = sum(1 for p in ps if p < 0.05)
    lines += ["", f"{len(ps)} cells tested: {below} with p < 0.05 ({0.05 * len(ps):.1f} expected by chance when both "
              f"sides draw from one distribution); smallest p {min(ps) if ps else math.nan:.3f} (Bonferroni level for "
              f"{len(ps)} cells: {0.05 / max(1, len(ps)):.4f})."]
    return lines, {"cells": len(ps), "below_0.05": below, "p": ps}


def finite_or_none(x):
    """JSON has no NaN or infinity: null for those."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: finite_or_none(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [finite_or_none(v) for v in x]
    return x


def main(argv):
    if len(argv) != 5:
        sys.stderr.write(__doc__)
        return 1
    out_dir, mr_path, global_path, local_path = argv[1:]
    for f in (mr_path, global_path, local_path):
        if not os.path.isfile(f):
            fail(f"{f}: no such results file")
    sand = os.environ.get("SAND", "build/sand")
    bootstrap = int(os.environ.get("BOOTSTRAP", "1000"))
    mr = analyse(sand, mr_path, bootstrap)
    g = analyse(sand, global_path, bootstrap)
    loc = analyse(sand, local_path, bootstrap)
    ours_global = points_by_key(mr, lambda p: abs(p["mass_ratio"] - 1) < 1e-9)
    ref_global = points_by_key(g, lambda p: abs(p["mass_ratio"] - 1) < 1e-9)
    ours_local = points_by_key(mr, lambda p: p["mass_ratio"] <= MONOMER_RATIO and p["b_frac"] == 0.0, per_b=True)
    ref_local = points_by_key(loc, lambda p: p["mass_ratio"] <= MONOMER_RATIO)
    g_rows, g_sum = compare(ours_global, ref_global, GLOBAL_QUANTITIES)
    l_rows, l_sum = compare(ours_local, ref_local, LOCAL_QUANTITIES)
    if not g_rows and not l_rows:
        fail("no class and velocity is on both sides (ratios in " + mr_path + ": " +
             ", ".join(f"{r:g}" for r in sorted({p["mass_ratio"] for p in mr["points"]})) + ")")
    lines = [f"Ends of the mass-ratio axis ({os.path.basename(mr_path)}) against the reproduction "
             f"({os.path.basename(global_path)}, {os.path.basename(local_path)}); {bootstrap} bootstrap replicates, "
             "68 % intervals; z = difference / half-widths in quadrature.", ""]
    lines += table("ratio 1 (b-averaged) against the equal-mass study", g_rows, g_sum, GLOBAL_QUANTITIES) + [""]
    lines += table("the monomer at b = 0 against the local study (central)", l_rows, l_sum, LOCAL_QUANTITIES) + [""]
    r_lines, r_sum = rank_table(monomer_ejecta(mr_path), monomer_ejecta(local_path))
    lines += r_lines
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "ends.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    with open(os.path.join(out_dir, "ends.json"), "w") as fh:
        json.dump(finite_or_none({"inputs": {"mass_ratio": mr_path, "global": global_path, "local": local_path, "bootstrap": bootstrap,
                              "program": mr.get("program")},
                   "global": {"summary": g_sum, "rows": [[list(k), c] for k, c in g_rows]},
                   "local": {"summary": l_sum, "rows": [[list(k), c] for k, c in l_rows]},
                   "local_rank_test": r_sum}), fh, indent=1)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
