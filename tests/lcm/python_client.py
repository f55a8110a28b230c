"""A client that is not ours: the PyPI `lcm` package with lcm-gen's Python types publishes object
lists of paper case 1 to a running gnep-lcmd and reads the answers (one trajectory and one status
per list). Usage: python_client.py GENERATED_PYTHON_DIR [LISTS]"""
import math
import select
import sys
import time

sys.path.insert(0, sys.argv[1])
import lcm  # noqa: E402  (PyPI lcm 1.5.3)
from gnep_lcm import object_list_t, object_t, planner_status_t, trajectory_t  # noqa: E402

LISTS = int(sys.argv[2]) if len(sys.argv) > 2 else 50
LANE_WIDTH, ARM_LENGTH = 3.15, 60.0


def car_on_approach(obj_id, arm_heading, s, v):
    """A car on the approach lane of an arm of the paper's intersection, s metres from the arm's end
    (right-hand traffic: the lane centre is half a lane to the right of the arm's axis)."""
    o = object_t()
    r = ARM_LENGTH - s
    o.id = obj_id
    o.classification = object_t.CLASS_CAR
    o.x = r * math.cos(arm_heading) - 0.5 * LANE_WIDTH * math.sin(arm_heading)
    o.y = r * math.sin(arm_heading) + 0.5 * LANE_WIDTH * math.cos(arm_heading)
    o.yaw = math.atan2(math.sin(arm_heading + math.pi), math.cos(arm_heading + math.pi))
    o.v, o.a = v, 0.0
    o.length, o.width = 4.09, 1.73
    o.existence_probability = 1.0
    o.position_covariance = [0.01, 0.0, 0.0, 0.01]
    o.yaw_variance, o.v_variance = 1e-4, 0.01
    return o


statuses, trajectories, predictions = {}, {}, {}


def on_status(channel, data):
    m = planner_status_t.decode(data)
    statuses.setdefault(m.source_seq, []).append(m)


def on_trajectory(channel, data):
    m = trajectory_t.decode(data)
    (trajectories if channel == "GNEP_TRAJECTORY" else predictions).setdefault(m.source_seq, []).append(m)


lc = lcm.LCM()  # LCM_DEFAULT_URL
lc.subscribe("GNEP_STATUS", on_status)
lc.subscribe("GNEP_TRAJECTORY", on_trajectory)
lc.subscribe("GNEP_PREDICTION", on_trajectory)


def pump(seconds):
    end = time.time() + seconds
    while time.time() < end:
        r, _, _ = select.select([lc.fileno()], [], [], max(0.0, end - time.time()))
        if r:
            lc.handle()


pump(0.2)
for k in range(LISTS):
    msg = object_list_t()
    msg.utime = int(time.time() * 1e6)
    msg.seq = k + 1
    msg.frame_id = "map"
    msg.has_ego = True
    msg.ego = car_on_approach(1, math.pi / 4, 20.0 + 0.3 * k, 7.0)          # arm 0 (NE)
    msg.objects = [car_on_approach(2, 5 * math.pi / 4, 25.0 + 0.3 * k, 7.5)]  # arm 2 (SW)
    msg.num_objects = len(msg.objects)
    lc.publish("GNEP_OBJECT_LIST", msg.encode())
    wait_until = time.time() + 3.0  # one list at a time: the answer first (or 3 s)
    while time.time() < wait_until and not (msg.seq in statuses and msg.seq in trajectories):
        pump(0.01)
deadline = time.time() + 5.0
while time.time() < deadline and not all(s in statuses and s in trajectories for s in range(1, LISTS + 1)):
    pump(0.05)

codes = {}
for s in range(1, LISTS + 1):
    for m in statuses.get(s, []):
        codes[m.code] = codes.get(m.code, 0) + 1
missing = [s for s in range(1, LISTS + 1) if len(statuses.get(s, [])) != 1 or len(trajectories.get(s, [])) != 1]
planned = sum(n for c, n in codes.items() if c < 100)
print(f"python client: {LISTS} lists, status codes {codes}, predictions {len(predictions)}, "
      f"not answered exactly once: {missing}")
first = trajectories.get(1, [None])[0]
if first is not None:
    p = first.points[0]
    print(f"first plan: {first.num_points} points, type {first.type}, starts at ({p.x:.2f}, {p.y:.2f}) v {p.v:.2f}")
# Behaviour, not plan quality: every list answered once, by known codes, most of them with a plan
# (the others with ERR_PLANNER and a FALLBACK stop, when the grids hold no feasible profile).
known = all(c in (planner_status_t.OK, planner_status_t.OK_APPROXIMATE, planner_status_t.OK_EGO_ALONE,
                  planner_status_t.OK_STOP_SIGN, planner_status_t.OK_GIVE_WAY, planner_status_t.OK_YIELD,
                  planner_status_t.DEADLINE_MISSED, planner_status_t.ERR_PLANNER) for c in codes)
ok = not missing and known and planned >= LISTS // 2 and first is not None and first.type == trajectory_t.TYPE_NORMAL
print("PASSED" if ok else "FAILED")
sys.exit(0 if ok else 1)
