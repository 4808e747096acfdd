#!/usr/bin/env python3
"""Seed inputs of the result-file fuzzers (fuzz_result_bytes.cpp, fuzz_result_values.cpp).

Usage: make_result_seeds.py BASES OUT_BYTES OUT_VALUES TOML...
BASES = the number of base files (HMCO_FUZZ_RESULT_FILES); the TOML files become config_toml texts.
The input formats are described at the top of each fuzzer's source.
"""
import pathlib
import struct
import sys


def write(directory, name, data):
    (directory / name).write_bytes(bytes(data))


def main():
    bases = int(sys.argv[1])
    out_bytes, out_values = pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
    tomls = [pathlib.Path(p) for p in sys.argv[4:]]
    out_bytes.mkdir(parents=True, exist_ok=True)
    out_values.mkdir(parents=True, exist_ok=True)

    def edit(op, offset, value):
        return bytes([op]) + struct.pack("<I", offset)[:3] + bytes([value])

    for b in range(bases):
        # fuzz_result_bytes: byte 1 is the mode (bit 0 re-stamp, bit 1 fix HDF5's checksums)
        write(out_bytes, f"b{b}_unchanged", [b, 0])
        write(out_bytes, f"b{b}_restamped", [b, 1])
        # a byte in the user block's text, its padding, the HDF5 superblock, the middle; truncation,
        # extension, an insertion and a copy
        for i, (op, offset, value) in enumerate([(0, 14, ord("0")), (0, 200, 1), (1, 512, 0x40), (1, 30000, 1),
                                                  (4, 60000, 0), (5, 0, 7), (2, 4096, 0), (6, 20000, 31)]):
            write(out_bytes, f"b{b}_edit{i}", bytes([b, 0]) + edit(op, offset, value))
            write(out_bytes, f"b{b}_edit{i}_restamped", bytes([b, 1]) + edit(op, offset, value))
        # inside HDF5's metadata structures (region pick in bits 0-7, byte in bits 8-23), checksums fixed
        for region in range(0, 64, 3):
            for i, (op, at, value) in enumerate([(7, 5, 0xff), (8, 40, 0x01), (7, 300, 0x00), (8, 1000, 0x80)]):
                write(out_bytes, f"b{b}_meta{region}_{i}", bytes([b, 3]) + edit(op, region | (at << 8), value))

        write(out_values, f"b{b}_unchanged", [b])
        # one simple instance of every op
        ops = [
            bytes([0, 3, 0]) + struct.pack("<I", 0) + bytes([4]) + struct.pack("<Q", 1000),   # n_updates[0] = huge
            bytes([0, 0, 0]) + struct.pack("<I", 1) + bytes([1]) + struct.pack("<Q", 7),      # status[1] = 7
            bytes([0, 8, 0x80]) + bytes([0]) + struct.pack("<Q", 0),                           # theta = NaN
            bytes([0, 7, 1]) + struct.pack("<II", 0, 1) + bytes([3]) + struct.pack("<Q", 0),  # theta_final ±inf
            bytes([1, 9, 0, 5, 3]),                                                           # grad as float32? (same shape)
            bytes([1, 15, 2, 2, 1, 5]),                                                       # run dimension 1-D of 5
            bytes([2, 3]), bytes([3, 10, 2, 0x40 | 2]),                                       # root attributes
            bytes([5, 200, 0x80, 0]) + struct.pack("<H", 8) + b"scenario",                    # an axis' config_key
            bytes([6, 8, 1, 1, 1]), bytes([7, 8, 9, 0]), bytes([7, 3, 2, 1]),
        ]
        # 8: an external link over theta, a soft link, a group, external data, a virtual dataset, a filter
        ops += [bytes([8, 8, 0x80 | k]) for k in range(6)] + [bytes([8, 200, k]) for k in range(6)]
        # 9: HDF5's metadata bytes after the edits, alone and after an HDF5 edit
        ops += [bytes([9]) + struct.pack("<HH", region, offset) + bytes([how, value])
                for region, offset, how, value in [(0, 5, 1, 0x40), (3, 100, 0, 0), (7, 17, 3, 0xff), (11, 800, 2, 1),
                                                   (20, 2000, 1, 0x08), (33, 64, 0, 0xff)]]
        ops.append(bytes([0, 3, 0]) + struct.pack("<I", 0) + bytes([4]) + struct.pack("<Q", 1000) +
                   bytes([9]) + struct.pack("<HH", 2, 9, ) + bytes([1, 0x10]))
        for i, op in enumerate(ops):
            write(out_values, f"b{b}_op{i}", bytes([b]) + op)
        for t in tomls:
            text = t.read_bytes()[:8191]
            write(out_values, f"b{b}_toml_{t.stem}", bytes([b, 4, 0, 0]) + struct.pack("<H", len(text)) + text)


if __name__ == "__main__":
    main()
