"""The exact oracles, in fractions (CPython only), and the vectors they make.

Written from the papers, not from lib/. Pulsed: T = 2d/c (eq. 1), N = floor(T f) (eq. 3), the
interval a shot implies [N/f, (N+1)/f), d = c T / 2 (eq. 2). Phase shift: the residual phase
(2 d f / c) mod 1 (eq. 5), the corrected Vernier rule and N (eq. 9, docs/errata.md), and
D = Lambda (N + phi) (eq. 3). `python host_tests/reference.py OUT.py` writes the vectors module
that the shared tests read on every runtime.
"""

import math
import random
import sys
from fractions import Fraction

# Light in standard air: c / n with n = 1.00027 (the package's default), exactly.
LIGHT_IN_AIR_MM_S = Fraction(299_792_458_000) / Fraction(1_000_270_000, 1_000_000_000)


def tof_s(distance_um, speed_mm_s):
    # eq. (1): T = 2d / c, with d in um and c in mm/s.
    return Fraction(2 * distance_um, 1000) / Fraction(speed_mm_s)


def count(distance_um, freq_hz, speed_mm_s):
    return math.floor(tof_s(distance_um, speed_mm_s) * freq_hz)


def distance_um(t_s, speed_mm_s):
    # eq. (2): d = c T / 2, in um.
    return t_s * Fraction(speed_mm_s) * 1000 / 2


def interval_um(shots, speed_mm_s):
    """The exact intersection of every shot's [N/f, (N+1)/f), as distances (lo, hi)."""
    lo = max(Fraction(n, f) for f, n in shots)
    hi = min(Fraction(n + 1, f) for f, n in shots)
    return distance_um(lo, speed_mm_s), distance_um(hi, speed_mm_s)


def best_interval_um(distance_um, freqs_hz, speed_mm_s):
    """The best a finite set of frequencies allows: a shot at every one of them, intersected."""
    return interval_um([(f, count(distance_um, f, speed_mm_s)) for f in freqs_hz], speed_mm_s)


def nearest_edge_error(lo_t, hi_t, freqs_hz):
    """Of every frequency f of the set and every count j, the edge j/f strictly inside
    (lo_t, hi_t) nearest its middle: |j/f - t| at the best, or None. Looks at every frequency."""
    t = (lo_t + hi_t) / 2
    best = None
    for f in freqs_hz:
        for j in (math.floor(t * f), math.floor(t * f) + 1):
            e = Fraction(j, f)
            if lo_t < e < hi_t and (best is None or abs(e - t) < best):
                best = abs(e - t)
    return best


def single_shot(n, f, speed_mm_s):
    """eqs. (5)-(7): bounds rounded outwards and the middle rounded to the nearest um."""
    lo, hi = interval_um([(f, n)], speed_mm_s)
    return math.floor(lo), math.ceil(hi), math.floor((lo + hi) / 2 + Fraction(1, 2))


TURN = 360_000


def phase_mdeg(distance_um, freq_hz, speed_mm_s):
    # eq. (5): the residual phase in turns, (2 d f / c) mod 1, as millidegrees rounded down.
    turns = tof_s(distance_um, speed_mm_s) * freq_hz
    return math.floor((turns - math.floor(turns)) * TURN)


def true_n(distance_um, freq_hz, speed_mm_s):
    # The ambiguity integer of a target: whole turns of phase at f (eq. 2).
    return math.floor(tof_s(distance_um, speed_mm_s) * freq_hz)


def vernier_rule(p1, p2, f_hz, df_hz, window=0):
    # The corrected rule (dPhi >= 0 -> dN = -window) and eq. (9) rounded: (N, dN).
    d_phi = Fraction(p2 - p1, TURN)
    dn = -window if d_phi >= 0 else -window - 1
    n_est = Fraction(f_hz, df_hz) * (d_phi - dn) - Fraction(p1, TURN)
    return math.floor(n_est + Fraction(1, 2)), dn


SPEED_LIGHT = 299_711_535_885
SPEED_SOUND = 343_000  # 343 m/s


