"""make figures: the papers' figures made again with the package's own code, each as a PNG
(matplotlib) and the CSV of its data, in build/figures/. The tests check the data
(host_tests/test_figures.py), never the pixels.

- Khan & Buttazzo (2017): Fig. 6 (analytic, eq. 15) and the simulation figures 14-20. Fig. 8 is
  a timing diagram, not data: skipped.
- Goncalves, Abreu & Castro Alves (the Vernier paper): Figs. 1, 2, 4 (the phases, dN and the
  rule), 5 (eq. 10), 6 and 7 (the uncertainty budget, eqs. 11-13), and simulated counterparts
  of the experiments of Figs. 9-11 (noisy phases of sim.Target through vernier.resolve). Fig. 3
  is the df = df_max point of Fig. 2 (the two phases equal), listed there; Fig. 8 is a photograph
  and a schematic of the set-up: skipped.
- Beyond the papers: the bisection on a finite set (whole_set), the Vernier's wrong integers
  against U_N (wrong_n), the budget's contributions (budget), the bisection under stop-time
  jitter against the shots (jitter_shots) and three frequencies' joint integers against the
  pairwise rule (dealias).

    python tools/figures.py [OUT_DIR]
"""

import csv
import functools
import math
import os
import random
import sys
import textwrap

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "lib"))

from rangefinder import gum, multifreq, plan, pulse, ranges, run, sim, sweep, vernier  # noqa: E402

PAPER = "Khan & Buttazzo 2017"
VERNIER_PAPER = "Gonçalves, Abreu & Castro Alves"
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
    # P(|e| > 1/2) = 2 Q(1 / (2 u_N)). Wrong: the distance a whole wavelength out, not N alone,
    # which a phase carried across its wrap by the noise shifts with D still right.
    f, df = 1_800_000_000, 25_000_000
    rows = []
    for u_mdeg in range(200, 1301, 100):
        u_n = gum.integer_budget(f, df, 2_500_000, u_phase_deg=u_mdeg / 1000).u
        predicted = math.erfc(1 / (2 * u_n) / 2**0.5)
        rng = random.Random(u_mdeg)
        wrong = 0
        trials = 1500
        for i in range(trials):
            d = rng.randint(100_000, 5_800_000)
            t = sim.Target(d, phase_noise_mdeg=u_mdeg, seed=i + 1)
            r = vernier.resolve(t.phase(f), t.phase(f + df), f, df, u_phase_mdeg=u_mdeg)
            wrong += gross(r.distance_um, d, f + df)
        rows.append([2 * u_n, wrong / trials, predicted])
    return ("Wrong N", "Wrong integers against U_N (k = 2), 1.8 / 1.825 GHz: Monte Carlo and the "
            "normal prediction", ["U_N", "wrong (Monte Carlo)", "wrong (predicted)"],
            rows)  # fmt: skip


def gross(distance_um, true_um, f_hz):
    # A wrong integer: the distance more than half a wavelength of f out (eq. 4).
    return abs(distance_um - true_um) > ranges.ambiguity_um(f_hz) // 2


# Goncalves, Abreu & Castro Alves: the set-up of section 6 and the budget's inputs of section 5.
G_FIG = "Goncalves Fig. %d"
F_HZ, DF_HZ = 1_800_000_000, 25_000_000  # f = 1.8 GHz, shifted by df = 25 MHz
F2_HZ = F_HZ + DF_HZ  # f' = 1.825 GHz
U_PHI_DEG = 0.87  # u_dphi of the analytical simulations (Figs. 6, 7)
U_MEASURED_DEG = 0.82  # u_dphi measured at 1.825 GHz (section 7): the experiments'
U_F_HZ = 1800.0  # u_f
U_AIR = 2.3e-8 / 2  # U_n = 2.3e-8 (k = 2), Ciddor
TURN = vernier.TURN


def turns(p_mdeg):
    return p_mdeg / TURN


def g_fig1():
    # The saw-tooth of eq. (5): the residual phase falls back to 0 every ambiguity distance
    # Lambda = c / (2 n f) (eq. 4), 83 mm at f, 82 mm at f'.
    rows = [[d, turns(vernier.phase(d, F_HZ)), turns(vernier.phase(d, F2_HZ))]
            for d in range(0, 300_001, 500)]  # fmt: skip
    return (G_FIG % 1, "Residual phase against distance at f = 1.8 GHz and f' = 1.825 GHz "
            "(eq. 5)", ["distance_um", "phase at f turns", "phase at f' turns"], rows)  # fmt: skip


