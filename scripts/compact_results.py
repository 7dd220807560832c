#!/usr/bin/python3
"""Shrinks a results file for the repository, in place: every record keeps all its keys, the ten
largest fragments keep every field, the others keep only n, phi_sigma (4 significant digits)
and from_projectile, and equal ones of those are listed once with their number in "count" --
all that `sand analyse` and scripts/calibration.py read. The record says so in "compacted". A
sweep resumes from a compacted file as from the original (ids unchanged); compacting twice
changes nothing.

    /usr/bin/python3 scripts/compact_results.py data/studies/results/NAME.jsonl
"""
import json
import os
import sys


def compact(record, keep=10):
    frags = record.get("fragments", [])
    out = frags[:keep]
    groups = {}  # (n, phi_sigma, from_projectile) -> count, in first-seen (descending n) order
    for f in frags[keep:]:
        key = (f["n"], float(f"{f['phi_sigma']:.4g}"), f.get("from_projectile", 0))
        groups[key] = groups.get(key, 0) + f.get("count", 1)
    for (n, phi, origin), count in groups.items():
        g = {"n": n, "phi_sigma": phi, "from_projectile": origin}
        if count > 1:
            g["count"] = count
        out.append(g)
    record["fragments"] = out
    record["compacted"] = (f"fragments beyond the {keep} largest keep n, phi_sigma, from_projectile; equal ones "
                           "listed once with their number in count (scripts/compact_results.py)")
    return record


def main(path):
    tmp = path + ".tmp"
    with open(path) as src, open(tmp, "w") as dst:
        for line in src:
            if line.strip():
                dst.write(json.dumps(compact(json.loads(line)), separators=(",", ":")) + "\n")
    os.replace(tmp, path)


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] in ("-h", "--help"):
        sys.exit(print(__doc__))
    if len(sys.argv) < 2:
        sys.exit("usage: compact_results.py RESULTS.jsonl [MORE.jsonl ...]")
    for p in sys.argv[1:]:
        if not os.path.isfile(p):
            sys.exit(f"compact_results.py: no such results file: {p}")
        try:
            main(p)
        except json.JSONDecodeError as e:
            os.remove(p + ".tmp")
            sys.exit(f"compact_results.py: {p}: not a JSON-lines results file ({e})")
