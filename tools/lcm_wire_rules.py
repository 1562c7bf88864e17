#!/usr/bin/env python3
"""Generates hbf/wire_rules.hpp: the wire layout of every LCM type, for the
bounded check of common/wire_check.h (docs/security.md, "Bounded decoding").

  lcm_wire_rules.py OUTPUT.hpp TYPE.lcm...

For each struct it emits a specialisation hbf::WireRules<hbf::TYPE> whose
Layout() lists the fields in wire order: scalars with their width, strings,
and arrays with their element width, the field that holds their length and
the protocol's limit of that length (hbf::MaxArrayLength() of
common/channels.h, checked by a static_assert, so an array whose length
field has no limit does not compile). The fingerprint comes from lcm-gen's
own header (TYPE::getHash()), so it cannot drift from the generated code.

It understands what hbf's .lcm files use (one package, one struct per file,
primitive fields, one-dimensional arrays sized by an earlier integer field
or a number, constants) and stops with a message naming the file and line
on anything else (a nested type, a multi-dimensional array, an array of
strings), so a new construct cannot be silently left unchecked.
"""
import pathlib
import re
import sys

WIDTHS = {"int8_t": 1, "byte": 1, "boolean": 1, "int16_t": 2, "int32_t": 4,
          "float": 4, "int64_t": 8, "double": 8}
INTEGERS = {"int8_t", "byte", "int16_t", "int32_t", "int64_t"}
FIELD = re.compile(r"^(\w+)\s+(\w+)\s*(\[\s*(\w+)\s*\])?\s*;$")
CONST = re.compile(r"^const\s+\w+\s+\w+\s*=\s*[^;]+;$")


def fail(path, line_no, text):
    sys.exit(f"{path}:{line_no}: lcm_wire_rules.py: {text}")


def parse(path):
    text = path.read_text(encoding="utf-8")
    package = None
    struct = None
    fields = []  # (name, type, dim or None)
    depth = 0
    for line_no, raw in enumerate(text.splitlines(), 1):
        line = re.sub(r"//.*", "", raw).strip()
        if not line:
            continue
        if "/*" in line:
            fail(path, line_no, "block comments are not understood")
        m = re.match(r"^package\s+(\w+)\s*;$", line)
        if m and depth == 0:
            package = m.group(1)
            continue
        m = re.match(r"^struct\s+(\w+)\s*(\{)?$", line)
        if m and depth == 0:
            if struct is not None:
                fail(path, line_no, "more than one struct")
            struct = m.group(1)
            depth = 1 if m.group(2) else 0
            continue
        if line == "{" and struct is not None and depth == 0:
            depth = 1
            continue
        if line == "}" and depth == 1:
            depth = 2
            continue
        if depth != 1:
            fail(path, line_no, f"not understood outside a struct body: {line}")
        if CONST.match(line):
            continue
        m = FIELD.match(line)
        if not m:
            fail(path, line_no, f"not a field this generator understands: "
                 f"{line}")
        ftype, name, dim = m.group(1), m.group(2), m.group(4)
        if ftype != "string" and ftype not in WIDTHS:
            fail(path, line_no, f"field '{name}': type '{ftype}' is not a "
                 "primitive (nested types are not supported)")
        if dim is not None and ftype == "string":
            fail(path, line_no, f"field '{name}': arrays of strings are not "
                 "supported")
        fields.append((name, ftype, dim, line_no))
    if package is None or struct is None or depth != 2:
        fail(path, 0, "expected one package and one complete struct")
    return package, struct, fields


def emit(path, package, struct, fields):
    index = {}
    rows = []
    asserts = []
    for i, (name, ftype, dim, line_no) in enumerate(fields):
        if dim is None:
            if ftype == "string":
                rows.append(f'{{"{name}", WireKind::kString, 0, false, -1, 0, '
                            '0}')
            else:
                integer = "true" if ftype in INTEGERS else "false"
                rows.append(f'{{"{name}", WireKind::kScalar, {WIDTHS[ftype]}, '
                            f"{integer}, -1, 0, 0}}")
        elif dim.isdigit():
            rows.append(f'{{"{name}", WireKind::kArray, {WIDTHS[ftype]}, '
                        f"false, -1, {dim}, {dim}}}")
        else:
            if dim not in index:
                fail(path, line_no, f"array '{name}' is sized by '{dim}', "
                     "which is not an earlier field")
            j = index[dim]
            if fields[j][1] not in INTEGERS or fields[j][2] is not None:
                fail(path, line_no, f"array '{name}' is sized by '{dim}', "
                     "which is not an integer scalar")
            limit = f'::hbf::MaxArrayLength("{dim}")'
            asserts.append(
                f'static_assert({limit} > 0, "{struct}.{name}: its length '
                f"field '{dim}' has no limit in hbf::MaxArrayLength() "
                '(common/channels.h)");')
            rows.append(f'{{"{name}", WireKind::kArray, {WIDTHS[ftype]}, '
                        f"false, {j}, 0, {limit}}}")
        index[name] = i
    run_id = (len(fields) >= 2 and fields[0][:3] == ("utime", "int64_t", None)
              and fields[1][:3] == ("run_id", "int64_t", None))
    body = ",\n      ".join(rows)
    return f"""
// {path.name}
template <>
struct WireRules<::{package}::{struct}> {{
  {chr(10).join(asserts) if asserts else "// (no arrays)"}
  static const WireLayout& Layout() {{
    static constexpr WireField kFields[] = {{
      {body}}};
    static const WireLayout layout{{
        "{struct}", ::{package}::{struct}::getHash(), kFields,
        sizeof(kFields) / sizeof(kFields[0]), {"true" if run_id else "false"}}};
    return layout;
  }}
}};
"""


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: lcm_wire_rules.py OUTPUT.hpp TYPE.lcm...")
    out = pathlib.Path(sys.argv[1])
    parts = []
    includes = []
    names = []
    for arg in sorted(sys.argv[2:]):
        path = pathlib.Path(arg)
        package, struct, fields = parse(path)
        if len(fields) > 64:
            fail(path, 0, "more than 64 fields (kMaxWireFields)")
        includes.append(f'#include "{package}/{struct}.hpp"')
        names.append(f"::{package}::{struct}")
        parts.append(emit(path, package, struct, fields))
    text = (
        "// Generated by tools/lcm_wire_rules.py from lcmtypes/*.lcm: do not "
        "edit.\n#pragma once\n\n"
        '#include "common/channels.h"\n#include "common/wire_check.h"\n' +
        "\n".join(includes) + "\n\nnamespace hbf {\n" + "".join(parts) +
        "\n/// Every message type of the protocol, in file-name order.\n"
        "template <class... T>\nstruct WireTypeList {};\n"
        f"using AllWireTypes = WireTypeList<{', '.join(names)}>;\n"
        f"inline constexpr int kNumWireTypes = {len(names)};\n\n"
        "}  // namespace hbf\n")
    out.parent.mkdir(parents=True, exist_ok=True)
    if not out.exists() or out.read_text(encoding="utf-8") != text:
        out.write_text(text, encoding="utf-8")


if __name__ == "__main__":
    main()
