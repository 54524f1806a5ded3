# Pulsed time of flight with a counter, refined by frequency: the number of steps the bisection
# needs (eq. 32), the base every pulsed stepper shares and the bisection stepper (eqs. 27-33,
# with the errata of docs/errata.md).
# Khan & Buttazzo (2017), Int. J. Embedded Systems 9(2), 157-167. The counter model, the exact
# interval and the result are interval.py's (units and notation there).
#
# This module imports only interval.py, so the two can be copied alone onto a board with a flat
# file system (the micro:bit); keep it small (host_tests/test_mpy_cross.py).

import gc

# On the micro:bit, a collection here, before interval.py is compiled, frees what the compiles so
# far left behind: the 44-line bisection lab failed in that compile (a MemoryError) without it
# and runs with it (host_tests/test_microbit_programs.py). Elsewhere it only costs a moment.
gc.collect()

from .interval import COARSE, INCONSISTENT, OK, SPEED_MM_S, Result, count, positive  # noqa: E402, F401


def steps_needed(f0_hz, sigma_um, speed_mm_s=SPEED_MM_S):
    # eq. (32): ceil(log2 m) with m = ceil(c / (2 f0 sigma)) (eq. 31).
    positive("f0_hz", f0_hz)
    positive("sigma_um", sigma_um)
    positive("speed_mm_s", speed_mm_s)
    m = -(-500 * speed_mm_s // (f0_hz * sigma_um))
    n = 0
    while 1 << n < m:
        n += 1
    return n


class Stepper:
    # Shots in, the exact interval out: feed() intersects each shot's interval with the others
    # and asks _next() (the subclass: a method's choice of the next frequency) what comes next.
    def _start(self, f0_hz, sigma_um, speed_mm_s):
        # The caller has checked f0_hz and speed_mm_s.
        self.freq_hz = f0_hz
        self.sigma_um = sigma_um
        self.speed_mm_s = speed_mm_s
        self.shots = []
        self.status = OK
        self.done = False
        self.result = None
        self.iv = (0, 1, 1, 0)  # [0, infinity)

    def _end(self, status):
        self.status = status
        self.done = True
        self.result = Result(self)

    def feed(self, count, actual_hz=None):  # noqa: F811 - the count of a shot, not the model
        if self.done:
            raise ValueError("feed: stepper is done")
        if not isinstance(count, int) or count < 0:
            raise ValueError("count must be an int >= 0, got %r" % (count,))
        f = self.freq_hz if actual_hz is None else actual_hz
        positive("actual_hz", f)
        self.shots.append((f, count))
        a, b, c, d = self.iv
        if count * b > a * f:
            a, b = count, f
        if (count + 1) * d < c * f:
            c, d = count + 1, f
        if a * d >= c * b:
            self._end(INCONSISTENT)  # the result keeps what the earlier shots agree on
        else:
            self.iv = (a, b, c, d)
            self._next()


class Bisection(Stepper):
    method = "bisection"

    def __init__(self, f0_hz, sigma_um, speed_mm_s=SPEED_MM_S, grid=None):
        self._limit = steps_needed(f0_hz, sigma_um, speed_mm_s) + 16
        self._start(f0_hz, sigma_um, speed_mm_s)
        self.grid = grid
        if grid is not None:
            self.freq_hz = min(grid.near(f0_hz) or [0], key=lambda f: abs(f - f0_hz))
            positive("grid near f0_hz", self.freq_hz)

    def _near(self, f):
        g = self.grid
        if g is None:
            return [g for g in (f - 1, f, f + 1) if g > 0]  # every integer Hz
        # A grid with split() searches its whole set for the interval (grids.py).
        return g.split(self.iv, f) if hasattr(g, "split") else g.near(f)

    def _next(self):
        a, b, c, d = self.iv
        ad, cb, bd = a * d, c * b, b * d  # each product once: big ints on 32-bit ports
        if (cb - ad) * 500 * self.speed_mm_s <= self.sigma_um * bd:
            return self._end(OK)
        # Aim the (N0+1)-th clock edge at the middle t of the interval: f = (N0+1)/t (eqs. 28-29).
        # For N0 = 0, t nears 0 and f grows without bound (errata); the steps stay bounded. A grid
        # with nothing near f, or nothing that splits the interval, ends the run: COARSE.
        m = ad + cb
        best = None
        if len(self.shots) <= self._limit:
            for f in self._near((2 * (self.shots[0][1] + 1) * bd + m // 2) // m):
                # Of the nearby frequencies, take the one whose edges j/f (any j) leave the
                # smallest widest part; widths are scaled by b*d*f, compared across f.
                j = a * f // b + 1
                k = -(-c * f // d) - 1
                if j <= k:
                    w = max(j * bd - ad * f, cb * f - k * bd)
                    if k > j:
                        w = max(w, bd)
                    if best is None or w * best[0] < best[1] * f:
                        best = (f, w)
        if best is None:
            return self._end(COARSE)
        self.freq_hz = best[0]  # feed() checks it
