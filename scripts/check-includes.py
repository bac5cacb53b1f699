#!/usr/bin/env python3
"""Every #include "midhmi/..." of the library follows docs/architecture.md.

The module table there says which modules each one uses ("depends on"); a
module may include itself, those it lists, and what they use in turn. A
header or source of a module that includes any other module's header is an
upward (or sideways) include: the check prints each one, file and line, and
exits 1. Run by CTest (include_directions).

    scripts/check-includes.py [SOURCE_DIR]
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
table = (root / "docs" / "architecture.md").read_text()

# The module table: from its header row to the first line that is not a row.
rows, inside = [], False
for line in table.splitlines():
    if line.startswith("| module |"):
        inside = True
        continue
    if inside:
        if not line.startswith("|"):
            break
        if not line.startswith("|---"):
            rows.append([c.strip() for c in line.strip().strip("|").split("|")])

modules, listed = [], {}
for cells in rows:
    name = re.match(r"`([a-z0-9_]+)`", cells[0])
    if not name:
        sys.exit(f"check-includes: a row of the module table names no module: {cells[0]}")
    modules.append(name.group(1))
    listed[name.group(1)] = cells[-1]
uses = {}
for m in modules:
    text = listed[m]
    if text.startswith("everything"):
        uses[m] = set(modules)
        continue
    # "core (its errors), Eigen", "nn, io, pose's detector interface": each
    # item's first word, where it is a module.
    deps = set()
    for item in text.split(","):
        word = re.match(r"\s*`?([a-z0-9_]+)", item)
        if word and word.group(1) in modules:
            deps.add(word.group(1))
    uses[m] = deps

def closure(m, seen=None):
    seen = set() if seen is None else seen
    for d in uses[m]:
        if d not in seen:
            seen.add(d)
            closure(d, seen)
    return seen

allowed = {m: closure(m) | {m} for m in modules}

def module_of_include(path):
    if path == "midhmi/decoder.hpp":
        return "decoder"
    if path == "midhmi/version.hpp":
        return "core"
    parts = path.split("/")
    return parts[1] if len(parts) > 2 else None

def files_of(m):
    yield from sorted((root / "include" / "midhmi" / m).rglob("*.hpp"))
    yield from sorted((root / "src" / m).rglob("*.[ch]pp"))
    if m == "decoder":
        yield root / "include" / "midhmi" / "decoder.hpp"

# A folder of a module the table does not name would escape the check.
for folder in [root / "include" / "midhmi", root / "src"]:
    for d in sorted(p for p in folder.iterdir() if p.is_dir()):
        if d.name not in modules:
            print(f"{d.relative_to(root)}: a module folder the table of docs/architecture.md does not name")
            sys.exit(1)

include = re.compile(r'^\s*#\s*include\s+"(midhmi/[^"]+)"')
problems, checked = [], 0
for m in modules:
    for f in files_of(m):
        if not f.is_file():
            continue
        checked += 1
        for number, line in enumerate(f.read_text(errors="replace").splitlines(), 1):
            hit = include.match(line)
            if not hit:
                continue
            target = module_of_include(hit.group(1))
            if target is None or target not in modules:
                problems.append(f"{f.relative_to(root)}:{number}: includes {hit.group(1)}, which is in no module of the table")
            elif target not in allowed[m]:
                problems.append(f"{f.relative_to(root)}:{number}: module '{m}' includes {hit.group(1)} of module '{target}', "
                                f"which docs/architecture.md does not let it use (it may use: {', '.join(sorted(allowed[m] - {m})) or 'nothing'})")

for p in problems:
    print(p)
print(f"check-includes: {checked} files of {len(modules)} modules, {len(problems)} include(s) against the module table")
sys.exit(1 if problems else 0)
