"""The RP2040's system PLL for the fakes: the clocks pico-sdk's set_sys_clock_khz accepts (used by
MicroPython's machine.freq() and CircuitPython's microcontroller.cpu.frequency)."""

import functools

XTAL_HZ = 12_000_000


@functools.cache
def sys_clocks_khz():
    # check_sys_clock_khz: 12 MHz * FBDIV / (PD1 * PD2), FBDIV 16..320, VCO 750..1600 MHz, PD1
    # and PD2 in 1..7; a clock it accepts is exact in kHz.
    ok = set()
    for fbdiv in range(16, 321):
        vco = XTAL_HZ * fbdiv
        if not 750_000_000 <= vco <= 1_600_000_000:
            continue
        for pd1 in range(1, 8):
            for pd2 in range(1, 8):
                if vco % (pd1 * pd2 * 1000) == 0:
                    ok.add(vco // (pd1 * pd2 * 1000))
    return frozenset(ok)


def sys_clock_khz_ok(khz):
    return khz in sys_clocks_khz()
