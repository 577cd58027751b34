#!/usr/bin/env python3
"""Writes the seed corpora fuzz/corpus/<target>/seed_* from the project's real inputs.

Run from the repository root: python3 fuzz/make_corpus.py [WAMIT_DIR]. Idempotent: it rewrites
the seed_* files only; regression inputs of findings (fuzz/corpus/<target>/crash_*, named by what
they found) are kept. WAMIT_DIR (default ../shared/reference/wamit/fpso) holds the FPSO reference
files, cut here to a few frequencies and headings so each seed stays small.
"""
import glob
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")


def read(rel):
    with open(os.path.join(ROOT, rel), "rb") as f:
        return f.read()


def put(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "seed_" + name), "wb") as f:
        f.write(data)


def clear(target):
    for p in glob.glob(os.path.join(CORPUS, target, "seed_*")):
        os.remove(p)


# --- modbus: [map selector] + MBAP frames, as a PLC / mbpoll / the soft-PLC send them ---
def mbap(tid, pdu, unit=1):
    return struct.pack(">HHHB", tid, 0, len(pdu) + 1, unit) + pdu


def regs(*words):
    return b"".join(struct.pack(">H", w) for w in words)


def real_abcd(x):
    return struct.pack(">f", x)


def modbus():
    clear("modbus")
    read_ir = mbap(1, b"\x04" + regs(0, 40))  # plant block, FC04
    read_hr = mbap(2, b"\x03" + regs(0, 5))  # operator set-points
    # The soft-PLC's lockstep cycle: one FC23 writing 10..15 and reading 100..144.
    outs = real_abcd(0.25) + regs(7) + regs(0, 0) + regs(1)
    fc23 = mbap(3, b"\x17" + regs(100, 45, 10, 6) + bytes([12]) + outs)
    fc16 = mbap(4, b"\x10" + regs(0, 2) + b"\x04" + real_abcd(190.0))  # target_depth 190 m
    fc06 = mbap(5, b"\x06" + regs(4, 1))
    fc05 = mbap(6, b"\x05" + regs(0, 0xFF00))
    fc15 = mbap(7, b"\x0f" + regs(0, 10) + b"\x02\xff\x03")
    fc01 = mbap(8, b"\x01" + regs(0, 16))
    fc02 = mbap(9, b"\x02" + regs(0, 8))
    put("modbus", "fc04_plant_block", b"\x00" + read_ir)
    put("modbus", "fc03_setpoints", b"\x00" + read_hr)
    put("modbus", "fc23_lockstep_cycle", b"\x00" + fc23)
    put("modbus", "fc16_target_depth", b"\x00" + fc16)
    put("modbus", "fc06_fc05_fc15", b"\x00" + fc06 + fc05 + fc15)
    put("modbus", "fc01_fc02", b"\x00" + fc01 + fc02)
    put("modbus", "pipelined", b"\x00" + read_ir + read_hr + fc23 + read_ir[:5])
    put("modbus", "nan_write", b"\x00" + mbap(10, b"\x10" + regs(0, 2) + b"\x04" + b"\x7f\xc0\x00\x00"))
    put("modbus", "bad_function", b"\x00" + mbap(11, b"\x2b\x0e\x01\x00") + mbap(12, b"\x08" + regs(0, 0)))
    put("modbus", "gap_and_limits", b"\x00" + mbap(13, b"\x03" + regs(5, 5)) + mbap(14, b"\x04" + regs(0, 126)))
    put("modbus", "conformance_map", b"\x01" + mbap(15, b"\x03" + regs(0, 125)) +
        mbap(16, b"\x10" + regs(0, 3) + b"\x06" + regs(1, 2, 3)) + mbap(17, b"\x0f" + regs(0, 2000 % 1969) + bytes([4]) + b"\xff" * 4))


