#!/usr/bin/python3
"""The break-cost scan of the contact-model calibration, second edition (issue 23).

  scripts/calibration_scan.py write [DIR]     the scan's study files (default
                                              data/studies/calibration-scan/)
  scripts/calibration_scan.py table RESULTS_DIR [--plot PNG] [--json OUT]
                                              the figure of merit per model from the scan's
                                              results (RESULTS_DIR/<model>-{local,headon}.jsonl),
                                              as a markdown table (and a plot)

The fit set is split from the judged set before anything is looked at (docs/calibration.md):

* fit on: the paper's local table (a monomer onto the four 1000-monomer targets at 2, 4, 8 m/s,
  E = 3.66, 14.6, 58.6 N_mu E_br: the ejected mass in log10 and the phi ratio) and its head-on
  statements for its fluffy (tpca D_f 2.0, the 0.155 column) and compact (tpca D_f 2.5, 0.251)
  classes at N = 200: erosion sets in at about 0.1 N E_br; at 3.66 N E_br the fluffy largest
  fragment holds ~15 % with q ~ -1, the compact outcome "can still be classified as erosion";
  at 14.6 N E_br q ~ -2.5 (fluffy) and -1.7 (compact); the fluffy filling factor peaks near
  0.5 N E_roll at 0.18 +- 0.02 from 0.155;
* judge on: the global tables with the seed-global-classes set-up (not run here).

Each statement is a target with a tolerance (below, TARGETS); the figure of merit is the mean of
((value - target) / tolerance)^2 over the statements plus the local table's mean squared z
(the fair comparison of `sand analyse --compare`), reported apart and summed.
"""
import json
import math
import os
import subprocess
import sys

SCAN = [  # (file stem, [engine] lines)
    ("pd09", 'model = "first-contact-every"'),
    ("first-contact", 'model = "first-contact"'),
    ("beta0.05", 'model = "break-cost"\nbreak_cost = 0.05'),
    ("beta0.1", 'model = "break-cost"\nbreak_cost = 0.1'),
    ("beta0.2", 'model = "break-cost"\nbreak_cost = 0.2'),
    ("beta0.4", 'model = "break-cost"\nbreak_cost = 0.4'),
    ("beta1-every", 'model = "break-cost"\nbreak_cost = 1.0'),
    ("break-scaled", 'model = "break-scaled"'),
]

LOCAL = """# Calibration scan (issue 23), fit set, local part: a monomer onto the paper's four
# 1000-monomer targets at 2, 4, 8 m/s (3.66, 14.6, 58.6 N_mu E_br), 3 target realisations.
# Written by scripts/calibration_scan.py write; model: {stem}.
name = "scan-{stem}-local"
seed = 2309
orientations = 1
realisations = 3
shared_orientations = true
material = "quartz"
max_wall_seconds = 1800
velocities = ["2m/s", "4m/s", "8m/s"]
b_frac = [0.0]
mass_ratios = [0.001]

[engine]
{engine}
""" + "".join(f"""
[[aggregate]]
name = "{n}"
method = "{m}"
n = 1000
{extra}phi = {phi}
""" for n, m, extra, phi in [("tpca-df1.5", "tpca", "df = 1.5\nkf = 1.6\n", 0.07), ("tpca-df2", "tpca", "df = 2.0\nkf = 1.6\n", 0.09),
                              ("pca", "pca", "", 0.13), ("tpca-df2.5", "tpca", "df = 2.5\nkf = 1.6\n", 0.16)])

HEADON = """# Calibration scan (issue 23), fit set, head-on part: the paper's fluffy (tpca D_f 2.0, 0.155)
# and compact (tpca D_f 2.5, 0.251) classes at N = 200 head on at 0.66, 1.22, 4, 8 m/s
# (0.1, 0.34 = 0.5 N E_roll, 3.66, 14.6 N E_br), 3 realisations x 2 orientations.
# Written by scripts/calibration_scan.py write; model: {stem}.
name = "scan-{stem}-headon"
seed = 2309
orientations = 2
realisations = 3
shared_orientations = true
material = "quartz"
max_wall_seconds = 1800
velocities = ["0.661m/s", "1.217m/s", "4m/s", "8m/s"]
b_frac = [0.0]
mass_ratios = [1.0]

[engine]
{engine}

[[aggregate]]
name = "tpca-df2-n200"
method = "tpca"
n = 200
df = 2.0
kf = 1.6
phi = 0.155

[[aggregate]]
name = "tpca-df2.5-n200"
method = "tpca"
n = 200
df = 2.5
kf = 1.6
phi = 0.251
"""

# (class, velocity [cm/s], quantity, target, tolerance, the paper's words)
TARGETS = [
    ("tpca-df2-n200", 66.1, "largest_fraction", 0.97, 0.03, "erosion onset at ~0.1 N E_br: a little mass off"),
    ("tpca-df2.5-n200", 66.1, "largest_fraction", 0.97, 0.03, "erosion onset at ~0.1 N E_br"),
    ("tpca-df2-n200", 121.7, "phi_ratio", 0.18 / 0.155, 0.02 / 0.155, "fluffy compaction peak near 0.5 N E_roll: 0.18 +- 0.02"),
    ("tpca-df2-n200", 400.0, "largest_fraction", 0.15, 0.07, "fluffy at 3.66 N E_br: largest ~15 %"),
    ("tpca-df2-n200", 400.0, "q", -1.0, 0.3, "fluffy at 3.66 N E_br: q ~ -1"),
    ("tpca-df2.5-n200", 400.0, "largest_fraction", 0.5, 0.2, "compact at 3.66 N E_br: still erosion (a large remnant)"),
    ("tpca-df2-n200", 800.0, "q", -2.5, 0.5, "fluffy at 14.6 N E_br: q ~ -2.5"),
    ("tpca-df2.5-n200", 800.0, "q", -1.7, 0.4, "compact at 14.6 N E_br: q ~ -1.7"),
]


