#!/usr/bin/env python3
"""The image fuzz target's seeds (tests/fuzz/corpus/image/), with the standard library
only: valid PNGs of every color type, depth and interlace, valid JPEGs (baseline and
progressive, color and grey, through a small DCT encoder of its own), and the hostile
files the checks refuse (truncated, a bad CRC, no IEND, an inflate bomb, headers that
declare 16384 x 16384 px, JPEGs that end before their EOI or after their headers).
Deterministic. tools/fuzz_seeds.py calls write_image_seeds(); run alone it writes
them to the folder given: tools/image_seeds.py DIR."""
import heapq
import math
import pathlib
import struct
import sys
import zlib


# ---- PNG --------------------------------------------------------------------------------

def png_chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]


def png_rows(width, height, pixel, channels, depth, interlace):
    """The filtered (filter 0) rows, packed MSB first, for the whole image or each pass."""
    out = bytearray()
    for x0, y0, dx, dy in ADAM7 if interlace else [(0, 0, 1, 1)]:
        xs, ys = range(x0, width, dx), range(y0, height, dy)
        if not xs or not ys:
            continue
        for y in ys:
            out.append(0)
            acc, bits = 0, 0
            for x in xs:
                for s in pixel(x, y)[:channels]:
                    if depth == 16:
                        out += s.to_bytes(2, "big")
                        continue
                    acc, bits = acc << depth | s & ((1 << depth) - 1), bits + depth
                    if bits == 8:
                        out.append(acc)
                        acc, bits = 0, 0
            if bits:
                out.append(acc << (8 - bits) & 0xFF)
    return bytes(out)


def png(width, height, pixel, color=2, depth=8, interlace=False, before_idat=b"", idat_parts=1):
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[color]
    stream = zlib.compress(png_rows(width, height, pixel, channels, depth, interlace), 9)
    out = b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, color, 0, 0,
                                                                int(interlace)))
    if color == 3:
        out += png_chunk(b"PLTE", bytes(v for i in range(256) for v in (i, 255 - i, (7 * i) & 255)))
    out += before_idat
    step = -(-len(stream) // idat_parts)
    for at in range(0, len(stream), step):
        out += png_chunk(b"IDAT", stream[at:at + step])
    return out + png_chunk(b"IEND", b"")


def png_with_stream(width, height, stream):
    """An 8-bit RGB header of width x height and `stream` as its one IDAT."""
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            png_chunk(b"IDAT", stream) + png_chunk(b"IEND", b""))


def zeros_stream(rows, row_bytes):
    c = zlib.compressobj(9)
    row = bytes(row_bytes)
    return b"".join(c.compress(row) for _ in range(rows)) + c.flush()


# ---- JPEG -------------------------------------------------------------------------------

ZIGZAG = [0, 1, 8, 16, 9, 2, 3, 10, 17, 24, 32, 25, 18, 11, 4, 5, 12, 19, 26, 33, 40, 48, 41, 34, 27, 20, 13, 6, 7,
          14, 21, 28, 35, 42, 49, 56, 57, 50, 43, 36, 29, 22, 15, 23, 30, 37, 44, 51, 58, 59, 52, 45, 38, 31, 39, 46,
          53, 60, 61, 54, 47, 55, 62, 63]
