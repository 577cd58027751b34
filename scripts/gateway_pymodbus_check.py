#!/usr/bin/python3
"""Independent Modbus client check of a running `hils gateway`, with pymodbus.

Reads every mapped entry of a register map, decodes it per the map's type / word order / scale /
unit with Python's struct module and its own unit table, round-trips writes, and provokes each
exception code. Prints one JSON object on stdout:
  {"values": {name: si_value}, "writes": {...}, "exceptions": {...}}
Exit code 2 if pymodbus is missing (the C++ test then skips), 1 on a connection failure.
Usage: gateway_pymodbus_check.py --port N --map config/register_map.yaml
"""
import argparse
import math
import struct
import sys

try:
    import yaml
    from pymodbus.client import ModbusTcpClient
    from pymodbus.pdu import ExceptionResponse
except ImportError as e:  # pragma: no cover
    print(f"skip: {e}", file=sys.stderr)
    sys.exit(2)

from regmap_words import FMT, WIDTH, bytes_to_words, words_to_bytes  # noqa: E402  (same folder)

# edge = si * factor
UNITS = {"": 1.0, "1": 1.0, "%": 100.0, "s": 1.0, "ms": 1e3, "m": 1.0, "mm": 1e3, "cm": 1e2,
         "m/s": 1.0, "mm/s": 1e3, "m/min": 60.0, "rad": 1.0, "mrad": 1e3,
         "deg": 180.0 / math.pi, "rad/s": 1.0, "deg/s": 180.0 / math.pi, "N": 1.0, "kN": 1e-3,
         "MN": 1e-6, "Pa": 1.0, "kPa": 1e-3, "bar": 1e-5, "MPa": 1e-6}


def decode(e, words):
    raw = struct.unpack(FMT[e["type"]], words_to_bytes(words, e.get("word_order", "ABCD")))[0]
    edge = raw * e.get("scale", 1.0) + e.get("offset", 0.0)
    return edge / UNITS[e.get("unit", "")]


def encode(e, si):
    edge = si * UNITS[e.get("unit", "")]
    raw = (edge - e.get("offset", 0.0)) / e.get("scale", 1.0)
    if e["type"] not in ("REAL", "LREAL"):
        raw = int(round(raw))
    return bytes_to_words(struct.pack(FMT[e["type"]], raw), e.get("word_order", "ABCD"))


def exc_code(rr):
    return rr.exception_code if isinstance(rr, ExceptionResponse) else 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--map", required=True)
    args = ap.parse_args()
    with open(args.map) as f:
        entries = yaml.safe_load(f)["entries"]
    c = ModbusTcpClient("127.0.0.1", port=args.port, timeout=3)
    if not c.connect():
        print("cannot connect", file=sys.stderr)
        return 1
    out = {"values": {}, "writes": {}, "exceptions": {}}
    for e in entries:
        if e.get("kind") == "memory":
            continue
        t, a, n = e["table"], e["address"], WIDTH[e["type"]]
        if t == "coil":
            rr = c.read_coils(a, 1, slave=1)
            out["values"][e["name"]] = float(rr.bits[0])
        elif t == "discrete_input":
            rr = c.read_discrete_inputs(a, 1, slave=1)
            out["values"][e["name"]] = float(rr.bits[0])
        else:
            read = c.read_input_registers if t == "input_register" else c.read_holding_registers
            rr = read(a, n, slave=1)
            if rr.isError():
                out["values"][e["name"]] = f"error {rr}"
                continue
            out["values"][e["name"]] = decode(e, rr.registers)
    by_name = {e["name"]: e for e in entries}
    # Writes round-trip (FC16 for 32-bit values, FC06 for 16-bit).
    for name, si in (("valve_cmd", -0.125), ("target_depth", 150.5), ("lowering_speed", 0.2)):
        if name not in by_name:
            continue
        e = by_name[name]
        w = c.write_registers(e["address"], encode(e, si), slave=1)
        rr = c.read_holding_registers(e["address"], WIDTH[e["type"]], slave=1)
        out["writes"][name] = {"ok": not w.isError(), "read_back": decode(e, rr.registers)}
    if "plc_heartbeat" in by_name:
        e = by_name["plc_heartbeat"]
        c.write_register(e["address"], 4242, slave=1)
        out["writes"]["plc_heartbeat"] = {
            "read_back": c.read_holding_registers(e["address"], 1, slave=1).registers[0]}
    # Exception codes where the spec says.
    ex = out["exceptions"]
    ex["fc07_read_exception_status"] = exc_code(c.read_exception_status(slave=1))  # 01
    ex["fc22_mask_write"] = exc_code(c.mask_write_register(0, 0xFFFF, 0, slave=1))  # 01
    ex["fc04_quantity_126"] = exc_code(c.read_input_registers(0, 126, slave=1))  # 03
    ex["fc03_unmapped_9000"] = exc_code(c.read_holding_registers(9000, 1, slave=1))  # 02
    ex["fc01_quantity_2001"] = exc_code(c.read_coils(0, 2001, slave=1))  # 03
    if "valve_cmd" in by_name:
        e = by_name["valve_cmd"]
        ex["fc16_valve_150pct"] = exc_code(c.write_registers(e["address"], encode(e, 1.5), slave=1))
        rr = c.read_holding_registers(e["address"], 2, slave=1)
        ex["valve_after_refused_write"] = decode(e, rr.registers)
    c.close()
    for k, v in out["values"].items():
        print(f"value {k} {v!r}")
    for k, v in out["writes"].items():
        print(f"write {k} {int(v.get('ok', True))} {v['read_back']!r}")
    for k, v in out["exceptions"].items():
        print(f"exception {k} {v!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
