"""Seeded traffic around the ego (arm 0, left turn by default, from s = 28 m at 7 m/s: the paper's
ego). Arrival times are drawn so that the other car reaches the junction when the ego does.

Each vehicle: id, arm, manoeuvre, depart [s], pos [m, front bumper on in{arm}], speed [m/s]; place: put
there without SUMO's insertion checks (which kept a car 12-20 m ahead of the ego waiting forever).
"""
import random

from network import MANOEUVRES

SCENARIOS = ("opposite_left", "crossing", "flows")
EGO_S0, EGO_V0 = 28.0, 7.0  # [m] (centre, arc length on the ego's path), [m/s]
CAR_LENGTH, CAR_WIDTH = 4.09, 1.73  # the Zoe's footprint, for every car


def _approach(rng, arrive, arm_length, cut):
    """A car at t = 0 (or later) that reaches the junction's entry about `arrive` s from now."""
    v = rng.uniform(6.0, 9.0)
    dist = v * arrive  # front bumper to the stop line
    pos = arm_length - cut - dist
    depart = 0.0
    if pos < 0.0:  # not yet on the map: it enters later at the arm's end
        depart, pos = -pos / v, 0.0
    return depart, max(pos, 0.0), v


def ego_arrival(arm_length, cut):
    """When the paper's ego, unhindered, reaches the stop line [s]."""
    return (arm_length - cut - (EGO_S0 + 0.5 * CAR_LENGTH)) / EGO_V0


def draw(kind, seed, arm_length=60.0, cut=10.5, ego_arm=0):
    """The other vehicles of one run."""
    if kind not in SCENARIOS:
        raise ValueError(f"scenario '{kind}': expected one of {', '.join(SCENARIOS)}")
    rng = random.Random(seed * 7919 + SCENARIOS.index(kind))
    t_ego = ego_arrival(arm_length, cut)
    cars = []
    opposite, left_of, right_of = (ego_arm + 2) % 4, (ego_arm + 1) % 4, (ego_arm + 3) % 4
    if kind == "opposite_left":
        d, p, v = _approach(rng, t_ego + rng.uniform(-1.5, 1.5), arm_length, cut)
        cars.append(dict(id="opp", arm=opposite, manoeuvre="left", depart=d, pos=p, speed=v))
    elif kind == "crossing":
        for n in range(rng.choice((1, 2, 2, 3))):
            arm = rng.choice((left_of, right_of))
            d, p, v = _approach(rng, t_ego + rng.uniform(-2.0, 2.0) + 2.5 * n, arm_length, cut)
            cars.append(dict(id=f"x{n}", arm=arm, manoeuvre=rng.choice(("straight", "straight", "left", "right")),
                             depart=d, pos=p, speed=v))
    else:  # flows: Poisson arrivals on every arm over 25 s, a car ahead of the ego now and then
        rate = 0.12  # [veh/s] per arm (430 veh/h)
        n = 0
        for arm in range(4):
            t = rng.uniform(-6.0, 0.0)
            while t < 25.0:
                pos = 0.0 if t >= 0.0 else min(-t * 8.0, arm_length - cut - 15.0)  # room to stop for the junction
                if arm == ego_arm and abs(pos - EGO_S0) < 12.0:  # keep clear of the ego at insertion
                    t += rng.expovariate(rate)
                    continue
                cars.append(dict(id=f"f{n}", arm=arm, manoeuvre=rng.choice(MANOEUVRES), depart=max(t, 0.0), pos=pos,
                                 speed=rng.uniform(6.0, 9.0)))
                n += 1
                t += max(rng.expovariate(rate), 1.5)
        if rng.random() < 0.5:  # a car ahead of the ego on its lane, clear of the flow's cars there
            pos = EGO_S0 + rng.uniform(12.0, 20.0)
            if all(abs(c["pos"] - pos) > 10.0 for c in cars if c["arm"] == ego_arm and c["depart"] == 0.0):
                cars.append(dict(id="ahead", arm=ego_arm, manoeuvre=rng.choice(MANOEUVRES), depart=0.0, pos=pos,
                                 speed=rng.uniform(5.0, 7.0), place=True))
    cars.sort(key=lambda c: c["depart"])
    return cars
