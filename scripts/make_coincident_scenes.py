#!/usr/bin/env python3
"""Writes the coincident-geometry test models in data/ (run from the repository root).

two_rooms_shared_wall.obj  two unit rooms side by side; the partition x = 1 is given by both faces,
                           2x2 on room A's side and 3x3 on room B's (twins that overlap partially)
room_with_plate.obj        a unit room with a hanging plate at z = 0.5 given by both faces
two_zones.vs3              two zones sharing a partition given by both faces, a door on each face of
                           it and windows on the outer walls (subsurfaces), a table in zone A
                           (obstruction-only boxes), in View3D's F 3 format
cornell_box_original.obj   the Cornell box as measured (Cornell University Program of Computer
                           Graphics, in metres): its walls are up to 5 mm out of plane and the light
                           lies in the ceiling's plane
Walls face into their rooms (vertices counter-clockwise seen from inside).
"""
import itertools


def grid_quad(origin, du, dv, n, m):
    """n x m quads over the parallelogram origin + s du + t dv, counter-clockwise about du x dv."""
    quads = []
    for a in range(n):
        for b in range(m):
            def p(s, t):
                return tuple(origin[k] + s * du[k] + t * dv[k] for k in range(3))
            s0, s1, t0, t1 = a / n, (a + 1) / n, b / m, (b + 1) / m
            quads.append([p(s0, t0), p(s1, t0), p(s1, t1), p(s0, t1)])
    return quads


def room_walls(x0, x1, n, skip_x1=False, skip_x0=False, n_x0=None, n_x1=None):
    """Inward walls of the box [x0,x1] x [0,1] x [0,1]: (name, quads)."""
    w = x1 - x0
    walls = []
    if not skip_x0:
        k = n_x0 or n
        walls.append(("x0", grid_quad((x0, 0, 0), (0, 1, 0), (0, 0, 1), k, k)))    # normal +x
    if not skip_x1:
        k = n_x1 or n
        walls.append(("x1", grid_quad((x1, 0, 0), (0, 0, 1), (0, 1, 0), k, k)))    # normal -x
    walls.append(("y0", grid_quad((x0, 0, 0), (0, 0, 1), (w, 0, 0), n, n)))        # normal +y
    walls.append(("y1", grid_quad((x0, 1, 0), (w, 0, 0), (0, 0, 1), n, n)))        # normal -y
    walls.append(("z0", grid_quad((x0, 0, 0), (w, 0, 0), (0, 1, 0), n, n)))        # normal +z
    walls.append(("z1", grid_quad((x0, 0, 1), (0, 1, 0), (w, 0, 0), n, n)))        # normal -z
    return walls


def write_obj(path, header, groups):
    verts, index, lines = [], {}, []
    for name, polys in groups:
        lines.append(f"g {name}")
        for poly in polys:
            ids = []
            for v in poly:
                key = tuple(round(c, 12) for c in v)
                if key not in index:
                    verts.append(key)
                    index[key] = len(verts)
                ids.append(index[key])
            lines.append("f " + " ".join(str(i) for i in ids))
    with open(path, "w") as f:
        for h in header:
            f.write(f"# {h}\n")
        for v in verts:
            f.write("v %.12g %.12g %.12g\n" % v)
        f.write("\n".join(lines) + "\n")


def two_rooms():
    groups = [("A_" + name, q) for name, q in room_walls(0, 1, 2)]
    groups += [("B_" + name, q) for name, q in room_walls(1, 2, 2, n_x0=3)]
    write_obj("data/two_rooms_shared_wall.obj",
              ["Two unit rooms sharing the wall x = 1, given by both faces (A_x1 2x2 faces -x into room A,",
               "B_x0 3x3 faces +x into room B). Every row of every patch sums to 1."], groups)


def room_with_plate():
    groups = [(name, q) for name, q in room_walls(0, 1, 1)]
    up = [[(0.25, 0.25, 0.5), (0.75, 0.25, 0.5), (0.75, 0.75, 0.5), (0.25, 0.75, 0.5)]]
    down = [[(0.25, 0.25, 0.5), (0.25, 0.75, 0.5), (0.75, 0.75, 0.5), (0.75, 0.25, 0.5)]]
    groups += [("plate_top", up), ("plate_bottom", down)]
    write_obj("data/room_with_plate.obj",
              ["A unit room with a plate [0.25,0.75]^2 at z = 0.5 given by both faces (top +z, bottom -z).",
               "Every row sums to 1."], groups)


