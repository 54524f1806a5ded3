"""What the fake peripherals are wired to: one simulated target, and the faults to inject.

The fakes (machine, rp2, ...) answer from here, so a board file under test sees a target exactly
as its real peripherals would.
"""

from rangefinder import sim


class World:
    def __init__(self):
        self.reset()

    def reset(self, distance_um=7_500_000, **target_kw):
        self.target = sim.Target(distance_um, **target_kw)
        self.echo = True  # False: the stop edge never comes
        self.stop_stuck_high = False  # the receiver output stuck high
        self.i2c_devices = {}  # address -> fake device, for busio/machine.I2C
        self.wiring = {}  # "trigger", "stop": pin ids; "clock": a function giving the clock (Hz)
        self.fired = False
        self.counted = 0
        self.slices = {}  # RP2040 PWM slice -> who holds it

    def claim_slice(self, n, who):
        if n in self.slices:
            raise ValueError("All timers for this pin are in use")  # CircuitPython's words
        self.slices[n] = who

    def fire(self):
        # TRIGGER rose: the window opens on the clock edge (a flip-flop clocked by the clock
        # makes the start synchronous) and closes at the echo; the gated counter sees
        # floor(T * f_clock) rising edges (the model). No echo: it counts on, past any counter.
        self.fired = True
        clock_hz = self.wiring["clock"]()
        if clock_hz is None:
            self.counted = 0  # no clock running: nothing to count
        elif self.echo:
            self.counted = (
                self.target.count(int(clock_hz)) if clock_hz == int(clock_hz) else
                self._count_exact(clock_hz)
            )  # fmt: skip
        else:
            self.counted = 1 << 40

    def count_at(self, clock_hz):
        # floor(T * f) for an int or rational clock.
        if clock_hz == int(clock_hz):
            return self.target.count(int(clock_hz))
        return self._count_exact(clock_hz)

    def _count_exact(self, clock_hz):
        # floor(T * f) for a rational f (a fake clock chip may make one).
        from fractions import Fraction

        t = self.target
        num = 2 * t.distance_um * 1_000_000_000 + t.delay_ps * t.speed_mm_s
        return int(Fraction(num) * clock_hz / (1_000_000_000_000 * t.speed_mm_s))

    def stop_level(self):
        if self.stop_stuck_high:
            return 1
        return 1 if self.fired and self.echo else 0


world = World()
