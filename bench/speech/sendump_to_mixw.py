#!/usr/bin/env python3
"""Writes a PocketSphinx model's quantized mixture weights (`sendump`) as the
Sphinx-3 `mixture_weights` file sphinxtrain's bw and map_adapt read.

Debian's en-us model ships only the sendump; sphinxtrain's own converter
(python/cmusphinx/sendump.py) is Python 2. Each weight is a byte b meaning
1.0001 ** -(b << mixw_shift), stored per stream, per density, per senone.

Usage: sendump_to_mixw.py SENDUMP MIXTURE_WEIGHTS
"""
import array
import struct
import sys


def main(src, dst):
    data = open(src, "rb").read()
    at = 0
    order = "<"

    def u32():
        nonlocal at, order
        (n,) = struct.unpack_from(order + "I", data, at)
        if n > 65536 and order == "<":
            order = ">"
            (n,) = struct.unpack_from(order + "I", data, at)
        at += 4
        return n

    def text():
        nonlocal at
        n = u32()
        if n == 0:
            return None
        s = data[at:at + n - 1].decode("ascii", "replace")
        at += n
        return s

    text()  # the title
    header = {}
    while (line := text()) is not None:
        key, _, value = line.partition(" ")
        header[key] = value.strip()
    if int(header.get("cluster_count", "0")) != 0:
        sys.exit(f"{src}: a clustered sendump (cluster_count {header['cluster_count']}) is not supported")
    shift = int(header.get("mixw_shift", "10"))
    streams = int(header["feature_count"])
    densities = u32()
    senones = u32()
    weights = array.array("f", bytes(4 * senones * streams * densities))
    for f in range(streams):
        for d in range(densities):
            row = data[at:at + senones]
            if len(row) != senones:
                sys.exit(f"{src}: truncated")
            at += senones
            for s, b in enumerate(row):
                weights[(s * streams + f) * densities + d] = 1.0001 ** -(b << shift)
    if sys.byteorder != "little":
        weights.byteswap()
    counts = struct.pack("<IIII", senones, streams, densities, senones * streams * densities)
    checksum = 0  # sphinxbase bio.c: over the counts and the floats as 32-bit words
    for (word,) in struct.iter_unpack("<I", counts + weights.tobytes()):
        checksum = ((((checksum << 20) | (checksum >> 12)) & 0xFFFFFFFF) + word) & 0xFFFFFFFF
    head = b"s3\nversion 1.0\nchksum0 yes\n"
    pad = (len(head) + len(b"endhdr\n")) & 3
    head += b" " * ((4 - pad) if pad else 0) + b"endhdr\n"
    with open(dst, "wb") as out:
        out.write(head + struct.pack("<I", 0x11223344) + counts + weights.tobytes() + struct.pack("<I", checksum))
    print(f"{dst}: {senones} senones x {streams} streams x {densities} densities")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
