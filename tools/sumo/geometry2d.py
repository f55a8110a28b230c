"""Footprints as rectangles, SUMO's and gnep's pose conventions, and the independent overlap check."""
import math


def compass_to_yaw(angle_deg):
    """SUMO's angle (0 = north, clockwise, degrees) -> gnep's yaw (counter-clockwise from +x, rad)."""
    yaw = math.radians(90.0 - angle_deg)
    return math.atan2(math.sin(yaw), math.cos(yaw))


def yaw_to_compass(yaw):
    return (90.0 - math.degrees(yaw)) % 360.0


def centre_from_front(fx, fy, yaw, length):
    """SUMO's position is the front bumper's middle; gnep's object is the footprint's centre."""
    return fx - 0.5 * length * math.cos(yaw), fy - 0.5 * length * math.sin(yaw)


def front_from_centre(cx, cy, yaw, length):
    return cx + 0.5 * length * math.cos(yaw), cy + 0.5 * length * math.sin(yaw)


def rectangle(cx, cy, yaw, length, width):
    """Corners of the footprint, counter-clockwise."""
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = 0.5 * length, 0.5 * width
    return [(cx + c * dx - s * dy, cy + s * dx + c * dy) for dx, dy in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))]


def _axes(poly):
    for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1]):
        yield (-(by - ay), bx - ax)


def overlap(p, q):
    """Separating axis test of two convex polygons (touching counts as overlap)."""
    for nx, ny in list(_axes(p)) + list(_axes(q)):
        pa = [x * nx + y * ny for x, y in p]
        qa = [x * nx + y * ny for x, y in q]
        if max(pa) < min(qa) or max(qa) < min(pa):
            return False
    return True


def _point_segment(px, py, ax, ay, bx, by):
    vx, vy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((px - ax) * vx + (py - ay) * vy) / (vx * vx + vy * vy)))
    return math.hypot(ax + t * vx - px, ay + t * vy - py)


def gap(p, q):
    """Distance between two convex polygons [m]; 0 when they overlap."""
    if overlap(p, q):
        return 0.0
    d = float("inf")
    for a, b in ((p, q), (q, p)):
        for px, py in a:
            for (ax, ay), (bx, by) in zip(b, b[1:] + b[:1]):
                d = min(d, _point_segment(px, py, ax, ay, bx, by))
    return d
