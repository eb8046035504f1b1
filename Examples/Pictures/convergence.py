"""Convergence plots of the paper's Example 3 like its Fig. 8 (g)-(k): F and
|grad F| against iterations and against seconds, for Lloyd, L-BFGS and
P-L-BFGS (and whatever else cvt_paper_planar ran), from the same 2000
random sites.

    /usr/bin/python3 convergence.py CVT_PAPER_PLANAR OUTPUT_DIR

Runs `CVT_PAPER_PLANAR --example 3 --history OUTPUT_DIR/history` (one
iteration,energy,gradient_norm,evaluations,seconds CSV per method; methods
this build does not provide are skipped), prints its table and writes
OUTPUT_DIR/convergence.png (matplotlib, no display needed).
"""
import csv
import glob
import os
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"lloyd": "Lloyd", "l_bfgs_7_": "L-BFGS(7)", "l_bfgs_20_": "L-BFGS(20)",
          "newton": "Newton", "p_l_bfgs_20_10_": "P-L-BFGS(20,10)",
          "p_l_bfgs_20_20_": "P-L-BFGS(20,20)", "p_l_bfgs_200_20_": "P-L-BFGS(200,20)"}
ORDER = list(LABELS)


def read(path):
    columns = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            for key, value in row.items():
                columns.setdefault(key, []).append(float(value))
    return columns


def main():
    program, output = sys.argv[1], sys.argv[2]
    history = os.path.join(output, "history")
    os.makedirs(history, exist_ok=True)
    for old in glob.glob(os.path.join(history, "example3_*.csv")):
        os.remove(old)
    subprocess.run([program, "--example", "3", "--history", history], check=True)

    runs = {}
    for path in glob.glob(os.path.join(history, "example3_*.csv")):
        key = os.path.basename(path)[len("example3_"):-len(".csv")]
        runs[key] = read(path)
    if "lloyd" not in runs or not any(k.startswith("l_bfgs") for k in runs):
        sys.exit("convergence: expected at least the Lloyd and L-BFGS histories in " + history)
    keys = sorted(runs, key=lambda k: ORDER.index(k) if k in ORDER else len(ORDER))

    figure, axes = plt.subplots(2, 2, figsize=(12, 8.5))
    f_min = min(min(r["energy"]) for r in runs.values())
    f_top = max(r["energy"][min(15, len(r["energy"]) - 1)] for r in runs.values())
    for key in keys:
        r, label = runs[key], LABELS.get(key, key)
        style = "-" if key != "lloyd" else "--"
        axes[0][0].plot(r["iteration"], r["energy"], style, label=label)
        axes[0][1].semilogy(r["iteration"], r["gradient_norm"], style, label=label)
        axes[1][0].plot(r["seconds"], r["energy"], style, label=label)
        axes[1][1].semilogy(r["seconds"], r["gradient_norm"], style, label=label)
    for row, x in ((0, "iterations"), (1, "seconds (one thread)")):
        axes[row][0].set_ylim(f_min - 0.02 * (f_top - f_min), f_top)  # zoom: F hardly moves later
        axes[row][0].set_ylabel("F(X)")
        axes[row][1].set_ylabel("|grad F(X)|")
        for a in axes[row]:
            a.set_xlabel(x)
            a.grid(True, which="both", alpha=0.3)
            a.legend()
    missing = [LABELS[k] for k in ("p_l_bfgs_20_20_",) if k not in runs]
    note = ("  (not in this build: " + ", ".join(missing) + ")") if missing else ""
    figure.suptitle("Example 3: regular octagon, rho = 1, 2000 sites, same start" + note)
    figure.tight_layout()
    png = os.path.join(output, "convergence.png")
    figure.savefig(png, dpi=110)
    print("wrote", png, "from", ", ".join(LABELS.get(k, k) for k in keys))


main()
