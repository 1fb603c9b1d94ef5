"""Every LCM type in lcmtypes/ is generated into the Python package `cheetah` and round-trips a message
with non-trivial values (encode -> decode -> equal, and the same bytes again).

The field list comes from parsing the .lcm files here, not from the generated code, so a type that was not
regenerated after an edit fails too."""
import glob
import importlib
import os
import random
import re
import zlib

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LCM_FILES = sorted(glob.glob(os.path.join(ROOT, "lcmtypes", "*.lcm")))

PRIMITIVES = {"int8_t", "int16_t", "int32_t", "int64_t", "float", "double", "string", "boolean", "byte"}
INT_RANGE = {"int8_t": 7, "int16_t": 15, "int32_t": 31, "int64_t": 63}


def parse_lcm(path):
    """Returns (struct name, [(type, name, [dims])]) of the one struct in an .lcm file."""
    text = open(path).read()
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    m = re.search(r"struct\s+(\w+)\s*\{(.*)\}", text, flags=re.S)
    assert m, f"{path}: no struct"
    fields = []
    for decl in m.group(2).split(";"):
        decl = decl.strip()
        if not decl or decl.startswith("const "):
            continue
        fm = re.fullmatch(r"([\w.]+)\s+(\w+)\s*((?:\[\s*\w+\s*\]\s*)*)", decl)
        assert fm, f"{path}: cannot parse field '{decl}'"
        dims = re.findall(r"\[\s*(\w+)\s*\]", fm.group(3))
        fields.append((fm.group(1), fm.group(2), dims))
    return m.group(1), fields


def value_of(typ, rng):
    if typ in INT_RANGE:
        b = INT_RANGE[typ]
        v = 0
        while v == 0:
            v = rng.randint(-(2 ** b), 2 ** b - 1)
        return v
    if typ == "double":
        return rng.uniform(-1e3, 1e3) or 1.5
    if typ == "float":
        return rng.randint(-4000, 4000) / 8.0 or 0.5  # exactly representable in single precision
    if typ == "boolean":
        return True
    if typ == "string":
        return "".join(rng.choice("abcxyz_ 019") for _ in range(rng.randint(1, 12)))
    raise AssertionError(f"no generator for {typ}")


def filled(module_name, rng):
    """A message of cheetah.<module_name> with every field set to a non-default value."""
    cls = getattr(importlib.import_module(f"cheetah.{module_name}"), module_name)
    _, fields = parse_lcm(os.path.join(ROOT, "lcmtypes", module_name + ".lcm"))
    msg = cls()
    lengths = {}
    # Length fields first: every named dimension gets a small positive size.
    for typ, name, dims in fields:
        for d in dims:
            if not d.isdigit():
                lengths[d] = rng.randint(2, 4)
    for typ, name, dims in fields:
        if name in lengths:
            setattr(msg, name, lengths[name])
    for typ, name, dims in fields:
        if name in lengths:
            continue
        sizes = [int(d) if d.isdigit() else lengths[d] for d in dims]

        def build(level):
            if level == len(sizes):
                if typ in PRIMITIVES:
                    return value_of(typ, rng)
                nested = typ.split(".")[-1]
                return filled(nested, rng)
            if typ == "byte" and level == len(sizes) - 1:
                return bytes(rng.randint(1, 255) for _ in range(sizes[level]))
            return [build(level + 1) for _ in range(sizes[level])]

        setattr(msg, name, build(0))
    return msg, fields


def as_plain(value):
    """Nested lists / tuples / LCM structs as comparable plain Python values."""
    if isinstance(value, (list, tuple)):
        return [as_plain(v) for v in value]
    if isinstance(value, (bytes, bytearray)):
        return bytes(value)
    if hasattr(value, "__slots__"):
        return {k: as_plain(getattr(value, k)) for k in value.__slots__}
    return value


TYPE_NAMES = [os.path.splitext(os.path.basename(p))[0] for p in LCM_FILES]


def test_every_definition_has_a_python_type():
    assert TYPE_NAMES, "no .lcm files found"
    pkg = importlib.import_module("cheetah")
    for name in TYPE_NAMES:
        struct_name, _ = parse_lcm(os.path.join(ROOT, "lcmtypes", name + ".lcm"))
        assert struct_name == name, f"{name}.lcm defines {struct_name}"
        assert hasattr(pkg, name), f"cheetah.{name} not generated"


@pytest.mark.parametrize("name", TYPE_NAMES)
def test_round_trip(name):
    rng = random.Random(zlib.crc32(name.encode()))  # fixed seed per type
    msg, fields = filled(name, rng)
    cls = type(msg)
    assert sorted(cls.__slots__) == sorted(f[1] for f in fields), "generated fields differ from the .lcm file"
    data = msg.encode()
    back = cls.decode(data)
    assert as_plain(back) == as_plain(msg)
    assert back.encode() == data
    # Non-trivial: the message differs from a default one.
    assert as_plain(msg) != as_plain(cls())
    # A corrupted fingerprint is refused.
    with pytest.raises(ValueError):
        cls.decode(bytes([data[0] ^ 0xFF]) + data[1:])
