#!/usr/bin/python3
"""README.md's architecture table against cmake/HexapodLayers.cmake: every folder of the table
with exactly the project folders the build allows it ("may depend on"), and every folder of the
layer table in the README. Usage: check_readme_table.py ROOT; exit 1 with the differences."""
import os
import re
import sys


def layers(root):
    text = open(os.path.join(root, "cmake", "HexapodLayers.cmake")).read()
    return {m.group(1): set(m.group(2).replace('""', "").split()) for m in re.finditer(r"set\(HEXAPOD_LAYER_(\w+)\s*([^)]*)\)", text)}


def readme(root, areas):
    rows = {}
    for line in open(os.path.join(root, "README.md")):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 4 or not cells[0].startswith("`"):
            continue
        folder = re.match(r"`([a-z0-9_]+)`", cells[0])
        if folder and folder.group(1) in areas:
            rows[folder.group(1)] = {t for t in re.findall(r"`([a-z0-9_]+)`", cells[3]) if t in areas}
    return rows


def main(argv):
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
    enforced = layers(root)
    told = readme(root, set(enforced))
    errors = [f"{a}: not in the README's table" for a in sorted(set(enforced) - set(told))]
    for a in sorted(told):
        if told[a] != enforced[a]:
            errors.append(f"{a}: the README says {sorted(told[a])}, the build allows {sorted(enforced[a])}")
    for e in errors:
        print("layer table:", e, file=sys.stderr)
    if not errors:
        print(f"layer table: {len(told)} folders, the README's table is the enforced one")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
