"""The REPL sessions of the README and the docs run as shown (doctest on CPython)."""

import doctest
import os
import sys

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "boards"))  # rf_sim: the board file that needs no board


def test_readme_and_docs_sessions_print_what_they_show():
    attempted_all = 0
    for page in ("README.md", "docs/methods.md", "docs/boards.md"):
        failed, attempted = doctest.testfile(
            os.path.join(ROOT, page), module_relative=False, optionflags=doctest.ELLIPSIS
        )
        assert failed == 0, page
        attempted_all += attempted
    assert attempted_all >= 40


def test_the_readme_fits_on_one_screen():
    with open(os.path.join(ROOT, "README.md")) as f:
        assert len(f.read().splitlines()) <= 50
