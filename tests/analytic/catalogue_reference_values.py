#!/usr/bin/env python3
"""High-precision values for tests/analytic/catalogue_test.cpp (the kHighPrecision table).

Each formula is the textbook form from research/reference.md section 1, evaluated with mpmath at 90
significant digits, which is more than the worst cancellation of these cases loses (< 45 digits).
The arguments are first rounded to double, exactly as the C++ test passes them, so the values are
those of the double inputs. C-16 has no printed closed form to copy: it is the double contour
integral of reference.md 3.1 with its one non-elementary integral done by mpmath.quad, so for C-16
this checks the numerics of catalogue.cpp, not its derivation (the table value and the 90° case do).

Run: python3 catalogue_reference_values.py   (needs python3-mpmath)
"""
from mpmath import mp, mpf, log, atan, sqrt, pi, cos, sin, quad, sign, nstr

mp.dps = 90


def M(x):
    return mpf(float(x))


def c11(a, b, c):
    X, Y = M(a) / M(c), M(b) / M(c)
    br = (log(sqrt((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y)))
          + X * sqrt(1 + Y * Y) * atan(X / sqrt(1 + Y * Y)) + Y * sqrt(1 + X * X) * atan(Y / sqrt(1 + X * X))
          - X * atan(X) - Y * atan(Y))
    return 2 / (pi * X * Y) * br


def c13(x1, x2, y1, y2, xi1, xi2, e1, e2, c):
    c = M(c)

    def G(u, v):
        return (u * sqrt(v * v + c * c) * atan(u / sqrt(v * v + c * c))
                + v * sqrt(u * u + c * c) * atan(v / sqrt(u * u + c * c))
                - c * c / 2 * log(u * u + v * v + c * c)) / (2 * pi)

    X, Y, XI, E = [M(x1), M(x2)], [M(y1), M(y2)], [M(xi1), M(xi2)], [M(e1), M(e2)]
    s = sum((-1) ** (i + j + k + l) * G(X[i] - XI[k], Y[j] - E[l])
            for i in range(2) for j in range(2) for k in range(2) for l in range(2))
    return s / ((X[1] - X[0]) * (Y[1] - Y[0]))


def c14(w, h, l):
    W, H = M(w) / M(l), M(h) / M(l)
    s = W * atan(1 / W) + H * atan(1 / H) - sqrt(H * H + W * W) * atan(1 / sqrt(H * H + W * W))
    s += (log((1 + W * W) * (1 + H * H) / (1 + W * W + H * H))
          + W * W * log(W * W * (1 + W * W + H * H) / ((1 + W * W) * (W * W + H * H)))
          + H * H * log(H * H * (1 + H * H + W * W) / ((1 + H * H) * (H * H + W * W)))) / 4
    return s / (pi * W)


def perp(x1, x2, y1, y2, xi1, xi2, e1, e2):
    X, Y, XI, E = [M(x1), M(x2)], [M(y1), M(y2)], [M(xi1), M(xi2)], [M(e1), M(e2)]
    tot = mpf(0)
    for i in range(2):
        for j in range(2):
            for k in range(2):
                for l in range(2):
                    u, c2 = X[i] - XI[k], Y[j] ** 2 + E[l] ** 2
                    if c2 == 0:
                        t = 0 if u == 0 else u * u * log(u * u) / 8
                    else:
                        c = sqrt(c2)
                        t = (u * u - c2) / 8 * log(u * u + c2) + c * u / 2 * atan(u / c)
                    tot += (-1) ** (i + j + k + l) * t
    return tot / pi / ((X[1] - X[0]) * (Y[1] - Y[0]))


def b3(a, b, c):
    A, B = a / c, b / c
    return (A / sqrt(1 + A * A) * atan(B / sqrt(1 + A * A)) + B / sqrt(1 + B * B) * atan(A / sqrt(1 + B * B))) / (2 * pi)


def ptpar(x1, x2, y1, y2, c):
    def S(x, y):
        return sign(x) * sign(y) * b3(abs(x), abs(y), M(c)) if x != 0 and y != 0 else 0
    x1, x2, y1, y2 = M(x1), M(x2), M(y1), M(y2)
    return S(x2, y2) - S(x1, y2) - S(x2, y1) + S(x1, y1)


def pperpc(a, b, c):
    a, b, c = M(a), M(b), M(c)
    if a == 0 or b == 0:
        return mpf(0)
    X, Y = a / b, c / b
    return (atan(1 / Y) - Y / sqrt(X * X + Y * Y) * atan(1 / sqrt(X * X + Y * Y))) / (2 * pi)


def pperp(x1, x2, z1, z2, c):
    def S(x, z):
        return sign(x) * pperpc(z, abs(x), c) if x != 0 else 0
    x1, x2 = M(x1), M(x2)
    return S(x2, z2) - S(x1, z2) - S(x2, z1) + S(x1, z1)


def disks(r1, r2, h):
    R1, R2 = M(r1) / M(h), M(r2) / M(h)
    X = 1 + (1 + R2 * R2) / (R1 * R1)
    return (X - sqrt(X * X - 4 * (R2 / R1) ** 2)) / 2


def ngon(n, r, h):
    r, h = M(r), M(h)
    m = r * cos(pi / n)
    g = mp.acos((r * r * cos(2 * pi / n) + h * h) / (r * r + h * h))
    return n / (2 * pi) * g * m / sqrt(m * m + h * h)


