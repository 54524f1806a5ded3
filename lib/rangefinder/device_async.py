# The device layer under asyncio: the same measurements, yielding to other tasks while a shot
# is under way. Only on ports with asyncio (MicroPython's asyncio, CPython's).

try:
    import asyncio
except ImportError:
    import uasyncio as asyncio


async def measure(rf, f0_hz=None, sigma_um=None, method="bisection", gap_hz=None, average=1,
                  raise_timeout=False, jitter_ps=None, jitter=None, shots=None):  # fmt: skip
    # As Rangefinder.measure; a cancelled task closes the measurement (the port's clocks go back).
    steps = rf._pulse(f0_hz or rf.f0_hz, sigma_um or (rf.sigma_um if method == "bisection"
                      else None), method, gap_hz, average, jitter_ps, jitter, shots)  # fmt: skip
    try:
        for _ in steps:
            await asyncio.sleep(0)
    finally:
        steps.close()
    return rf._finish(raise_timeout)


async def read_phases(rf, freqs_hz, average=1, raise_timeout=False):
    steps = rf._phases(freqs_hz, average)
    try:
        for _ in steps:
            await asyncio.sleep(0)
    finally:
        steps.close()
    return rf._finish_phases(raise_timeout)
