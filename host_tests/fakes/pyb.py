"""A fake `pyb` (MicroPython 1.29, pyboard v1.1) for CPython: Pin by name and Timer with output
compare and input capture channels. When an OC_ACTIVE channel's compare is set, its pin rises at
that count (the world's TRIGGER); an IC channel on the same timer then captures the counter at
the echo, floor(T * source_freq) counts later. Signatures follow micropython-stm32-pybv11-stubs."""

from fractions import Fraction

from world import world

_NAMES = {"X%d" % i for i in range(1, 23)} | {"Y%d" % i for i in range(1, 13)}

# pyb.freq(): the supported sysclk (MHz, docs/library/pyb.rst); with sysclk alone, MicroPython
# asks for hclk = sysclk, pclk1 = sysclk / 4 and pclk2 = sysclk / 2 (ports/stm32/modmachine.c).
SYSCLKS_MHZ = (8, 16, 24, 30, 32, 36, 40, 42, 48, 54, 56, 60, 64, 72, 84, 96, 108, 120, 144, 168)
_clocks = {"sysclk": 168_000_000}


def freq(sysclk=None, hclk=None, pclk1=None, pclk2=None, /):
    if sysclk is None:
        s = _clocks["sysclk"]
        return (s, s, s // 4, s // 2)
    if hclk is not None:
        raise NotImplementedError("fake: only pyb.freq(sysclk)")
    below = [m for m in SYSCLKS_MHZ if m * 1_000_000 <= sysclk]
    if not below:
        raise ValueError("fake: sysclk below 8 MHz")
    _clocks["sysclk"] = below[-1] * 1_000_000  # the largest supported, not above the request
    return None


_TIMERS = {}  # id -> the Timer object, for the fake stm registers


class Pin:
    IN = 0
    OUT_PP = 1
    AF_PP = 2

    def __init__(self, id, /, mode=IN, pull=None, *, value=None, alt=-1):
        if id not in _NAMES:
            raise ValueError("Pin(%r) doesn't exist" % (id,))
        self.id = id

    def name(self):
        return self.id


class Timer:
    UP = 0
    IC = 8
    OC_ACTIVE = 3
    OC_INACTIVE = 4
    OC_TOGGLE = 5
    OC_FORCED_ACTIVE = 6
    OC_FORCED_INACTIVE = 7
    RISING = 0
    FALLING = 2
    BOTH = 10
    HIGH = 0
    LOW = 2

    def __init__(self, id, /, *, freq=None, prescaler=None, period=None, mode=UP, div=1,
                 callback=None, deadtime=0):  # fmt: skip
        if not 1 <= id <= 14:
            raise ValueError("Timer(%d) doesn't exist" % id)
        _TIMERS[id] = self
        if period is not None and id not in (2, 5) and period > 0xFFFF:
            raise ValueError("period must be between 0 and 65535")
        self.id = id
        self.prescaler_ = prescaler or 0
        self.period_ = period if period is not None else 0xFFFF
        self._channels = {}
        self._count = 12345

    def source_freq(self):
        # timer_get_source_freq: PCLK, doubled when its APB prescaler is not 1 (it is 4 for PCLK1
        # and 2 for PCLK2 here).
        _, _, pclk1, pclk2 = freq()
        return 2 * (pclk2 if self.id in (1, 8, 9, 10, 11) else pclk1)

    def prescaler(self, value=None, /):
        if value is None:
            return self.prescaler_
        if not 0 <= value <= 0xFFFF:
            raise ValueError("prescaler must be 0..65535")
        self.pending_prescaler = value  # preloaded: the counter takes it at the next update
        return None

    def _update(self):
        # An update event (EGR.UG, or the counter wrapping): the preloaded PSC takes effect.
        self.prescaler_ = getattr(self, "pending_prescaler", self.prescaler_)
        self._count = 0

    def _tick_hz(self):
        return Fraction(self.source_freq(), self.prescaler_ + 1)

    def counter(self, value=None, /):
        if value is not None:
            self._count = value
            return None
        self._count = (self._count + 977) % (self.period_ + 1)  # time passes between reads
        return self._count

    def period(self, value=None, /):
        return self.period_ if value is None else None

    def channel(self, channel, /, mode=None, *, callback=None, pin=None, pulse_width=None,
                pulse_width_percent=None, compare=None, polarity=None):  # fmt: skip
        if not 1 <= channel <= 4:
            raise ValueError("invalid channel")
        old = self._channels.get(channel)
        ch = TimerChannel(self, mode, callback)
        # The output pin keeps its level across set-ups, until forced or matched.
        ch.level = old.level if old else 0
        if mode == Timer.OC_FORCED_INACTIVE:
            ch.level = 0
        elif mode == Timer.OC_FORCED_ACTIVE:
            ch.level = 1
        self._channels[channel] = ch
        if compare is not None:
            ch.compare(compare)
        return ch

    def _fired(self, at):
        # TRIGGER rose at count `at`: the IC channels capture at the echo.
        world.wiring["clock"] = self._tick_hz  # the timer counts its own ticks
        world.fire()
        for ch in self._channels.values():
            if ch.mode == Timer.IC and world.echo:
                ch._capture = (at + world.counted) % (self.period_ + 1)
                if ch.callback:
                    ch.callback(self)


class TimerChannel:
    def __init__(self, timer, mode, callback):
        self.timer = timer
        self.mode = mode
        self.callback = callback
        self._capture = 0
        self._compare = 0

    def capture(self, value=None, /):
        return self._capture if value is None else None

    def compare(self, value=None, /):
        if value is None:
            return self._compare
        self._compare = value
        if self.mode == Timer.OC_ACTIVE and not self.level:
            self.level = 1  # the output rises at the match: a trigger edge
            self.timer._fired(value)
        return None

    def callback(self, fun, /):
        self.callback = fun
