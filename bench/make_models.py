#!/usr/bin/env python3
"""Writes the View3D models of bench/real_files.py into data/ (run from the repository root):

  zone_office.vs3     an EnergyPlus-style office zone: 6 walls, a window and a door (subsurfaces), a
                      partition stub standing on the floor and a desk (obstructions); encl=1.
  zone_classroom.vs3  a classroom zone: three windows, a door, four desks (obstructions); encl=1.
  building.vs3        a two-storey building of 20 rooms (2 rows of 5 per floor): partitions given by both
                      faces (twins), doors between neighbours as subsurfaces on both faces, two windows
                      per room on the outside wall, a desk (obstruction) and a cabinet against a wall.

Each face is written counter-clockwise seen from the side it faces (View3D's convention): room faces
inward, furniture outward. Pure Python, no dependencies; the output is deterministic.
"""
import sys


class Model:
    def __init__(self, title, control):
        self.title, self.control = title, control
        self.vertices, self.surfaces, self.obstructions = [], [], []

    def vertex(self, p):
        self.vertices.append(p)
        return len(self.vertices)

    def rect(self, p, u, v, name, kind="S", base=0):
        """The rectangle p, p+u, p+u+v, p+v (normal u x v); returns its surface number."""
        corners = [p, add(p, u), add(add(p, u), v), add(p, v)]
        ids = [self.vertex(c) for c in corners]
        # View3D wants every obstruction after the radiating surfaces: those are numbered first.
        (self.obstructions if kind == "O" else self.surfaces).append((kind, ids, base, name))
        return len(self.surfaces)

    def write(self, path):
        with open(path, "w") as f:
            f.write(f"T {self.title}\nC {self.control}\nF 3\n")
            for k, (x, y, z) in enumerate(self.vertices, 1):
                f.write(f"V {k} {x:.4f} {y:.4f} {z:.4f}\n")
            for k, (kind, ids, base, name) in enumerate(self.surfaces + self.obstructions, 1):
                emit = "0" if kind == "O" else "0.9"
                f.write(f"{kind} {k} {' '.join(map(str, ids))} {base} 0 {emit} {name}\n")
            f.write("End of data\n")


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def scale(s, a):
    return tuple(s * x for x in a)


def room(m, o, size, tag):
    """An inward box at corner o of size (w, d, h): faces by name, each (surface, origin, u, v)."""
    w, d, h = size
    X, Y, Z = (w, 0, 0), (0, d, 0), (0, 0, h)
    faces = {
        "floor": (o, X, Y),
        "ceiling": (add(o, Z), Y, X),
        "south": (o, Z, X),
        "north": (add(o, Y), X, Z),
        "west": (o, Y, Z),
        "east": (add(o, X), Z, Y),
    }
    return {k: (m.rect(p, u, v, f"{tag}_{k}"), p, u, v) for k, (p, u, v) in faces.items()}


def opening(m, face, a, b, s, t, name):
    """A subsurface of `face` covering [a, a+s] x [b, b+t] of its (u, v) parameters."""
    base, p, u, v = face
    return m.rect(add(add(p, scale(a, u)), scale(b, v)), scale(s, u), scale(t, v), name, base=base)


def block(m, lo, hi, name, kind="O", skip=()):
    """An outward box [lo, hi] without its bottom (it stands on a floor); `skip` drops faces by name."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    dx, dy, dz = (x1 - x0, 0, 0), (0, y1 - y0, 0), (0, 0, z1 - z0)
    faces = {
        "top": ((x0, y0, z1), dx, dy),
        "south": ((x0, y0, z0), dx, dz),
        "north": ((x0, y1, z0), dz, dx),
        "west": ((x0, y0, z0), dz, dy),
        "east": ((x1, y0, z0), dy, dz),
    }
    for k, (p, u, v) in faces.items():
        if k not in skip:
            m.rect(p, u, v, name, kind)


def office():
    m = Model("EnergyPlus-style office zone: window, door, partition stub and desk", "encl=1 eps=1e-4")
    r = room(m, (0, 0, 0), (4, 5, 2.7), "office")
    opening(m, r["south"], 0.3, 0.2, 0.45, 0.6, "window")  # (u, v) of south = (z, x)
    opening(m, r["north"], 0.1, 0.0, 0.25, 0.78, "door")  # (u, v) of north = (x, z)
    # A partition stub standing on the floor, 1.5 m into the room from the west wall, 1.6 m high.
    m.rect((0.0, 2.5, 0.0), (1.5, 0, 0), (0, 0, 1.6), "stub", "O")
    m.rect((1.5, 2.5, 0.0), (-1.5, 0, 0), (0, 0, 1.6), "stub", "O")
    block(m, (2.2, 1.0, 0.0), (3.6, 1.8, 0.75), "desk")
    return m


def classroom():
    m = Model("classroom zone: three windows, a door, four desks", "encl=1 eps=1e-4")
    r = room(m, (0, 0, 0), (8, 7, 3.0), "classroom")
    for k in range(3):  # south (u, v) = (z, x)
        opening(m, r["south"], 0.3, 0.08 + 0.3 * k, 0.5, 0.24, f"window{k + 1}")
    opening(m, r["west"], 0.75, 0.0, 0.15, 0.7, "door")  # west (u, v) = (y, z)
    for k in range(4):
        x0, y0 = 1.0 + 3.5 * (k % 2), 1.5 + 3.0 * (k // 2)
        block(m, (x0, y0, 0.0), (x0 + 2.0, y0 + 1.2, 0.75), f"desk{k + 1}")
    return m


def building():
    m = Model("two-storey building: 20 rooms, twin partitions, doors, windows, desks, cabinets", "encl=0 eps=1e-4")
    w, d, h = 4.0, 3.0, 2.7
    for level in range(2):
        for row in range(2):
            for col in range(5):
                o = (col * w, row * d, level * h)
                tag = f"L{level}R{row}C{col}"
                r = room(m, o, (w, d, h), tag)
                outside = r["south"] if row == 0 else r["north"]
                if row == 0:  # south (u, v) = (z, x)
                    opening(m, outside, 0.35, 0.1, 0.45, 0.3, f"{tag}_window1")
                    opening(m, outside, 0.35, 0.6, 0.45, 0.3, f"{tag}_window2")
                else:  # north (u, v) = (x, z)
                    opening(m, outside, 0.1, 0.35, 0.3, 0.45, f"{tag}_window1")
                    opening(m, outside, 0.6, 0.35, 0.3, 0.45, f"{tag}_window2")
                # A door to the east neighbour on both faces of the partition: east (u, v) = (z, y),
                # west (u, v) = (y, z).
                if col < 4:
                    opening(m, r["east"], 0.0, 0.55, 0.78, 0.3, f"{tag}_door_e")
                if col > 0:
                    opening(m, r["west"], 0.55, 0.0, 0.3, 0.78, f"{tag}_door_w")
                x, y, z = o
                block(m, (x + 1.2, y + 1.0, z), (x + 2.8, y + 1.8, z + 0.75), f"{tag}_desk")
                # A cabinet against the west wall (its back face lies on the wall: left out).
                block(m, (x, y + 0.2, z), (x + 0.5, y + 0.8, z + 1.8), f"{tag}_cabinet", "S", skip=("west",))
    return m


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "data"
    for name, make in (("zone_office", office), ("zone_classroom", classroom), ("building", building)):
        model = make()
        model.write(f"{out}/{name}.vs3")
        print(f"{out}/{name}.vs3: {len(model.surfaces) + len(model.obstructions)} surfaces")
