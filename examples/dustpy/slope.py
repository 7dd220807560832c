#!/usr/bin/env python3
"""What the recipe's per-pair fragment slope q changes: the compact run of run.py again with one
slope for every pair, DustPy's q = 1/6 (n(m) ~ m^-11/6), which DustPy's own arrays could hold.

    PYTHONPATH=build/python /work/venv-dustpy/bin/python examples/dustpy/slope.py [OUT]

Writes slope.json next to run.py's summary.json (OUT defaults to docs/dustpy)."""
import json
import os
import sys
import time

import numpy as np

import run as ex
import sand.dustpy as sd
from sand.recipe import Recipe


def main(out):
    res = {}
    for label, q in (("recipe q", None), ("q = 1/6 for all pairs", 1.0 / 6.0)):
        s = ex.make_sim(100.0)
        s.dust.fill[...] = 0.25
        ex.make_local(s)
        c = sd.attach(s, fill=0.25, model=sd.RecipeModel(Recipe(), force_q=q))
        r = ex.run(s, label)
        m, r_au = r["m"], r["r_au"]
        res[label] = {"wall_s": r["wall_s"], "mass_change": r["mass_change"],
                      "at_1e5yr": {f"{r_au[ir]:.1f} au": ex.describe(m, r["Sigma"][-1][ir]) for ir in range(1, len(r_au) - 1)}}
    with open(os.path.join(out, "slope.json"), "w") as f:
        json.dump(res, f, indent=1)
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "docs", "dustpy"))
