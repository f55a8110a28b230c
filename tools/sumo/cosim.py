"""One co-simulation run: SUMO (libsumo, 0.1 s steps) drives the other cars; the ego is driven by
gnep-lcmd over LCM (`--ego gnep`) or by SUMO's own driver model (`--ego sumo`, the baseline).

Each step (ego gnep): SUMO's state -> object_list_t (footprint centres, yaw counter-clockwise from +x)
-> gnep-lcmd -> trajectory_t; the ego takes the plan's state dt later (perfect tracking) and is put
there in SUMO by moveToXY(keepRoute=2) on its route, whose turn lane is the planner's path, so
SUMO's drivers see it where it is. The clock is lock-step (the lists carry the simulation's time;
the daemon's time gate is opened as for a log replay), so a run does not depend on wall time.
"""
import math
import os
import select
import signal
import subprocess
import sys
import time

import geometry2d as g2
import network
import scenarios

DT = 0.1  # [s]
T_MAX = 40.0  # [s] a run that has not finished by then is "stuck"
STOP_V = 0.1  # [m/s] below: stopped
UTIME0 = 1_800_000_000_000_000  # [us] the lists' clock at t = 0


class Daemon:
    """gnep-lcmd as a child process (inside the caller's network namespace)."""

    def __init__(self, binary, log_path, args=()):
        self.log_path = log_path
        self.log = open(log_path, "w")
        self.proc = subprocess.Popen([binary, "--stale-ms", "1e12", "--seq-reset-ms", "1e12", "--watchdog-ms", "1e6",
                                      *args], stdout=self.log, stderr=subprocess.STDOUT)
        for _ in range(600):
            if "listening on" in open(log_path).read():
                return
            if self.proc.poll() is not None:
                break
            time.sleep(0.02)
        raise RuntimeError(f"gnep-lcmd did not start: {open(log_path).read()}")

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        rc = self.proc.wait(timeout=20)
        self.log.close()
        return rc, open(self.log_path).read()


class Link:
    """The LCM side: publish a list, wait for its status (and its trajectory when one is announced)."""

    def __init__(self, gen_python_dir):
        sys.path.insert(0, gen_python_dir)
        import lcm  # noqa: PLC0415
        from gnep_lcm import object_list_t, object_t, planner_status_t, trajectory_t  # noqa: PLC0415
        self.T = dict(list=object_list_t, obj=object_t, status=planner_status_t, traj=trajectory_t)
        self.lc = lcm.LCM()  # LCM_DEFAULT_URL (udpm in scripts/lcm-netns.sh)
        self.status, self.traj = {}, {}
        self.lc.subscribe("GNEP_STATUS", lambda c, d: self._on(self.status, planner_status_t.decode(d)))
        self.lc.subscribe("GNEP_TRAJECTORY", lambda c, d: self._on(self.traj, trajectory_t.decode(d)))

    @staticmethod
    def _on(store, m):
        store[m.source_seq] = m

    def obj(self, oid, x, y, yaw, v, a, length, width):
        o = self.T["obj"]()
        o.id, o.classification = oid, self.T["obj"].CLASS_CAR
        o.x, o.y, o.yaw, o.v, o.a = x, y, yaw, max(v, 0.0), a
        o.length, o.width, o.existence_probability = length, width, 1.0
        o.position_covariance = [0.01, 0.0, 0.0, 0.01]
        o.yaw_variance, o.v_variance = 1e-4, 0.01
        return o

    def ask(self, seq, utime, ego, objects, timeout=3.0):
        m = self.T["list"]()
        m.utime, m.seq, m.frame_id, m.has_ego, m.ego = utime, seq, "map", True, ego
        m.objects, m.num_objects = objects, len(objects)
        t0 = time.perf_counter()
        self.lc.publish("GNEP_OBJECT_LIST", m.encode())
        end = t0 + timeout
        while time.perf_counter() < end:
            st = self.status.get(seq)
            if st is not None and (st.trajectory_type < 0 or seq in self.traj):
                return st, self.traj.pop(seq, None), 1e3 * (time.perf_counter() - t0)
            r, _, _ = select.select([self.lc.fileno()], [], [], max(0.0, end - time.perf_counter()))
            if r:
                self.lc.handle()
        return self.status.get(seq), self.traj.pop(seq, None), None


