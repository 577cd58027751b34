#!/usr/bin/python3
"""The clients of bench/soak.sh: abusive Modbus/TCP clients, a good polling client and a
WebSocket viewer of the web view, each a loop until SIGTERM. Standard library only.

  soak_clients.py abuse MODE HOST:PORT [--pause-file F] [--stats F]
      MODE garbage: connect, send random bytes, read whatever comes, reconnect
           half:    a valid MBAP header and half its PDU, then silence until dropped (or 5 s)
           flood:   open up to --width connections at once, close them, again (within the
                    gateway's --max-clients)
           badreq:  well-formed requests the server must refuse: unknown function codes,
                    illegal addresses and counts (exception replies expected)
  soak_clients.py good HOST:PORT --stats F [--period-ms 100]
      FC4 input registers 0..39 and FC3 holding 100..144 every period: counts replies,
      exception replies and failures (timeouts, resets); --stats is written at exit.
  soak_clients.py ws HOST:PORT --stats F
      a WebSocket client of /ws: counts frames and bytes, reconnects when dropped.

With --pause-file, a client that sees the file closes its connections and idles until it is
gone (soak.sh counts descriptors with the abusers quiet).
"""
import argparse
import base64
import json
import os
import random
import signal
import socket
import struct
import sys
import time

stop = False


def on_term(*_):
    global stop
    stop = True


signal.signal(signal.SIGTERM, on_term)
signal.signal(signal.SIGINT, on_term)


def hostport(s):
    h, p = s.rsplit(":", 1)
    return h, int(p)


def paused(args):
    return args.pause_file and os.path.exists(args.pause_file)


def nap(s):
    end = time.monotonic() + s
    while not stop:
        left = end - time.monotonic()
        if left <= 0:
            break
        time.sleep(min(0.05, left))


def connect(addr, timeout=2.0):
    s = socket.create_connection(addr, timeout=timeout)
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    return s


def drain(s, t=0.05):
    s.settimeout(t)
    try:
        while s.recv(4096):
            pass
        return False  # closed by the server
    except socket.timeout:
        return True
    except OSError:
        return False


def mbap(tid, pdu, unit=1):
    return struct.pack(">HHHB", tid & 0xFFFF, 0, len(pdu) + 1, unit) + pdu


def abuse(args, st):
    addr = hostport(args.target)
    rnd = random.Random(args.seed)
    tid = 0
    while not stop:
        if paused(args):
            nap(0.2)
            continue
        try:
            if args.mode == "flood":
                socks = []
                for _ in range(rnd.randint(1, args.width)):
                    socks.append(connect(addr))
                    st["connects"] += 1
                nap(0.05)
                for s in socks:
                    s.close()
                nap(0.1)
                continue
            s = connect(addr)
            st["connects"] += 1
            end = time.monotonic() + rnd.uniform(1, 5)
            while not stop and not paused(args) and time.monotonic() < end:
                if args.mode == "garbage":
                    s.sendall(bytes(rnd.getrandbits(8) for _ in range(rnd.randint(1, 300))))
                elif args.mode == "half":
                    pdu = struct.pack(">BHH", 3, 0, 10)
                    s.sendall(mbap(tid, pdu)[: 7 + rnd.randint(0, len(pdu) - 1)])
                    tid += 1
                    st["sent"] += 1
                    # then silence: the server waits for the rest (idle timeout) or not
                    drain(s, 5.0)
                    break
                else:  # badreq
                    choice = rnd.randint(0, 3)
                    if choice == 0:
                        pdu = bytes([rnd.choice([0x07, 0x08, 0x11, 0x2B, 0x5A, 0x80 + 3])]) + b"\0\0"
                    elif choice == 1:
                        pdu = struct.pack(">BHH", 4, 60000, 10)     # illegal address
                    elif choice == 2:
                        pdu = struct.pack(">BHH", 3, 0, 2000)       # count beyond the spec
                    else:
                        pdu = struct.pack(">BHHB", 16, 0, 0, 0)     # write of zero registers
                    s.sendall(mbap(tid, pdu))
                    tid += 1
                    st["sent"] += 1
                    s.settimeout(1.0)
                    try:
                        r = s.recv(260)
                        if not r:
                            break
                        if len(r) >= 8 and r[7] & 0x80:
                            st["exceptions_seen"] += 1
                    except socket.timeout:
                        pass
                    nap(0.02)
                    continue
                st["sent"] += 1
                if not drain(s, 0.02):
                    break
                nap(0.02)
            s.close()
        except OSError:
            st["errors"] += 1
            nap(0.2)
        nap(0.05)