def two_zones():
    """View3D F 3: zone A [0,4]x[0,3]x[0,2.5], zone B [4,7]x[0,3]x[0,2.5], partition x = 4 by both
    faces with a door on each face, a window on A's y = 0 wall and on B's x = 7 wall, a table in A."""
    V, S = [], []

    def vid(p):
        p = tuple(float(c) for c in p)
        if p not in V:
            V.append(p)
        return V.index(p) + 1

    def surf(kind, quad, name, base=0):
        S.append((kind, [vid(p) for p in quad], base, name))
        return len(S)

    def box_faces(lo, hi, outward=True):
        (x0, y0, z0), (x1, y1, z1) = lo, hi
        faces = {
            "xlo": [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)],  # normal -x
            "xhi": [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)],  # +x
            "ylo": [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)],  # -y
            "yhi": [(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)],  # +y
            "zlo": [(x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (x1, y0, z0)],  # -z
            "zhi": [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],  # +z
        }
        if not outward:
            faces = {k: list(reversed(v)) for k, v in faces.items()}
        return faces

    H = 2.5
    a = box_faces((0, 0, 0), (4, 3, H), outward=False)
    b = box_faces((4, 0, 0), (7, 3, H), outward=False)
    # Zone A
    surf("S", a["zlo"], "A_floor")
    surf("S", a["zhi"], "A_ceiling")
    wa = surf("S", a["ylo"], "A_south")
    surf("S", a["yhi"], "A_north")
    surf("S", a["xlo"], "A_west")
    pa = surf("S", a["xhi"], "A_partition")
    # Zone B
    surf("S", b["zlo"], "B_floor")
    surf("S", b["zhi"], "B_ceiling")
    surf("S", b["ylo"], "B_south")
    surf("S", b["yhi"], "B_north")
    pb = surf("S", b["xlo"], "B_partition")
    eb = surf("S", b["xhi"], "B_east")
    # Subsurfaces: a window in A's south wall (normal +y), the door on both faces of the partition,
    # a window in B's east wall (normal -x).
    surf("S", [(1, 0, 0.9), (2.5, 0, 0.9), (2.5, 0, 2.1), (1, 0, 2.1)][::-1], "A_window", wa)
    surf("S", [(4, 1, 0), (4, 1, 2.1), (4, 2, 2.1), (4, 2, 0)], "A_door", pa)
    surf("S", [(4, 1, 0), (4, 1, 2.1), (4, 2, 2.1), (4, 2, 0)][::-1], "B_door", pb)
    surf("S", [(7, 0.5, 1), (7, 2.5, 1), (7, 2.5, 2), (7, 0.5, 2)][::-1], "B_window", eb)
    # A table in zone A: a top given by both faces (obstruction-only) and four legs as boxes.
    top = box_faces((1, 1, 0.72), (2.6, 2, 0.75))
    for k in ("zhi", "zlo", "xlo", "xhi", "ylo", "yhi"):
        surf("O", top[k], "table_top")
    for (x, y) in ((1.05, 1.05), (2.5, 1.05), (1.05, 1.9), (2.5, 1.9)):
        leg = box_faces((x, y, 0), (x + 0.05, y + 0.05, 0.72))
        for k in ("xlo", "xhi", "ylo", "yhi"):
            surf("O", leg[k], "table_leg")
    with open("data/two_zones.vs3", "w") as f:
        f.write("T Two zones sharing a partition given by both faces; doors, windows, a table\n")
        f.write("C encl=0 list=0 eps=1e-4\n")
        f.write("F 3\n")
        f.write("! zone A [0,4]x[0,3]x[0,2.5], zone B [4,7]x[0,3]x[0,2.5]\n")
        for k, v in enumerate(V, 1):
            f.write("V %d %g %g %g\n" % (k, *v))
        for k, (kind, ids, base, name) in enumerate(S, 1):
            ids = ids + [0] * (4 - len(ids))
            if kind == "O":
                f.write("O %d %d %d %d %d 0 0 0 %s\n" % (k, *ids, name))
            else:
                f.write("S %d %d %d %d %d %d 0 0.9 %s\n" % (k, *ids, base, name))
        f.write("End of data\n")


