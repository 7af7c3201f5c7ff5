#!/usr/bin/env python3
"""ROS 2 .msg files and the IDL the runtime compiles, side by side (docs/distributed.md, "ROS 2").

  msg_idl.py generate OUT_DIR PKG MSG...
      Writes OUT_DIR/PKG/msg/NAME.idl for each .msg, in the shape rosidl gives a .msg (one struct
      per file, module PKG::msg, an #include per referenced type; plus an include guard): what
      `fastddsgen -typeros2` reads to make the same DDS types a ROS 2 node of package PKG has.

  msg_idl.py check MSG_DIR PKG IDL...
      Compares every .msg of MSG_DIR with the struct of that name in the IDL files (written in
      ROS 2's DDS mapping, module PKG::msg::dds_, type NAME_), field by field: name, type, order,
      arrays. Also compares every struct that appears in more than one IDL file across the two
      shapes (ROS 2 shape and DDS mapping). Prints one line per mismatch and exits 1 if any.

Standard library only.
"""

import pathlib
import re
import sys

# .msg primitive -> IDL type (rosidl's mapping).
PRIMITIVES = {
    "bool": "boolean",
    "byte": "octet",
    "char": "uint8",
    "float32": "float",
    "float64": "double",
    "int8": "int8",
    "uint8": "uint8",
    "int16": "int16",
    "uint16": "uint16",
    "int32": "int32",
    "uint32": "uint32",
    "int64": "int64",
    "uint64": "uint64",
    "string": "string",
}

FIELD = re.compile(r"^([A-Za-z0-9_/]+)(\[(<=)?(\d*)\])?\s+([a-z][a-z0-9_]*)\s*(=.*)?$")


class Field:
    """One member: `base` is a primitive IDL type or `pkg::msg::Type`; `array` is None (single),
    ("sequence", None), ("sequence", N) or ("array", N)."""

    def __init__(self, name, base, array):
        self.name, self.base, self.array = name, base, array

    def key(self):
        return (self.name, self.base, self.array)

    def __str__(self):
        kind = "" if self.array is None else f" {self.array[0]}<{self.array[1] or ''}>"
        return f"{self.base}{kind} {self.name}"


