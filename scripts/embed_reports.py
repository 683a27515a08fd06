#!/usr/bin/python3
"""Copies sections of the generated reports into the docs, so every result table there is data.

Usage: embed_reports.py [--check] FILE...

In FILE, a block
    <!-- embed: docs/experiments/claims/claims.md#Climb probability against slope -->
    ...
    <!-- end embed -->
is replaced by the lines under that heading of the report (to the next heading of the same or a
higher level, the heading itself left out); "#" alone takes the report's body after its title.
Paths are from the repository's root. With --check nothing is written and the exit status is 1 if
some block differs from its report (then run without --check).
"""
import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
BLOCK = re.compile(r"(<!-- embed: ([^#\s]+)#([^>]*?) -->\n)(.*?)(<!-- end embed -->)", re.S)


LINK = re.compile(r"(!?\[[^\]]*\]\()([^)#:]+)(\))")


def section(path, heading, doc):
    """The section's lines, its relative links made relative to doc."""
    lines = open(os.path.join(ROOT, path)).read().splitlines()
    base = os.path.dirname(os.path.join(ROOT, path))
    lines = [LINK.sub(lambda m: m.group(1) + os.path.relpath(os.path.join(base, m.group(2)), os.path.dirname(os.path.abspath(doc)))
                      + m.group(3), l) for l in lines]
    if not heading:
        start = next((i + 1 for i, l in enumerate(lines) if l.startswith("# ")), 0)
        body = lines[start:]
    else:
        at = [i for i, l in enumerate(lines) if re.match(r"#+ ", l) and l.split(" ", 1)[1].strip() == heading]
        if not at:
            raise SystemExit(f"embed_reports: {path} has no heading '{heading}'")
        level = len(lines[at[0]].split(" ", 1)[0])
        body = []
        for l in lines[at[0] + 1:]:
            m = re.match(r"(#+) ", l)
            if m and len(m.group(1)) <= level:
                break
            body.append(l)
    while body and not body[0].strip():
        body.pop(0)
    while body and not body[-1].strip():
        body.pop()
    return "\n".join(body) + "\n"


def main(argv):
    check = "--check" in argv
    files = [a for a in argv[1:] if a != "--check"]
    if not files or "-h" in argv or "--help" in argv:
        print(__doc__.strip())
        return 0 if files or "-h" in argv or "--help" in argv else 64
    stale = []
    for f in files:
        text = open(f).read()
        new = BLOCK.sub(lambda m: m.group(1) + section(m.group(2), m.group(3).strip(), f) + m.group(5), text)
        if new != text:
            stale.append(f)
            if not check:
                open(f, "w").write(new)
    if check and stale:
        print(f"embed_reports: {', '.join(stale)} not what the reports say; run scripts/embed_reports.py {' '.join(files)}",
              file=sys.stderr)
        return 1
    print("embed_reports: " + ("up to date" if check else f"{len(stale)} file(s) rewritten"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
