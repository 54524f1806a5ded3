"""Every module of lib/ and boards/ compiles with mpy-cross; the micro:bit core stays small."""

import ast
import glob
import importlib
import os
import subprocess
import sys

from support.paths import ROOT

sys.path.insert(0, os.path.join(ROOT, "tools"))
import microbit  # noqa: E402

MODULES = sorted(
    glob.glob(os.path.join(ROOT, "lib", "**", "*.py"), recursive=True)
    + glob.glob(os.path.join(ROOT, "boards", "**", "*.py"), recursive=True)
)
MPY_CROSS = os.path.join(os.path.dirname(sys.executable), "mpy-cross")


def test_every_module_compiles(tmp_path):
    assert MODULES
    for path in MODULES:
        out = tmp_path / (os.path.basename(path) + ".mpy")
        p = subprocess.run([MPY_CROSS, "-o", str(out), path], capture_output=True, text=True)
        assert p.returncode == 0, path + ": " + p.stderr
        assert out.stat().st_size > 0


# The micro:bit compiles what it imports, needing about 2.8 times the stripped source while it
# does: the design aims at ~2.5 KB per core module. The budgets are the sizes the modules had when
# written (pulse.py 2885 B, over the aim; vernier.py 1958 B, small enough to compile in what
# pulse.py leaves); runtimes/test_microbit.py measures the heap on the emulated board. At
# 2904 B pulse.py no longer ran the board's bisections (a MemoryError): it is 2875 B now.
# vernier.py grew to 2057 B with the checks of its speed and window (3872 B free with both),
# and to 2072 B with distance_um the best estimate (distance1_um f's alone, combined_um kept).
# pulse.py was then split in two (interval.py 851 B and 2149 B, pulse.py importing the other
# after a collection): that ran the 45-line bisection lab where the 2875 B whole did not. Back as
# one import-free module (2886 B), without its lambda, its comprehension and its _near() helper,
# it runs a longer program of the lab's kind than the two did, and one that imports both core
# modules too: on the micro:bit each function costs more heap than its source suggests, and a
# compile nested in another's import more still (tools/microbit fit). With the bisection on a
# grid moved to grids.py (pulse.py 2634 B) the 60-line program of the lab's kind runs.
CORE_BUDGETS = {"pulse.py": 2720, "vernier.py": 2080}  # pulse.py: 2700 before the 2**60 caps


def test_core_modules_fit_the_micro_bit_budget():
    for name, budget in CORE_BUDGETS.items():
        with open(os.path.join(ROOT, "lib", "rangefinder", name)) as f:
            size = len(microbit.strip(f.read()))
        assert size <= budget, "%s: %d bytes stripped > %d" % (name, size, budget)


def test_core_modules_import_nothing():
    # Not even each other: each can be copied alone onto a board.
    for name in CORE_BUDGETS:
        with open(os.path.join(ROOT, "lib", "rangefinder", name)) as f:
            tree = ast.parse(f.read())
        imports = [n for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))]
        assert imports == [], name


def test_core_modules_have_no_lambda_comprehension_or_inner_function():
    # Each is a function of its own on the board, and costs its heap: the 60-line program of
    # the bisection lab's kind ran only once pulse.py had none (tools/microbit fit).
    nested = (ast.Lambda, ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)
    for name in CORE_BUDGETS:
        with open(os.path.join(ROOT, "lib", "rangefinder", name)) as f:
            tree = ast.parse(f.read())
        found = [n.lineno for n in ast.walk(tree) if isinstance(n, nested)]
        for fn in ast.walk(tree):
            if isinstance(fn, ast.FunctionDef):
                found += [n.lineno for s in fn.body for n in ast.walk(s)
                          if isinstance(n, (ast.FunctionDef, ast.ClassDef))]  # fmt: skip
        assert not found, "%s: lines %s" % (name, found)


def test_stripping_makes_a_relative_import_flat():
    # The micro:bit has no directories: `from .x import y` there is `from x import y`.
    flat = microbit.strip("from .pulse import count\n")  # noqa: B005
    assert flat == "from pulse import count\n"


def stripped(tmp_path, name):
    # The core module `name` as the micro:bit gets it (microbit.strip), as `name`_stripped.
    with open(os.path.join(ROOT, "lib", "rangefinder", name + ".py")) as f:
        (tmp_path / (name + "_stripped.py")).write_text(microbit.strip(f.read()))
    sys.path.insert(0, str(tmp_path))
    try:
        return importlib.import_module(name + "_stripped")
    finally:
        sys.path.remove(str(tmp_path))


def test_stripped_core_behaves_like_the_source(tmp_path):
    # The stripped module is what the micro:bit imports: it must give the same results.
    from rangefinder import pulse

    ps = stripped(tmp_path, "pulse")
    for d in (0, 1, 12_345_678, 999_999_999):
        a, b = ps.Bisection(50_000_000, 10_000), pulse.Bisection(50_000_000, 10_000)
        while not a.done:
            a.feed(ps.count(d, a.freq_hz))
            b.feed(pulse.count(d, b.freq_hz))
        assert b.done
        assert a.result.shots == b.result.shots
        assert (a.result.lo_um, a.result.hi_um) == (b.result.lo_um, b.result.hi_um)


def test_stripped_vernier_behaves_like_the_source(tmp_path):
    from rangefinder import sim, vernier

    vs = stripped(tmp_path, "vernier")
    f, df = 1_800_000_000, 25_000_000
    for i, d in enumerate((0, 1, 1_234_567, 5_994_229, 5_994_231, 3_000_000)):
        t = sim.Target(d, phase_noise_mdeg=300 * (i % 2), seed=i + 1)
        p1, p2 = t.phase(f), t.phase(f + df)
        for u in (0, 300):
            a = vs.resolve(p1, p2, f, df, u_phase_mdeg=u)
            b = vernier.resolve(p1, p2, f, df, u_phase_mdeg=u)
            assert (a.status, a.n, a.n2, a.distance_um, a.margin) == (
                b.status,
                b.n,
                b.n2,
                b.distance_um,
                b.margin,
            )


def test_package_files_are_up_to_date():
    # package.json and one package-<board>.json per MicroPython board (tools/packages.py).
    p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "packages.py"), "--check"],
                       capture_output=True, text=True)  # fmt: skip
    assert p.returncode == 0, p.stdout
    import json

    with open(os.path.join(ROOT, "package-rf_pico_pio.json")) as f:
        urls = json.load(f)["urls"]
    assert ["rf_pico_pio.py", "boards/rf_pico_pio.py"] in urls
    for _, src in urls:
        assert os.path.exists(os.path.join(ROOT, src))
