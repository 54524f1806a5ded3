"""The classroom programs of examples/microbit/ as a teacher ships them: `make microbit-hex` builds
one .hex per program (the firmware, the stripped core modules it imports and the program as
main.py, by @microbit/microbit-fs), and the emulated board that boots that very .hex prints what
CPython prints for the same program and the same stripped modules."""

import glob
import os
import subprocess
import sys

import pytest
from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "tools"))
import microbit  # noqa: E402

PROGRAMS = sorted(glob.glob(os.path.join(ROOT, "examples", "microbit", "*.py")))
# The heap a program leaves when it ends, typed at the prompt afterwards, as measured when the
# budget was written: the Vernier lab 6496 B. The bisection lab leaves too little for the
# prompt's parser to take a line ("MemoryError: parser could not allocate enough memory"), so
# its heap is measured by its running at all, in the test above.
HEAP_LEFT_MIN = {"vernier_lab.py": 5000}
# Typed at the prompt once main.py is done, with what it imported still there.
# One short line at a time: the bisection lab leaves too little for the parser to take them as one.
HEAP_LEFT = ["import gc", "gc.collect()", "gc.mem_free()"]


@pytest.mark.parametrize(
    "program, core",
    [
        ("import pulse\n", ["pulse.py"]),
        ("from pulse import Bisection\n", ["pulse.py"]),
        ("import gc\nimport vernier, pulse\n", ["pulse.py", "vernier.py"]),
        ("import vernier\n", ["vernier.py"]),
        ("print(1)\n", []),
    ],
)
def test_a_hex_gets_the_core_modules_its_program_imports(program, core):
    assert sorted(microbit.core_for(program)) == core


def test_there_are_the_bisection_and_the_vernier_labs():
    assert [os.path.basename(p) for p in PROGRAMS] == ["bisection_lab.py", "vernier_lab.py"]


@pytest.mark.parametrize("program", PROGRAMS, ids=os.path.basename)
def test_a_classroom_program_is_30_to_60_lines(program):
    with open(program) as f:
        assert 30 <= len(f.read().splitlines()) <= 60


@pytest.fixture(scope="module")
def booted(tmp_path_factory):
    # {program: (what main.py printed, the reply to HEAP_LEFT)}: each program's .hex built and
    # booted once, as a teacher flashes it.
    out = {}
    for program in PROGRAMS:
        hex_path = microbit.build_hex(program, out_dir=str(tmp_path_factory.mktemp("hex")))
        out[program] = microbit.boot(hex_path, then=HEAP_LEFT)
    return out


@pytest.mark.parametrize("program", PROGRAMS, ids=os.path.basename)
def test_the_hex_of_a_program_boots_and_prints_what_cpython_prints(program, booted):
    got = booted[program][0]
    assert "Error" not in got, got
    assert got == microbit.on_cpython(program)


@pytest.mark.parametrize("program", [p for p in PROGRAMS if p.endswith("vernier_lab.py")])
def test_a_program_leaves_heap_to_spare_on_the_board(program, booted):
    reply = booted[program][1]
    free = int(reply.split()[0])
    print("%s: %d B of heap free when it ends" % (os.path.basename(program), free))
    assert free >= HEAP_LEFT_MIN[os.path.basename(program)]


def test_make_microbit_hex_builds_one_hex_per_program():
    p = subprocess.run(
        [sys.executable, os.path.join(ROOT, "tools", "microbit.py"), "hex"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stderr
    built = p.stdout.split()
    assert [os.path.basename(h) for h in built] == [
        os.path.basename(pr)[:-3] + ".hex" for pr in PROGRAMS
    ]
    for h in built:
        with open(os.path.join(ROOT, h)) as f:
            assert f.readline().startswith(":")  # Intel hex


# The budgets, on the emulated board: a 60-line program that imports pulse (the bisection lab
# grown by plain lines; `python tools/microbit.py fit`: every length up to 65 runs) runs, and so
# does a 20-line one importing both core modules, one of the lengths past 8 that happen to run
# (docs/boards.md): the aim of 30 is not met. The heap each leaves is printed, where the prompt
# can still parse the lines that ask for it.
@pytest.mark.parametrize("kind, lines", [("bisection_lab.py", 60), ("both", 20)])
def test_the_budget_programs_run(kind, lines, tmp_path):
    if kind == "both":
        base = microbit.FIT_BOTH
    else:
        with open(os.path.join(microbit.PROGRAMS, kind)) as f:
            base = f.read()
    text = microbit.padded(base, lines)
    assert len(text.splitlines()) == lines
    path = tmp_path / "budget.py"
    path.write_text(text)
    hex_path = microbit.build_hex(str(path), out_dir=str(tmp_path))
    out, reply = microbit.boot(hex_path, then=HEAP_LEFT)
    assert "Error" not in out, out
    assert out.splitlines()[-1] == "note %d" % (lines - len(base.splitlines()) - 1)
    left = reply.split()[0] if reply[:1].isdigit() else "too little for the prompt to parse a line"
    print("%s grown to %d lines: heap left %s" % (kind, lines, left))
