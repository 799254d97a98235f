#!/usr/bin/env python3
"""Writes the hostile sample files of ../forestry.json into this folder.

Every file is small and made from scratch here (no outside data), so the
set can be rebuilt: python3 make_samples.py. Rasters are 16 x 16 pixels.
"""
import json
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
W = H = 16


def out(name, data):
    mode = "w" if isinstance(data, str) else "wb"
    with open(os.path.join(HERE, name), mode) as f:
        f.write(data)


def pixels(bands):
    """A green square on grey, `bands` bytes per pixel (4th = NIR)."""
    rows = []
    for y in range(H):
        row = bytearray()
        for x in range(W):
            green = 4 <= x < 12 and 4 <= y < 12
            px = [40, 160, 40, 200] if green else [120, 120, 120, 60]
            row += bytes(px[:bands])
        rows.append(bytes(row))
    return b"".join(rows)


# ---- TIFF -------------------------------------------------------------------

SHORT, LONG, DOUBLE = 3, 4, 12


def tiff(bands=3, compression=1, strip_offset=None, geo=None):
    """A little-endian baseline TIFF, one uncompressed strip. `geo` is a dict
    tag -> list of doubles (33550 scale, 33922 tiepoint, 34264 matrix)."""
    data = pixels(bands)
    entries = {
        256: (LONG, [W]),
        257: (LONG, [H]),
        258: (SHORT, [8] * bands),
        259: (SHORT, [compression]),
        262: (SHORT, [2]),
        273: (LONG, [0]),
        277: (SHORT, [bands]),
        278: (LONG, [H]),
        279: (LONG, [len(data)]),
        284: (SHORT, [1]),
    }
    if bands == 4:
        entries[338] = (SHORT, [0])  # ExtraSamples: unspecified (NIR)
    for tag, values in (geo or {}).items():
        entries[tag] = (DOUBLE, values)
    if geo:
        entries[34735] = (SHORT, [1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 32610])
    size = {SHORT: 2, LONG: 4, DOUBLE: 8}
    fmt = {SHORT: "<H", LONG: "<I", DOUBLE: "<d"}
    n = len(entries)
    extra_start = 8 + 2 + 12 * n + 4
    directory = struct.pack("<H", n)
    extra = b""
    strip_field = None
    for tag in sorted(entries):
        kind, values = entries[tag]
        blob = b"".join(struct.pack(fmt[kind], v) for v in values)
        directory += struct.pack("<HHI", tag, kind, len(values))
        if tag == 273:
            strip_field = 8 + len(directory)
        if len(blob) <= 4:
            directory += blob.ljust(4, b"\0")
        else:
            if len(extra) % 2:
                extra += b"\0"
            directory += struct.pack("<I", extra_start + len(extra))
            extra += blob
    directory += struct.pack("<I", 0)
    head = b"II" + struct.pack("<HI", 42, 8)
    body = bytearray(head + directory + extra)
    start = len(body) if strip_offset is None else strip_offset
    body[strip_field:strip_field + 4] = struct.pack("<I", start)
    return bytes(body) + data


UTM_SCALE = {33550: [0.6, 0.6, 0.0], 33922: [0, 0, 0, 600000.0, 4400000.0, 0]}
NAN, INF = float("nan"), float("inf")

# ---- PNG --------------------------------------------------------------------


def png(bands=3):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    colour = {1: 0, 3: 2, 4: 6}[bands]
    raw = pixels(bands)
    rows = b"".join(b"\0" + raw[y * W * bands:(y + 1) * W * bands] for y in range(H))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, colour, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def png_declared(width, height):
    """A PNG header that declares a huge image and holds almost nothing."""
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b""))


# ---- GeoJSON ----------------------------------------------------------------


def square(x0, y0, side):
    return {"type": "Polygon",
            "coordinates": [[[x0, y0], [x0 + side, y0], [x0 + side, y0 + side], [x0, y0 + side], [x0, y0]]]}


def lot(lot_id, side=40.0, x0=0.0, **props):
    p = {"id": lot_id, "zone": "residential"}
    p.update(props)
    return {"type": "Feature", "properties": p, "geometry": square(x0, 0.0, side)}


def collection(features):
    return json.dumps({"type": "FeatureCollection", "features": features}) + "\n"


def plant(pid, lot_id, x, y, **props):
    p = {"id": pid, "lot_id": lot_id, "species": "tilia_cordata", "age": 20, "pruning": 1.0}
    p.update(props)
    return {"type": "Feature", "properties": p, "geometry": {"type": "Point", "coordinates": [x, y]}}


