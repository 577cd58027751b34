#!/usr/bin/python3
"""Independent Modbus reference for the browser tests, with pymodbus (only /usr/bin/python3 has it).

Optionally advances a lockstep gateway (--steps N writes of step_request, with a wall-clock pause
of --pause-ms after every --chunk of them, so a watching page sees the plant move) and writes entries
(--write NAME=VALUE, VALUE in the map's unit), then reads every mapped entry of the register map
and prints one JSON object: {"entries": {name: {"words": [...], "value": v}}, "steps": N}.
`words` are the raw registers (0/1 for bits) as Modbus returns them; `value` is decoded per the
map's type, word order, scale and offset, in the map's (edge) unit, with Python's struct module.
Exit 2 if pymodbus or yaml is missing (the caller skips), 1 on a connection or Modbus error.
"""
import argparse
import json
import os
import struct
import sys
import time

try:
    import yaml
    from pymodbus.client import ModbusTcpClient
except ImportError as e:  # pragma: no cover
    print(f"skip: {e}", file=sys.stderr)
    sys.exit(2)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from regmap_words import FMT, WIDTH, bytes_to_words, words_to_bytes  # noqa: E402


def decode(e, words):
    if e["type"] == "BOOL":
        return float(words[0])
    raw = struct.unpack(FMT[e["type"]], words_to_bytes(words, e.get("word_order", "ABCD")))[0]
    return raw * e.get("scale", 1.0) + e.get("offset", 0.0)


def encode(e, edge):
    raw = (edge - e.get("offset", 0.0)) / e.get("scale", 1.0)
    if e["type"] not in ("REAL", "LREAL"):
        raw = int(round(raw))
    return bytes_to_words(struct.pack(FMT[e["type"]], raw), e.get("word_order", "ABCD"))


def check(rr, what):
    if rr.isError():
        raise RuntimeError(f"{what}: {rr}")
    return rr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--map", required=True)
    ap.add_argument("--steps", type=int, default=0, help="step_request writes before reading")
    ap.add_argument("--chunk", type=int, default=0, help="pause after every CHUNK steps")
    ap.add_argument("--pause-ms", type=float, default=0.0, help="the pause, ms (wall)")
    ap.add_argument("--write", action="append", default=[], help="NAME=VALUE (map unit)")
    args = ap.parse_args()
    with open(args.map) as f:
        entries = [e for e in yaml.safe_load(f)["entries"] if e.get("kind") != "memory"]
    by_name = {e["name"]: e for e in entries}
    c = ModbusTcpClient("127.0.0.1", port=args.port, timeout=5)
    if not c.connect():
        print(f"cannot connect to 127.0.0.1:{args.port}", file=sys.stderr)
        return 1
    try:
        for w in args.write:
            name, value = w.split("=", 1)
            e = by_name[name]
            check(c.write_registers(e["address"], encode(e, float(value)), slave=1), f"write {w}")
        if args.steps:
            a = by_name["step_request"]["address"]
            for i in range(args.steps):
                check(c.write_register(a, (i + 1) & 0xFFFF, slave=1), "step_request")
                if args.chunk and (i + 1) % args.chunk == 0:
                    time.sleep(args.pause_ms * 1e-3)
        out = {}
        for e in entries:
            t, a = e["table"], e["address"]
            if t in ("coil", "discrete_input"):
                read = c.read_coils if t == "coil" else c.read_discrete_inputs
                words = [int(check(read(a, 1, slave=1), e["name"]).bits[0])]
            else:
                read = c.read_input_registers if t == "input_register" else c.read_holding_registers
                words = list(check(read(a, WIDTH[e["type"]], slave=1), e["name"]).registers)
            out[e["name"]] = {"words": words, "value": decode(e, words)}
    except RuntimeError as err:
        print(err, file=sys.stderr)
        return 1
    finally:
        c.close()
    json.dump({"entries": out, "steps": args.steps}, sys.stdout)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
