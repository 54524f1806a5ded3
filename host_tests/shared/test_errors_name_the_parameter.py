# Errors name the parameter as the caller wrote it (issue 21), with its range: a function that
# passes a value on to another checker names it by its own parameter's name, not the callee's
# (single_shot's freq_hz is Single's f0_hz), on CPython as on MicroPython. Each test matches the
# name with the words after it ("freq_hz must be ..."), so the callee's name does not pass.

from expect import raises

from rangefinder import pulse, sim
from rangefinder.device import calibration, calstore
from rangefinder.phase import calibration as phasecal
from rangefinder.pulsed import grids, jitter, methods, sweeps
from rangefinder.uncertainty import air

IV = (1, 10_000_000, 2, 10_000_000)  # 0.1 us <= T < 0.2 us


def test_single_shot_names_its_freq_hz():
    raises(ValueError, "freq_hz must be an int in [1, 2**60)", sweeps.single_shot, 3, 0)


def test_rp2040_pll_names_its_sys_min_hz():
    raises(ValueError, "sys_min_hz must be an int >= 1", grids.rp2040_pll, sys_min_hz=0)


def test_rp2040_pll_names_its_sys_max_hz():
    raises(ValueError, "sys_max_hz must be an int >= 48000000", grids.rp2040_pll,
           sys_min_hz=48_000_000, sys_max_hz=1)  # fmt: skip


def test_a_divided_grid_names_the_freq_hz_it_cannot_make():
    g = grids.Divided([100_000_000], [1, 2])
    raises(ValueError, "freq_hz=30000000 is not a clock of this grid", g.setting, 30_000_000)


def test_a_divided_grid_names_a_freq_hz_that_is_no_frequency():
    g = grids.Divided([100_000_000], [1, 2])
    raises(ValueError, "freq_hz must be an int >= 1", g.setting, None)  # was "unsupported"


def test_a_table_names_freqs_hz_that_are_no_list():
    raises(ValueError, "freqs_hz must be a list, tuple, range or set", grids.Table, None)


def test_a_divided_grid_names_sources_hz_that_are_no_list():
    raises(ValueError, "sources_hz must be a list, tuple, range or set", grids.Divided, 5, [1])


def test_a_divided_grid_names_empty_sources_hz():
    # Not "no clock in [min_hz, max_hz]": there were no sources to divide.
    raises(
        ValueError,
        "sources_hz must be a list, tuple, range or set of 1 to",
        grids.Divided,
        [],
        [1],
    )


def test_a_divided_grid_names_dividers_that_are_no_list():
    raises(
        ValueError,
        "dividers must be a list, tuple, range or set",
        grids.Divided,
        [100_000_000],
        None,
    )


def test_nearest_edge_names_neighbours_that_are_no_function():
    raises(ValueError, "neighbours must be a function", grids.nearest_edge, IV, 1, 10**8, None)


def test_measure_names_a_count_at_that_is_no_function():
    raises(ValueError, "count_at must be a function", methods.measure, 5, 50_000_000, 10_000)


def test_measure_still_takes_a_target_s_count():
    r = methods.measure(sim.Target(3_000_000).count, 50_000_000, 10_000)
    assert r.status == pulse.OK


def test_the_jitter_law_is_named_kind_where_the_caller_wrote_kind():
    raises(ValueError, "kind must be one of 'uniform', 'gauss'", jitter.cdf, 0, 100, "box")
    raises(ValueError, "kind must be one of 'uniform', 'gauss'", jitter.density, 0, 100, None)


def test_calstore_names_its_path():
    raises(ValueError, "path must be a file name (a str)", calstore.check_path, 5)
    raises(ValueError, "path must be a file name (a str)", calstore.load, None)
    raises(ValueError, "path must be a file name (a str)", calstore.save, "",
           calibration.Calibration())  # fmt: skip


def test_a_calibration_record_names_its_data():
    raises(ValueError, "data must be a calibration record", calibration.from_record, "x")


def test_correct_names_offsets_mdeg_that_are_no_dict():
    points = [(1_800_000_000, 297_403)]
    raises(ValueError, "offsets_mdeg must be a dict", phasecal.correct, points, None)
    raises(ValueError, "offsets_mdeg must be a dict", phasecal.correct, points, "x")


def test_air_names_each_input_that_is_no_number():
    # Once "unsupported operand" (None) or "'<=' not supported" (a list).
    raises(ValueError, "wavelength_nm must be a finite number in [300, 1700]", air.refractivity,
           None)  # fmt: skip
    raises(ValueError, "t_c must be a finite number in [-40, 100]", air.refractivity, 633.0,
           [1])  # fmt: skip
    raises(ValueError, "p_pa must be a finite number in [10000, 140000]",
           air.refractive_index_ppb, 633.0, p_pa=None)  # fmt: skip
    raises(ValueError, "rh_percent must be a finite number in [0, 100]", air.sound_speed_mm_s,
           rh_percent=[1])  # fmt: skip
    raises(ValueError, "co2_ppm must be a finite number in [0, 10000]", air.sound_speed_mm_s,
           co2_ppm=None)  # fmt: skip


def test_air_keeps_cramer_s_ranges_for_the_speed_of_sound():
    raises(ValueError, "t_c must be a finite number in [-40, 60]", air.sound_speed_mm_s, 61.0)
    raises(ValueError, "p_pa must be a finite number in [75000, 102000]", air.sound_speed_mm_s,
           20.0, 50.0, 50_000.0)  # fmt: skip


def test_a_grid_takes_a_range_or_a_set_of_clocks_but_not_a_huge_one():
    assert grids.Divided([120_000_000], range(1, 5)).freqs_hz == [
        30_000_000,
        40_000_000,
        60_000_000,
        120_000_000,
    ]
    assert grids.Table({50_000_000, 40_000_000}).freqs_hz == [40_000_000, 50_000_000]
    raises(
        ValueError,
        "dividers must be a list, tuple, range or set of 1 to",
        grids.Divided,
        [120_000_000],
        range(1, 10**9),
    )