def cornell():
    """Cornell box data (mm, y up), converted to metres; walls and blocks oriented to face the room."""
    light = [(343.0, 548.8, 227.0), (343.0, 548.8, 332.0), (213.0, 548.8, 332.0), (213.0, 548.8, 227.0)]
    floor = [(552.8, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 559.2), (549.6, 0.0, 559.2)]
    ceiling = [(556.0, 548.8, 0.0), (556.0, 548.8, 559.2), (0.0, 548.8, 559.2), (0.0, 548.8, 0.0)]
    back = [(549.6, 0.0, 559.2), (0.0, 0.0, 559.2), (0.0, 548.8, 559.2), (556.0, 548.8, 559.2)]
    right = [(0.0, 0.0, 559.2), (0.0, 0.0, 0.0), (0.0, 548.8, 0.0), (0.0, 548.8, 559.2)]
    left = [(552.8, 0.0, 0.0), (549.6, 0.0, 559.2), (556.0, 548.8, 559.2), (556.0, 548.8, 0.0)]
    short_block = [
        [(130.0, 165.0, 65.0), (82.0, 165.0, 225.0), (240.0, 165.0, 272.0), (290.0, 165.0, 114.0)],
        [(290.0, 0.0, 114.0), (290.0, 165.0, 114.0), (240.0, 165.0, 272.0), (240.0, 0.0, 272.0)],
        [(130.0, 0.0, 65.0), (130.0, 165.0, 65.0), (290.0, 165.0, 114.0), (290.0, 0.0, 114.0)],
        [(82.0, 0.0, 225.0), (82.0, 165.0, 225.0), (130.0, 165.0, 65.0), (130.0, 0.0, 65.0)],
        [(240.0, 0.0, 272.0), (240.0, 165.0, 272.0), (82.0, 165.0, 225.0), (82.0, 0.0, 225.0)],
    ]
    tall_block = [
        [(423.0, 330.0, 247.0), (265.0, 330.0, 296.0), (314.0, 330.0, 456.0), (472.0, 330.0, 406.0)],
        [(423.0, 0.0, 247.0), (423.0, 330.0, 247.0), (472.0, 330.0, 406.0), (472.0, 0.0, 406.0)],
        [(472.0, 0.0, 406.0), (472.0, 330.0, 406.0), (314.0, 330.0, 456.0), (314.0, 0.0, 456.0)],
        [(314.0, 0.0, 456.0), (314.0, 330.0, 456.0), (265.0, 330.0, 296.0), (265.0, 0.0, 296.0)],
        [(265.0, 0.0, 296.0), (265.0, 330.0, 296.0), (423.0, 330.0, 247.0), (423.0, 0.0, 247.0)],
    ]
    centre = (278.0, 274.4, 279.6)

    def newell(poly):
        n = [0.0, 0.0, 0.0]
        for k in range(len(poly)):
            a, b = poly[k], poly[(k + 1) % len(poly)]
            n[0] += (a[1] - b[1]) * (a[2] + b[2])
            n[1] += (a[2] - b[2]) * (a[0] + b[0])
            n[2] += (a[0] - b[0]) * (a[1] + b[1])
        return n

    def mean(poly):
        return [sum(p[k] for p in poly) / len(poly) for k in range(3)]

    def orient(poly, towards=None, away=None):
        n, c = newell(poly), mean(poly)
        ref = towards if towards is not None else away
        d = sum(n[k] * (ref[k] - c[k]) for k in range(3))
        if (towards is not None and d < 0) or (away is not None and d > 0):
            poly = list(reversed(poly))
        return poly

    def metres(poly):
        return [tuple(round(c / 1000.0, 6) for c in p) for p in poly]

    groups = [(name, [metres(orient(q, towards=centre))]) for name, q in
              (("floor", floor), ("ceiling", ceiling), ("back", back), ("right", right), ("left", left))]
    groups.append(("light", [metres(orient(light, towards=(278.0, 0.0, 279.6)))]))
    for name, block in (("short_block", short_block), ("tall_block", tall_block)):
        c = mean(list(itertools.chain(*block)))
        groups.append((name, [metres(orient(q, away=c)) for q in block]))
    write_obj("data/cornell_box_original.obj",
              ["The Cornell box as measured (Cornell University Program of Computer Graphics), in metres,",
               "y up, open at z = 0. The left wall is up to 5 mm out of plane; the light lies in the",
               "ceiling's plane (a subsurface of it). Faces point into the room, blocks outward."], groups)


if __name__ == "__main__":
    two_rooms()
    room_with_plate()
    two_zones()
    cornell()
