#!/usr/bin/python3
"""The library's layers (docs/architecture.md, "Layers"), checked: every file under src/ and every
public header may include only headers of its own layer and of the layers below it.

    /usr/bin/python3 tests/tools/check_layers.py SOURCE_DIR

A file's layer is its folder under src/ (src/physics/deck.c is in physics). A public header
include/freeboard/NAME.h is in the layer of src/*/NAME.c, or of the table PUBLIC below when no
source file has its name. Exits 1 naming each include that breaks the rule (file:line), and
each file or public header whose layer is unknown."""

import os
import re
import sys

# What each layer may include besides itself (the graph of docs/architecture.md).
ALLOWED = {
    "core": [],
    "stats": ["core"],
    "structure": ["core"],
    "physics": ["core", "stats"],
    "solve": ["core", "stats", "physics", "structure"],
    "io": ["core", "stats", "physics", "structure", "solve"],
    "run": ["core", "stats", "physics", "structure", "solve", "io"],
    "api": ["core", "stats", "physics", "structure", "solve", "io", "run"],
}

# Public headers without a source file of their name.
PUBLIC = {
    "export": "core",
    "version": "core",
    "freeboard": "api",
    "flat": "api",
    "output": "io",
}

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])(?:freeboard/)?([A-Za-z0-9_]+)\.h[>"]')


def main(root):
    src = os.path.join(root, "src")
    layer_of = {}  # header name (no .h) -> layer
    files = []  # (path, layer)
    problems = []
    for entry in sorted(os.listdir(src)):
        path = os.path.join(src, entry)
        if os.path.isfile(path) and entry.endswith((".c", ".h")):
            problems.append(f"src/{entry}: not in a layer's folder")
        if not os.path.isdir(path):
            continue
        if entry not in ALLOWED:
            problems.append(f"src/{entry}/: not a layer ({', '.join(ALLOWED)})")
            continue
        for name in sorted(os.listdir(path)):
            if name.endswith((".c", ".h")):
                base = name[:-2]
                files.append((os.path.join(path, name), entry))
                if base in layer_of and layer_of[base] != entry:
                    problems.append(f"src/{entry}/{name}: {base} is also in {layer_of[base]}")
                layer_of.setdefault(base, entry)
    public_dir = os.path.join(root, "include", "freeboard")
    public = set()
    for name in sorted(os.listdir(public_dir)):
        if not name.endswith(".h"):
            continue
        base = name[:-2]
        public.add(base)
        layer = layer_of.get(base, PUBLIC.get(base))
        if layer is None:
            problems.append(f"include/freeboard/{name}: no layer (no src/*/{base}.c)")
            continue
        layer_of.setdefault(base, layer)
        files.append((os.path.join(public_dir, name), layer))
    for base in PUBLIC:
        layer_of.setdefault(base, PUBLIC[base])

    for path, layer in files:
        rel = os.path.relpath(path, root)
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                name = m.group(2)
                if m.group(1) == "<" and not line.split("<", 1)[1].startswith("freeboard/"):
                    continue  # a system header
                if m.group(1) == "<" and name not in public:
                    continue  # version.h.in's generated header and the like
                target = layer_of.get(name)
                if target is None:
                    continue  # a system header included with quotes would be named here
                if target != layer and target not in ALLOWED[layer]:
                    problems.append(
                        f"{rel}:{number}: {layer} includes {name}.h of {target} "
                        f"({layer} may include {', '.join([layer] + ALLOWED[layer])})")
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        print(f"check_layers: {len(problems)} problem(s)", file=sys.stderr)
        return 1
    print(f"check_layers: {len(files)} files, every include within its layer or below")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: check_layers.py SOURCE_DIR", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