def write(d):
    os.makedirs(d, exist_ok=True)
    for stem, engine in SCAN:
        for part, text in (("local", LOCAL), ("headon", HEADON)):
            with open(os.path.join(d, f"{stem}-{part}.toml"), "w", encoding="utf-8") as fh:
                fh.write(text.format(stem=stem, engine=engine))
    print(f"calibration_scan: {2 * len(SCAN)} study files in {d}")


def analyse(sand, files, out_dir, compare):
    args = [sand, "analyse", *files, "-o", out_dir, "--json"]
    if compare:
        args += ["--compare", compare]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"calibration_scan: error: sand analyse {' '.join(files)}: {r.stderr.strip()}")
    return json.loads(r.stdout)


def table(results_dir, plot, json_out):
    sand = os.environ.get("SAND", "build/sand")
    rows = []
    for stem, _ in SCAN:
        local = os.path.join(results_dir, f"{stem}-local.jsonl")
        headon = os.path.join(results_dir, f"{stem}-headon.jsonl")
        if not (os.path.isfile(local) and os.path.isfile(headon)):
            continue
        tmp = f"/tmp/calibration-scan-{os.getpid()}-{stem}"
        lj = analyse(sand, [local], tmp + "-l", "data/recipe")
        hj = analyse(sand, [headon], tmp + "-h", None)
        per = {}
        for p in hj["per_b"]:
            f = p["fit"] if "fit" in p else p
            per[(p["class"], round(p["velocity"], 1))] = f
        chi_h, details = 0.0, []
        for cls, v, q, target, tol, words in TARGETS:
            f = per.get((cls, round(v, 1)))
            val = f.get(q) if f else None
            if val is None or (isinstance(val, float) and math.isnan(val)):
                details.append((words, None, target))
                chi_h += 9.0  # a missing statement counts as 3 tolerances off
                continue
            chi_h += ((val - target) / tol) ** 2
            details.append((words, val, target))
        chi_h /= len(TARGETS)
        summ = {(s["table"], s["range"]): s for s in lj.get("comparison_fair", {}).get("summaries", [])}
        ej = summ.get(("local_ejected_mass", "all"), {})
        ph = summ.get(("local_phi_ratio", "all"), {})
        rows.append({"model": stem, "version": lj.get("record_versions"), "headon_chi2": chi_h,
                     "local_ejected_chi2": ej.get("chi2_per_cell"), "local_ejected_bias_dex": ej.get("bias"),
                     "local_phi_chi2": ph.get("chi2_per_cell"), "local_phi_bias": ph.get("bias"),
                     "statements": [{"statement": w, "sand": v, "paper": t} for w, v, t in details]})
    if not rows:
        raise SystemExit(f"calibration_scan: error: no complete model in {results_dir}")
    print("| model | head-on chi^2 / statement | local ejected mass chi^2 / cell | its bias [dex] | local phi chi^2 | merit (sum) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        merit = r["headon_chi2"] + (r["local_ejected_chi2"] or 0) + (r["local_phi_chi2"] or 0)
        r["merit"] = merit
        print(f"| {r['model']} | {r['headon_chi2']:.2f} | {r['local_ejected_chi2']:.2f} | {r['local_ejected_bias_dex']:+.2f} | "
              f"{r['local_phi_chi2']:.2f} | {merit:.2f} |")
    print()
    print("| statement | paper | " + " | ".join(r["model"] for r in rows) + " |")
    print("|---|---|" + "---|" * len(rows))
    for k, (cls, v, q, target, tol, words) in enumerate(TARGETS):
        vals = [r["statements"][k]["sand"] for r in rows]
        print(f"| {words} ({q}) | {target:.3g} | " + " | ".join("-" if x is None else f"{x:.3g}" for x in vals) + " |")
    if json_out:
        with open(json_out, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.5, 4))
        x = range(len(rows))
        ax.plot(x, [r["headon_chi2"] for r in rows], "o-", label="head-on statements")
        ax.plot(x, [r["local_ejected_chi2"] for r in rows], "s-", label="local ejected mass (z^2)")
        ax.plot(x, [r["local_phi_chi2"] for r in rows], "^-", label="local phi ratio (z^2)")
        ax.plot(x, [r["merit"] for r in rows], "k*-", label="sum")
        ax.set_xticks(list(x))
        ax.set_xticklabels([r["model"] for r in rows], rotation=30, ha="right", fontsize=8)
        ax.set_ylabel("chi^2 per statement / cell")
        ax.set_yscale("log")
        ax.legend(fontsize=8)
        ax.set_title("break-cost scan on the fit set (issue 23)", fontsize=10)
        fig.tight_layout()
        fig.savefig(plot, dpi=110)
        print(f"calibration_scan: wrote {plot}")


def main(argv):
    if len(argv) < 2 or argv[1] not in ("write", "table"):
        raise SystemExit(__doc__)
    if argv[1] == "write":
        write(argv[2] if len(argv) > 2 else "data/studies/calibration-scan")
        return
    if len(argv) < 3:
        raise SystemExit("usage: scripts/calibration_scan.py table RESULTS_DIR [--plot PNG] [--json OUT]")
    plot = argv[argv.index("--plot") + 1] if "--plot" in argv else None
    js = argv[argv.index("--json") + 1] if "--json" in argv else None
    table(argv[2], plot, js)


if __name__ == "__main__":
    main(sys.argv)