D_FIG2_UM = 5_000_000  # a target at the far end of the paper's [0, 5] m range


def g_fig2():
    # A fixed target, a second frequency f + df: dN = N - N' (eq. 7) is 0 or -1 only while
    # df < df_max = c / (2 n D) (eq. 10), about 30 MHz at 5 m, then -2, -3 (section 4.1); the
    # Vernier rule's dN beside it. At df = df_max, listed exactly, the phases are equal (Fig. 3).
    df_max = ranges.max_step_hz(D_FIG2_UM)
    n, p = pulse.count(D_FIG2_UM, F_HZ), vernier.phase(D_FIG2_UM, F_HZ)
    rows = []
    for df in sorted(set(range(0, 100 * MHZ + 1, MHZ // 4)) | {df_max}):
        p2 = vernier.phase(D_FIG2_UM, F_HZ + df)
        dn = n - pulse.count(D_FIG2_UM, F_HZ + df)
        rows.append([df, turns(p), turns(p2), dn, vernier.delta_n(p, p2)])
    return (G_FIG % 2, "dN = N - N' of a second frequency f + df against df, target at 5 m, "
            "f = 1.8 GHz (eqs. 7, 10)", ["df_hz", "phase at f turns", "phase at f+df turns",
                                         "dN = N - N'", "dN by the rule"], rows)  # fmt: skip


def g_fig4():
    # df < df_max: the sign of dPhi = phi' - phi gives dN (section 4.3), with the errata's
    # dPhi >= 0 -> 0 (so D = 0 is 0, not D_max). Beyond D_max = c / (2 n df) = 6.0 m (eq. 10)
    # the true dN is -1 or -2 and the window-0 rule is one D_max out (section 4.3's offset);
    # the coarse distance of eq. (8) shows it.
    rows = []
    for d in range(0, 7_000_001, 5_000):
        p1, p2 = vernier.phase(d, F_HZ), vernier.phase(d, F2_HZ)
        dn = pulse.count(d, F_HZ) - pulse.count(d, F2_HZ)
        rule = vernier.delta_n(p1, p2)
        rows.append([d, turns(p2 - p1), dn, rule, vernier.resolve(p1, p2, F_HZ, DF_HZ).coarse_um])
    return (G_FIG % 4, "dPhi = phi' - phi and dN against distance, f = 1.8 GHz, df = 25 MHz "
            "(eqs. 6-8)", ["distance_um", "dPhi turns", "dN = N - N'", "dN by the rule",
                           "coarse distance um (eq. 8)"], rows)  # fmt: skip


def g_fig5():
    # The unambiguous range against the frequency shift (eq. 10), 1 MHz .. 1 GHz, and the
    # shift for the paper's 5 m (df_max about 30 MHz, section 6).
    steps = {int(10 ** (6 + i / 30)) for i in range(91)} | {ranges.max_step_hz(5_000_000)}
    rows = [[df, ranges.range_um(df)] for df in sorted(steps)]
    return (G_FIG % 5, "Unambiguous distance D_max against the frequency shift df_max (eq. 10)",
            ["df_max_hz", "D_max um"], rows)  # fmt: skip


PAIRS_HZ = (100 * MHZ, 500 * MHZ, 1000 * MHZ, F_HZ)  # the f of each pair; f' = f + 25 MHz


@functools.lru_cache(maxsize=None)
def budgets():
    # Figs. 6 and 7's parameters: D = [0, 1000] m in 0.1 m steps, df = 25 MHz, u_f = 1.8 kHz,
    # u_dphi = 0.87 deg, U_n = 2.3e-8 (k = 2). For each f: U_N (eq. 12, the two phases as the
    # inputs: docs/errata.md), U_D from the phase at f' with the reference of eq. (13) (the
    # paper's 580 um "@ 1.825 GHz" holds that sqrt(2)), and for f = 1.8 GHz U_N in eq. (12)'s
    # printed form (phi and dPhi as independent inputs).
    rows = []
    for d in range(0, 1_000_000_001, 100_000):
        row = [d]
        for f in PAIRS_HZ:
            row.append(gum.integer_budget(f, DF_HZ, d, u_phase_deg=U_PHI_DEG, u_f_hz=U_F_HZ).U)
        row.append(
            gum.integer_budget(
                F_HZ, DF_HZ, d, u_phase_deg=U_PHI_DEG, u_f_hz=U_F_HZ, correlated=False
            ).U
        )
        for f in PAIRS_HZ:
            row.append(
                gum.distance_budget(
                    f + DF_HZ, None, d, u_phase_deg=U_PHI_DEG, u_f_hz=U_F_HZ, u_n=U_AIR
                ).U
            )
        rows.append(row)
    return tuple(rows)


def _ghz(f):
    return "%gGHz" % (f / 1e9)


def g_fig6():
    header = (["distance_um"] + ["U_N f=%s" % _ghz(f) for f in PAIRS_HZ]
              + ["U_N f=1.8GHz eq.(12) as printed", "U_N limit"]
              + ["U_D um f'=%s" % _ghz(f + DF_HZ) for f in PAIRS_HZ])  # fmt: skip
    n = len(PAIRS_HZ) + 2
    rows = [list(r[:n]) + [0.5] + list(r[n:]) for r in budgets()]
    return (G_FIG % 6, "Expanded uncertainty (k = 2) of N and of the distance against D, "
            "df = 25 MHz, u_f = 1.8 kHz, u_dphi = 0.87 deg (eqs. 11-13)", header,
            rows)  # fmt: skip


def g_fig7():
    n = len(PAIRS_HZ) + 2
    header = ["distance_um"] + ["U_D / D f'=%s" % _ghz(f + DF_HZ) for f in PAIRS_HZ]
    rows = [[r[0]] + [u / r[0] for u in r[n:]] for r in budgets() if r[0]]
    return (G_FIG % 7, "Relative expanded uncertainty (k = 2) of the distance against D, "
            "df = 25 MHz, u_f = 1.8 kHz, u_dphi = 0.87 deg (eqs. 11, 13)", header,
            rows)  # fmt: skip


def budget():
    # Beyond the papers: each input's share of U_N and U_D (k |c u|, eqs. 11-13) for the
    # set-up, 1.8 / 1.825 GHz and the measured 0.82 deg, against D: the phases dominate up to
    # about 200 m, then the oscillator's u_f; the refractive index never does.
    header, rows = ["distance_um"], []
    for i in range(61):
        d = int(10 ** (5 + i / 15))  # 0.1 m .. 1 km
        n = gum.integer_budget(F_HZ, DF_HZ, d, u_phase_deg=U_MEASURED_DEG, u_f_hz=U_F_HZ)
        u = gum.distance_budget(
            F2_HZ, None, d, u_phase_deg=U_MEASURED_DEG, u_f_hz=U_F_HZ, u_n=U_AIR
        )
        if not rows:
            header += ["U_N " + c.name for c in n.contributions] + ["U_N"]
            header += ["U_D um " + c.name for c in u.contributions] + ["U_D um"]
        rows.append([d] + [n.k * c.u for c in n.contributions] + [n.U]
                    + [u.k * c.u for c in u.contributions] + [u.U])  # fmt: skip
    return ("Budget", "Contributions k |c u| to U_N and U_D against D, 1.8 / 1.825 GHz, "
            "u_phi = 0.82 deg, u_f = 1.8 kHz, U_n = 2.3e-8", header, rows)  # fmt: skip


U_MEASURED_MDEG = round(U_MEASURED_DEG * 1000)  # the measuring path's unit


def reading(d_um, seed):
    # One measurement of the experiments: a pair of phases of a target at d_um with the
    # measured phase noise (sim.Target), resolved by the Vernier rule (eq. 9).
    t = sim.Target(d_um, phase_noise_mdeg=U_MEASURED_MDEG, seed=seed)
    p1 = t.phase(F_HZ)
    r = vernier.resolve(p1, t.phase(F2_HZ), F_HZ, DF_HZ, u_phase_mdeg=U_MEASURED_MDEG)
    return p1, r


STAGE_ZERO_UM = 1_000_000  # where the stage's 0 mm mark is: the paper does not say; 1 m here


def g_fig9():
    # One pair of phases at each stage position, 0 .. 100 mm in 10 mm steps: the estimate of N
    # (eq. 9, corrected; from eq. 8's coarse distance, N = D / Lambda - phi) with +- U_N (k = 2,
    # eq. 12), the integer it rounds to and the truth. Lambda is 83 mm: N steps once.
    rows = []
    for i, pos in enumerate(range(0, 100_001, 10_000)):
        d = STAGE_ZERO_UM + pos
        p1, r = reading(d, 9000 + i)
        est = r.coarse_um * F_HZ / (500 * vernier.SPEED_MM_S) - turns(p1)
        u_n = gum.integer_budget(F_HZ, DF_HZ, d, u_phase_deg=U_MEASURED_DEG, u_f_hz=U_F_HZ).U
        rows.append([pos / 1000, est, est - u_n, est + u_n, r.n, pulse.count(d, F_HZ)])
    return (G_FIG % 9, "The integer N at each stage position, one pair of noisy phases each, "
            "with +- U_N (k = 2), 1.8 / 1.825 GHz, u_phi = 0.82 deg",
            ["position_mm", "N estimate", "N - U_N", "N + U_N", "N resolved", "N true"],
            rows)  # fmt: skip


def stage_sweep(zero_um, positions_um, seed):
    # Section 7's procedure: eleven measurements at each position, each referenced to one of
    # eleven at the 0 mark (eq. 13), D from the phase at f' = 1.825 GHz (eq. 3). A wrong
    # integer there or at the mark puts it a whole Lambda' (82 mm) out, as the paper saw: it is
    # counted and left out of the mean. U_D: eqs. (11) and (13).
    refs = [reading(zero_um, seed + j)[1] for j in range(11)]
    n_ref = pulse.count(zero_um, F2_HZ)
    rows = []
    for i, pos in enumerate(positions_um):
        d = zero_um + pos
        errs = []
        for j, ref in enumerate(refs):
            r = reading(d, seed + 1000 * (i + 1) + j)[1]
            if r.n2 == pulse.count(d, F2_HZ) and ref.n2 == n_ref:
                errs.append(r.distance2_um - ref.distance2_um - pos)
        u_d = gum.distance_budget(
            F2_HZ, None, d, u_phase_deg=U_MEASURED_DEG, u_f_hz=U_F_HZ, u_n=U_AIR
        ).U
        mean = sum(errs) / len(errs)
        sd = (sum((e - mean) ** 2 for e in errs) / (len(errs) - 1)) ** 0.5
        rows.append([pos / 1000, mean, -u_d, u_d, 2 * sd, 11 - len(errs)])
    return rows


SWEEP_HEADER = ["position_mm", "mean error um", "-U_D um", "+U_D um", "2 std of one um",
                "wrong N (of 11)"]  # fmt: skip


def g_fig10():
    rows = stage_sweep(STAGE_ZERO_UM, range(0, 100_001, 10_000), 10_000)
    return (G_FIG % 10, "Displacement error from the 0 mm mark, mean of 11, and U_D (k = 2) at "
            "1.825 GHz, u_phi = 0.82 deg, 0 .. 100 mm", SWEEP_HEADER, rows)  # fmt: skip


def g_fig11():
    rows = stage_sweep(4_808_000, range(0, 10_001, 1_000), 11_000)
    return (G_FIG % 11, "Displacement error from the 4.808 m mark, mean of 11, and U_D (k = 2) "
            "at 1.825 GHz, u_phi = 0.82 deg, 4.808 .. 4.818 m", SWEEP_HEADER, rows)  # fmt: skip


JITTER_PS = 300
JITTER_SHOTS = (8, 16, 32, 64, 128, 256)


def _bench():
    sys.path.insert(0, os.path.join(ROOT, "tools"))
    import bench

    return bench


JITTER_HEADER = ["shots", "uniform: bounds hold", "uniform: +-2u holds", "gauss: bounds hold",
                 "gauss: +-2u holds", "uniform: RMS mm", "uniform: Cramer-Rao mm",
                 "gauss: RMS mm", "gauss: Cramer-Rao mm"]  # fmt: skip


def jitter_shots(targets=100):
    # Beyond the papers: jitter.Bisection (run.measure told the jitter) under J = 300 ps of
    # uniform and gauss stop-time jitter, 50 MHz, sigma 30 mm, targets 0.5 .. 50 m as in make
    # bench's jitter table, against the shot budget: how often the bounds and distance +- 2u
    # hold the truth, the RMS error, and the Cramer-Rao line for the shots used (1.00 J and
    # 1.25 J over sqrt(K), as a distance: docs/errata.md).
    k_um = _bench().K_UM / 1e12  # um per ps of round trip
    rng = random.Random(5)
    ds = [int(10 ** rng.uniform(math.log10(5e5), math.log10(5e7))) for _ in range(targets)]
    rows = []
    for shots in JITTER_SHOTS:
        cover, errors = [], []
        for kind, cr in (("uniform", 1.0), ("gauss", 1.2533)):
            inb = u2 = sq = used = 0
            for i, d in enumerate(ds):
                t = sim.Target(d, jitter_ps=JITTER_PS, jitter=kind, seed=i + 1)
                r = run.measure(t.count, 50 * MHZ, 30_000, jitter_ps=JITTER_PS, jitter=kind,
                                shots=shots)  # fmt: skip
                inb += r.lo_um <= d <= r.hi_um
                u2 += abs(r.distance_um - d) <= 2 * r.u_um
                sq += (r.distance_um - d) ** 2
                used += len(r.shots)
            cover += [inb / targets, u2 / targets]
            rms_mm = math.sqrt(sq / targets) / 1000
            errors += [rms_mm, cr * JITTER_PS * k_um / 1000 / math.sqrt(used / targets)]
        rows.append([shots] + cover + errors)
    return ("Jitter", "jitter.Bisection under 300 ps of stop-time jitter against the shots: "
            "coverage and RMS error, 50 MHz, sigma 30 mm, %d targets 0.5 .. 50 m" % targets,
            JITTER_HEADER, rows)  # fmt: skip


THREE_HZ = (1_800_000_000, 1_825_000_000, 1_900_000_000)


def dealias(trials=600):
    # Beyond the papers: wrong integers (a distance more than half the finest wavelength out)
    # against the phase noise, 1.8 / 1.825 / 1.9 GHz, targets 0 .. 5 m (the window is 6.0 m):
    # the pairwise Vernier rule on 1.8 / 1.825 GHz (vernier.resolve), the joint maximum
    # likelihood over all three (multifreq.resolve_many) and the brute-force ML oracle of
    # host_tests/test_multifreq_montecarlo.py (floats, from the model), beside the predictions
    # 2 Q(1 / U_N) for the pair (eq. 12, k = 2) and gum.gross_error_rate for the three.
    sys.path.insert(0, os.path.join(ROOT, "host_tests"))
    from test_multifreq_montecarlo import ml_oracle

    f1, f2, f_k = THREE_HZ
    rows = []
    for u_deg in (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0):
        u = round(u_deg * 1000)
        rng = random.Random(u)
        pair = joint = oracle = 0
        for i in range(trials):
            d = rng.randint(0, 5_000_000)
            t = sim.Target(d, phase_noise_mdeg=u, seed=i + 1)
            points = [(f, t.phase(f)) for f in THREE_HZ]
            r = vernier.resolve(points[0][1], points[1][1], f1, f2 - f1, u_phase_mdeg=u)
            pair += gross(r.distance_um, d, f_k)
            joint += gross(multifreq.resolve_many(points, u_phase_mdeg=u).distance_um, d, f_k)
            oracle += gross(ml_oracle(points), d, f_k)
        u_n = gum.integer_budget(f1, f2 - f1, 2_500_000, u_phase_deg=u_deg).U
        union = gum.gross_error_rate(list(THREE_HZ), u_phase_deg=u_deg)
        rows.append([u_deg, pair / trials, math.erfc(1 / u_n / 2**0.5), joint / trials,
                     oracle / trials, union])  # fmt: skip
    return ("De-aliasing", "Wrong integers against the phase noise, targets 0 .. 5 m: the "
            "Vernier pair 1.8 / 1.825 GHz against the joint ML of 1.8 / 1.825 / 1.9 GHz (%d "
            "each)" % trials, ["u_phi_deg", "pair (Vernier rule)", "pair predicted 2Q(1/U_N)",
                               "three: resolve_many", "three: brute-force ML",
                               "three: predicted (union bound)"], rows)  # fmt: skip


FIGURES = (fig6, fig14, fig15, fig16, fig17, fig18, fig19, fig20, g_fig1, g_fig2, g_fig4,
           g_fig5, g_fig6, g_fig7, g_fig9, g_fig10, g_fig11, whole_set, wrong_n, budget,
           jitter_shots, dealias)  # fmt: skip

# How a figure is drawn where not as one panel of every column against the first: "panels",
# (columns or the prefix they share, y label, y scale) each; "xscale"; "fmt" (markers where the
# points are a simulated experiment's or a Monte Carlo's).
STYLE = {
    G_FIG % 2: {"panels": [("phase", "turns", "linear"), ("dN", "dN", "linear")]},
    G_FIG % 4: {"panels": [("dPhi", "turns", "linear"), ("dN", "dN", "linear"),
                           ("coarse", "um", "linear")]},
    G_FIG % 5: {"xscale": "log", "panels": [(None, "um", "log")]},
    G_FIG % 6: {"panels": [("U_N", "", "linear"), ("U_D", "um", "log")]},
    G_FIG % 7: {"xscale": "log", "panels": [(None, "", "log")]},
    G_FIG % 9: {"fmt": "o-"},
    G_FIG % 10: {"fmt": "o-", "panels": [(SWEEP_HEADER[1:5], "um", "linear")]},
    G_FIG % 11: {"fmt": "o-", "panels": [(SWEEP_HEADER[1:5], "um", "linear")]},
    "Budget": {"xscale": "log", "panels": [("U_N", "", "log"), ("U_D", "um", "log")]},
    "Jitter": {"xscale": "log", "fmt": "o-",
               "panels": [(JITTER_HEADER[1:5], "share of targets", "linear"),
                          (JITTER_HEADER[5:], "mm", "log")]},
    "De-aliasing": {"fmt": "o-", "panels": [(None, "share wrong", "linear")]},
}  # fmt: skip


def columns(header, wanted):
    # A panel's columns: all but x (None), those starting with a prefix, or those listed.
    if wanted is None:
        return header[1:]
    if isinstance(wanted, str):
        return [c for c in header[1:] if c.startswith(wanted)]
    return wanted


def source(label):
    # The title's second line: where the figure comes from.
    if label.startswith("Fig."):
        return "after %s of %s" % (label, PAPER)
    if label.startswith("Goncalves Fig."):
        n = int(label.split()[-1])
        if n >= 9:
            return "a simulated counterpart of the experiment of Fig. %d of %s" % (
                n,
                VERNIER_PAPER,
            )
        return "after Fig. %d of %s" % (n, VERNIER_PAPER)
    return "beyond the papers"


def file_name(label):
    return label.replace(". ", "").replace(" ", "_").replace("-", "_").lower()


def write(fig, out_dir):
    label, title, header, rows = fig
    name = file_name(label)
    with open(os.path.join(out_dir, name + ".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    style = STYLE.get(label, {})
    panels = style.get("panels", [(None, "", "linear")])
    fig_, axes = plt.subplots(
        len(panels),
        1,
        sharex=True,
        squeeze=False,
        figsize=(7, 4.5 if len(panels) == 1 else 2.2 + 2.3 * len(panels)),
    )
    x = [r[0] for r in rows]
    for ax, (wanted, unit, yscale) in zip(axes[:, 0], panels):
        for n, col in enumerate(columns(header, wanted)):
            i = header.index(col)
            pts = [(a, r[i]) for a, r in zip(x, rows) if r[i] is not None]
            # A dash pattern of its own per line: curves that coincide (f and f' terms, the two
            # laws' bounds at 100 %) still show each.
            dashes = ("-", "--", ":", "-.")[n % 4]
            marker = style.get("fmt", "-").replace("-", "") or None
            width = 2.0 if n % 2 == 0 else 1.2
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, label=col,
                    markersize=3, linestyle=dashes, linewidth=width)  # fmt: skip
        ax.set_yscale(yscale)
        ax.set_ylabel(unit)
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xscale(style.get("xscale", "linear"))
    axes[-1, 0].set_xlabel(header[0])
    text = textwrap.fill(title, 80) + "\n(%s)" % source(label)
    axes[0, 0].set_title(text, fontsize=9)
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
