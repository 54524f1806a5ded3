"""make figures: Fig. 6 (analytic, eq. 15) and the simulation figures 14-20 of Khan & Buttazzo
(2017), made again with the package's own code, each as a PNG (matplotlib) and the CSV of its
data, in build/figures/. The tests check the data (host_tests/test_figures.py), never the pixels.

    python tools/figures.py [OUT_DIR]
"""

import csv
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "lib"))

from rangefinder import plan, pulse, sim, sweep  # noqa: E402

PAPER = "Khan & Buttazzo 2017"
MHZ = 1_000_000
D_MAX_UM = 20_000_000  # the paper's maximum distance for Figs. 14-17


def counts_at(d_um, f0_hz):
    return pulse.count(d_um, f0_hz)


def fig6():
    # tau+ (eq. 15), the timing error, shown as the distance it stands for (c tau / 2), against
    # f0 for N0 = 1, 5, 10, 20, with G = 10 MHz.
    rows = []
    for f0 in range(20 * MHZ, 501 * MHZ, 20 * MHZ):
        rows.append([f0] + [plan.finc_resolution_um(f0, 10 * MHZ, n0) for n0 in (1, 5, 10, 20)])
    return ("Fig. 6", "F-inc's maximum timing error as a distance against f0, G = 10 MHz (eq. 15)",
            ["f0_hz", "N0=1 um", "N0=5 um", "N0=10 um", "N0=20 um"], rows)  # fmt: skip


def fig14():
    # The single shot at 20 m: its maximum error c / (4 f0) (eq. 9) and the actual one.
    rows = []
    for f0 in range(10 * MHZ, 1001 * MHZ, 10 * MHZ):
        r = sweep.single_shot(counts_at(D_MAX_UM, f0), f0)
        rows.append([f0, plan.max_error_um(f0), abs(r.distance_um - D_MAX_UM)])
    return ("Fig. 14", "Spatial error of a single shot against f0, target at 20 m (eq. 9)",
            ["f0_hz", "max error um", "error um"], rows)  # fmt: skip


