"""Checks of SUMO's pose conventions and the footprint check (tools/sumo/geometry2d.py); plain python3.
Run by the ctest before the co-simulation: python3 tools/sumo/test_geometry2d.py"""
import math
import random
import sys

import geometry2d as g2


def boundary(poly, n=200):
    """n points on each edge."""
    for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1]):
        for k in range(n):
            f = k / n
            yield ax + f * (bx - ax), ay + f * (by - ay)


def inside(poly, x, y):
    """Convex, counter-clockwise."""
    return all((bx - ax) * (y - ay) - (by - ay) * (x - ax) >= 0 for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1]))


def main():
    bad = []
    # compass: 0 = north, 90 = east, clockwise; yaw: 0 = +x (east), counter-clockwise
    for compass, yaw in ((0.0, math.pi / 2), (90.0, 0.0), (180.0, -math.pi / 2), (270.0, math.pi), (45.0, math.pi / 4)):
        got = g2.compass_to_yaw(compass)
        if abs(math.atan2(math.sin(got - yaw), math.cos(got - yaw))) > 1e-12:
            bad.append(f"compass {compass} -> yaw {got}, expected {yaw}")
    rng = random.Random(16)
    for _ in range(500):
        yaw = rng.uniform(-math.pi, math.pi)
        back = g2.compass_to_yaw(g2.yaw_to_compass(yaw))
        if abs(math.atan2(math.sin(back - yaw), math.cos(back - yaw))) > 1e-9:
            bad.append(f"yaw {yaw} -> compass -> {back}")
        x, y, L = rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(3, 6)
        fx, fy = g2.front_from_centre(x, y, yaw, L)
        if abs(math.hypot(fx - x, fy - y) - L / 2) > 1e-9 or max(map(abs, (g2.centre_from_front(fx, fy, yaw, L)[0] - x,
                                                                        g2.centre_from_front(fx, fy, yaw, L)[1] - y))) > 1e-9:
            bad.append("front/centre not inverse")
    # the footprint check against brute force: 300 random pairs of rectangles
    for _ in range(500):
        p = g2.rectangle(0.0, 0.0, rng.uniform(-math.pi, math.pi), 4.09, 1.73)
        q = g2.rectangle(rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-math.pi, math.pi), 4.09, 1.73)
        touching = any(inside(q, x, y) for x, y in boundary(p, 50)) or any(inside(p, x, y) for x, y in boundary(q, 50))
        brute = 0.0 if touching else min(math.hypot(a[0] - b[0], a[1] - b[1])
                                         for a in boundary(p, 40) for b in boundary(q, 40))
        if g2.overlap(p, q) and brute > 0.06:  # beyond the sampling's resolution
            bad.append(f"overlap reported, brute force {brute:.3f} m apart: {p} {q}")
        if not g2.overlap(p, q):
            if touching:
                bad.append(f"no overlap reported, brute force touching: {p} {q}")
            elif not (g2.gap(p, q) <= brute + 1e-9 and brute - g2.gap(p, q) < 0.06):
                bad.append(f"gap {g2.gap(p, q)} vs brute force {brute}")
    # two cars side by side, 0.5 m between them; nose to tail, 2 m
    a = g2.rectangle(0, 0, 0, 4.0, 2.0)
    if abs(g2.gap(a, g2.rectangle(0, 2.5, 0, 4.0, 2.0)) - 0.5) > 1e-9 or abs(g2.gap(a, g2.rectangle(6, 0, 0, 4.0, 2.0)) - 2.0) > 1e-9:
        bad.append("axis-aligned gaps")
    for b in bad[:10]:
        print("FAILED:", b)
    print(f"geometry2d: {len(bad)} failures")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
