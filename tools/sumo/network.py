"""gnep's intersection as a SUMO network: the same arms (headings, lengths), 3.15 m lanes, and every
junction-internal lane shaped as gnep's reference path of that manoeuvre.

gnep's paths come from `gnep-solve --export-paths` (CSV: arm, manoeuvre, s, x, y, yaw, kappa, dkappa every
0.1 m). Each arm k is one edge in{k} (towards the centre) and one edge out{k}; both end CUT metres from the
centre along the arm's axis, before any turn begins (gnep's right turn starts 10.4 m out on the default
map), so the straight lanes are gnep's straight approach and exit, and the internal lane of
in{k} -> out{j} is gnep's path between the two cuts, point for point (SUMO rounds to 1 cm).
"""
import csv
import math
import os
import subprocess
from dataclasses import dataclass, field

MANOEUVRES = ("left", "straight", "right")
JUNCTION_TYPES = ("priority", "right_before_left", "allway_stop")
CUT = 10.5  # [m] from the centre along each arm's axis: where the junction begins (SUMO's stop line)


def exit_arm(arm, manoeuvre):
    """Arms are counter-clockwise; right-hand traffic: a left turn leaves by the arm before."""
    return (arm + {"left": 3, "straight": 2, "right": 1}[manoeuvre]) % 4


@dataclass
class Path:
    """One gnep reference path, sampled every ds metres of arc length."""
    s: list = field(default_factory=list)
    x: list = field(default_factory=list)
    y: list = field(default_factory=list)
    yaw: list = field(default_factory=list)
    kappa: list = field(default_factory=list)

    @property
    def length(self):
        return self.s[-1]

    def at(self, s):
        """(x, y, yaw) at arc length s, linear between samples, clamped to the ends."""
        ds = self.s[1] - self.s[0]
        i = min(max(int(s / ds), 0), len(self.s) - 2)
        f = min(max((s - self.s[i]) / ds, 0.0), 1.0)
        dyaw = math.atan2(math.sin(self.yaw[i + 1] - self.yaw[i]), math.cos(self.yaw[i + 1] - self.yaw[i]))
        return (self.x[i] + f * (self.x[i + 1] - self.x[i]), self.y[i] + f * (self.y[i + 1] - self.y[i]),
                self.yaw[i] + f * dyaw)

    def kappa_at(self, s):
        ds = self.s[1] - self.s[0]
        return self.kappa[min(max(int(round(s / ds)), 0), len(self.s) - 1)]

    def project(self, px, py, s_hint=None, window=15.0):
        """Arc length of the point of the path nearest (px, py) and its distance; searched within
        `window` metres of s_hint when given (paths overlap near the centre)."""
        ds = self.s[1] - self.s[0]
        lo, hi = 0, len(self.s) - 2
        if s_hint is not None:
            lo = max(0, int((s_hint - window) / ds))
            hi = min(len(self.s) - 2, int((s_hint + window) / ds) + 1)
        best = (float("inf"), 0.0)
        for i in range(lo, hi + 1):
            ax, ay, bx, by = self.x[i], self.y[i], self.x[i + 1], self.y[i + 1]
            vx, vy = bx - ax, by - ay
            t = ((px - ax) * vx + (py - ay) * vy) / (vx * vx + vy * vy)
            # inside a segment; past the first or last sample the (straight) ends are extended
            t = max(0.0 if i > 0 else -1e9, min(1.0 if i < len(self.s) - 2 else 1e9, t))
            d = math.hypot(ax + t * vx - px, ay + t * vy - py)
            if d < best[0]:
                best = (d, self.s[i] + t * ds)
        return best[1], best[0]


def read_paths(csv_path):
    """{(arm, manoeuvre): Path} from gnep-solve --export-paths."""
    paths = {}
    with open(csv_path) as f:
        for r in csv.DictReader(f):
            p = paths.setdefault((int(r["arm"]), r["manoeuvre"]), Path())
            p.s.append(float(r["s"]))
            p.x.append(float(r["x"]))
            p.y.append(float(r["y"]))
            p.yaw.append(float(r["yaw"]))
            p.kappa.append(float(r["kappa"]))
    return paths