def fig15():
    # F-inc's resolution (eq. 15) at the far end, d_max = 20 m, against G, f0 = 50, 100, 200 MHz;
    # G_max = c / (2 d_max) (eq. 26) is where F-inc stops improving on a single shot.
    rows = []
    for g in range(MHZ // 2, 15 * MHZ + 1, MHZ // 2):
        row = [g]
        for f0 in (50 * MHZ, 100 * MHZ, 200 * MHZ):
            row.append(plan.finc_resolution_um(f0, g, counts_at(D_MAX_UM, f0)))
        rows.append(row + [plan.gap_max_hz(D_MAX_UM)])
    return ("Fig. 15", "Spatial error of F-inc against G, d_max = 20 m (eqs. 15, 26)",
            ["gap_hz", "f0=50MHz um", "f0=100MHz um", "f0=200MHz um", "G_max hz"],
            rows)  # fmt: skip


def fig16():
    # F-inc's actual error |d - d_e| against d at f0 = 100 MHz, G = 1, 3, 5, 7 MHz.
    rows = []
    for d in range(100_000, D_MAX_UM + 1, 100_000):
        row = [d]
        for g in (1 * MHZ, 3 * MHZ, 5 * MHZ, 7 * MHZ):
            s = sweep.FInc(100 * MHZ, g)
            t = sim.Target(d)
            while not s.done:
                s.feed(t.count(s.freq_hz))
            row.append(abs(s.result.distance_um - d))
        rows.append(row)
    return ("Fig. 16", "Spatial error of F-inc against distance, f0 = 100 MHz",
            ["distance_um", "G=1MHz um", "G=3MHz um", "G=5MHz um", "G=7MHz um"], rows)  # fmt: skip


def finc_gap_for(f0_hz, sigma_um, d_max_um=D_MAX_UM):
    # The largest whole-Hz G whose resolution (eq. 15) at d_max is within sigma (bisection).
    n0 = counts_at(d_max_um, f0_hz)
    lo, hi = 0, f0_hz - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if plan.finc_resolution_um(f0_hz, mid, n0) <= sigma_um:
            lo = mid
        else:
            hi = mid
    return lo


SIGMAS_UM = (10_000, 50_000, 100_000)


def fig17():
    rows = [[f0] + [finc_gap_for(f0, s) for s in SIGMAS_UM]
            for f0 in range(50 * MHZ, 1001 * MHZ, 50 * MHZ)]  # fmt: skip
    return ("Fig. 17", "F-inc's gap G for a resolution sigma against f0, d_max = 20 m (eq. 15)",
            ["f0_hz"] + ["sigma=%dcm hz" % (s // 10_000) for s in SIGMAS_UM], rows)  # fmt: skip


def finc_steps(f0_hz, sigma_um):
    # eq. (16) for the target at d_max, with the G of Fig. 17.
    g = finc_gap_for(f0_hz, sigma_um)
    n0 = counts_at(D_MAX_UM, f0_hz)
    return plan.finc_max_steps(f0_hz, g, n0) if g and n0 else None


def fig18():
    rows = [[f0] + [finc_steps(f0, s) for s in SIGMAS_UM]
            for f0 in range(50 * MHZ, 1001 * MHZ, 50 * MHZ)]  # fmt: skip
    return ("Fig. 18", "F-inc's steps (eq. 16, target at 20 m) for a resolution sigma against f0",
            ["f0_hz"] + ["sigma=%dcm steps" % (s // 10_000) for s in SIGMAS_UM], rows)  # fmt: skip


def fig19():
    rows = [[f0, finc_steps(f0, 10_000), pulse.steps_needed(f0, 10_000)]
            for f0 in range(50 * MHZ, 2001 * MHZ, 50 * MHZ)]  # fmt: skip
    return ("Fig. 19", "Steps of F-inc (eq. 16) and of the bisection (eq. 32) against f0, 1 cm",
            ["f0_hz", "finc steps", "bisection steps"], rows)  # fmt: skip


def fig20():
    sigmas = (1_000, 5_000, 10_000, 50_000)
    rows = [[f0] + [pulse.steps_needed(f0, s) for s in sigmas]
            for f0 in range(10 * MHZ, 2001 * MHZ, 10 * MHZ)]  # fmt: skip
    return ("Fig. 20", "Steps of the bisection (eq. 32) against f0",
            ["f0_hz"] + ["sigma=%dmm steps" % (s // 1000) for s in sigmas], rows)  # fmt: skip


def whole_set():
    # Beyond the papers: the bisection on the RP2040 PLL's whole-kHz set (divider 2) against the
    # best that set allows (a shot at every frequency, intersected), and near() alone beside it.
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import bench
    from rangefinder import grids

    grid = grids.rp2040_pll(divider=2)
    rows = []
    for i in range(60):
        d = int(10 ** (5.69897 + 2 * i / 59))  # 0.5 .. 50 m
        r, _ = bench.run_on(grid, d)
        near, _ = bench.run_on(bench.NearOnly(grid), d)
        rows.append([d, r.width_um, near.width_um, bench.best_width_um(d, grid.freqs_hz)])
    return ("Whole set", "Bisection on the RP2040 PLL's set (f/2): width reached against the best "
            "the set allows, 50 MHz, 1 cm", ["distance_um", "whole set um", "near() alone um",
                                             "best allowed um"], rows)  # fmt: skip


def wrong_n():
    # Beyond the papers: how often the Vernier's N is wrong against U_N = 2 u_N (eq. 12), Monte
    # Carlo of noisy phases at 1.8 / 1.825 GHz, targets 0 .. 5 m, beside the normal prediction
    # P(|e| > 1/2) = 2 Q(1 / (2 u_N)).
    import math
    import random

    from rangefinder import gum, vernier

    f, df = 1_800_000_000, 25_000_000
    rows = []
    for u_mdeg in range(200, 1301, 100):
        u_n = gum.integer_budget(f, df, 2_500_000, u_mdeg / 1000).u
        predicted = math.erfc(1 / (2 * u_n) / 2**0.5)
        rng = random.Random(u_mdeg)
        wrong = 0
        trials = 1500
        for i in range(trials):
            d = rng.randint(100_000, 5_800_000)
            t = sim.Target(d, phase_noise_mdeg=u_mdeg, seed=i + 1)
            r = vernier.resolve(t.phase(f), t.phase(f + df), f, df, u_phase_mdeg=u_mdeg)
            wrong += r.n != pulse.count(d, f)
        rows.append([2 * u_n, wrong / trials, predicted])
    return ("Wrong N", "Wrong integers against U_N (k = 2), 1.8 / 1.825 GHz: Monte Carlo and the "
            "normal prediction", ["U_N", "wrong (Monte Carlo)", "wrong (predicted)"],
            rows)  # fmt: skip


FIGURES = (fig6, fig14, fig15, fig16, fig17, fig18, fig19, fig20, whole_set, wrong_n)


def write(fig, out_dir):
    label, title, header, rows = fig
    name = label.replace(". ", "").replace(" ", "_").lower()
    with open(os.path.join(out_dir, name + ".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig_, ax = plt.subplots(figsize=(7, 4.5))
    x = [r[0] for r in rows]
    for i, col in enumerate(header[1:], start=1):
        pts = [(a, r[i]) for a, r in zip(x, rows) if r[i] is not None]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], label=col)
    ax.set_xlabel(header[0])
    source = "after %s of %s" % (label, PAPER) if label.startswith("Fig.") else "beyond the papers"
    ax.set_title("%s\n(%s)" % (title, source), fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    fig_.tight_layout()
    fig_.savefig(os.path.join(out_dir, name + ".png"), dpi=100)
    plt.close(fig_)
    return name


def main(argv):
    out_dir = argv[1] if len(argv) > 1 else os.path.join(ROOT, "build", "figures")
    os.makedirs(out_dir, exist_ok=True)
    for make in FIGURES:
        print(os.path.join(out_dir, write(make(), out_dir) + ".png"))


if __name__ == "__main__":
    main(sys.argv)
