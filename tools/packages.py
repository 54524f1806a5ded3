"""Write the mip package files: package.json (the library) and package-<board>.json (that board
file, installed as a top-level module, with the library as its one dependency), and manifest.py's
version. The version lives in one place, lib/rangefinder/__init__.py's __version__, and the
repository's address in one other, pyproject.toml's [tool.rangefinder] repository; everything
else is written from them. The files sit at the top of the repository because mip resolves
relative paths against the package file's own location, and "../" does not travel through a URL.
A dependency cannot be relative (mip and mpremote take a dep as an index name, a local file or an
absolute URL), so the board files name the library by the repository's address: whoever
publishes a copy sets it once in pyproject.toml and runs this. `python tools/packages.py
--check` fails when a file is out of date (the tests run it).

    mpremote mip install github:OWNER/rangefinder/package-rf_pico_pio.json
"""

import glob
import json
import os
import sys

import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def version():
    with open(os.path.join(ROOT, "lib", "rangefinder", "__init__.py")) as f:
        for line in f:
            if line.startswith("__version__"):
                return line.split("=")[1].strip().strip('"')
    raise SystemExit("no __version__ in lib/rangefinder/__init__.py")


def repository():
    with open(os.path.join(ROOT, "pyproject.toml"), "rb") as f:
        return tomllib.load(f)["tool"]["rangefinder"]["repository"]


VERSION = version()
# The library, as a board package's dependency: the default branch, as a board file installed
# without @ref comes from.
LIBRARY_DEP = [repository() + "/package.json", "HEAD"]


def library():
    paths = sorted(glob.glob(os.path.join(ROOT, "lib", "rangefinder", "*.py")))
    return [["rangefinder/" + os.path.basename(p), "lib/rangefinder/" + os.path.basename(p)]
            for p in paths]  # fmt: skip


def packages():
    out = {"package.json": {"urls": library(), "deps": [], "version": VERSION}}
    for board in sorted(glob.glob(os.path.join(ROOT, "boards", "rf_*.py"))):
        name = os.path.basename(board)
        if name.startswith("rf_cp_"):
            continue  # CircuitPython installs with circup and a copy, not mip
        out["package-" + name[:-3] + ".json"] = {
            "urls": [[name, "boards/" + name]],
            "deps": [LIBRARY_DEP],
            "version": VERSION,
        }
    return out


def manifest():
    with open(os.path.join(ROOT, "manifest.py")) as f:
        lines = f.read().splitlines(True)
    return "".join('    version="%s",\n' % VERSION if line.strip().startswith("version=") else line
                   for line in lines)  # fmt: skip


def main(argv):
    stale = []
    files = {rel: json.dumps(content, indent=2) + "\n" for rel, content in packages().items()}
    files["manifest.py"] = manifest()
    for rel, text in files.items():
        path = os.path.join(ROOT, rel)
        current = open(path).read() if os.path.exists(path) else None
        if current != text:
            stale.append(rel)
            if "--check" not in argv:
                with open(path, "w") as f:
                    f.write(text)
    if stale and "--check" in argv:
        print("out of date (run python tools/packages.py):", " ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