def export_paths(gnep_solve, out_csv, scenario=None):
    cmd = [gnep_solve, "--export-paths", out_csv] + (["--scenario", scenario] if scenario else [])
    subprocess.run(cmd, check=True)
    return read_paths(out_csv)


@dataclass
class Arms:
    headings: list  # [rad], counter-clockwise
    lengths: list   # [m]
    lane_width: float


def arms_from_paths(paths):
    """Arm headings and lengths from the paths themselves: the straight path from arm k starts on
    its incoming lane at rho u_k + (w/2) n_k (docs/model.md)."""
    headings, lengths, width = [], [], None
    for k in range(4):
        p = paths[(k, "straight")]
        th = p.yaw[0] + math.pi  # the car drives towards the centre
        th = math.atan2(math.sin(th), math.cos(th))
        ux, uy, nx, ny = math.cos(th), math.sin(th), -math.sin(th), math.cos(th)
        rho = p.x[0] * ux + p.y[0] * uy
        w2 = p.x[0] * nx + p.y[0] * ny
        headings.append(th)
        lengths.append(rho)
        width = 2 * w2
    return Arms(headings, lengths, width)


def internal_shape(paths, arms, arm, manoeuvre, cut=CUT):
    """gnep's path of (arm, manoeuvre) between the cut on the entry arm and the cut on the exit arm."""
    p = paths[(arm, manoeuvre)]
    s0 = arms.lengths[arm] - cut
    s1 = p.length - (arms.lengths[exit_arm(arm, manoeuvre)] - cut)
    pts = [p.at(s0)[:2]]
    ds = p.s[1] - p.s[0]
    i = int(math.ceil(s0 / ds + 1e-9))
    while p.s[i] < s1 - 1e-9:
        pts.append((p.x[i], p.y[i]))
        i += 1
    pts.append(p.at(s1)[:2])
    pts = [q for k, q in enumerate(pts) if k == 0 or math.hypot(q[0] - pts[k - 1][0], q[1] - pts[k - 1][1]) > 1e-6]
    return pts, s0, s1


def _fmt(pts):
    return " ".join(f"{x:.2f},{y:.2f}" for x, y in pts)


def gnep_rules(junction_type, cut=CUT, priority_arms=(1, 3)):
    """gnep's map rules (the intersection JSON of gnep-lcmd --map) of this SUMO junction type: an
    all-way stop's signs on every arm; the priority junction's give-way signs on the arms off the
    main road; right before left. Every line at SUMO's (cut)."""
    if junction_type == "allway_stop":
        return {"arms": [{"stop": True, "stop_line": cut} for _ in range(4)]}
    if junction_type == "priority":
        return {"arms": [{"give_way": k not in priority_arms, "stop_line": cut} for k in range(4)]}
    if junction_type == "right_before_left":
        return {"right_before_left": True, "arms": [{"stop_line": cut} for _ in range(4)]}
    raise ValueError(f"junction type '{junction_type}'")