QUANT = [1 + 2 * ((i % 8) + (i // 8)) for i in range(64)]  # natural order


def fdct(block):
    out = [0.0] * 64
    for v in range(8):
        for u in range(8):
            s = sum(block[y * 8 + x] * math.cos((2 * x + 1) * u * math.pi / 16) * math.cos((2 * y + 1) * v * math.pi / 16)
                    for y in range(8) for x in range(8))
            out[v * 8 + u] = s * (1 / math.sqrt(2) if u == 0 else 1) * (1 / math.sqrt(2) if v == 0 else 1) / 4
    return out


def category(v):
    return abs(v).bit_length()


def value_bits(v, n):
    return v if v >= 0 else v + (1 << n) - 1


class Huffman:
    """Canonical codes from symbol counts, with the all-ones code left free (a reserved
    symbol of count 1), as JPEG requires; small images never need more than 16 bits."""

    def __init__(self, freq):
        heap = [(f, i, [s]) for i, (s, f) in enumerate(sorted(freq.items()))] + [(1, -1, [None])]
        heapq.heapify(heap)
        lengths = {s: 0 for s in list(freq) + [None]}
        counter = len(heap)
        while len(heap) > 1:
            f1, _, a = heapq.heappop(heap)
            f2, _, b = heapq.heappop(heap)
            for s in a + b:
                lengths[s] += 1
            heapq.heappush(heap, (f1 + f2, counter, a + b))
            counter += 1
        del lengths[None]
        assert max(lengths.values()) <= 16
        self.symbols = sorted(lengths, key=lambda s: (lengths[s], s))
        self.bits = [sum(1 for s in self.symbols if lengths[s] == n) for n in range(1, 17)]
        self.codes, code, prev = {}, 0, lengths[self.symbols[0]]
        for s in self.symbols:
            code <<= lengths[s] - prev
            prev = lengths[s]
            self.codes[s] = (code, lengths[s])
            code += 1

    def segment(self, table_class):
        body = bytes([table_class << 4]) + bytes(self.bits) + bytes(self.symbols)
        return b"\xff\xc4" + struct.pack(">H", len(body) + 2) + body


class BitWriter:
    def __init__(self):
        self.out, self.acc, self.n = bytearray(), 0, 0

    def put(self, value, n):
        for i in range(n - 1, -1, -1):
            self.acc, self.n = self.acc << 1 | (value >> i) & 1, self.n + 1
            if self.n == 8:
                self.out += b"\xff\x00" if self.acc == 0xFF else bytes([self.acc])
                self.acc, self.n = 0, 0

    def flush(self):
        while self.n:
            self.put(1, 1)
        return bytes(self.out)


def dc_codes(blocks):
    prev, out = 0, []
    for b in blocks:
        n = category(b[0] - prev)
        out.append([(n, value_bits(b[0] - prev, n), n)])
        prev = b[0]
    return out


def ac_codes(block):
    out, run = [], 0
    for v in block[1:]:
        if v == 0:
            run += 1
            continue
        while run > 15:
            out.append((0xF0, 0, 0))
            run -= 16
        n = category(v)
        out.append((run << 4 | n, value_bits(v, n), n))
        run = 0
    return out + [(0x00, 0, 0)] if run else out


def count(code_lists):
    f = {}
    for codes in code_lists:
        for s, _, _ in codes:
            f[s] = f.get(s, 0) + 1
    return f


def entropy(code_lists, table):
    w = BitWriter()
    for codes in code_lists:
        for s, extra, n in codes:
            w.put(*table.codes[s])
            w.put(extra, n)
    return w.flush()


def jpeg(width, height, pixel, grey=False, progressive=False, extra=b""):
    """A 4:4:4 (or grey) JPEG of pixel(x, y) -> (r, g, b): baseline, or progressive with
    one DC scan and one AC scan per component (spectral selection only)."""
    ncomp, bw, bh = 1 if grey else 3, (width + 7) // 8, (height + 7) // 8

    def sample(c, x, y):
        r, g, b = pixel(min(x, width - 1), min(y, height - 1))[:3]
        if grey or c == 0:
            return 0.299 * r + 0.587 * g + 0.114 * b
        if c == 1:
            return -0.168736 * r - 0.331264 * g + 0.5 * b + 128
        return 0.5 * r - 0.418688 * g - 0.081312 * b + 128

    comps = []
    for c in range(ncomp):
        blocks = []
        for by in range(bh):
            for bx in range(bw):
                coeffs = fdct([sample(c, bx * 8 + i % 8, by * 8 + i // 8) - 128 for i in range(64)])
                blocks.append([int(round(coeffs[ZIGZAG[k]] / QUANT[ZIGZAG[k]])) for k in range(64)])
        comps.append(blocks)
    body = struct.pack(">BHHB", 8, height, width, ncomp) + b"".join(bytes([c + 1, 0x11, 0]) for c in range(ncomp))
    out = (b"\xff\xd8" + extra + b"\xff\xdb\x00\x43\x00" + bytes(QUANT[z] for z in ZIGZAG) +
           (b"\xff\xc2" if progressive else b"\xff\xc0") + struct.pack(">H", len(body) + 2) + body)

    def sos(cs, ss, se):
        b = bytes([len(cs)]) + b"".join(bytes([c + 1, 0]) for c in cs) + bytes([ss, se, 0])
        return b"\xff\xda" + struct.pack(">H", len(b) + 2) + b

    dc = [dc_codes(blocks) for blocks in comps]
    ac = [[ac_codes(b) for b in blocks] for blocks in comps]
    if progressive:
        dcs = [dc[c][i][0:1] for i in range(bw * bh) for c in range(ncomp)]
        dct = Huffman(count(dcs))
        out += dct.segment(0) + sos(range(ncomp), 0, 0) + entropy(dcs, dct)
        for c in range(ncomp):
            act = Huffman(count(ac[c] + [[(0x00, 0, 0)]]))
            out += act.segment(1) + sos([c], 1, 63) + entropy(ac[c], act)
        return out + b"\xff\xd9"
    dct = Huffman(count(dc[c][i] for c in range(ncomp) for i in range(bw * bh)))
    act = Huffman(count([a for blocks in ac for a in blocks] + [[(0x00, 0, 0)]]))
    w = BitWriter()
    for i in range(bw * bh):
        for c in range(ncomp):
            for table, codes in ((dct, dc[c][i]), (act, ac[c][i])):
                for s, extra, n in codes:
                    w.put(*table.codes[s])
                    w.put(extra, n)
    return out + dct.segment(0) + act.segment(1) + sos(range(ncomp), 0, 63) + w.flush() + b"\xff\xd9"


def with_size(jpeg_bytes, width, height):
    """The same JPEG with its frame header saying width x height."""
    at = max(jpeg_bytes.find(b"\xff\xc0"), jpeg_bytes.find(b"\xff\xc2"))
    return jpeg_bytes[:at + 5] + struct.pack(">HH", height, width) + jpeg_bytes[at + 9:]


def after_headers(jpeg_bytes):
    """The JPEG up to the end of its first scan header, then its EOI: no image data."""
    at = jpeg_bytes.find(b"\xff\xda")
    return jpeg_bytes[:at + 2 + struct.unpack(">H", jpeg_bytes[at + 2:at + 4])[0]] + b"\xff\xd9"


# ---- The seeds --------------------------------------------------------------------------

def gradient(x, y):
    return ((x * 9) & 255, (y * 13) & 255, ((x + y) * 5) & 255, (x * y) & 255)


def hostile_files():
    """The files the checks refuse, each named for what is wrong with it."""
    good = png(40, 30, gradient)
    idat = good.find(b"IDAT") - 4
    idat_end = idat + 12 + struct.unpack(">I", good[idat:idat + 4])[0]
    bad_crc = bytearray(good)
    bad_crc[idat_end - 1] ^= 0x01
    photo = jpeg(32, 24, gradient)
    small = jpeg(8, 8, lambda x, y: (128, 128, 128))
    small_progressive = jpeg(8, 8, lambda x, y: (128, 128, 128), progressive=True)
    return {
        "png-truncated.png": good[:len(good) // 2],
        "png-bad-crc.png": bytes(bad_crc),
        "png-no-iend.png": good[:-12],
        "png-inflate-bomb.png": png_with_stream(64, 64, zeros_stream(1000, 193)),
        "png-too-little-data.png": png_with_stream(64, 64, zeros_stream(10, 193)),
        "png-16384-declared.png": png_with_stream(16384, 16384, zeros_stream(64, 3 * 16384 + 1)),
        "png-cgbi.png": good[:33] + png_chunk(b"CgBI", b"\x50\x00\x20\x06") + good[33:],
        "jpeg-no-eoi.jpg": photo[:-2],
        "jpeg-truncated.jpg": photo[:len(photo) * 2 // 3],
        "jpeg-ends-after-headers.jpg": after_headers(with_size(small, 1024, 1024)),
        "jpeg-16384-ends-after-headers.jpg": after_headers(with_size(small, 16384, 16384)),
        "jpeg-16384-progressive-ends-after-headers.jpg": after_headers(with_size(small_progressive, 16384, 16384)),
        "jpeg-12-bit.jpg": small.replace(b"\xff\xc0\x00\x11\x08", b"\xff\xc0\x00\x11\x0c", 1),
    }


def valid_files():
    comment = b"\xff\xfe\x00\x0ccurtain fuzz"
    return {
        "png-rgb8.png": png(40, 30, gradient),
        "png-rgba8.png": png(33, 17, gradient, color=6),
        "png-grey1.png": png(19, 7, lambda x, y: ((x + y) % 2,), color=0, depth=1),
        "png-palette4.png": png(21, 9, lambda x, y: (x % 16,), color=3, depth=4),
        "png-grey16.png": png(12, 12, lambda x, y: (x * 5000,), color=0, depth=16),
        "png-rgb16-interlaced.png": png(23, 19, lambda x, y: (x * 2800, y * 3400, 60000), depth=16, interlace=True),
        "png-grey-alpha-interlaced.png": png(17, 13, gradient, color=4, interlace=True),
        "png-text-and-trns.png": png(16, 16, gradient, before_idat=png_chunk(b"tEXt", b"Title\0curtain") +
                                     png_chunk(b"tRNS", b"\0\1\0\2\0\3")),
        "png-idat-in-three.png": png(40, 30, gradient, idat_parts=3),
        "jpeg-baseline.jpg": jpeg(32, 24, gradient),
        "jpeg-grey.jpg": jpeg(20, 12, gradient, grey=True),
        "jpeg-progressive.jpg": jpeg(24, 16, gradient, progressive=True),
        "jpeg-progressive-grey.jpg": jpeg(16, 16, gradient, grey=True, progressive=True, extra=comment),
    }


def write_image_seeds(folder):
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for name, data in {**valid_files(), **hostile_files()}.items():
        (folder / name).write_bytes(data)


if __name__ == "__main__":
    write_image_seeds(sys.argv[1])
