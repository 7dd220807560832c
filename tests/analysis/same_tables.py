#!/usr/bin/python3
"""same_tables.py SHIPPED FRESH REL: the shipped recipe table equals the one `sand analyse` makes
now, line by line: metadata lines equal (but the analysing program's own version line), numbers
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


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: same_tables.py SHIPPED FRESH REL")
    err = main(*sys.argv[1:])
    sys.exit(err)
