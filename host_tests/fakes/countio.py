"""A fake `countio` (CircuitPython 10, RP2040) for CPython, counting what the fake world's wire
carries, the way CircuitPython's RP2040 port counts it.

ports/raspberrypi/common-hal/countio/Counter.c: the pin must be a PWM channel-B pin; the slice
(both channels) is claimed; the slice runs pwm_get_default_config() (DIV 1, TOP 0xFFFF) in
PWM_DIV_B_RISING (or _FALLING) mode, so its 16-bit counter CTR counts the B pin's edges; the
wrap IRQ adds 65536 to the software count; reading `count` adds CTR to it and zeroes CTR;
setting `count` (and `reset()`) zeroes CTR and sets the software count. The software count is an
mp_int_t, 32 bits on the RP2040 (datasheets.py "cp.countio_bits"): it wraps as C's does there,
so past 2**31 - 1 counts `count` reads negative, and past 2**32 small again.

The slice counts what it samples: the RP2040's PWM counter advances at most once per clk_sys
cycle (RP2040 datasheet, PWM chapter), so the B input is taken at clk_sys, a clock free-running
against the shot (random phase). The edges come from the world's shot, COUNT = CLK AND WINDOW
(`shot.count_pulses`), sampled by `world.sampled_count`: never a count from the distance. A
clock with a high or low half not longer than a clk_sys cycle is a failure (AssertionError), as
it is on the hardware, where edges are lost.
"""

import microcontroller
import world as _world
from datasheets import PART
from world import world


def _mp_int(n):
    # n as the port's mp_int_t holds it: two's complement, cp.countio_bits wide.
    bits = PART["cp.countio_bits"]
    return (n + (1 << (bits - 1))) % (1 << bits) - (1 << (bits - 1))


class Edge:
    RISE = 1
    FALL = 2
    RISE_AND_FALL = 3


class Counter:
    def __init__(self, pin, *, edge=Edge.FALL, pull=None):
        world.call("countio.Counter")
        if pin.number % 2 == 0:
            raise RuntimeError("Pin must be on PWM Channel B")  # CircuitPython's words
        if edge == Edge.RISE_AND_FALL:
            raise NotImplementedError("RISE_AND_FALL not available on this chip")
        if edge != Edge.RISE:
            # The board files count rising edges; falling ones are not modelled here.
            raise NotImplementedError("fake countio: only Edge.RISE is modelled")
        self.slice = (pin.number >> 1) & 7
        held = world.slices.setdefault(self.slice, {})
        if held:
            raise RuntimeError("PWM slice already in use")
        held["A"] = held["B"] = "countio"  # pwmio_claim_slice_ab_channels: the whole slice
        self.pin = pin
        self._count = 0  # the software part: the wrap IRQ's 65536s and what reads added
        self._ctr = 0  # CTR, 16 bits
        self._follow(world.shot)
        self._seen = self._edges(self._shot)  # a shot before the counter existed: not counted

    def _follow(self, shot):
        # Count `shot` from now on, sampled by clk_sys (the CPU clock at its trigger, which the
        # digitalio fake notes), free-running against the shot's trigger.
        self._shot = shot
        f = getattr(shot, "cpu_hz", None) or microcontroller.cpu.hz()
        f *= PART["rp2.pwm_b_samples_per_clk"]
        self._sampler = _world.Clock(f, world.phase_for(f))

    def _edges(self, shot):
        # The edges the slice has seen of `shot` by now: COUNT sampled at clk_sys.
        if shot is None or shot.clock is None:
            return 0
        if world.front != "gated":
            raise AssertionError("fake countio: COUNT is CLK AND WINDOW, world.front must be "
                                 "'gated', not %r" % world.front)  # fmt: skip
        pulses = shot.count_pulses(world.now)
        return _world.sampled_count(pulses, shot.clock, self._sampler)

    def _update(self):
        # Bring CTR and the IRQ's count up to now.
        if self._shot is not world.shot:
            self._advance(self._edges(self._shot) - self._seen)  # the rest of the shot before
            self._follow(world.shot)
            self._seen = 0
        seen = self._edges(self._shot)
        self._advance(seen - self._seen)
        self._seen = seen

    def _advance(self, n):
        wrap = PART["cp.countio_wrap"]
        total = self._ctr + n
        # counter_interrupt_handler: += 65536 a wrap
        self._count = _mp_int(self._count + wrap * (total // wrap))
        self._ctr = total % wrap

    def _check(self):
        if self.pin is None:
            raise ValueError("Object has been deinitialized and can no longer be used. "
                             "Create a new object.")  # fmt: skip

    @property
    def count(self):
        world.call("countio.Counter.count")
        self._check()
        self._update()
        self._count = _mp_int(self._count + self._ctr)  # common_hal_countio_counter_get_count
        self._ctr = 0
        return self._count

    @count.setter
    def count(self, value):
        world.call("countio.Counter.count=")
        self._check()
        self._update()
        self._ctr = 0
        self._count = _mp_int(value)

    def reset(self):
        world.call("countio.Counter.reset")
        self._check()
        self._update()
        self._ctr = 0
        self._count = 0

    def deinit(self):
        world.call("countio.Counter.deinit")
        if self.pin is not None:
            world.slices.pop(self.slice, None)
            self.pin = None