# --- regmap: the shipped maps and cut-down ones ---
def regmap():
    clear("regmap")
    full = read("config/register_map.yaml")
    put("regmap", "register_map.yaml", full)
    put("regmap", "conformance.yaml", read("config/maps/conformance.yaml"))
    lines = full.decode().splitlines(keepends=True)
    head = [l for l in lines if not l.lstrip().startswith("- {version")][:60]
    put("regmap", "register_map_head.yaml", "".join(head).encode())
    put("regmap", "bits_and_units.yaml", b"""map_version: 1
unit_id: 1
entries:
  - {name: status, table: input_register, address: 0, type: UINT, signal: plant_status, bits: [running, safe_state, brake]}
  - {name: depth, table: input_register, address: 1, type: INT, scale: 0.01, offset: -10, unit: m, signal: manifold_depth, min: 0, max: 300}
  - {name: valve, table: holding_register, address: 0, type: REAL, word_order: CDAB, unit: "%", signal: valve_cmd, access: RW}
  - {name: scratch, kind: memory, table: coil, address: 0, count: 16}
  - {name: map_version, table: input_register, address: 29, type: UINT, signal: map_version}
""")


# --- scenario: overlays of the shipped cases (small), and one full case ---
def scenario():
    clear("scenario")
    for rel in ["config/scenarios/case_1-3_fault_freeze.yaml",
                "config/scenarios/case_1-3_fault_link_close.yaml",
                "config/scenarios/case_1-3_dnv.yaml",
                "config/scenarios/paper/case_1-3.yaml",
                "config/scenarios/realistic/case_1-4.yaml",
                "config/scenarios/case_1-3.yaml"]:
        data = read(rel)
        # The fuzz input stands for a file in config/scenarios/: bases are relative to it.
        data = data.replace(b"base: ../", b"base: ")
        put("scenario", rel.replace("config/scenarios/", "").replace("/", "_"), data)


