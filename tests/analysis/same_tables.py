#!/usr/bin/python3
"""same_tables.py SHIPPED FRESH REL: the shipped recipe table equals the one `sand analyse` makes
now; same_tables.py --dirs SHIPPED_DIR FRESH_DIR MIN: every table under SHIPPED_DIR so, the same
number of tables on both sides and at least MIN of them. Line by line: metadata lines equal (but the analysing program's own version line), numbers
equal to 1e-9 relative (the last digits may differ between CPUs: -march=native contracts
multiply-adds differently). Exits non-zero with a line naming the first difference."""
import sys


def lines(p):
    return [l.rstrip("\n") for l in open(p) if not l.startswith("# program:")]


def main(shipped, fresh, rel):
    a, b = lines(shipped), lines(fresh)
    if len(a) != len(b):
        return f"FAIL: {rel}: {len(a)} lines shipped, {len(b)} made by analyse"
    for x, y in zip(a, b):
        if x.startswith("#") or y.startswith("#"):
            if x != y:
                return f"FAIL: {rel}: shipped '{x}' but analyse makes '{y}'"
            continue
        fx, fy = x.split(","), y.split(",")
        if len(fx) != len(fy):
            return f"FAIL: {rel}: row '{x}' vs '{y}'"
        for u, v in zip(fx, fy):
            try:
                du, dv = float(u), float(v)
            except ValueError:
                if u != v:
                    return f"FAIL: {rel}: '{u}' vs '{v}'"
                continue
            if abs(du - dv) > 1e-9 * max(abs(du), abs(dv), 1e-300):
                return f"FAIL: {rel}: shipped {u}, analyse makes {v}"
    return None


def dirs(shipped, fresh, minimum):
    import os

    def tables(d):
        return sorted(os.path.relpath(os.path.join(r, f), d) for r, _, fs in os.walk(d) for f in fs if f.endswith(".csv"))

    ours, theirs = tables(shipped), tables(fresh)
    for rel in ours:
        if rel not in theirs:
            return f"FAIL: analyse does not make {rel}"
        err = main(os.path.join(shipped, rel), os.path.join(fresh, rel), rel)
        if err:
            return err
    if len(ours) < minimum or len(theirs) != len(ours):
        return f"FAIL: {len(ours)} tables shipped (at least {minimum} expected), analyse makes {len(theirs)}"
    print(f"{len(ours)} shipped tables equal analyse's output")
    return None


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--dirs":
        sys.exit(dirs(sys.argv[2], sys.argv[3], int(sys.argv[4])))
    if len(sys.argv) != 4:
        sys.exit("usage: same_tables.py SHIPPED FRESH REL | --dirs SHIPPED_DIR FRESH_DIR MIN")
    sys.exit(main(*sys.argv[1:]))