def sample_plan(traj, t):
    """The plan's (x, y, yaw, v, a, kappa) at t [s] from its start, linear between points."""
    pts = traj.points
    if t <= pts[0].t:
        p = pts[0]
        return p.x, p.y, p.yaw, p.v, p.a, p.kappa
    for p, q in zip(pts, pts[1:]):
        if q.t >= t:
            f = (t - p.t) / (q.t - p.t) if q.t > p.t else 0.0
            dyaw = math.atan2(math.sin(q.yaw - p.yaw), math.cos(q.yaw - p.yaw))
            return (p.x + f * (q.x - p.x), p.y + f * (q.y - p.y), p.yaw + f * dyaw, p.v + f * (q.v - p.v),
                    p.a + f * (q.a - p.a), p.kappa + f * (q.kappa - p.kappa))
    p = pts[-1]
    return p.x, p.y, p.yaw, 0.0 if p.v < STOP_V else p.v, p.a, p.kappa


def sumo_args(net, routes, seed):
    return ["sumo", "-n", net, "-r", routes, "--step-length", str(DT), "--seed", str(seed),
            "--collision.check-junctions", "true", "--collision.action", "warn", "--collision.mingap-factor", "0",
            "--no-step-log", "true", "--no-warnings", "true", "--time-to-teleport", "-1",
            "--default.action-step-length", str(DT)]


def write_routes(path, cars, ego_arm, ego_manoeuvre):
    """Routes of every (arm, manoeuvre), one vType, and the cars; the ego departs at t = 0 from the
    paper's state (SUMO's departPos is the front bumper)."""
    with open(path, "w") as f:
        f.write("<routes>\n")
        f.write(f'  <vType id="car" length="{scenarios.CAR_LENGTH}" width="{scenarios.CAR_WIDTH}" accel="2.5" '
                'decel="4.0" emergencyDecel="9.0" sigma="0.5" minGap="2.0" speedFactor="normc(0.8,0.1,0.6,1.0)"/>\n')
        f.write(f'  <vType id="ego" length="{scenarios.CAR_LENGTH}" width="{scenarios.CAR_WIDTH}" accel="2.5" '
                'decel="4.0" emergencyDecel="9.0" sigma="0.0" minGap="2.0" speedFactor="0.8" color="1,0,0"/>\n')
        for k in range(4):
            for m in network.MANOEUVRES:
                f.write(f'  <route id="r{k}{m}" edges="in{k} out{network.exit_arm(k, m)}"/>\n')
        ego_front = scenarios.EGO_S0 + 0.5 * scenarios.CAR_LENGTH
        f.write(f'  <vehicle id="ego" type="ego" route="r{ego_arm}{ego_manoeuvre}" depart="0" '
                f'departPos="{ego_front:.2f}" departSpeed="{scenarios.EGO_V0:.2f}"/>\n')
        for c in cars:
            checks = ' insertionChecks="none"' if c.get("place") else ""
            f.write(f'  <vehicle id="{c["id"]}" type="car" route="r{c["arm"]}{c["manoeuvre"]}" depart="{c["depart"]:.1f}" '
                    f'departPos="{c["pos"]:.2f}" departSpeed="{c["speed"]:.2f}"{checks}/>\n')
        f.write("</routes>\n")