def hinge(phideg, a, b, l):
    old = mp.dps
    mp.dps = 40
    phi = M(phideg) * pi / 180
    a, b, l = M(a), M(b), M(l)

    def ipar(d):
        r = (l * l - d * d) / 2 * log(l * l + d * d) - mpf(3) / 2 * l * l
        if d > 0:
            r += d * d / 2 * log(d * d) + 2 * l * d * atan(l / d)
        return r

    def line(sig, h):
        if h == 0:
            return sig * log(abs(sig)) - sig if sig != 0 else mpf(0)
        return sig / 2 * log(sig * sig + h * h) - sig + h * atan(sig / h)

    # Breakpoints from min(a, b)/64 geometrically up to a, so that quad resolves the near-singular
    # start when a and b differ by orders of magnitude.
    points = [mpf(0)]
    x = min(a, b) / 64
    while x < a:
        points.append(x)
        x *= 4
    points.append(a)

    def J(D):
        return quad(lambda s: line(b - s * cos(phi), sqrt(D * D + (s * sin(phi)) ** 2))
                    - line(-s * cos(phi), sqrt(D * D + (s * sin(phi)) ** 2)), points)

    c = sqrt(a * a + b * b - 2 * a * b * cos(phi))
    r = (ipar(a) + ipar(b) - ipar(c) - ipar(0) + 2 * cos(phi) * (J(l) - J(0))) / (2 * pi * a * l)
    mp.dps = old
    return r


CASES = [
    ("TINY-PAR: 1e-3 squares at distance 10", "c11", (1e-3, 1e-3, 10)),
    ("PAR-D1em6: unit squares at 1e-6", "c11", (1, 1, 1e-6)),
    ("PAR-D100", "c11", (1, 1, 100)),
    ("C-11 aspect 1e4 at 1e3", "c11", (1, 1e-4, 1000)),
    ("C-13 thin strips far along c", "c13", (0, 1, 0, 1e-4, 0, 1, 0, 1e-4, 1000)),
    ("C-13 grazing, offset 5 at c = 0.01", "c13", (0, 1, 0, 1, 5, 6, 0, 1, 0.01)),
    ("C-13 far along x (1e5)", "c13", (0, 1, 0, 1, 1e5, 100001, 0, 1, 1)),
    ("C-13 diagonal offset 100", "c13", (-1, 1, -1, 1, 100, 101, 100, 101, 1)),
    ("C-13 overlapping at c = 1e-6", "c13", (0, 1, 0, 1, 0.3, 1.7, -0.2, 0.4, 1e-6)),
    ("C-14 W = 1e-6", "c14", (1e-6, 1, 1)),
    ("C-14 W = H = 1e4", "c14", (1e4, 1e4, 1)),
    ("perpendicular, shifted half an edge (PERP-SHIFT0p5)", "perp", (0, 1, 0, 1, 0.5, 1.5, 0, 1)),
    ("perpendicular, far along the common line", "perp", (0, 1, 0, 1, 1e5, 100001, 0, 1)),
    ("perpendicular, far from the common line", "perp", (0, 1, 1000, 1001, 0, 1, 1000, 1001)),
    ("perpendicular, gap 1e-6", "perp", (0, 1, 1e-6, 1, 0, 1, 0, 1)),
    ("PT-TINY-FAR: 1e-3 square at distance 5", "ptpar", (-5e-4, 5e-4, -5e-4, 5e-4, 5)),
    ("point to parallel, off axis 1e3", "ptpar", (1000, 1001, 1000, 1001, 1)),
    ("point to parallel, grazing 1e4 at c = 1e-6", "ptpar", (1e4, 10000.0001, 10, 11, 1e-6)),
    ("point to perpendicular, small at 1e3", "pperp", (0.2, 0.3, 0.5, 0.6, 1000)),
    ("point to perpendicular, far along x", "pperp", (1e5, 100001, 0, 1, 1)),
    ("point to perpendicular corner, a = 1e-6", "pperpc", (1e-6, 1, 1)),
    ("C-41 r1 = 0.2, r2 = 10", "disks", (0.2, 10, 1)),
    ("C-41 tiny disks", "disks", (1e-6, 1e-6, 1)),
    ("triangle on axis", "ngon", (3, 1, 1)),
    ("tiny heptagon on axis", "ngon", (7, 1e-6, 1)),
    ("C-16 1 degree", "hinge", (1, 1, 1, 1)),
    ("C-16 179 degrees", "hinge", (179, 1, 1, 1)),
    ("C-16 60 degrees, 2 x 0.5 x 1.5", "hinge", (60, 2, 0.5, 1.5)),
    ("C-16 30 degrees, a = 1e-4", "hinge", (30, 1e-4, 1, 1)),
    ("C-16 wide to narrow, a/b = 1e8", "hinge", (30, 1e4, 1e-4, 1)),
    ("C-16 narrow to wide at 0.01 degree", "hinge", (0.01, 1e-4, 1e4, 1)),
]

ENUM = {"c11": "kC11", "c13": "kC13", "c14": "kC14", "perp": "kPerpendicular", "ptpar": "kPointToParallel",
        "pperp": "kPointToPerpendicular", "pperpc": "kPointToPerpendicularCorner", "disks": "kCoaxialDisks",
        "ngon": "kPolygonOnAxis", "hinge": "kHinged"}

if __name__ == "__main__":
    # Rows of kHighPrecision in catalogue_test.cpp.
    for label, kind, args in CASES:
        value = globals()[kind](*args)
        arguments = ", ".join(repr(float(a)) for a in args)
        print(f'    {{"{label}", Oracle::{ENUM[kind]}, {{{arguments}}}, {nstr(value, 21, min_fixed=-4, max_fixed=2)}}},')
