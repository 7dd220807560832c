#!/usr/bin/python3
"""Which energy normalisation makes the outcome smoothest across the mass ratio (issue 26;
docs/mass-ratio.md, "The normalisation").

usage: mass_ratio_smoothness.py RESULTS.jsonl [OUT.md]   (env SAND, default build/sand; BOOTSTRAP, default 400)

A normalisation X (E / (N_mu E_br) or E / (N E_br)) is good for a table over the mass ratio
when, at fixed X, the outcome hardly changes from one ratio to the next: the slices collapse.
For each class, quantity and pair of neighbouring ratios, both slices (b-averaged points,
`sand analyse --json --bootstrap`) are interpolated linearly in log X onto the X of each other's
points inside the range the two share, and the jump is measured as
    chi2 = mean over those points of (Q_r1 - Q_r2)^2 / (s_1^2 + s_2^2)
with s the 68 % half-widths (interpolated too). chi2 ~ 1 is a collapse within the noise; much
more than 1 is a real change with the ratio at fixed X. Pairs whose slices do not overlap in X
are listed as "no overlap" (E / (N E_br) shifts by (1 + r)^2 / r between slices).
Prints one table per quantity: per normalisation the chi2 (and the rms difference, in the
quantity's own unit) of each neighbouring pair and their medians.
"""
import collections
import json
import math
import os
import subprocess
import sys
import tempfile

# growth_efficiency is 1 - ejected_mass (both per projectile mass): one of them is enough
QUANTITIES = ["M_G", "largest_over_target", "M_r", "ejected_mass", "phi_ratio"]
NORMALISATIONS = {"E/(N_mu E_br)": "E_over_Nmu_Ebr", "E/(N E_br)": "E_over_N_Ebr"}
MIN_SPREAD = 1e-3  # floor of s in chi2: a slice that sticks everywhere has zero intervals


def fail(message):
    sys.exit(f"mass_ratio_smoothness.py: error: {message}")


def interp(xs, ys, x):
    """Linear in log x; xs increasing; x inside [xs[0], xs[-1]]."""
    lx = math.log(x)
    for k in range(len(xs) - 1):
        a, b = math.log(xs[k]), math.log(xs[k + 1])
        if a <= lx <= b:
            t = 0.0 if b == a else (lx - a) / (b - a)
            return ys[k] + t * (ys[k + 1] - ys[k])
    raise ValueError("outside the range")


def slice_curve(points, key, q):
    """Sorted (X, Q, s) of one ratio slice, the points with a finite Q."""
    out = []
    for p in points:
        v = p.get(q)
        if v is None or (isinstance(v, float) and math.isnan(v)):
            continue
        iv = p.get("interval", {}).get(q)
        s = 0.5 * (iv[1] - iv[0]) if iv else 0.0
        out.append((p[key], v, max(s, MIN_SPREAD)))
    return sorted(out)


def pair_chi2(c1, c2):
    """The jump between two slices over the X range they share, (chi2, rms difference); None
    without overlap."""
    if len(c1) < 2 or len(c2) < 2:
        return None
    lo, hi = max(c1[0][0], c2[0][0]), min(c1[-1][0], c2[-1][0])
    if lo >= hi:
        return None
    terms, squares = [], []
    for own, other in ((c1, c2), (c2, c1)):
        xs, ys, ss = zip(*other)
        for x, y, s in own:
            if lo <= x <= hi:
                d2 = (y - interp(xs, ys, x)) ** 2
                terms.append(d2 / (s * s + interp(xs, ss, x) ** 2))
                squares.append(d2)
    if not terms:
        return None
    return sum(terms) / len(terms), math.sqrt(sum(squares) / len(squares))


def smoothness(points, quantities=QUANTITIES, normalisations=NORMALISATIONS):
    """{quantity: {normalisation: [(class, r1, r2, (chi2, rms) or None)]}} over neighbouring ratios."""
    by_class = collections.defaultdict(lambda: collections.defaultdict(list))
    for p in points:
        by_class[p["class"]][p["mass_ratio"]].append(p)
    out = {q: {n: [] for n in normalisations} for q in quantities}
    for cls, slices in sorted(by_class.items()):
        ratios = sorted(slices)
        for r1, r2 in zip(ratios, ratios[1:]):
            for q in quantities:
                for name, key in normalisations.items():
                    chi2 = pair_chi2(slice_curve(slices[r1], key, q), slice_curve(slices[r2], key, q))
                    out[q][name].append((cls, r1, r2, chi2))
    return out


def median(values):
    v = sorted(values)
    if not v:
        return math.nan
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def report(result):
    lines = []
    for q, per_norm in result.items():
        lines += [f"### {q}", "", "| class | ratios | " + " | ".join(f"chi2 (rms jump) at fixed {n}" for n in per_norm) + " |",
                  "|---|---|" + "---|" * len(per_norm)]
        first = next(iter(per_norm.values()))
        for k, (cls, r1, r2, _) in enumerate(first):
            cells = []
            for rows in per_norm.values():
                c = rows[k][3]
                cells.append("no overlap" if c is None else f"{c[0]:.3g} ({c[1]:.2g})")
            lines.append(f"| {cls} | {r1:g} - {r2:g} | " + " | ".join(cells) + " |")
        lines.append("| median | | " + " | ".join(
            f"{median([r[3][0] for r in rows if r[3] is not None]):.3g} "
            f"({median([r[3][1] for r in rows if r[3] is not None]):.2g}; {sum(r[3] is not None for r in rows)} pairs)"
            for rows in per_norm.values()) + " |")
        lines.append("")
    return lines


def main(argv):
    if len(argv) not in (2, 3):
        sys.stderr.write(__doc__)
        return 1
    path = argv[1]
    if not os.path.isfile(path):
        fail(f"{path}: no such results file")
    sand = os.environ.get("SAND", "build/sand")
    bootstrap = os.environ.get("BOOTSTRAP", "400")
    out = subprocess.run([sand, "analyse", path, "--json", "--bootstrap", bootstrap, "--allow-mixed-versions"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        fail(f"sand analyse {path}: {out.stderr.strip()}")
    points = json.loads(out.stdout)["points"]
    if len({p["mass_ratio"] for p in points}) < 2:
        fail(f"{path}: fewer than two mass ratios")
    lines = [f"Smoothness across the mass ratio ({os.path.basename(path)}, {bootstrap} bootstrap replicates): "
             "chi2 of neighbouring ratio slices at fixed normalised energy (about 1: the slices collapse).", ""]
    lines += report(smoothness(points))
    text = "\n".join(lines) + "\n"
    if len(argv) == 3:
        with open(argv[2], "w") as fh:
            fh.write(text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
