# The exact interval of counter shots, which every pulsed stepper shares (Khan & Buttazzo
# (2017), Int. J. Embedded Systems 9(2), 157-167): the counter model (eqs. 1-3) and the result,
# the distance bounds of the intersection of all shots' intervals.
#
# Integer math. Units: distance in micrometres (_um), frequency in hertz (_hz), wave speed in
# millimetres per second (_mm_s). A time T in seconds is kept as exact fractions: a shot at f
# with count N says N/f <= T < (N+1)/f (eq. 3), and `iv = (a, b, c, d)` holds the intersection
# of all shots, a/b <= T < c/d. The distance of a time T is T * speed_mm_s * 500 um (eq. 2).
#
# This module imports nothing, and pulse.py only this one, so the two can be copied alone onto a
# board with a flat file system (the micro:bit). Two modules rather than one: the micro:bit
# compiles each on import, in RAM about 2.8 times its source, and this split is the one measured
# to run the 44-line bisection lab where the whole did not (host_tests/test_microbit_programs.py).
# Keep both small (host_tests/test_mpy_cross.py).

SPEED_MM_S = 299711535885  # light in standard air: c / 1.00027

OK = "ok"
INCONSISTENT = "inconsistent"  # the shots' intervals do not intersect: noise, motion, wiring
COARSE = "coarse"  # stopped wider than sigma: the frequencies cannot split the interval further


def count(distance_um, freq_hz, speed_mm_s=SPEED_MM_S):
    # N = floor(T * f) with T = 2d/c (eq. 1). Unchecked: the model in the stepper's hot loop on
    # the micro:bit; sim.Target checks what it is given.
    return 2 * distance_um * freq_hz // (1000 * speed_mm_s)


def positive(name, value):
    # Whole numbers > 0 only: the measuring path stays in integers.
    if not isinstance(value, int) or value <= 0:
        raise ValueError("%s must be an int > 0, got %r" % (name, value))


class Result:
    # lo_um <= true distance <= hi_um (rounded outwards); distance_um is the middle (rounded).
    def __init__(self, s):
        if not s.shots:
            raise ValueError("no shots yet")
        k = 500 * s.speed_mm_s
        a, b, c, d = s.iv
        self.method = s.method
        self.status = s.status
        self.shots = s.shots[:]  # (freq_hz, count), the first included: a copy
        self.steps = len(s.shots) - 1  # after the first, as the paper counts them
        self.lo_um = a * k // b
        self.hi_um = -(-c * k // d)
        self.width_um = self.hi_um - self.lo_um
        self.distance_um = (k * (a * d + c * b) + b * d) // (2 * b * d)
        self.u_um = self.width_um * 289 // 1000  # GUM: rectangular, width / sqrt(12)

    def __repr__(self):
        return "<%s %s: %d um in [%d, %d], %d shots>" % (
            self.method,
            self.status,
            self.distance_um,
            self.lo_um,
            self.hi_um,
            len(self.shots),
        )