# --- wamit: the FPSO reference cut to 3 periods and 3 headings, NUL-separated ---
def wamit(src):
    clear("wamit")
    if not os.path.isdir(src):
        print(f"make_corpus: {src} missing: wamit seeds not written", file=sys.stderr)
        return
    def f(ext):
        with open(os.path.join(src, "fpso" + ext), "rb") as fh:
            return fh.read()
    out = b"".join(l for l in f(".out").splitlines(keepends=True)
                   if b"Volumes (VOLX" in l or b"Center of Buoyancy" in l)
    def cut(data, periods, headings):
        keep = []
        for l in data.splitlines(keepends=True):
            t = l.split()
            if not t:
                continue
            per = float(t[0])
            if per not in periods:
                continue
            if headings is not None and float(t[1]) not in headings:
                continue
            keep.append(l)
        return b"".join(keep)
    one = f(".1")
    periods_all = sorted({float(l.split()[0]) for l in one.splitlines() if l.split()})
    finite = [p for p in periods_all if p > 0]
    periods = {-1.0, 0.0, finite[0], finite[len(finite) // 2], finite[-1]}
    headings = {0.0, 90.0, 180.0}
    parts = [f(".gdf"), out, f(".frc"), f(".hst"), cut(one, periods, None),
             cut(f(".3"), periods, headings), cut(f(".4"), periods, {90.0})]
    put("wamit", "fpso_cut", b"\0".join(parts))
    # Without the y-symmetry (ISY 0): no mirrored headings.
    gdf = parts[0].replace(b"0  1               ISX  ISY", b"0  0               ISX  ISY")
    put("wamit", "fpso_cut_isy0", b"\0".join([gdf] + parts[1:]))


# --- st: the shipped programs, the golden programs and the diagnostics' sources ---
def st():
    for t in ("st_compile", "st_engine"):
        clear(t)
    both = {"ahc_main_with_cont_c.st": read("iec_programs/cont_c.st") + read("iec_programs/ahc_main.st"),
            "cont_c.st": read("iec_programs/cont_c.st")}
    s7 = b"".join(read(p[len(ROOT) + 1:]) for p in sorted(glob.glob(os.path.join(ROOT, "iec_programs/s7/*.scl"))))
    both["s7_program.scl"] = s7
    for p in sorted(glob.glob(os.path.join(ROOT, "tests/plc_emulator/golden/*.st"))):
        both["golden_" + os.path.basename(p)] = read(p[len(ROOT) + 1:])
    for t in ("st_compile", "st_engine"):
        for name, data in both.items():
            put(t, name, data)
    errs = sorted(glob.glob(os.path.join(ROOT, "tests/plc_emulator/golden/errors/*.st")))
    for p in errs[:20]:
        put("st_compile", "error_" + os.path.basename(p), read(p[len(ROOT) + 1:]))
    for p in sorted(glob.glob(os.path.join(ROOT, "tests/plc_emulator/scl_corpus/*/*.scl")))[:6]:
        put("st_engine", "scl_corpus_" + os.path.basename(p), read(p[len(ROOT) + 1:]))
    # Faults: the engine must stop, not crash.
    put("st_engine", "fault_loop.st", b"PROGRAM p\nVAR i : INT; END_VAR\nWHILE TRUE DO i := i + 1; END_WHILE;\nEND_PROGRAM\n")
    put("st_engine", "fault_div.st", b"PROGRAM p\nVAR a : DINT := 1; b : DINT; END_VAR\na := a / b;\nEND_PROGRAM\n")
    put("st_engine", "fault_index.st", b"PROGRAM p\nVAR a : ARRAY[1..3] OF INT; i : INT := 7; END_VAR\na[i] := 1;\nEND_PROGRAM\n")


# --- web: [flags] + HTTP requests a browser and tools send, then WebSocket control messages ---
def web():
    clear("web")
    def req(target, method="GET", extra=b""):
        return (method.encode() + b" " + target.encode() + b" HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n" + extra + b"\r\n")
    put("web", "index", b"\x03" + req("/") + req("/assets/main.js") + req("/api/info"))
    put("web", "api_state_head", b"\x02" + req("/api/state", "HEAD") + req("/api/nope"))
    put("web", "traversal", b"\x03" + req("/../secret.txt") + req("/%2e%2e/secret.txt") + req("/leak.txt") + req("/assets/%2E%2E%2Fleak.txt"))
    put("web", "bad_escape_and_method", b"\x01" + req("/a%zz") + req("/", "POST", b"Content-Length: 4\r\n") + b"abcd")
    put("web", "no_front_end", b"\x00" + req("/index.html") + req("/main.js"))
    ws = (b"GET /ws HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
          b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
          b"Origin: http://127.0.0.1:8080\r\n\r\n")
    msgs = [b'{"type":"write","name":"target_depth","value":190,"id":1}',
            b'{"type":"write","name":"ahc_mode","value":2,"id":"a"}',
            b'{"type":"write","name":"lowering_speed","value":null}',
            b'{"type":"write","name":"valve_cmd","value":0.5}',
            b'{"type":"hello"}', b'[1,2', b'{"type":"write","name":"target_depth","value":1e400}']
    put("web", "ws_control", b"\x06" + ws + b"\0".join(msgs))
    put("web", "ws_cross_site", b"\x06" + ws.replace(b"http://127.0.0.1:8080", b"http://evil.example") + msgs[0])
    put("web", "ws_rebinding", b"\x06" + ws.replace(b"127.0.0.1:8080", b"evil.example:8080") + msgs[0])
    put("web", "chunked_keepalive", b"\x03" + b"GET /api/info HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n3\r\nabc\r\n0\r\n\r\n" + req("/", extra=b"Connection: close\r\n"))


if __name__ == "__main__":
    wamit_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "..", "shared", "reference", "wamit", "fpso")
    modbus()
    regmap()
    scenario()
    wamit(wamit_dir)
    st()
    web()