def read_regs(s, tid, fc, start, count):
    s.sendall(mbap(tid, struct.pack(">BHH", fc, start, count)))
    hdr = b""
    while len(hdr) < 7:
        chunk = s.recv(7 - len(hdr))
        if not chunk:
            raise ConnectionError("closed")
        hdr += chunk
    rtid, _, length, _ = struct.unpack(">HHHB", hdr)
    body = b""
    while len(body) < length - 1:
        chunk = s.recv(length - 1 - len(body))
        if not chunk:
            raise ConnectionError("closed")
        body += chunk
    if rtid != tid & 0xFFFF:
        raise ConnectionError(f"transaction id {rtid} for {tid}")
    return body[0] & 0x80 != 0


def good(args, st):
    addr = hostport(args.target)
    tid = 0
    s = None
    period = args.period_ms / 1000.0
    while not stop:
        t0 = time.monotonic()
        try:
            if s is None:
                s = connect(addr)
                s.settimeout(2.0)
                st["connects"] += 1
            for fc, start, count in ((4, 0, 40), (3, 100, 45)):
                tid += 1
                st["requests"] += 1
                if read_regs(s, tid, fc, start, count):
                    st["exceptions"] += 1
                else:
                    st["replies"] += 1
        except (OSError, ConnectionError) as e:
            st["failures"] += 1
            st["last_failure"] = str(e)
            if s is not None:
                s.close()
            s = None
        nap(max(0.0, period - (time.monotonic() - t0)))


def ws(args, st):
    addr = hostport(args.target)
    while not stop:
        try:
            s = connect(addr, 5.0)
            key = base64.b64encode(os.urandom(16)).decode()
            s.sendall((f"GET /ws HTTP/1.1\r\nHost: {args.target}\r\nUpgrade: websocket\r\n"
                       f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                       "Sec-WebSocket-Version: 13\r\n\r\n").encode())
            resp = b""
            while b"\r\n\r\n" not in resp:
                chunk = s.recv(4096)
                if not chunk:
                    raise ConnectionError("closed during handshake")
                resp += chunk
            if b" 101 " not in resp.split(b"\r\n", 1)[0]:
                raise ConnectionError(resp.split(b"\r\n", 1)[0].decode(errors="replace"))
            st["connects"] += 1
            s.settimeout(1.0)
            buf = resp.split(b"\r\n\r\n", 1)[1]
            while not stop:
                try:
                    chunk = s.recv(65536)
                except socket.timeout:
                    continue
                if not chunk:
                    raise ConnectionError("closed")
                buf += chunk
                st["bytes"] += len(chunk)
                # count whole frames (server frames are unmasked)
                while len(buf) >= 2:
                    n = buf[1] & 0x7F
                    off = 2
                    if n == 126:
                        if len(buf) < 4:
                            break
                        n = struct.unpack(">H", buf[2:4])[0]
                        off = 4
                    elif n == 127:
                        if len(buf) < 10:
                            break
                        n = struct.unpack(">Q", buf[2:10])[0]
                        off = 10
                    if len(buf) < off + n:
                        break
                    opcode, payload = buf[0] & 0x0F, buf[off:off + n]
                    buf = buf[off + n:]
                    if opcode == 0x9:  # ping: a viewer answers (masked, as a client must)
                        mask = os.urandom(4)
                        s.sendall(bytes([0x8A, 0x80 | len(payload)]) + mask
                                  + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))
                        st["pings"] = st.get("pings", 0) + 1
                    elif opcode == 0x8:
                        raise ConnectionError("close frame from the server")
                    else:
                        st["frames"] += 1
            s.close()
        except (OSError, ConnectionError) as e:
            st["failures"] += 1
            st["last_failure"] = str(e)
            st.setdefault("failure_log", [])
            if len(st["failure_log"]) < 20:
                st["failure_log"].append(f"{time.strftime('%H:%M:%S')} {e}")
            nap(1.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=["abuse", "good", "ws"])
    ap.add_argument("mode_or_target")
    ap.add_argument("target", nargs="?")
    ap.add_argument("--pause-file")
    ap.add_argument("--stats")
    ap.add_argument("--width", type=int, default=6)
    ap.add_argument("--period-ms", type=float, default=100.0)
    ap.add_argument("--seed", type=int, default=14)
    args = ap.parse_args()
    if args.kind == "abuse":
        args.mode = args.mode_or_target
        if args.mode not in ("garbage", "half", "flood", "badreq") or not args.target:
            ap.error("abuse MODE HOST:PORT, MODE one of garbage half flood badreq")
    else:
        args.target = args.mode_or_target
    st = {"connects": 0, "sent": 0, "errors": 0, "exceptions_seen": 0, "requests": 0,
          "replies": 0, "exceptions": 0, "failures": 0, "frames": 0, "bytes": 0}
    try:
        {"abuse": abuse, "good": good, "ws": ws}[args.kind](args, st)
    finally:
        if args.stats:
            with open(args.stats + ".tmp", "w") as f:
                json.dump(st, f)
            os.replace(args.stats + ".tmp", args.stats)


if __name__ == "__main__":
    sys.exit(main())
