# Nothing runs away (issue 21): every input that sizes work has a stated maximum, refused at once
# beyond it with a ValueError naming it, and every loop is bounded by such a number. Budgets are
# counts (shots, calls, steps), never the clock.

from expect import raises

from rangefinder import device, pulse, sim
from rangefinder.phase import multifreq
from rangefinder.pulsed import grids, jitter, methods, sweeps
from rangefinder.uncertainty import gum

F0, SIGMA = 50_000_000, 30_000


def test_a_jittered_bisection_refuses_more_shots_than_max_shots():
    jitter.Bisection(F0, SIGMA, jitter_ps=300, shots=jitter.MAX_SHOTS)
    raises(ValueError, "shots", jitter.Bisection, F0, SIGMA, jitter_ps=300,
           shots=jitter.MAX_SHOTS + 1)  # fmt: skip


def test_settings_refuse_10_to_the_30_shots_when_built():
    raises(ValueError, "shots", methods.Settings, F0, SIGMA, jitter_ps=300, shots=10**30)


def test_the_rangefinder_refuses_10_to_the_30_shots_before_a_shot():
    port = sim.PulsePort(sim.Target(7_500_000, jitter_ps=300))
    rf = device.Rangefinder(port)
    raises(ValueError, "shots", rf.measure, F0, SIGMA, jitter_ps=300, shots=10**30)
    assert port.target.shots == 0


def test_a_jitter_sweep_refuses_more_edges_than_max_edges():
    raises(ValueError, "edges", jitter.Spread, 80_000_000, 300_000, F0,
           edges=jitter.MAX_EDGES + 1)  # fmt: skip


def test_a_jitter_sweep_refuses_more_shots_per_edge_than_max_per_edge():
    raises(ValueError, "per_edge", jitter.Spread, 80_000_000, 300_000, F0,
           per_edge=jitter.MAX_PER_EDGE + 1)  # fmt: skip


def test_a_sweep_takes_at_most_max_steps_whatever_f0_over_gap_is():
    # eq. (17) would allow f0 / G = 10**8 steps here.
    assert sweeps.FInc(100_000_000, 1).max_steps == sweeps.MAX_STEPS
    assert sweeps.FDec(100_000_000, 1).max_steps == sweeps.MAX_STEPS


def test_a_sweep_refuses_more_steps_than_max_steps():
    raises(ValueError, "max_steps", sweeps.FInc, F0, 1000, max_steps=sweeps.MAX_STEPS + 1)


def test_a_split_looks_at_most_at_max_counts_counts():
    # A target 10 km away on a set up to 200 MHz: about 13 000 counts could have an edge inside.
    calls = []

    def neighbours(x):
        calls.append(x)
        return [x, x + 1]

    t = 2 * 10_000_000_000 * F0 // (1000 * pulse.SPEED_MM_S)  # the count at F0
    f, looked = grids.nearest_edge((t, F0, t + 1, F0), 1, 200_000_000, neighbours)
    assert looked == len(calls) == grids.MAX_COUNTS
    assert f is not None


def test_a_split_with_more_counts_looks_at_the_highest_frequencies():
    # The highest MAX_COUNTS counts: their edges lie at frequencies near the set's top.
    seen = []

    def neighbours(x):
        seen.append(x)  # the frequency putting count j's edge at the middle
        return [x]

    t = 2 * 10_000_000_000 * F0 // (1000 * pulse.SPEED_MM_S)
    grids.nearest_edge((t, F0, t + 1, F0), 1, 200_000_000, neighbours)
    assert min(seen) > 150_000_000


def test_a_divided_set_refuses_more_than_max_pairs():
    sources = list(range(1_000_000, 1_001_001))  # 1001 sources, by 1000 dividers
    raises(ValueError, "sources_hz and dividers", grids.Divided, sources, list(range(1, 1001)))


def test_the_rp2040_set_refuses_more_than_1024_state_machine_dividers():
    raises(ValueError, "sm_dividers", grids.rp2040_pll, sm_dividers=1025)


def test_gross_error_rate_refuses_a_window_longer_than_max_candidates():
    # 1.5 Hz apart from nothing: 1.27e9 candidates, each a step of the union bound.
    raises(ValueError, "freqs_hz", gum.gross_error_rate, [1.8e9, 1.5, 1.9e9], u_phase_deg=1.0)


def test_gross_error_rate_refuses_more_window_candidates_than_max_candidates():
    raises(ValueError, "window_candidates", gum.gross_error_rate, [1e8, 1.1e8], u_phase_deg=1.0,
           window_candidates=gum.MAX_CANDIDATES + 1)  # fmt: skip


def test_gross_error_rate_refuses_more_frequencies_than_max_frequencies():
    freqs = [100_000_000 + 1_000_000 * i for i in range(gum.MAX_FREQUENCIES + 1)]
    raises(ValueError, "freqs_hz", gum.gross_error_rate, freqs, u_phase_deg=1.0)


def test_gum_limits_are_multifreqs():
    assert gum.MAX_CANDIDATES == multifreq.MAX_CANDIDATES
    assert gum.MAX_FREQUENCIES == multifreq.MAX_FREQUENCIES


def test_resolve_many_refuses_more_frequencies_than_max_frequencies():
    points = [(100_000_000 + 1_000_000 * i, 0) for i in range(multifreq.MAX_FREQUENCIES + 1)]
    raises(ValueError, "points", multifreq.resolve_many, points)


def test_plan_frequencies_refuses_a_range_longer_than_its_window_naming_range_um():
    grid = grids.Continuous(1, 150_000_000)
    raises(ValueError, "range_um", gum.plan_frequencies, 10**12, 10_000, grid, u_phase_deg=1.0)


def test_plan_frequencies_passes_over_a_frequency_too_close_to_another():
    # For 5 m below 150 MHz the step is 29.4 MHz: 120.6 MHz. The set's only other frequency is
    # 1 kHz from it, a window of 150 000 candidates: not rated, not taken.
    rated = []
    union = gum._union

    def counting(freqs, sigma, span, stop):
        rated.append(span)
        return union(freqs, sigma, span, stop)

    grid = grids.Table([120_599_000, 120_600_000, 150_000_000])
    gum._union = counting
    try:
        p = gum.plan_frequencies(5_000_000, 10_000, grid, u_phase_deg=1.0, count=3)
    finally:
        gum._union = union
    assert p.freqs_hz == [120_600_000, 150_000_000]
    assert rated and max(rated) <= gum.MAX_PLAN_WINDOW
