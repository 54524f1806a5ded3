# Pulsed time of flight under stop-time jitter: the bisection of pulse.py with every shot's
# interval widened by the jitter, so the bounds stay true, then dithered estimation, finer than
# the jitter itself. The papers assume noiseless counts; this is the package's (docs/errata.md).
#
# Model: a shot at f counts N = floor((T + e) f), with e the stop-time jitter: uniform in
# [-J, J] (jitter="uniform") or normal with standard deviation J ("gauss"). The shot then says
# N/f - W <= T < (N+1)/f + W, with W = J (uniform: always true) or W = GAUSS_K J (gauss: each
# shot's bound misses with probability 3.2e-5, so the bounds of a run of 200 shots hold at least
# 99.4 % of the time).
#
# Dither: once the interval is a few J wide, a clock edge E = j/f is put at the estimate t and
# the count reaches j (y = 1) with probability F((T - E)/J), F the jitter's distribution. The
# Robbins-Monro step t += g (y - F((t - E)/J)) / k, k = 1, 2, ..., with g = J / F'(0) (2J uniform,
# sqrt(2 pi) J gauss) moves the edge with the estimate and converges to T with variance J**2/K
# (uniform) and (pi/2) J**2/K (gauss) after K such shots: the Cramer-Rao limit of shots at the
# middle, 1.00 J/sqrt(K) and 1.25 J/sqrt(K).
#
# Integer math: times in femtoseconds (_fs); F and its density from a table in steps of J/8.

from . import pulse
from .pulse import COARSE, INCONSISTENT, OK, SPEED_MM_S, positive

UNIFORM = "uniform"
GAUSS = "gauss"
GAUSS_K = 4  # gauss: bounds widened by 4 standard deviations
_FS = 1_000_000_000_000_000  # femtoseconds per second
_ONE = 65536  # probabilities and densities are scaled by 2**16
# The normal distribution Phi(i/8) and density phi(i/8), i = 0..32 (0 to 4 sigma), times 2**16.
_CDF = (32768, 36028, 39237, 42347, 45316, 48104, 50684, 53033, 55138, 56997, 58612, 59994,
        61158, 62123, 62911, 63544, 64045, 64435, 64735, 64961, 65129, 65252, 65341, 65404,
        65448, 65478, 65498, 65512, 65521, 65527, 65530, 65533, 65534)  # fmt: skip
_PDF = (26145, 25942, 25341, 24370, 23073, 21506, 19735, 17829, 15858, 13886, 11970, 10159,
        8488, 6982, 5654, 4508, 3538, 2734, 2080, 1558, 1149, 834, 596, 419, 290, 198, 133, 88,
        57, 37, 23, 14, 9)  # fmt: skip
_SQRT_2PI = 164274  # sqrt(2 pi) * 2**16


def _table(table, x, s, end):
    # table at |x| / s, linearly between its steps of 1/8; `end` beyond 4.
    u = 8 * abs(x)
    i = u // s
    if i >= 32:
        return end
    return table[i] + (table[i + 1] - table[i]) * (u - i * s) // s


