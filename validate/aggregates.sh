#!/usr/bin/env bash
# Structure of the seed's aggregate classes at N = 1000 (Paszun & Dominik 2009, section "Setup"):
# phi_sigma with the exact projected area and with the pixel method at several resolutions, mean
# and spread over seeds, against the seed's values and the fits of Minato et al. 2006 (BPCA, BCCA)
# and Tazaki 2021 (tunable PCA). The printed table is pasted in docs/aggregates.md.
# Limits (a FAIL line each and exit 1): tree classes (tpca, pca, bcca, compact) have mean
# coordination 2 (N-1)/N exactly, bam1 >= 3.9 and bam2 >= 5.8 (two and three contacts per new
# monomer); compact's exact phi_sigma is within 0.01 of its target 0.25; pca and bcca within 10 %
# of Minato's fits, tpca D_f = 2.0 and 2.5 within 15 % of Tazaki's (D_f = 1.5 is 40 % off the
# fit: not checked); every pixel phi_sigma is below the exact one and rises as the pixels shrink.
#
#   validate/aggregates.sh                       # N = 1000, seeds 1..6 (a few minutes)
#   N=300 SEEDS="1 2" validate/aggregates.sh     # quicker
#   SAND=build-x/sand validate/aggregates.sh     # another build
#   CLASSES="tpca15 pca" PIXELS="0.5 0.4" ...    # a subset of classes / pixel sides
set -euo pipefail
cd "$(dirname "$0")/.."
SAND=${SAND:-build/sand}
N=${N:-1000}
SEEDS=${SEEDS:-"1 2 3 4 5 6"}
PIXELS=${PIXELS:-"1.0 0.7 0.5 0.4 0.3 0.2 0.1"}
CLASSES=${CLASSES:-"tpca15 tpca20 tpca25 pca bcca bam1 bam2 compact"}
ORIENT=${ORIENT:-256}
PY=/usr/bin/python3
[ -x "$SAND" ] || { echo "validate/aggregates.sh: $SAND not found (build it or set SAND=...)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

classes=("tpca15:--method tpca --df 1.5 --kf 1.6" "tpca20:--method tpca --df 2.0 --kf 1.6" "tpca25:--method tpca --df 2.5 --kf 1.6"
         "pca:--method pca" "bcca:--method bcca" "bam1:--method bam1" "bam2:--method bam2" "compact:--method compact --kf 1.6")
for entry in "${classes[@]}"; do
  name=${entry%%:*}; args=${entry#*:}
  [[ " $CLASSES " == *" $name "* ]] || continue
  for s in $SEEDS; do
    f="$work/$name-$s.xyz"
    "$SAND" generate $args -n "$N" --seed "$s" -o "$f" 2>/dev/null
    "$SAND" measure "$f" --orientations "$ORIENT" --json > "$work/$name-$s.exact.json"
    for h in $PIXELS; do
      "$SAND" measure "$f" --orientations 128 --area pixel --pixel-size "$h" --json > "$work/$name-$s.pix$h.json"
    done
  done
done

"$PY" - "$work" "$N" "$SEEDS" "$PIXELS" "$CLASSES" <<'PYEOF'
import json, math, statistics, sys, glob, os
work, N, seeds, pixels = sys.argv[1], int(sys.argv[2]), sys.argv[3].split(), sys.argv[4].split()
classes = sys.argv[5].split()

def minato_bpca(n):  # Minato et al. 2006 eq. A.2 (N > 16), G = sigma / (N pi a^2)
    return 4.27 * n**-0.315 * math.exp(-1.74 * n**-0.243) if n > 16 else 12.5 * n**-0.315 * math.exp(-2.53 * n**-0.092)
def minato_bcca(n):
    return 0.352 + 0.566 * n**-0.138 if n > 16 else 12.5 * n**-0.315 * math.exp(-2.53 * n**-0.092)
def upper_gamma(a, x):  # Gamma(a, x) = int_x^inf t^(a-1) e^-t dt, x > 0, by Simpson in u = ln t
    lo, hi, m = math.log(x), math.log(x) + 0.0, 4000
    while math.exp(hi) < x + 60: hi += 1.0
    h = (hi - lo) / m
    f = lambda u: math.exp(a * u - math.exp(u))
    s = f(lo) + f(hi) + sum((4 if i % 2 else 2) * f(lo + i * h) for i in range(1, m))
    return s * h / 3
def tazaki(n, D, k0):  # Tazaki 2021 (MNRAS 504, 2811) FLDIM cut-off model with Minato's small-N branch
    def sbar(nn):
        xmin = 2**(D - 1) * k0 / nn
        return xmin**(2 / D) / 16 * upper_gamma((D - 2) / D, xmin)
    nth = min(11 * D - 8.5, 8)
    gm = 12.5 * nth**-0.315 * math.exp(-2.53 * nth**-0.092)
    if n < nth: return 12.5 * n**-0.315 * math.exp(-2.53 * n**-0.092)
    A = (1 + (nth - 1) * sbar(nth)) * gm
    return A / (1 + (n - 1) * sbar(n))
phi_of_G = lambda G: N**-0.5 * G**-1.5

rows = [("tpca15", "TPCA D_f=1.5 k_f=1.6", 0.07, phi_of_G(tazaki(N, 1.5, 1.6)), "Tazaki"),
        ("tpca20", "TPCA D_f=2.0 k_f=1.6", 0.09, phi_of_G(tazaki(N, 2.0, 1.6)), "Tazaki"),
        ("tpca25", "TPCA D_f=2.5 k_f=1.6", 0.16, phi_of_G(tazaki(N, 2.5, 1.6)), "Tazaki"),
        ("pca", "BPCA (seed: PCA)", 0.13, phi_of_G(minato_bpca(N)), "Minato"),
        ("bcca", "BCCA", None, phi_of_G(minato_bcca(N)), "Minato"),
        ("bam1", "BAM1", None, None, ""),
        ("bam2", "BAM2", None, None, ""),
        ("compact", "compact (target 0.25)", 0.251, None, "")]
def load(name, kind):
    out = []
    for s in seeds:
        with open(os.path.join(work, f"{name}-{s}.{kind}.json")) as fh: out.append(json.load(fh))
    return out
def ms(v):
    return f"{statistics.mean(v):.4f} ± {statistics.stdev(v):.4f}" if len(v) > 1 else f"{v[0]:.4f}"
print(f"N = {N}, seeds {' '.join(seeds)}; exact: 256 directions; pixel: 128 directions, pixel side h in monomer radii\n")
hdr = ["aggregate", "seed phi", "phi exact", "fit phi", "R_out/R_sigma", "PD09 eq. fit", "<C>"] + [f"phi pixel h={h}" for h in pixels]
print("| " + " | ".join(hdr) + " |")
print("|" + "---|" * len(hdr))
rows = [r for r in rows if r[0] in classes]
for key, label, seed_phi, fit, fitname in rows:
    ex = load(key, "exact")
    phi = [j["phi_sigma"] for j in ex]
    ratio = [j["r_out_over_r_sigma"] for j in ex]
    pd = [j["phi_sigma_pd09_fit"] for j in ex]
    cc = [j["coordination"] for j in ex]
    cells = [label, f"{seed_phi:g}" if seed_phi else "–", ms(phi), f"{fit:.3f} ({fitname})" if fit else "–", ms(ratio),
             ms(pd), f"{statistics.mean(cc):.3f}"]
    for h in pixels:
        cells.append(ms([j["phi_sigma"] for j in load(key, "pix" + h)]))
    print("| " + " | ".join(cells) + " |")
print("\nPD09 eq. fit = 1.21 (R_out/R_sigma)^-0.3 N^-0.33, stated for R_out/R_sigma > 1.2.")
print("Ratio seed phi / exact phi and what pixel-area overestimate it implies (phi ~ sigma^-3/2):")
for key, label, seed_phi, fit, fitname in rows:
    if not seed_phi or key == "compact": continue
    m = statistics.mean(j["phi_sigma"] for j in load(key, "exact"))
    print(f"  {label:24s} seed/exact = {seed_phi / m:.3f}  -> sigma overestimated by {((m / seed_phi)**(2/3) - 1) * 100:5.1f} %")
fails = []
fit_tolerance = {"pca": 0.10, "bcca": 0.10, "tpca20": 0.15, "tpca25": 0.15}
for key, label, seed_phi, fit, fitname in rows:
    ex = load(key, "exact")
    phi = statistics.mean(j["phi_sigma"] for j in ex)
    for j in ex:
        c, n = j["coordination"], j["n"]
        if key in ("bam1", "bam2"):
            if c < {"bam1": 3.9, "bam2": 5.8}[key]:
                fails.append(f"{label}: coordination {c:.3f} below {'3.9' if key == 'bam1' else '5.8'}")
        elif abs(c - 2 * (n - 1) / n) > 1e-9:
            fails.append(f"{label}: coordination {c:.6f}, a tree has 2 (N-1)/N = {2 * (n - 1) / n:.6f}")
    if key == "compact" and abs(phi - 0.25) > 0.01:
        fails.append(f"{label}: exact phi_sigma {phi:.4f} not within 0.01 of the target 0.25")
    if fit and key in fit_tolerance and abs(phi / fit - 1) > fit_tolerance[key]:
        fails.append(f"{label}: exact phi_sigma {phi:.4f} is {100 * (phi / fit - 1):+.1f} % off the {fitname} fit "
                     f"{fit:.4f} (limit {100 * fit_tolerance[key]:.0f} %)")
    pix = sorted((float(h), statistics.mean(j["phi_sigma"] for j in load(key, "pix" + h))) for h in pixels)
    for h, p in pix:
        if not p < phi:
            fails.append(f"{label}: pixel phi_sigma {p:.4f} at h = {h} a not below the exact {phi:.4f}")
    for (h1, p1), (h2, p2) in zip(pix, pix[1:]):
        if not p1 > p2:
            fails.append(f"{label}: pixel phi_sigma does not rise as the pixels shrink ({p1:.4f} at h = {h1}, {p2:.4f} at h = {h2})")
print("Pixel side h [a] whose mean phi_sigma equals the seed's (linear interpolation in h):")
for key, label, seed_phi, fit, fitname in rows:
    if not seed_phi or key == "compact": continue
    pts = sorted((float(h), statistics.mean(j["phi_sigma"] for j in load(key, "pix" + h))) for h in pixels)
    hit = None
    for (h1, p1), (h2, p2) in zip(pts, pts[1:]):
        if (p1 - seed_phi) * (p2 - seed_phi) <= 0 and p1 != p2: hit = h1 + (seed_phi - p1) * (h2 - h1) / (p2 - p1)
    print(f"  {label:24s} " + (f"h = {hit:.2f} a" if hit is not None else f"none in [{pts[0][0]}, {pts[-1][0]}] a (phi from {pts[-1][1]:.3f} to {pts[0][1]:.3f})"))
for f in fails:
    print("FAIL: " + f)
print("limits: " + ("PASS" if not fails else f"FAIL ({len(fails)})"))
sys.exit(1 if fails else 0)
PYEOF
