"""Register words <-> value bytes per a register map entry, with Python's struct module only.

The independent (not the C++ codec) reference the pymodbus checks share: scripts/
gateway_pymodbus_check.py and tests/web/modbus_probe.py.
"""
import struct

WIDTH = {"BOOL": 1, "INT": 1, "UINT": 1, "DINT": 2, "UDINT": 2, "REAL": 2, "LREAL": 4}
FMT = {"INT": ">h", "UINT": ">H", "DINT": ">i", "UDINT": ">I", "REAL": ">f", "LREAL": ">d"}


def words_to_bytes(words, order):
    """Registers as sent -> big-endian value bytes, undoing the word order."""
    if order in ("CDAB", "DCBA"):
        words = list(reversed(words))
    raw = b"".join(struct.pack(">H", w) for w in words)
    if order in ("BADC", "DCBA"):
        raw = b"".join(raw[i:i + 2][::-1] for i in range(0, len(raw), 2))
    return raw


def bytes_to_words(raw, order):
    """Big-endian value bytes -> registers as sent, applying the word order."""
    if order in ("BADC", "DCBA"):
        raw = b"".join(raw[i:i + 2][::-1] for i in range(0, len(raw), 2))
    words = [struct.unpack(">H", raw[i:i + 2])[0] for i in range(0, len(raw), 2)]
    if order in ("CDAB", "DCBA"):
        words = list(reversed(words))
    return words
