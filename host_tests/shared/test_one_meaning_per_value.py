# One meaning per value (issue 21): a bool is never an int, on CPython as on MicroPython; a
# number is not the bool or the option it equals; a number too large for a float is a ValueError
# naming the parameter and its range, never an OverflowError.

from expect import raises

from rangefinder import intmath, pulse, sim, vernier
from rangefinder.phase import multifreq
from rangefinder.pulsed import grids, jitter, methods, sweeps
from rangefinder.uncertainty import air, gum

F0, SIGMA = 50_000_000, 30_000


def test_settings_refuse_true_for_sigma_um():
    # CPython took it for 1 um: 23 shots.
    raises(ValueError, "sigma_um", methods.Settings, F0, True)


def test_settings_refuse_true_for_sigma_um_whatever_the_method():
    raises(ValueError, "sigma_um", methods.Settings, F0, True, method="finc", gap_hz=1_000_000)


def test_settings_refuse_false_for_jitter_ps():
    raises(ValueError, "jitter_ps", methods.Settings, F0, SIGMA, jitter_ps=False)


def test_settings_refuse_a_float_zero_for_jitter_ps():
    raises(ValueError, "jitter_ps", methods.Settings, F0, SIGMA, jitter_ps=0.0)


def test_the_bisection_refuses_true_for_sigma_um():
    raises(ValueError, "sigma_um", pulse.Bisection, F0, True)


def test_a_stepper_refuses_true_for_a_count():
    b = pulse.Bisection(F0, SIGMA)
    raises(ValueError, "count", b.feed, True)


def test_a_stepper_refuses_true_for_actual_hz():
    b = pulse.Bisection(F0, SIGMA)
    raises(ValueError, "actual_hz", b.feed, 2, True)


def test_a_sweep_refuses_true_for_gap_hz():
    raises(ValueError, "gap_hz", sweeps.FInc, F0, True)


def test_vernier_refuses_true_for_df_hz():
    # CPython took it for 1 Hz: "ambiguous".
    raises(ValueError, "df_hz", vernier.resolve, 0, 1000, 1_800_000_000, True)


def test_resolve_many_refuses_true_for_a_phase():
    raises(ValueError, "p_mdeg", multifreq.resolve_many, [(100_000_000, True), (110_000_000, 0)])


def test_isqrt_refuses_true():
    raises(ValueError, "n", intmath.isqrt, True)


def test_a_table_refuses_true_for_a_frequency():
    raises(ValueError, "freqs_hz", grids.Table, [True, 60_000_000])


def test_a_continuous_set_refuses_true_for_max_hz():
    raises(ValueError, "max_hz", grids.Continuous, 1, True)


def test_a_jitter_sweep_refuses_true_for_a_count():
    s = jitter.Spread(80_000_000, 300_000, F0)
    raises(ValueError, "count", s.feed, True)


def test_the_simulated_port_refuses_true_for_polls():
    raises(ValueError, "polls", sim.PulsePort, sim.Target(1_000_000), polls=True)


def test_the_simulated_port_refuses_1_for_echo():
    raises(ValueError, "echo", sim.PulsePort, sim.Target(1_000_000), echo=1)


def test_the_simulated_phase_port_refuses_what_is_not_a_target():
    raises(ValueError, "target", sim.PhasePort, None)


def test_the_simulated_port_refuses_a_string_for_a_target():
    # A str has a count() method too.
    raises(ValueError, "target", sim.PulsePort, "x")


def test_the_random_numbers_refuse_true_for_a_seed():
    raises(ValueError, "seed", sim.Rng, True)


def test_a_split_refuses_an_empty_interval():
    raises(ValueError, "iv", grids.nearest_edge, (5, 1, 1, 1), 1, 100, lambda x: [x])


def test_gum_refuses_1_for_correlated():
    raises(ValueError, "correlated", gum.integer_budget, 1.8e9, 2.5e7, 1_000_000,
           u_phase_deg=0.87, correlated=1)  # fmt: skip


def test_gum_refuses_a_float_for_count():
    raises(ValueError, "count", gum.plan_frequencies, 5_000_000, 20_000,
           grids.Continuous(1, 150_000_000), u_phase_deg=2.5, count=3.0)  # fmt: skip


def test_gum_refuses_true_for_k():
    raises(ValueError, "k", gum.Budget, "D", "um", [], True)


def test_gum_refuses_10_to_the_400_naming_the_parameter_and_its_range():
    # CPython raised OverflowError converting it to a float.
    raises(ValueError, "f_hz must be a finite number in (0, 1e+18]", gum.distance_budget,
           10**400, None, 0, u_phase_deg=0.82)  # fmt: skip


def test_gum_refuses_10_to_the_400_for_a_distance():
    raises(ValueError, "distance_um", gum.integer_budget, 1.8e9, 2.5e7, 10**400,
           u_phase_deg=0.87)  # fmt: skip


def test_a_plan_whose_frequency_would_pass_max_quantity_says_so():
    # A range of 1e-12 um needs a step of 1e26 Hz: no plan, and why.
    p = gum.plan_pair(1e-12, 1e-12, u_phase_deg=0.87)
    assert not p.feasible and "MAX_QUANTITY" in p.reason


def test_air_refuses_true_for_a_temperature():
    raises(ValueError, "t_c", air.sound_speed_mm_s, True)


def test_air_refuses_1_for_group():
    raises(ValueError, "group", air.refractivity, 633, group=1)


def test_air_refuses_true_for_n_ppb():
    raises(ValueError, "n_ppb", air.light_speed_mm_s, True)
