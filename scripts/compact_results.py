#!/usr/bin/python3
"""Shrinks a results file for the repository, in place: every record keeps all its keys, the ten
largest fragments keep every field, the others keep only n, phi_sigma (4 significant digits)
and from_projectile -- all that `sand analyse` and scripts/calibration.py read. The record says
so in "compacted". A sweep resumes from a compacted file as from the original (ids unchanged).

    /usr/bin/python3 scripts/compact_results.py data/studies/results/NAME.jsonl
"""
import json
import os
import sys


def compact(record, keep=10):
    frags = record.get("fragments", [])
    out = frags[:keep]
    for f in frags[keep:]:
        out.append({"n": f["n"], "phi_sigma": float(f"{f['phi_sigma']:.4g}"), "from_projectile": f.get("from_projectile", 0)})
    record["fragments"] = out
    record["compacted"] = f"fragments beyond the {keep} largest keep n, phi_sigma, from_projectile (scripts/compact_results.py)"
    return record


def main(path):
    tmp = path + ".tmp"
    with open(path) as src, open(tmp, "w") as dst:
        for line in src:
            if line.strip():
                dst.write(json.dumps(compact(json.loads(line)), separators=(",", ":")) + "\n")
    os.replace(tmp, path)


if __name__ == "__main__":
    for p in sys.argv[1:]:
        main(p)
