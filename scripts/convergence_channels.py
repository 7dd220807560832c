#!/usr/bin/python3
"""Where the impact energy goes, against N (issue 25, part 2; docs/convergence.md).

usage: convergence_channels.py RESULTS.jsonl [MORE.jsonl ...] [-o OUT.md]

The classes of the convergence studies are named <family>-n<N>. Per (family, E/(N E_br), b, N)
the records' energy channels as fractions of the impact energy (rolling, sliding, twisting,
breaking, the extra first-contact cost, damping, and the kinetic energy left at the end) and the
contacts broken per monomer, each as the mean over the realisations with its standard error
(the scatter between aggregates / sqrt(n)); and per channel the change from the smallest to the
largest N in units of the combined standard errors (z). Prints the tables (markdown), or writes
them to OUT.md.
"""
import collections
import json
import math
import os
import re
import sys

CHANNELS = ["rolling", "sliding", "twisting", "breaking", "first_contact", "damping"]
COLUMNS = [f"dissipated_{c}" for c in CHANNELS] + ["kinetic_left", "broken_per_monomer"]
SHORT = {"dissipated_rolling": "roll", "dissipated_sliding": "slide", "dissipated_twisting": "twist",
         "dissipated_breaking": "break", "dissipated_first_contact": "first contact",
         "dissipated_damping": "damping", "kinetic_left": "kinetic left", "broken_per_monomer": "broken / N"}


def channels(record):
    """The record's energy channels over the impact energy, and the contacts broken per monomer."""
    e = record["energy"]
    impact = e["impact"]
    if not impact > 0:
        raise ValueError(f"record {record['task'].get('id', '?')}: impact energy {impact} is not positive")
    out = {f"dissipated_{c}": e.get(f"dissipated_{c}", 0.0) / impact for c in CHANNELS}
    final = e["final"]
    out["kinetic_left"] = (final["kinetic_translation"] + final["kinetic_rotation"]) / impact
    out["broken_per_monomer"] = record["contacts_broken"] / (record["N1"] + record["N2"])
    return out


def mean_and_error(values):
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, math.nan
    var = sum((v - m) ** 2 for v in values) / (n - 1)
    return m, math.sqrt(var / n)


def z_change(first, last):
    (m0, s0), (m1, s1) = first, last
    d = m1 - m0
    s = math.hypot(s0, s1)
    if not math.isfinite(s):
        return math.nan
    if s == 0:
        return 0.0 if d == 0 else math.copysign(math.inf, d)
    return d / s


def group(records):
    """(family, E/(N E_br) rounded, b, N) -> list of channel dicts."""
    out = collections.defaultdict(list)
    for r in records:
        t = r["task"]
        m = re.fullmatch(r"(.+)-n(\d+)", t["class"])
        if not m:
            raise ValueError(f"class '{t['class']}' is not named <family>-n<N>")
        out[(m.group(1), round(r["E_over_N_Ebr"], 2), t["b_frac"], int(m.group(2)))].append(channels(r))
    return out


def tables(groups):
    lines = []
    points = collections.defaultdict(dict)  # (family, E, b) -> N -> {column: (mean, err)}
    for (fam, e, b, n), rows in groups.items():
        points[(fam, e, b)][n] = {c: mean_and_error([row[c] for row in rows]) for c in COLUMNS}
        points[(fam, e, b)][n]["count"] = len(rows)
    head = "| family | E/(N E_br) | b | N | n | " + " | ".join(SHORT[c] for c in COLUMNS) + " |"
    lines += [head, "|" + "---|" * (5 + len(COLUMNS))]
    for key in sorted(points):
        fam, e, b = key
        by_n = points[key]
        for n in sorted(by_n):
            p = by_n[n]
            cells = [f"{p[c][0]:.3f} ± {p[c][1]:.3f}" if c != "broken_per_monomer" else f"{p[c][0]:.2f} ± {p[c][1]:.2f}"
                     for c in COLUMNS]
            lines.append(f"| {fam} | {e:g} | {b:g} | {n} | {p['count']} | " + " | ".join(cells) + " |")
    lines += ["", "z of the change from the smallest to the largest N (difference / standard errors in quadrature):", ""]
    lines += ["| family | E/(N E_br) | b | N | " + " | ".join(SHORT[c] for c in COLUMNS) + " |",
              "|" + "---|" * (4 + len(COLUMNS))]
    for key in sorted(points):
        fam, e, b = key
        ns = sorted(points[key])
        if len(ns) < 2:
            continue
        zs = [z_change(points[key][ns[0]][c], points[key][ns[-1]][c]) for c in COLUMNS]
        lines.append(f"| {fam} | {e:g} | {b:g} | {ns[0]} to {ns[-1]} | " + " | ".join(f"{z:+.1f}" for z in zs) + " |")
    return "\n".join(lines) + "\n", points


def main(argv):
    args = argv[1:]
    out = None
    if "-o" in args:
        i = args.index("-o")
        if i + 1 >= len(args):
            sys.exit("convergence_channels.py: error: -o needs a file name")
        out = args[i + 1]
        del args[i:i + 2]
    if not args:
        sys.stderr.write(__doc__)
        return 1
    records = []
    for f in args:
        if not os.path.isfile(f):
            sys.exit(f"convergence_channels.py: error: {f}: no such results file")
        with open(f) as fh:
            records += [json.loads(line) for line in fh if line.strip()]
    try:
        text, _ = tables(group(records))
    except (KeyError, ValueError) as e:
        sys.exit(f"convergence_channels.py: error: {e}")
    text = ("Energy channels as fractions of the impact energy, mean ± standard error over the realisations "
            f"(scripts/convergence_channels.py, {len(records)} records)\n\n") + text
    if out:
        with open(out, "w") as fh:
            fh.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