def run(net, paths, junction_type, scenario, seed, ego_driver, work, link=None, ego_arm=0, ego_manoeuvre="left"):
    """One run; returns its record (a dict of the metrics). link: a Link (ego_driver 'gnep')."""
    import libsumo as ts  # noqa: PLC0415  (in the venv)
    arms = network.arms_from_paths(paths)
    path = paths[(ego_arm, ego_manoeuvre)]
    L, W = scenarios.CAR_LENGTH, scenarios.CAR_WIDTH
    s_line = arms.lengths[ego_arm] - network.CUT  # the stop line (junction entry) on the ego's path [m]
    exit_arm = network.exit_arm(ego_arm, ego_manoeuvre)
    s_done = path.length - (arms.lengths[exit_arm] - network.CUT) + 5.0  # ego centre 5 m past the junction
    cars = scenarios.draw(scenario, seed, arms.lengths[ego_arm], network.CUT, ego_arm)
    routes = os.path.join(work, f"{junction_type}-{scenario}-{seed}-{ego_driver}.rou.xml")
    write_routes(routes, cars, ego_arm, ego_manoeuvre)
    ts.start(sumo_args(net, routes, seed))
    rec = dict(junction=junction_type, scenario=scenario, seed=seed, ego=ego_driver, cars=len(cars), completed=False,
               time=None, sumo_collisions=0, footprint_collision_steps=0, first_collision_t=None, min_gap=None,
               stops=[], stop_line_compliant=None, lists=0, answered=0, codes={}, fallbacks=0, err_answers=0,
               max_jerk_lon=0.0, max_jerk_lat=0.0, latency_ms=[], pose_error_max=0.0, sumo_speed_error_max=0.0, min_gap_ahead=None, object_lateral_max=0.0,
               collision_partners=[], inconsistent_collision_steps=0, stuck_s=None)
    obj_ids, seq = {}, 0
    try:
        ts.simulationStep()  # t = dt: the ego and the first cars are on the map
        ts.vehicle.setSpeedMode("ego", 0 if ego_driver == "gnep" else 31)
        ts.vehicle.setLaneChangeMode("ego", 0)
        x, y, yaw = path.at(scenarios.EGO_S0)
        ego = dict(x=x, y=y, yaw=yaw, v=scenarios.EGO_V0, a=0.0, kappa=0.0, s=scenarios.EGO_S0)
        plan, plan_t0 = None, 0.0
        stopped, crossed_line, a_prev, alat_prev = False, False, None, None
        collided_pairs, seen = set(), set()
        t = DT
        while t < T_MAX + 1e-9:
            ids = [v for v in ts.vehicle.getIDList() if v != "ego"]
            seen.update(ids)
            others = {}
            for vid in ids:
                fx, fy = ts.vehicle.getPosition(vid)
                oyaw = g2.compass_to_yaw(ts.vehicle.getAngle(vid))
                cx, cy = g2.centre_from_front(fx, fy, oyaw, L)
                others[vid] = (cx, cy, oyaw, ts.vehicle.getSpeed(vid), ts.vehicle.getAcceleration(vid),
                               ts.vehicle.getRouteID(vid))
            if ego_driver == "sumo":  # the baseline: read SUMO's ego like any car
                fx, fy = ts.vehicle.getPosition("ego")
                eyaw = g2.compass_to_yaw(ts.vehicle.getAngle("ego"))
                cx, cy = g2.centre_from_front(fx, fy, eyaw, L)
                s, _ = path.project(cx, cy, ego["s"])
                ego.update(x=cx, y=cy, yaw=eyaw, v=ts.vehicle.getSpeed("ego"), a=ts.vehicle.getAcceleration("ego"),
                           kappa=path.kappa_at(s), s=s)
            else:
                objects = []
                near = sorted(others.items(), key=lambda kv: math.hypot(kv[1][0] - ego["x"], kv[1][1] - ego["y"]))[:63]
                for vid, (cx, cy, oyaw, v, a, _) in near:
                    oid = obj_ids.setdefault(vid, len(obj_ids) + 2)
                    objects.append(link.obj(oid, cx, cy, oyaw, v, a, L, W))
                seq += 1
                rec["lists"] += 1
                st, traj, lat = link.ask(seq, UTIME0 + int(round(t * 1e6)),
                                         link.obj(1, ego["x"], ego["y"], ego["yaw"], ego["v"], ego["a"], L, W), objects)
                if st is not None:
                    rec["answered"] += 1 if (st.trajectory_type < 0 or traj is not None) else 0
                    rec["codes"][str(st.code)] = rec["codes"].get(str(st.code), 0) + 1
                    rec["err_answers"] += 1 if st.code >= 100 else 0
                    if lat is not None:
                        rec["latency_ms"].append(lat)
                if traj is not None and traj.num_points > 0:
                    plan, plan_t0 = traj, t
                    if traj.type != 0:
                        rec["fallbacks"] += 1
                if plan is not None:
                    nx_, ny_, nyaw, nv, na, nk = sample_plan(plan, t + DT - plan_t0)
                else:  # no plan yet: brake at 2.5 m/s^2 along the path
                    nv = max(0.0, ego["v"] - 2.5 * DT)
                    na = (nv - ego["v"]) / DT
                    nx_, ny_, nyaw = path.at(ego["s"] + 0.5 * (ego["v"] + nv) * DT)
                    nk = path.kappa_at(ego["s"])
                s, _ = path.project(nx_, ny_, ego["s"])
                ego.update(x=nx_, y=ny_, yaw=nyaw, v=nv, a=na, kappa=nk, s=s)
                fx, fy = g2.front_from_centre(nx_, ny_, nyaw, L)
                ts.vehicle.moveToXY("ego", "", 0, fx, fy, g2.yaw_to_compass(nyaw), keepRoute=2)
            ts.simulationStep()
            t += DT
            if ego_driver == "gnep":  # the pose SUMO holds vs the one commanded
                px, py = ts.vehicle.getPosition("ego")
                fx, fy = g2.front_from_centre(ego["x"], ego["y"], ego["yaw"], L)
                rec["pose_error_max"] = max(rec["pose_error_max"], math.hypot(px - fx, py - fy))
                rec["sumo_speed_error_max"] = max(rec["sumo_speed_error_max"], abs(ts.vehicle.getSpeed("ego") - ego["v"]))
            # the cars as they are now (after the step), the ego's footprint, gaps
            ego_rect = g2.rectangle(*(_ego_centre(ts, L) if ego_driver == "sumo" else (ego["x"], ego["y"], ego["yaw"])),
                                    L, W)
            overlap_now, gaps_now = set(), {}
            for vid in ts.vehicle.getIDList():
                if vid == "ego":
                    continue
                fx, fy = ts.vehicle.getPosition(vid)
                oyaw = g2.compass_to_yaw(ts.vehicle.getAngle(vid))
                cx, cy = g2.centre_from_front(fx, fy, oyaw, L)
                if math.hypot(cx - ego_rect[0][0], cy - ego_rect[0][1]) > 20.0:
                    continue
                gp = g2.gap(ego_rect, g2.rectangle(cx, cy, oyaw, L, W))
                rec["min_gap"] = gp if rec["min_gap"] is None else min(rec["min_gap"], gp)
                gaps_now[vid] = gp
                r = ts.vehicle.getRouteID(vid)
                if int(r[1]) == ego_arm and path.project(cx, cy, ego["s"])[0] > ego["s"]:  # ahead on the ego's arm
                    rec["min_gap_ahead"] = gp if rec["min_gap_ahead"] is None else min(rec["min_gap_ahead"], gp)
                if gp == 0.0:
                    overlap_now.add(vid)
                ref = paths[(int(r[1]), r[2:])]
                rec["object_lateral_max"] = max(rec["object_lateral_max"], ref.project(cx, cy)[1])
            if overlap_now:
                rec["footprint_collision_steps"] += 1
                if rec["first_collision_t"] is None:
                    rec["first_collision_t"] = round(t, 1)
            sumo_now = set()
            for c in ts.simulation.getCollisions():
                if "ego" in (c.collider, c.victim):
                    other = c.victim if c.collider == "ego" else c.collider
                    sumo_now.add(other)
                    if other not in collided_pairs:
                        collided_pairs.add(other)
                        rec["sumo_collisions"] += 1
                        rec["collision_partners"].append(dict(t=round(t, 1), other=other, type=c.type,
                                                              footprint_gap=gaps_now.get(other)))
            # steps where SUMO reports a contact the rigid rectangles do not show (its footprint on a
            # curve is not the rectangle of the front pose: seen 0.5-1.2 m apart, after a first contact)
            if any(gaps_now.get(o, 1e9) > 0.6 for o in sumo_now):
                rec["inconsistent_collision_steps"] += 1
                rec.setdefault("inconsistent", []).append([round(t, 1), {o: gaps_now.get(o) for o in sumo_now}])
            # jerk of what the ego executed
            alat = ego["v"] ** 2 * ego["kappa"]
            if a_prev is not None and t > 3 * DT:
                rec["max_jerk_lon"] = max(rec["max_jerk_lon"], abs(ego["a"] - a_prev) / DT)
                rec["max_jerk_lat"] = max(rec["max_jerk_lat"], abs(alat - alat_prev) / DT)
            a_prev, alat_prev = ego["a"], alat
            # stops, the stop line, completion
            s_front = ego["s"] + 0.5 * L
            if ego["v"] < STOP_V and not stopped:
                stopped = True
                rec["stops"].append(dict(t=round(t, 1), to_line=round(s_line - s_front, 2)))
            elif ego["v"] > 0.5:
                stopped = False
            if not crossed_line and s_front > s_line + 0.3:
                crossed_line = True
                rec["stop_line_compliant"] = any(-0.3 <= st_["to_line"] <= 3.0 for st_ in rec["stops"])
            if ego["s"] >= s_done:
                rec["completed"], rec["time"] = True, round(t, 1)
                break
        if not rec["completed"]:
            rec["stuck_s"] = round(ego["s"], 2)
        rec["cars_on_map"] = len(seen)  # of rec["cars"]: the others departed later than the run lasted
    finally:
        ts.close()
    lat = sorted(rec.pop("latency_ms"))
    rec["latency_p50_ms"] = lat[len(lat) // 2] if lat else None
    rec["latency_max_ms"] = lat[-1] if lat else None
    rec["latency_n"] = len(lat)
    rec["latency_sorted"] = lat
    return rec


def _ego_centre(ts, length):
    fx, fy = ts.vehicle.getPosition("ego")
    yaw = g2.compass_to_yaw(ts.vehicle.getAngle("ego"))
    cx, cy = g2.centre_from_front(fx, fy, yaw, length)
    return cx, cy, yaw
