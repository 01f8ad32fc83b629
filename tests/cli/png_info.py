#!/usr/bin/env python3
"""Prints `width height` of a PNG, or with --pixel X Y that pixel's RGBA; with --centre-differs exits 0
when the middle of the picture is not background (8-bit RGB/RGBA, non-interlaced: what CageLab
writes). Standard library only."""
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(path + ": not a PNG")
    pos, idat, width = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    return width, height, depth, colour, idat


def decode_rows(path, last_row):
    """The unfiltered rows 0..last_row, and the channels per pixel."""
    width, height, depth, colour, idat = read_png(path)
    channels = {2: 3, 6: 4}[colour]
    raw = zlib.decompress(idat)
    stride = width * channels
    prev = bytearray(stride)
    rows = []
    for row in range(last_row + 1):
        start = row * (stride + 1)
        kind = raw[start]
        line = bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        rows.append(line)
        prev = line
    return rows, channels


def pixel(path, x, y):
    rows, channels = decode_rows(path, y)
    px = rows[y][x * channels:(x + 1) * channels]
    return list(px) + ([255] if channels == 3 else [])


def centre_differs(path):
    """True when over a tenth of the middle quarter's pixels differ from the corner pixel (the
    background) by more than 16 in some channel: something is drawn there."""
    width, height, _, _, _ = read_png(path)
    rows, channels = decode_rows(path, height * 5 // 8)
    px = lambda x, y: tuple(rows[y][x * channels:x * channels + 3])
    bg = px(0, 0)
    centre = [px(x, y) for y in range(height * 3 // 8, height * 5 // 8) for x in range(width * 3 // 8, width * 5 // 8)]
    differ = sum(1 for p in centre if max(abs(p[j] - bg[j]) for j in range(3)) > 16)
    return differ > len(centre) // 10


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[2] == "--centre-differs":
        sys.exit(0 if centre_differs(sys.argv[1]) else 1)
    if len(sys.argv) == 5 and sys.argv[2] == "--pixel":
        print(*pixel(sys.argv[1], int(sys.argv[3]), int(sys.argv[4])))
    else:
        w, h, _, _, _ = read_png(sys.argv[1])
        print(w, h)
