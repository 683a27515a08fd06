#!/usr/bin/env python3
"""Rewrites one IDL file of idl/ (rosidl layout) into the variant Cyclone's idlc needs to speak ROS 2.

idlc names a type by its IDL scope, while ROS 2 (and fastddsgen -typeros2) put every message type
on the wire as pkg::msg::dds_::X_. So each `struct X { ... };` becomes
`module dds_ { struct X_ { ... }; };` and every qualified reference pkg::msg::Y to a struct becomes
pkg::msg::dds_::Y_. Constant modules (X_Constants) and typedefs stay where they are: they never reach
the wire. @verbatim and @default annotations are dropped: idlc 0.10 does not know the first and
its C generator ignores the second (with a warning), and neither changes anything on the wire.
Includes keep their paths, so the output tree mirrors idl/; each file gets an include guard, which
rosidl's IDL lacks, because includes meet (Marker includes Point and Pose, Pose includes Point).

usage: ros2_wire_idl.py IN.idl OUT.idl
"""
import re
import sys


def strip_annotation(text: str, name: str) -> str:
    """Removes every `@name (...)` annotation, honouring string literals with escapes."""
    out = []
    i = 0
    while True:
        j = text.find("@" + name, i)
        if j < 0:
            out.append(text[i:])
            return "".join(out)
        out.append(text[i:j])
        k = text.index("(", j)
        depth = 0
        in_string = False
        while True:
            c = text[k]
            if in_string:
                if c == "\\":
                    k += 1
                elif c == '"':
                    in_string = False
            elif c == '"':
                in_string = True
            elif c == "(":
                depth += 1
            elif c == ")":
                depth -= 1
                if depth == 0:
                    break
            k += 1
        i = k + 1


def wrap_structs(text: str) -> str:
    """struct X { ... }; -> module dds_ { struct X_ { ... }; };"""
    out = []
    i = 0
    for m in re.finditer(r"\bstruct\s+([A-Za-z_][A-Za-z0-9_]*)\s*\{", text):
        if m.start() < i:
            raise ValueError("nested struct in IDL is not supported")
        out.append(text[i:m.start()])
        depth = 0
        k = m.end() - 1
        while True:
            if text[k] == "{":
                depth += 1
            elif text[k] == "}":
                depth -= 1
                if depth == 0:
                    break
            k += 1
        end = text.index(";", k) + 1
        body = text[m.end():k]
        out.append("module dds_ { struct %s_ {%s}; };" % (m.group(1), body))
        i = end
    out.append(text[i:])
    return "".join(out)


def qualify_references(text: str) -> str:
    """pkg::msg::Y -> pkg::msg::dds_::Y_ for struct types (not X_Constants modules)."""
    def repl(m: re.Match) -> str:
        name = m.group(2)
        if name.endswith("_Constants"):
            return m.group(0)
        return "%s::msg::dds_::%s_" % (m.group(1), name)
    return re.sub(r"\b([A-Za-z_][A-Za-z0-9_]*)::msg::([A-Za-z_][A-Za-z0-9_]*)\b", repl, text)


def main(argv: list) -> int:
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    try:
        with open(argv[1], encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        print("ros2_wire_idl: cannot read %s: %s" % (argv[1], e.strerror), file=sys.stderr)
        return 1
    try:
        text = qualify_references(wrap_structs(strip_annotation(strip_annotation(text, "verbatim"), "default")))
    except (ValueError, IndexError) as e:
        print("ros2_wire_idl: %s: malformed IDL (%s)" % (argv[1], e), file=sys.stderr)
        return 1
    header = "// Generated from %s by src/interop/ros2_wire_idl.py: do not edit.\n" % argv[1]
    guard = "HEXAPOD_WIRE_" + re.sub(r"[^A-Za-z0-9]", "_", argv[1].split("/idl/")[-1]).upper()
    with open(argv[2], "w", encoding="utf-8") as f:
        f.write("%s#ifndef %s\n#define %s\n%s\n#endif\n" % (header, guard, guard, text))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