def parse_msg(path, pkg):
    fields = []
    for lineno, raw in enumerate(pathlib.Path(path).read_text().splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        m = FIELD.match(line)
        if not m:
            raise SystemExit(f"{path}:{lineno}:1: not a field 'TYPE NAME': {raw.strip()}")
        typ, bracket, bounded, size, name, const = m.groups()
        if const:
            raise SystemExit(f"{path}:{lineno}:1: constants are not supported: {raw.strip()}")
        if typ in PRIMITIVES:
            base = PRIMITIVES[typ]
        elif "/" in typ:
            dep_pkg, dep_type = typ.split("/", 1)
            base = f"{dep_pkg}::msg::{dep_type}"
        else:
            base = f"{pkg}::msg::{typ}"
        if bracket is None:
            array = None
        elif bounded or not size:
            array = ("sequence", int(size) if size else None)
        else:
            array = ("array", int(size))
        fields.append(Field(name, base, array))
    return fields


def to_ros_idl(pkg, name, fields, source):
    includes = sorted({f.base for f in fields if "::" in f.base})
    guard = f"COHORT_ROS2_{pkg}_MSG_{name}_IDL".upper()
    # An include guard too, which rosidl's own output has not: fastddsgen runs the C
    # preprocessor over every file and includes, and a type defined twice is an error there.
    out = [f"// Generated from {source} by ros2/msg_idl.py (the shape rosidl gives a .msg).",
           f"#ifndef {guard}", f"#define {guard}"]
    for inc in includes:
        out.append('#include "{}.idl"'.format(inc.replace("::", "/")))
    out += [f"module {pkg} {{", "  module msg {", f"    struct {name} {{"]
    for f in fields:
        if f.array is None:
            out.append(f"      {f.base} {f.name};")
        elif f.array[0] == "sequence":
            bound = f", {f.array[1]}" if f.array[1] else ""
            out.append(f"      sequence<{f.base}{bound}> {f.name};")
        else:
            out.append(f"      {f.base} {f.name}[{f.array[1]}];")
    out += ["    };", "  };", "};", "#endif", ""]
    return "\n".join(out)


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    return re.sub(r"^\s*#[^\n]*", " ", text, flags=re.M)


def ros_name(scoped):
    """pkg::msg::dds_::Type_ (DDS mapping) -> pkg::msg::Type (ROS 2 shape); others unchanged."""
    parts = scoped.split("::")
    if len(parts) == 4 and parts[1] == "msg" and parts[2] == "dds_" and parts[3].endswith("_"):
        return f"{parts[0]}::msg::{parts[3][:-1]}"
    return scoped


TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(?:::[A-Za-z_][A-Za-z0-9_]*)*|\d+|[{};<>,\[\]]")


def parse_idl(path):
    """Every struct of an IDL file: {"pkg::msg::Type": [Field, ...]} in ROS 2 naming."""
    tokens = TOKEN.findall(strip_comments(pathlib.Path(path).read_text()))
    structs, scope, pos = {}, [], 0
    blocks = []  # what each '{' opened: a module name, a struct, or None

    def resolve(typ):
        if typ in ("boolean", "octet", "float", "double", "string", "char", "long", "short") or \
                re.fullmatch(r"u?int(8|16|32|64)", typ):
            return typ
        if "::" not in typ:  # a name in the enclosing scope
            typ = "::".join(scope + [typ])
        return ros_name(typ)

    while pos < len(tokens):
        tok = tokens[pos]
        if tok == "module":
            scope.append(tokens[pos + 1])
            blocks.append("module")
            pos += 3  # module NAME {
        elif tok == "struct":
            name = tokens[pos + 1]
            full = ros_name("::".join(scope + [name]))
            pos += 3  # struct NAME {
            fields = []
            while tokens[pos] != "}":
                if tokens[pos] == "sequence":
                    base = resolve(tokens[pos + 2])
                    pos += 3
                    bound = None
                    if tokens[pos] == ",":
                        bound = int(tokens[pos + 1])
                        pos += 2
                    pos += 1  # >
                    array = ("sequence", bound)
                else:
                    base = resolve(tokens[pos])
                    pos += 1
                    array = None
                fname = tokens[pos]
                pos += 1
                if tokens[pos] == "[":
                    array = ("array", int(tokens[pos + 1]))
                    pos += 3
                pos += 1  # ;
                fields.append(Field(fname, base, array))
            pos += 2  # } ;
            structs[full] = fields
        elif tok == "}":
            if blocks.pop() == "module":
                scope.pop()
            pos += 2 if pos + 1 < len(tokens) and tokens[pos + 1] == ";" else 1
        else:
            pos += 1
    return structs


def compare(what, expected, got):
    problems = []
    for k in range(max(len(expected), len(got))):
        e = expected[k] if k < len(expected) else None
        g = got[k] if k < len(got) else None
        if e is None or g is None or e.key() != g.key():
            problems.append(f"{what}: field {k + 1}: expected {e or 'nothing'}, found {g or 'nothing'}")
    return problems


def check(msg_dir, pkg, idl_files):
    parsed = {str(p): parse_idl(p) for p in idl_files}
    seen = {}
    for path, structs in parsed.items():
        for name, fields in structs.items():
            seen.setdefault(name, []).append((path, fields))
    problems, count = [], 0
    msgs = sorted(pathlib.Path(msg_dir).glob("*.msg"))
    if not msgs:
        problems.append(f"{msg_dir}: no .msg files")
    for msg in msgs:
        name = f"{pkg}::msg::{msg.stem}"
        fields = parse_msg(msg, pkg)
        if name not in seen:
            problems.append(f"{msg}: no struct {pkg}::msg::dds_::{msg.stem}_ in the IDL")
            continue
        for path, got in seen[name]:
            problems += compare(f"{msg} vs {path} {name}", fields, got)
            count += 1
    # Structs defined in several files (the runtime's DDS mapping and ROS 2 shaped copies).
    for name, where in sorted(seen.items()):
        for path, fields in where[1:]:
            problems += compare(f"{where[0][0]} vs {path} {name}", where[0][1], fields)
            count += 1
    for p in problems:
        print(p)
    print(f"{count} comparisons of {len(msgs)} .msg files and {len(seen)} IDL structs, "
          f"{len(problems)} mismatches")
    return 1 if problems else 0


def main(argv):
    if len(argv) >= 4 and argv[1] == "generate":
        out, pkg = pathlib.Path(argv[2]), argv[3]
        (out / pkg / "msg").mkdir(parents=True, exist_ok=True)
        for msg in argv[4:]:
            name = pathlib.Path(msg).stem
            text = to_ros_idl(pkg, name, parse_msg(msg, pkg), f"{pkg}/msg/{name}.msg")
            target = out / pkg / "msg" / f"{name}.idl"
            if not target.exists() or target.read_text() != text:
                target.write_text(text)
        return 0
    if len(argv) >= 5 and argv[1] == "check":
        return check(argv[2], argv[3], argv[4:])
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