def make_vectors(seed=2026):
    rng = random.Random(seed)
    counts = []
    for _ in range(150):
        d = rng.choice([rng.randint(0, 1000), rng.randint(0, 10**9)])
        f = rng.randint(1, 2 * 10**9)
        c = rng.choice([SPEED_LIGHT, SPEED_SOUND])
        counts.append((d, f, c, count(d, f, c)))
    # Targets exactly on a clock edge: 2 d f = k * 1000 c, so T f = k and the count is k.
    for k, f in [(1, 1000), (7, 343_000), (12, 686_000)]:
        d = k * 1000 * SPEED_SOUND // (2 * f)
        counts.append((d, f, SPEED_SOUND, count(d, f, SPEED_SOUND)))
    singles = []
    for _ in range(40):
        n, f = rng.randint(0, 10**6), rng.randint(1, 2 * 10**9)
        singles.append((n, f, SPEED_LIGHT) + single_shot(n, f, SPEED_LIGHT))
    runs = [
        ("bisection", 12_345_678, 50_000_000, 10_000, 0, "continuous"),
        ("bisection", 0, 50_000_000, 10_000, 0, "continuous"),
        ("bisection", 1, 100_000_000, 100_000, 0, "continuous"),
        ("bisection", 99_999_999, 100_000_000, 100_000, 0, "continuous"),
        ("bisection", 12_345_678, 50_000_000, 10_000, 0, "pll"),
        ("bisection", 3_210_000, 62_500_000, 1_000, 0, "pio"),
        ("bisection", 21_544_346, 50_000_000, 10_000, 0, "pio-board"),
        ("bisection", 1_000, 50_000_000, 10_000, 0, "pio-dividers"),
        ("bisection", 46_415_888, 50_000_000, 1_000, 0, "sparse"),
        ("bisection", 7_500_000, 50_000_000, 1_000, 0, "upto150"),
        ("bisection", 12_345_678, 50_000_000, 5_000, 0, "si5351"),
        ("finc", 20_000_000, 100_000_000, 0, 1_000_000, "continuous"),
        ("fdec", 20_000_000, 100_000_000, 0, 1_000_000, "continuous"),
        ("single", 20_000_000, 100_000_000, 0, 0, "continuous"),
    ]
    for _ in range(40):
        runs.append(
            (
                rng.choice(["bisection", "bisection", "finc", "fdec"]),
                rng.randint(0, 10**9),
                rng.randint(10**6, 2 * 10**9),
                rng.randint(1, 10**6),
                0,
                rng.choice(["continuous", "continuous", "pll", "pio-board", "sparse", "upto150"]),
            )
        )
        if runs[-1][0] != "bisection":
            method, d, f0 = runs[-1][:3]
            runs[-1] = (method, d, f0, 0, rng.randint(f0 // 1000, f0 // 20), "continuous")
    resolves = []
    for f, df in [
        (1_800_000_000, 25_000_000),
        (1_825_000_000, 25_000_000),
        (100_000_000, 7_000_000),
    ]:
        d_max = Fraction(500 * SPEED_LIGHT, df)  # eq. (10), um
        for w in (0, 1):
            lo, hi = w * d_max, (w + 1) * d_max
            edges = [lo, lo + 1, hi - 1, hi - Fraction(1, 2), hi + 1]
            picks = [math.floor(x) for x in edges] + [
                rng.randint(math.ceil(lo), math.floor(hi) - 1) for _ in range(12)
            ]
            for d in picks:
                resolves.append((d, f, df, w, 0))
                resolves.append((d, f, df, w, 870))
    ladders = []
    for freqs in (
        [1_000_000, 10_000_000, 100_000_000],
        [1_800_000_000, 1_825_000_000],
        [150_000_000, 155_000_000, 175_000_000],
    ):
        coarsest = min([f for f in freqs] + [b - a for a in freqs for b in freqs if b > a])
        reach = 500 * SPEED_LIGHT // coarsest  # the range of the longest synthetic wavelength
        for _ in range(10):
            ladders.append((rng.randint(1000, reach - 1000), freqs, 0, 0))
    # Runs under jitter (the stepper's own output: the same on every runtime). Near targets, far
    # ones, both laws, the widened bisection alone (shots 0) and dithered, on three grids.
    jitters = []
    for _ in range(12):
        jitters.append(
            (
                rng.randint(500_000, 50_000_000),
                50_000_000,
                30_000,
                rng.choice([50, 300, 1000]),
                rng.choice(["uniform", "gauss"]),
                rng.choice([0, 60, 200]),
                rng.choice(["continuous", "pio-board", "si5351"]),
                rng.randint(1, 10**6),
            )
        )
    return {
        "JITTERS": jitters,
        "COUNTS": counts,
        "SINGLES": singles,
        "RUNS": runs,
        "RESOLVES": resolves,
        "LADDERS": ladders,
    }


def write(path):
    vectors = make_vectors()
    with open(path, "w") as f:
        f.write("# Generated by host_tests/reference.py (exact fractions); do not edit.\n")
        for name, rows in vectors.items():
            f.write("%s = [\n" % name)
            for row in rows:
                f.write("    %r,\n" % (row,))
            f.write("]\n")


if __name__ == "__main__":
    write(sys.argv[1])