def cdf(x_fs, j_fs, kind):
    # F(x / J) * 2**16: the probability that the jitter is below x.
    if kind == UNIFORM:
        return min(max((x_fs + j_fs) * (_ONE // 2) // j_fs, 0), _ONE)
    v = _table(_CDF, x_fs, j_fs, _ONE)
    return v if x_fs >= 0 else _ONE - v


def density(x_fs, j_fs, kind):
    # J * F'(x / J) * 2**16: the jitter's density at x, in units of 1/J.
    if kind == UNIFORM:
        return _ONE // 2 if -j_fs < x_fs < j_fs else 0
    return _table(_PDF, x_fs, j_fs, 0)


def isqrt(n):
    # The integer square root, by Newton's method: a bounded loop.
    x = n
    y = (x + 1) // 2
    while y < x:
        x, y = y, (y + n // y) // 2
    return x


class Result(pulse.Result):
    # pulse.Result with the distance from the dither's estimate where there is one, and u_um,
    # its standard uncertainty (GUM): from the dither where it ran, else the bounds' (a
    # rectangular distribution, width / sqrt(12)).
    def __init__(self, s):
        pulse.Result.__init__(self, s)
        self.jitter_ps = s.jitter_ps
        self.jitter = s.jitter
        self.dithered = len(s.edges_fs)
        k = s.speed_mm_s
        if s.estimate_fs is not None:
            d = (s.estimate_fs * k + 1_000_000_000_000) // 2_000_000_000_000  # rounded
            self.distance_um = min(max(d, self.lo_um), self.hi_um)
        u_fs = s.u_fs()
        if u_fs is not None:
            self.u_um = min(self.u_um, -(-u_fs * k // 2_000_000_000_000))


class Bisection(pulse.Bisection):
    # The bisection with the jitter stated: jitter_ps = J, jitter "uniform" or "gauss", shots = the
    # most shots to take in all (None: no limit but the bisection's own, and no dither). With
    # jitter_ps = 0 it is pulse.Bisection, shot for shot.
    method = "bisection"

    def __init__(self, f0_hz, sigma_um, speed_mm_s=SPEED_MM_S, grid=None, jitter_ps=0,
                 jitter=UNIFORM, shots=None):  # fmt: skip
        if jitter not in (UNIFORM, GAUSS):
            raise ValueError("jitter must be 'uniform' or 'gauss', got %r" % (jitter,))
        if not isinstance(jitter_ps, int) or jitter_ps < 0:
            raise ValueError("jitter_ps must be an int >= 0, got %r" % (jitter_ps,))
        if shots is not None:
            positive("shots", shots)
        self.jitter_ps = jitter_ps
        self.jitter = jitter
        self.max_shots = shots
        self.j_fs = 1000 * jitter_ps
        self.widen_fs = self.j_fs * (GAUSS_K if jitter == GAUSS else 1)
        self.estimate_fs = None  # the dither's estimate of T
        self.edges_fs = []  # the edge of every dithered shot
        self._edge = None  # (j, f) of the dithered shot under way
        pulse.Bisection.__init__(self, f0_hz, sigma_um, speed_mm_s, grid)

    def feed(self, count, actual_hz=None):
        if not self.widen_fs:
            return pulse.Bisection.feed(self, count, actual_hz)
        if self.done:
            raise ValueError("feed: stepper is done")
        if not isinstance(count, int) or count < 0:
            raise ValueError("count must be an int >= 0, got %r" % (count,))
        f = self.freq_hz if actual_hz is None else actual_hz
        positive("actual_hz", f)
        self.shots.append((f, count))
        # [N/f - W, (N+1)/f + W), over f * 1e15, intersected with what is known (eq. 3, widened).
        w, q = self.widen_fs * f, f * _FS
        a, b, c, d = self.iv
        lo, hi = max(0, count * _FS - w), (count + 1) * _FS + w
        if lo * b > a * q:
            a, b = lo, q
        if hi * d < c * q:
            c, d = hi, q
        if a * d >= c * b:
            return self._end(INCONSISTENT)  # contradict each other beyond the jitter
        self.iv = (a, b, c, d)
        if self._edge is not None:
            self._step(count >= self._edge[0], self._edge[0] * _FS // f)
        self._next()

    def _step(self, reached, edge_fs):
        # One Robbins-Monro step of the estimate, kept within the bounds.
        self.edges_fs.append(edge_fs)
        k = len(self.edges_fs)
        t = self.estimate_fs
        miss = (_ONE if reached else 0) - cdf(t - edge_fs, self.j_fs, self.jitter)
        gain = 2 * _ONE * self.j_fs if self.jitter == UNIFORM else _SQRT_2PI * self.j_fs
        t += gain * miss // (_ONE * _ONE * k)
        lo, hi = self._bounds_fs()
        self.estimate_fs = min(max(t, lo), hi)

    def _bounds_fs(self):
        a, b, c, d = self.iv
        return a * _FS // b, c * _FS // d

    def _next(self):
        if self.max_shots is not None and len(self.shots) >= self.max_shots:
            return self._end(OK)  # the budget is spent: _end decides the status
        if self.estimate_fs is not None:
            return self._aim()
        lo, hi = self._bounds_fs()
        if self.widen_fs and self.max_shots and hi - lo <= 2 * (self.widen_fs + self.j_fs):
            return self._dither()  # near the jitter's size: the bisection's splits tell little
        pulse.Bisection._next(self)

    def _end(self, status):
        # The bisection is over; with jitter and shots left, the dither begins.
        left = self.max_shots is not None and len(self.shots) < self.max_shots
        if status != INCONSISTENT and self.widen_fs and left and self.estimate_fs is None:
            return self._dither()
        if status != INCONSISTENT and (self.widen_fs or self.max_shots is not None):
            status = OK if self._fine() else COARSE
        pulse.Bisection._end(self, status)
        self.result = Result(self)

    def _fine(self):
        a, b, c, d = self.iv
        if (c * b - a * d) * 500 * self.speed_mm_s <= self.sigma_um * b * d:
            return True
        u_fs = self.u_fs()
        return u_fs is not None and u_fs * self.speed_mm_s <= self.sigma_um * 1_000_000_000_000

    def _dither(self):
        lo, hi = self._bounds_fs()
        self.estimate_fs = (lo + hi) // 2
        self._aim()

    def _aim(self):
        # The clock edge nearest the estimate, of what the grid offers.
        t = self.estimate_fs
        f0 = self.shots[0][0]
        aim = max(1, (max(1, (t * f0 + _FS // 2) // _FS) * _FS + t // 2) // max(t, 1))
        if self.grid is None:
            offered = [g for g in (aim - 1, aim, aim + 1) if g > 0]
        elif hasattr(self.grid, "split"):
            h = max(self.widen_fs + self.j_fs, 1)
            offered = self.grid.split((max(0, t - h), _FS, t + h, _FS), aim)
        else:
            offered = self.grid.near(aim)
        best = None
        for f in offered:
            j = max(1, (t * f + _FS // 2) // _FS)
            err = abs(j * _FS // f - t)
            if best is None or err < best[0]:
                best = (err, j, f)
        if best is None:
            return self._end(COARSE)
        self._edge = best[1:]
        self.freq_hz = best[2]

    def u_fs(self):
        # The dither's standard uncertainty of T: 1 / sqrt(sum of the information its shots
        # carry at the estimate), 4 F'(x)**2 / J**2 each, as a Robbins-Monro estimator gets it.
        if self.estimate_fs is None:
            return None
        s = 0
        for e in self.edges_fs:
            s += density(self.estimate_fs - e, self.j_fs, self.jitter) ** 2
        if not s:
            return None
        return -(-(_ONE // 2) * self.j_fs // isqrt(s))
