# Phase-shift ranging with more than two frequencies: the range of the coarsest synthetic
# wavelength with the resolution of the finest, by the integer math of vernier.resolve.
#
# From the measured phases (f_i, p_i) come "levels": each frequency with its own phase, and each
# difference f_j - f_i with the phase difference (p_j - p_i) mod TURN (a synthetic wavelength,
# eq. 10). Sorted from the smallest frequency (the longest range) to the largest, each level
# finds its ambiguity integer from the distance of the level before (eqs. 3 and 9):
#     M_j = round(D_(j-1) * 2 n lvl_j / c - psi_j),   D_j = c (M_j + psi_j) / (2 n lvl_j).

from .vernier import AMBIGUOUS, OK, OUT_OF_WINDOW, SPEED_MM_S, TURN, _check


class Level:
    # One rung of the ladder: its frequency, integer, margin (thousandths to the rounding
    # boundary) and the distance it gives.
    def __init__(self, freq_hz, n, margin, distance_um):
        self.freq_hz = freq_hz
        self.n = n
        self.margin = margin
        self.distance_um = distance_um

    def __repr__(self):
        return "Level(%d Hz, N=%d, margin %d/1000, %d um)" % (
            self.freq_hz,
            self.n,
            self.margin,
            self.distance_um,
        )


class Ladder:
    def __repr__(self):
        return "<ladder %s: %d um over %d levels, coarse %d um>" % (
            self.status,
            self.distance_um,
            len(self.levels),
            self.coarse_um,
        )


def _levels(points):
    # (freq_hz, psi_mdeg, coefficients of the raw phases), one per distinct frequency.
    by_f = {}
    for i, (f, p) in enumerate(points):
        by_f[f] = (f, p, {i: 1})
    for i, (fi, pi) in enumerate(points):
        for j, (fj, pj) in enumerate(points):
            if fj > fi and fj - fi not in by_f:
                by_f[fj - fi] = (fj - fi, (pj - pi) % TURN, {j: 1, i: -1})
    return [by_f[f] for f in sorted(by_f)]


def _norm2(c_hi, coef_lo, c_lo, coef_hi):
    # |c_hi * coef_lo - c_lo * coef_hi|^2 over the raw phases.
    keys = set(coef_lo) | set(coef_hi)
    return sum((c_hi * coef_lo.get(k, 0) - c_lo * coef_hi.get(k, 0)) ** 2 for k in keys)


def resolve_many(points, speed_mm_s=SPEED_MM_S, window=0, u_phase_mdeg=0):
    # points: [(f_hz, p_mdeg), ...]. Targets in [window * R, (window + 1) * R), R the range of the
    # smallest level. u_phase_mdeg: the standard uncertainty of each phase (0: not stated).
    _check("speed_mm_s", speed_mm_s, 1)
    if not isinstance(points, (list, tuple)) or len(points) < 2:
        raise ValueError("points must hold at least two (f_hz, p_mdeg), got %r" % (points,))
    for point in points:
        if not isinstance(point, tuple) or len(point) != 2:
            raise ValueError("points must be (f_hz, p_mdeg) pairs, got %r" % (point,))
    for f, p in points:
        _check("f_hz", f, 1)
        _check("p_mdeg", p, 0, TURN)
    if len(set(f for f, _ in points)) != len(points):
        freqs = [f for f, _ in points]
        raise ValueError("points must have distinct frequencies, got %r" % (freqs,))
    _check("window", window, 0)
    _check("u_phase_mdeg", u_phase_mdeg, 0)
    u = max(u_phase_mdeg, 1)  # at least the 1 mdeg step of the phases
    k = 500 * speed_mm_s
    levels = _levels(points)
    out = Ladder()
    out.status = OK
    f0, psi0, coef0 = levels[0]
    # The coarsest level's integer is the window. Within U of its ends the target may be at the
    # other end (the sign of dPhi, section 4.3).
    edge2 = 9 * u * u * sum(c * c for c in coef0.values())
    if u_phase_mdeg and min(psi0, TURN - psi0) ** 2 < edge2:
        out.status = AMBIGUOUS
    m = window
    # The coarsest level's margin: how far its phase is from the 0/360 wrap (the window's ends).
    margin0 = min(psi0, TURN - psi0) * 1000 // TURN
    out.levels = [Level(f0, m, margin0, k * (m * TURN + psi0) // (f0 * TURN))]
    for f, psi, coef in levels[1:]:
        # x = D_prev * 2 f / c - psi, as the fraction a/b.
        a = (m * TURN + psi0) * f - psi * f0
        b = f0 * TURN
        m = (2 * a + b) // (2 * b)
        e = abs(a - m * b)
        un2 = _norm2(f, coef0, f0, coef) * u * u  # u_x^2 in units of 1/b
        if e * e > 9 * un2 or (b - e) ** 2 <= 4 * un2:
            # No integer within 3 u_x of the estimate, or a second one within U_x = 2 u_x.
            out.status = AMBIGUOUS
        out.levels.append(Level(f, m, (b - 2 * e) * 500 // b, k * (m * TURN + psi) // (f * TURN)))
        f0, psi0, coef0 = f, psi, coef
    out.n = m
    out.distance_um = out.levels[-1].distance_um
    out.coarse_um = out.levels[0].distance_um
    # In the window: window <= D * 2 n lvl_0 / c < window + 1, exactly.
    x = (m * TURN + psi0) * levels[0][0]
    if not window * f0 * TURN <= x < (window + 1) * f0 * TURN:
        out.status = OUT_OF_WINDOW
    return out