def write_network(paths, junction_type, out_dir, netconvert="netconvert", cut=CUT, priority_arms=(1, 3)):
    """Writes out_dir/gnep.{nod,edg,con}.xml and builds out_dir/gnep.net.xml. Returns the net path.
    In a `priority` junction the road through `priority_arms` is the main road."""
    if junction_type not in JUNCTION_TYPES:
        raise ValueError(f"junction type '{junction_type}': expected one of {', '.join(JUNCTION_TYPES)}")
    arms = arms_from_paths(paths)
    os.makedirs(out_dir, exist_ok=True)
    base = os.path.join(out_dir, "gnep")
    u = [(math.cos(t), math.sin(t)) for t in arms.headings]
    corners = []
    for k in range(4):
        ux, uy = u[k]
        nx, ny = -uy, ux
        w = arms.lane_width
        corners += [(cut * ux - w * nx, cut * uy - w * ny), (cut * ux + w * nx, cut * uy + w * ny)]
    with open(base + ".nod.xml", "w") as f:
        f.write("<nodes>\n")
        f.write(f'  <node id="C" x="0" y="0" type="{junction_type}" shape="{_fmt(corners + corners[:1])}"/>\n')
        for k in range(4):
            L = arms.lengths[k]
            f.write(f'  <node id="E{k}" x="{L * u[k][0]:.4f}" y="{L * u[k][1]:.4f}" type="dead_end"/>\n')
        f.write("</nodes>\n")
    with open(base + ".edg.xml", "w") as f:
        f.write("<edges>\n")
        for k in range(4):
            L, (ux, uy) = arms.lengths[k], u[k]
            far, near = (L * ux, L * uy), (cut * ux, cut * uy)
            prio = 2 if (junction_type == "priority" and k in priority_arms) else 1
            common = f'numLanes="1" width="{arms.lane_width:.2f}" speed="13.89" priority="{prio}" spreadType="right"'
            f.write(f'  <edge id="in{k}" from="E{k}" to="C" {common} shape="{_fmt([far, near])}"/>\n')
            f.write(f'  <edge id="out{k}" from="C" to="E{k}" {common} shape="{_fmt([near, far])}"/>\n')
        f.write("</edges>\n")
    with open(base + ".con.xml", "w") as f:
        f.write("<connections>\n")
        for k in range(4):
            for m in MANOEUVRES:
                pts, _, _ = internal_shape(paths, arms, k, m, cut)
                f.write(f'  <connection from="in{k}" to="out{exit_arm(k, m)}" fromLane="0" toLane="0" '
                        f'shape="{_fmt(pts)}"/>\n')
        f.write("</connections>\n")
    net = base + ".net.xml"
    subprocess.run([netconvert, "-n", base + ".nod.xml", "-e", base + ".edg.xml", "-x", base + ".con.xml",
                    "--no-turnarounds", "true", "--offset.disable-normalization", "true",
                    "--junctions.corner-detail", "0", "--output-file", net, "--no-warnings", "true"],
                   check=True, stdout=subprocess.DEVNULL)
    return net


def lane_agreement(net_file, paths, cut=CUT):
    """Max distance [m] of every lane-shape vertex of the net's lanes from gnep's path of the route
    they belong to, and per (arm, manoeuvre) the worst. Checks the straight edges too."""
    import sumolib  # noqa: PLC0415  (from the venv)
    net = sumolib.net.readNet(net_file, withInternal=True)
    arms = arms_from_paths(paths)
    worst = {}
    for k in range(4):
        for m in MANOEUVRES:
            p = paths[(k, m)]
            j = exit_arm(k, m)
            lanes = [net.getEdge(f"in{k}").getLane(0)]
            conn = [c for c in net.getEdge(f"in{k}").getOutgoing()[net.getEdge(f"out{j}")]][0]
            via = conn.getViaLaneID()
            while via:  # a turn may be split at internal junctions: follow the via chain
                lane = net.getLane(via)
                lanes.append(lane)
                nxt = [c.getViaLaneID() for c in lane.getOutgoing() if c.getViaLaneID()]
                via = nxt[0] if nxt and net.getLane(nxt[0]).getEdge().getFunction() == "internal" else None
            lanes.append(net.getEdge(f"out{j}").getLane(0))
            d = 0.0
            shape_len = 0.0
            for lane in lanes:
                shape = lane.getShape()
                for (ax, ay), (bx, by) in zip(shape, shape[1:]):  # vertices and midpoints
                    for px, py in ((ax, ay), (0.5 * (ax + bx), 0.5 * (ay + by)), (bx, by)):
                        d = max(d, p.project(px, py)[1])
                    shape_len += math.hypot(bx - ax, by - ay)
            worst[(k, m)] = (d, shape_len, p.length, len(lanes))
    return worst
