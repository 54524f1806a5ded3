# Pyboard v1.1 (MicroPython): pulsed time of flight timed by TIM2, a 32-bit timer at 84 MHz. An
# output-compare channel raises TRIGGER at a chosen count, so the start is synchronous with the
# counting clock; an input-capture channel latches the count at the echo.
#
# WIRING
# pyboard  signal           to
# X3       TRIGGER (out)    TIM2 CH3 output compare: the emitter's driver input
# X2       STOP    (in)     TIM2 CH2 input capture: the receiver's comparator output
# GND      GND              both boards
#
# The counting clock is TIM2's tick, f = sysclk / (2 (PSC + 1)): pyb.freq(sysclk) makes PCLK1 =
# sysclk / 4 and the timer runs at twice that. The prescaler alone gives only 84 MHz / k, whose
# clock edges all fall on 84 MHz's (1.78 m apart), so the board also changes sysclk among the
# supported settings from 48 MHz (below 36 MHz USB stops working; changing it while USB is in use
# may upset USB, so measure from a script, or make(sysclks_hz=(168_000_000,))). That set holds 80
# clocks of 1..84 MHz, and the bisection searches all of it at every step; sysclk goes back as
# it was after every measurement. Averaging and calibration work as on every board.
#
# >>> import rf_pyboard
# >>> rf = rf_pyboard.make()
# >>> rf.measure(84_000_000, 500_000)

import pyb
import stm

from rangefinder import device, grids

_MASK = 0x3FFFFFFF  # TIM2's period: the count wraps here
_LEAD = 20_000  # counts between arming and the trigger edge (240 us): time to set it up


SYSCLKS_HZ = tuple(m * 1_000_000 for m in (48, 54, 56, 60, 64, 72, 84, 96, 108, 120, 144, 168))


def timer_grid(sysclks_hz=SYSCLKS_HZ, min_hz=1_000_000):
    # TIM2's ticks sysclk / (2 (PSC + 1)), whole Hz; setting(f) gives (sysclk, 2 (PSC + 1)).
    top = max(sysclks_hz) // (2 * min_hz)
    return grids.Divided(sysclks_hz, [2 * (p + 1) for p in range(top)], min_hz=min_hz)


class TimerPort:
    def __init__(self, trigger_pin="X3", stop_pin="X2", grid=None):
        self.tim = pyb.Timer(2, prescaler=0, period=_MASK)
        self.trigger_pin = pyb.Pin(trigger_pin)
        self.stop = self.tim.channel(2, pyb.Timer.IC, pin=pyb.Pin(stop_pin),
                                     polarity=pyb.Timer.RISING, callback=self._echo)  # fmt: skip
        self.grid = grid or timer_grid()  # a grids.Divided: it says how to make each clock
        self.max_count = _MASK
        self.home_hz = pyb.freq()[0]  # sysclk, put back after each measurement (idle)
        self._start = None
        self._stop = None

    def _echo(self, tim):
        self._stop = self.stop.capture()

    def set_clock(self, freq_hz):
        sysclk, div = self.grid.setting(grids.nearest(self.grid, freq_hz, "TIM2"))
        if pyb.freq()[0] != sysclk:
            pyb.freq(sysclk)
        psc = div // 2 - 1
        if self.tim.prescaler() != psc:
            self.tim.prescaler(psc)
            # PSC is preloaded: it counts at the new rate only from an update event, so make one
            # (TIM2 EGR.UG; RM0090 18.4.6).
            stm.mem32[stm.TIM2 + stm.TIM_EGR] = 1
        return self.tim.source_freq() // (psc + 1)  # what the timer really counts at

    def idle(self):
        # The measurement is over: sysclk as it was (UARTs, timers and USB follow it).
        if pyb.freq()[0] != self.home_hz:
            pyb.freq(self.home_hz)

    def fire(self):
        self._stop = None
        # TRIGGER low now (forced: OC_INACTIVE would only act at a compare match), then high at
        # the compare count, in step with the timer.
        self.tim.channel(3, pyb.Timer.OC_FORCED_INACTIVE, pin=self.trigger_pin)
        self._start = (self.tim.counter() + _LEAD) & _MASK
        self.tim.channel(3, pyb.Timer.OC_ACTIVE, pin=self.trigger_pin, compare=self._start,
                         polarity=pyb.Timer.HIGH)  # fmt: skip

    def poll(self):
        if self._stop is None or self._start is None:
            return None
        self.tim.channel(3, pyb.Timer.OC_FORCED_INACTIVE, pin=self.trigger_pin)
        return (self._stop - self._start) & _MASK


def make(calibration_file="rf_cal.json", sysclks_hz=SYSCLKS_HZ, trigger_pin="X3", stop_pin="X2"):
    port = TimerPort(trigger_pin, stop_pin, grid=timer_grid(sysclks_hz))
    return device.Rangefinder(port, calibration_file=calibration_file)
