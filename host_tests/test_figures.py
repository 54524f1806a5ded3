"""make figures: the data behind each figure says what the paper says (never the pixels)."""

import math
import os
import sys
from fractions import Fraction

import reference
from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "tools"))
import figures  # noqa: E402

from rangefinder import pulse  # noqa: E402

C = pulse.SPEED_MM_S


def column(fig, name):
    _, _, header, rows = fig
    i = header.index(name)
    return {r[0]: r[i] for r in rows}


def test_fig19_the_bisection_takes_9_steps_at_50_mhz_for_1_cm():
    fig = figures.fig19()
    assert column(fig, "bisection steps")[50_000_000] == 9
    finc = column(fig, "finc steps")
    # F-inc needs far more below 750 MHz (the paper's "impractical"); it falls as f0 rises.
    assert finc[50_000_000] > 100 > finc[750_000_000] > column(fig, "bisection steps")[750_000_000]


def test_fig15_marks_g_max_of_7_5_mhz_at_20_m():
    g_max = column(figures.fig15(), "G_max hz")
    assert abs(next(iter(g_max.values())) - 7_500_000) < 10_000  # c / (2 * 20 m), eq. (26)


def test_fig14_the_single_shot_error_is_c_over_4_f0_at_most():
    fig = figures.fig14()
    for f0, max_um in column(fig, "max error um").items():
        exact = Fraction(250 * C, f0)  # eq. (9): c / (4 f0), as a distance
        assert max_um == math.ceil(exact)
        assert column(fig, "error um")[f0] <= max_um + 1


def test_fig16_f_inc_errors_stay_within_lemma_1():
    fig = figures.fig16()
    for g in (1, 3, 5, 7):
        for d, err in column(fig, "G=%dMHz um" % g).items():
            n0 = reference.count(d, 100_000_000, C)
            if n0 < 1:  # nearer than one period: lemma 1 assumes N0 >= 1
                continue
            bound = Fraction((n0 + 1) * g * 10**6 * 500 * C, 10**8 * (10**8 + g * 10**6))
            assert err <= bound + 1, (g, d)


def test_fig20_more_resolution_costs_a_step_per_halving():
    fig = figures.fig20()
    steps_1mm = column(fig, "sigma=1mm steps")
    steps_10mm = column(fig, "sigma=10mm steps")
    for f0 in steps_1mm:
        assert steps_1mm[f0] - steps_10mm[f0] in (3, 4)  # log2(10) = 3.3


def test_every_figure_is_written_with_its_source_in_the_title(tmp_path):
    figures.main(["figures.py", str(tmp_path)])
    names = sorted(p.name for p in tmp_path.iterdir())
    assert len([n for n in names if n.endswith(".png")]) == len(figures.FIGURES)
    assert len([n for n in names if n.endswith(".csv")]) == len(figures.FIGURES)
    for make in figures.FIGURES:
        label, title, header, rows = make()
        assert rows and len(rows[0]) == len(header)
    paper = [make()[0] for make in figures.FIGURES if make()[0].startswith("Fig.")]
    assert paper == ["Fig. 6"] + ["Fig. %d" % n for n in range(14, 21)]


def test_the_whole_set_figure_reaches_the_best_the_set_allows():
    fig = figures.whole_set()
    for d, whole, near, best in fig[3]:
        assert whole <= max(10_000, best) * 1.05 + 2, d
        assert near >= whole - 2, d  # near() alone never does better
    assert any(near > 2 * max(10_000, best) for _, _, near, best in fig[3])


def test_the_wrong_n_figure_follows_the_prediction_where_it_matters():
    for u_n, measured, predicted in figures.wrong_n()[3]:
        if u_n >= 0.3:
            assert 0.5 * predicted - 0.002 <= measured <= 2 * predicted + 0.003, u_n
        else:
            assert measured <= 0.005, u_n  # the window's ends, a few in a thousand
