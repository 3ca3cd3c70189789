#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
# Makes the *_sparse.msh test meshes from the square*.msh ones: the same mesh with large,
# sparse node and element tags (node tag t -> 1000003 t + 2^40 + 12345, element tag t ->
# 1000003 t + 2^53 + 1, both beyond 32 bits and the element tags beyond what a double holds
# exactly). Run from this directory: /usr/bin/python3 make_sparse.py
import struct

NODE = lambda t: 1000003 * t + 2**40 + 12345
ELEM = lambda t: 1000003 * t + 2**53 + 1
NODES_PER_TYPE = {1: 2, 2: 3, 15: 1}


def section(lines, name):
    start = lines.index("$" + name) + 1
    return start, lines.index("$End" + name)


def ascii41(src, dst):
    lines = open(src).read().split("\n")
    s, e = section(lines, "Nodes")
    blocks, total, lo, hi = map(int, lines[s].split())
    lines[s] = f"{blocks} {total} {NODE(lo)} {NODE(hi)}"
    i = s + 1
    for _ in range(blocks):
        n = int(lines[i].split()[3])
        for k in range(n):
            lines[i + 1 + k] = str(NODE(int(lines[i + 1 + k])))
        i += 1 + 2 * n
    s, e = section(lines, "Elements")
    blocks, total, lo, hi = map(int, lines[s].split())
    lines[s] = f"{blocks} {total} {ELEM(lo)} {ELEM(hi)}"
    i = s + 1
    for _ in range(blocks):
        n = int(lines[i].split()[3])
        for k in range(n):
            t = [int(v) for v in lines[i + 1 + k].split()]
            lines[i + 1 + k] = " ".join([str(ELEM(t[0]))] + [str(NODE(v)) for v in t[1:]]) + " "
        i += 1 + n
    open(dst, "w").write("\n".join(lines))


def ascii22(src, dst):
    lines = open(src).read().split("\n")
    s, e = section(lines, "Nodes")
    for i in range(s + 1, e):
        t = lines[i].split()
        lines[i] = " ".join([str(NODE(int(t[0])))] + t[1:])
    s, e = section(lines, "Elements")
    for i in range(s + 1, e):
        t = [int(v) for v in lines[i].split()]
        ntags = t[2]
        head, nodes = t[: 3 + ntags], t[3 + ntags :]
        lines[i] = " ".join([str(ELEM(head[0]))] + [str(v) for v in head[1:]] +
                            [str(NODE(v)) for v in nodes])
    open(dst, "w").write("\n".join(lines))


def binary41(src, dst):
    b = bytearray(open(src, "rb").read())
    u = lambda p: struct.unpack_from("<Q", b, p)[0]
    put = lambda p, v: struct.pack_into("<Q", b, p, v)
    p = b.index(b"$Nodes\n") + 7
    blocks, total, lo, hi = (u(p + 8 * k) for k in range(4))
    put(p + 16, NODE(lo)), put(p + 24, NODE(hi))
    p += 32
    for _ in range(blocks):
        dim, tag, param = struct.unpack_from("<3i", b, p)
        n = u(p + 12)
        p += 20
        for k in range(n):
            put(p + 8 * k, NODE(u(p + 8 * k)))
        p += 8 * n + 24 * n  # tags, then x y z (no parametric nodes in the square)
    p = b.index(b"$Elements\n") + 10
    blocks, total, lo, hi = (u(p + 8 * k) for k in range(4))
    put(p + 16, ELEM(lo)), put(p + 24, ELEM(hi))
    p += 32
    for _ in range(blocks):
        dim, tag, etype = struct.unpack_from("<3i", b, p)
        n = u(p + 12)
        p += 20
        per = 1 + NODES_PER_TYPE[etype]
        for k in range(n * per):
            v = u(p + 8 * k)
            put(p + 8 * k, ELEM(v) if k % per == 0 else NODE(v))
        p += 8 * n * per
    open(dst, "wb").write(bytes(b))


ascii41("square_v41.msh", "square_v41_sparse.msh")
ascii22("square_v22.msh", "square_v22_sparse.msh")
binary41("square_v41_binary.msh", "square_v41_binary_sparse.msh")
