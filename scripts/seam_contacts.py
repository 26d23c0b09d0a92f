#!/usr/bin/python3
"""Contacts across each seam of a tiled bed, from its preparation's checkpoint (BED.part)
or from the finished bed (BED).

    scripts/seam_contacts.py BED.part TILES TILE_WIDTH BLOCK_FIRST BLOCK_LAST
    scripts/seam_contacts.py BED TILES TILE_WIDTH

The checkpoint holds the finished settlings (the patch first, then the intruder's block,
the last block settling last) and the state of the one under way. This lays the patch out
as dem's preparation does (copies side by side, every odd tile mirrored), puts the block's
grains in place of its tiles, and counts the contacts (r_i + r_j > |x_i - x_j|) across
each seam x = k W, as the whole bed starts and in the state under way. A line of 400 d
through the bulk of the paper's grains crosses ~500 contacts. Needs Debian's python3-numpy
and python3-scipy. docs/engine.md, "Beds of a million grains", reads its output.
"""
import struct
import sys

import numpy as np
from scipy.spatial import cKDTree

MAGIC = b"AMBPREP\n"
BED_MAGIC = b"AMBED00\n"


def read_bed(path):
    """The grains of a bed file (dem/src/bed.cpp, save_bed): x, y, vx, vy, radius."""
    data = open(path, "rb").read()
    at = 8 + 4 + 8  # magic, version, fingerprint
    grains = []
    for _ in range(5):
        n = struct.unpack_from("<Q", data, at)[0]
        grains.append(np.frombuffer(data, "<f8", n, at + 8))
        at += 8 + 8 * n
    return grains


def read_checkpoint(path):
    data = open(path, "rb").read()
    if data[:8] != MAGIC:
        sys.exit(f"seam_contacts: {path} is not a bed preparation's checkpoint")
    at = 8

    def get(fmt):
        nonlocal at
        value = struct.unpack_from(fmt, data, at)[0]
        at += struct.calcsize(fmt)
        return value

    def vector():
        nonlocal at
        n = get("<Q")
        v = np.frombuffer(data, "<f8", n, at)
        at += 8 * n
        return v

    if get("<I") != 2:
        sys.exit(f"seam_contacts: {path} is not of checkpoint format 2")
    get("<Q"), get("<i")  # fingerprint, engine revision
    finished = []
    for _ in range(get("<Q")):
        get("<Q")  # the settling's input hash
        grains = [vector() for _ in range(5)]  # x, y, vx, vy, radius
        get("<d"), get("<B"), get("<i")  # time, settled, contacts
        finished.append(grains)
    current = None
    if get("<B"):
        get("<Q")
        current = [vector() for _ in range(5)]
    return finished, current


def seam_counts(x, y, r, tiles, width):
    pairs = cKDTree(np.c_[x, y]).query_pairs(2 * r.max(), output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    touching = r[i] + r[j] > np.hypot(x[i] - x[j], y[i] - y[j])
    i, j = i[touching], j[touching]
    return [int(((x[i] - k * width) * (x[j] - k * width) < 0).sum()) for k in range(1, tiles)]


def main():
    if len(sys.argv) == 4 and open(sys.argv[1], "rb").read(8) == BED_MAGIC:
        tiles, width = int(sys.argv[2]), float(sys.argv[3])
        x, y, _, _, r = read_bed(sys.argv[1])
        print("seams at x =", ", ".join(f"{k * width:g}" for k in range(1, tiles)), "m")
        print("contacts across each, in the finished bed:", seam_counts(x, y, r, tiles, width))
        return
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    path, tiles, width, first, last = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
    if tiles < 2 or not width > 0 or not 0 <= first <= last < tiles:
        sys.exit("seam_contacts: TILES >= 2, TILE_WIDTH > 0 and 0 <= BLOCK_FIRST <= BLOCK_LAST < TILES")
    finished, current = read_checkpoint(path)
    if len(finished) < 2:
        sys.exit(f"seam_contacts: {path} holds {len(finished)} finished settlings; the patch and the block are needed")
    patch, block = finished[0], finished[-1]
    xs = [t * width + (width - patch[0] if t % 2 else patch[0]) for t in range(tiles)]
    x = np.concatenate(xs)
    y = np.tile(patch[1], tiles)
    r = np.tile(patch[4], tiles)
    outside = (x < first * width) | (x >= (last + 1) * width)
    x = np.concatenate([x[outside], block[0]])
    y = np.concatenate([y[outside], block[1]])
    r = np.concatenate([r[outside], block[4]])
    print("seams at x =", ", ".join(f"{k * width:g}" for k in range(1, tiles)), "m")
    print("contacts across each, as the whole bed starts:", seam_counts(x, y, r, tiles, width))
    if current is not None and len(current[0]) == len(x):
        print("the same, in the settling under way:", seam_counts(current[0], current[1], current[4], tiles, width))


if __name__ == "__main__":
    main()