def main():
    # Rasters (coverage-infer).
    out("strip-beyond-end.tif", tiff(strip_offset=1 << 20))
    out("unknown-compression.tif", tiff(compression=60000))
    full = tiff(bands=4, geo=UTM_SCALE)
    out("naip-cut.tif", full[:len(full) // 2])
    out("scale-nan.tif", tiff(geo={33550: [NAN, 0.6, 0.0], 33922: UTM_SCALE[33922]}))
    out("scale-zero.tif", tiff(geo={33550: [0.0, 0.0, 0.0], 33922: UTM_SCALE[33922]}))
    out("transform-zero.tif", tiff(geo={34264: [0.0] * 16}))
    out("transform-inf.tif", tiff(geo={34264: [INF, 0, 0, 600000, 0, -0.6, 0, 4400000, 0, 0, 0, 0, 0, 0, 0, 1]}))
    out("tiepoint-huge.tif", tiff(geo={33550: [0.6, 0.6, 0.0], 33922: [0, 0, 0, 1e300, 4400000.0, 0]}))
    out("huge-pixel.png", png())
    out("huge-pixel.pgw", "1e308\n0\n0\n-1e308\n600000\n4400000\n")
    out("zero-pixel.png", png())
    out("zero-pixel.pgw", "0\n0\n0\n0\n600000\n4400000\n")
    out("world-nan.png", png())
    out("world-nan.pgw", "0.6\n0\n0\n-0.6\nnan\n4400000\n")
    out("declared-huge.png", png_declared(200000, 200000))
    # The map for reconstruct: one band, NaN pixel scale.
    out("map-scale-nan.tif", tiff(bands=1, geo={33550: [NAN, NAN, 0.0], 33922: UTM_SCALE[33922]}))
    out("map-lots.geojson", collection([lot("a", 4.0, 600001.0)]))

    # Training lists.
    out("train-image.png", png())
    out("train-mask.png", png(1))
    out("train-weight-inf.txt", "train-image.png train-mask.png inf\n")
    out("train-colour-range.txt", "train-image.png train-image.png 999,0,-3\n")
    out("train-many.txt", "".join("train-image.png train-mask.png\n" for _ in range(40)))

    # ppm-place.
    out("lot-1000km2.geojson", collection([lot("huge", 31623.0)]))
    road = {"type": "Feature", "properties": {"kind": "road", "clearance": 3},
            "geometry": {"type": "LineString", "coordinates": [[-1.0e6, -1.0e6], [1.0e6, 1.0e6 + 40.0]]}}
    out("road-2000km.geojson", collection([lot("a"), road]))
    out("lot-mu-string.geojson", collection([lot("a", ppm={"mu": "big"})]))
    out("lot-sigma-negative.geojson", collection([lot("a", ppm={"sigma": -1})]))
    out("lot-mu-overflow.geojson", collection([lot("a")]).replace('"zone"', '"ppm": {"mu": 1e999}, "zone"'))
    out("lot-escape-id.geojson", collection([lot("\u001b[31mred\u001b[0m"), lot("\u001b[31mred\u001b[0m", x0=100.0)]))
    out("lot-edge-clearance-string.geojson", collection([lot("a", edge_clearance="wide")]))
    building = {"type": "Feature", "properties": {"kind": "building", "height": -3},
                "geometry": square(10.0, 10.0, 5.0)}
    out("building-height-negative.geojson", collection([lot("a"), building]))
    out("lot-zone-number.geojson", collection([lot("a", zone=3)]))
    out("config-mu-string.json", json.dumps({"zones": {"residential": {"ppm": {"mu": "3"}}}}) + "\n")
    out("config-zones-array.json", json.dumps({"zones": [1, 2]}) + "\n")
    out("config-walls-string.json", json.dumps({"defaults": {"envelope": {"walls": "far"}}}) + "\n")
    out("config-species-number.json", json.dumps({"zones": {"other": {"species": [7]}}}) + "\n")
    out("config-layers-number.json", json.dumps({"defaults": {"layers": 5}}) + "\n")
    species = json.load(open(os.path.join(HERE, "..", "..", "..", "..", "configs", "species.json")))
    first = dict(species["species"][0])
    first.pop("growth", None)
    out("species-height-string.json", json.dumps({"species": [dict(first, height_max="tall")]}) + "\n")
    out("species-height-huge.json", json.dumps({"species": [dict(first, height_max=1e300)]}) + "\n")
    out("species-colour-range.json", json.dumps({"species": [dict(first, colour=[0, 999, 0])]}) + "\n")
    out("species-growth-string.json",
        json.dumps({"species": [dict(first, growth={"internode_length": "long"})]}) + "\n")

    out("lot-coordinates-huge.geojson", collection([lot("far", 40.0, 1.0e200)]))
    flat = {"type": "Feature", "properties": {"id": "flat", "zone": "other"},
            "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [20, 0], [40, 0], [0, 0]]]}}
    out("stats-lot-zero-area.geojson", collection([lot("a"), flat]))
    out("stats-lot-kind-number.geojson", collection([lot("a", kind=5)]))

    # grow-trees.
    out("grow-lots.geojson", collection([lot("a")]))
    out("grow-plants-pile.geojson", collection([plant("a/%d" % i, "a", 20.0, 20.0) for i in range(40)]))
    out("grow-plant-age-string.geojson", collection([plant("a/0", "a", 20.0, 20.0, age="old")]))
    out("grow-plant-pruning-range.geojson", collection([plant("a/0", "a", 20.0, 20.0, pruning=7)]))
    out("grow-plant-height-negative.geojson", collection([plant("a/0", "a", 20.0, 20.0, height=-2)]))
    out("grow-plant-species-number.geojson", collection([plant("a/0", "a", 20.0, 20.0, species=12)]))


if __name__ == "__main__":
    main()
