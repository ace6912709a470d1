"""Costs of annex A.4's pieces, in one run: belief update, plan, executed iteration, collision checks.

On the jug's 7-view model cloud at a nominal pose on the table (chapter A.4's scene):

* the point-cloud collision checker of Sec. 4.2 (bounding box, then KD-tree) against brute force
  (every cloud point against every robot body), queries per second, on random arm + hand
  configurations near the object; both must agree on every query;
* a plan (Sec. 4.3-4.4: global PRM build + A*, local refinement, smoothing) from a start 25 cm
  behind the goal to a palm pose above the jug, with and without IR3NE's information term;
* a belief update (Sec. 4.5: the evidence likelihood of every particle, Bayes' rule, resampling);
* an executed iteration in SAPIEN (the guarded, compliant execution of that plan).

Writes ``benchmarks/results/infogain_replanning.json``. Usage:
``python benchmarks/bench_infogain_replanning.py [--queries 300] [--plans 3]``.
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")


def main() -> dict:
    from pacman_lab.core.report import write_benchmark
    from pacman_lab.infogain_replanning.belief import Belief
    from pacman_lab.infogain_replanning.collision import CloudCollider, brute_force_collides
    from pacman_lab.infogain_replanning.costs import CostParams
    from pacman_lab.infogain_replanning.observation import Evidence, evidence_loglik
    from pacman_lab.infogain_replanning.prm import InfoTerm, Planner, PRMParams
    from pacman_lab.infogain_replanning.robot import default_manipulator
    from pacman_lab.infogain_replanning.trial import _obj, model_views

    ap = argparse.ArgumentParser()
    ap.add_argument("--queries", type=int, default=300)
    ap.add_argument("--plans", type=int, default=3)
    args = ap.parse_args()
    t_all = time.perf_counter()
    rng = np.random.default_rng(0)
    robot = default_manipulator()
    _, _, model = model_views(0)
    T_obj = np.eye(4)
    cloud = model.world(T_obj)
    col = CloudCollider(cloud, table_z=None)

    # a goal: a rim pre-grasp from above (fingers down, palm normal towards the jug's axis, the
    # point between thumb and fingers 8 cm above the rim on the arm's side)
    T_goal = np.eye(4)
    T_goal[:3, :3] = np.column_stack([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])
    T_goal[:3, 3] = np.array([-0.046, 0.0, 0.175 + 0.08]) - T_goal[:3, :3] @ [0.045, 0.18, -0.01]
    x0 = np.zeros(robot.n)
    x0[1], x0[3], x0[5] = 0.3, 1.2, -0.9
    x_goal, ok, _, _ = robot.ik_palm(T_goal, x0, restarts=8)
    T_home = T_goal.copy()
    T_home[:3, 3] += [-0.25, 0.0, 0.15]
    x_home, ok2, _, _ = robot.ik_palm(T_home, x_goal, restarts=8)

    # 1) collision checker vs brute force, on configurations near the goal
    X = robot.clip(x_goal + rng.normal(0, 0.15, (args.queries, robot.n)))
    geo = [robot.geometry(x) for x in X]
    t0 = time.perf_counter()
    fast = [col.body_hits(*g) for g in geo]
    t_fast = time.perf_counter() - t0
    t0 = time.perf_counter()
    brute = [brute_force_collides(cloud, *g) for g in geo]
    t_brute = time.perf_counter() - t0
    agree = all(np.array_equal(a, b) for a, b in zip(fast, brute))
    colliding = sum(bool(b.any()) for b in brute)

    # 2) plans, Eq. (5) (MYCROFT) and Eq. (6) (IR3NE)
    cp, pp = CostParams(), PRMParams()
    hyps = np.repeat(T_obj[None], 5, 0)
    hyps[1:, :3, 3] += rng.normal(0, 0.005, (4, 3))
    info = InfoTerm(model, hyps, 100.0, 0.10, np.full(3, 0.01 ** 2 + 2.5e-5))
    plans = {"MYCROFT (Eq. 5)": None, "IR3NE (Eq. 6)": info}
    plan_times, plan_parts, path = {}, {}, None
    for name, it in plans.items():
        ts, parts = [], []
        for k in range(args.plans):
            pl = Planner(robot, CloudCollider(cloud, table_z=0.0), cp, pp, np.random.default_rng(k), info=it)
            t0 = time.perf_counter()
            res = pl.plan(x_home, x_goal)
            ts.append(time.perf_counter() - t0)
            parts.append((res.t_global, res.t_local, res.t_smooth, res.states_checked, res.edges_checked))
            path = res.path if path is None else path
        plan_times[name] = float(np.mean(ts))
        P = np.array(parts)
        plan_parts[name] = {"global_prm_s": float(P[:, 0].mean()), "local_prm_s": float(P[:, 1].mean()),
                            "smoothing_s": float(P[:, 2].mean()), "states_checked": float(P[:, 3].mean()),
                            "edges_checked": float(P[:, 4].mean())}

    # 3) belief update: 60 particles, 10 free configurations and one touching link
    poses = np.repeat(T_obj[None], 60, 0)
    poses[:, :3, 3] += rng.normal(0, 0.005, (60, 3))
    b = Belief(poses, np.ones(60))
    caps = [robot.geometry(x) for x in path[-10:]]
    hand = robot.is_hand_cap
    ev = Evidence(free=[(a[hand], bb[hand], r[hand]) for a, bb, r, _, _ in caps],
                  touch=(caps[-1][0][hand][:1], caps[-1][1][hand][:1], caps[-1][2][hand][:1]),
                  quiet=(caps[-1][0][hand][1:], caps[-1][1][hand][1:], caps[-1][2][hand][1:]))
    reps = 5
    t0 = time.perf_counter()
    for _ in range(reps):
        b2 = b.updated(evidence_loglik(model, b.poses, ev, 0.01)).resampled(rng)
    t_update = (time.perf_counter() - t0) / reps

    # 4) an executed iteration in SAPIEN: the plan, guarded and compliant
    from pacman_lab.sim.dexterous import DexterousSim, HandPhysics

    sim = DexterousSim(_obj(), T_obj, HandPhysics(contact_stop_force=1.0), mount="lwr")
    sim.teleport(arm=x_home[:7], hand=robot.hand20(x_home))
    t0 = time.perf_counter()
    sim_time = 0.0
    for w in path[1:]:
        q = robot.reduce(np.asarray(sim.robot.get_qpos(), float))
        dur = max(0.05, float(np.max(np.abs(w - q))) / 0.8)
        r = sim.move(arm=w[:7], hand=robot.hand20(w), duration=dur, stop_on_contact=True, stop_force=1.0)
        sim_time += r["time"]
        if r["stopped"]:
            break
    t_exec = time.perf_counter() - t0

    data = {
        "scene": "jug 7-view model cloud at the origin, LWR + DLR-HIT-II-like hand (22 planning DoF)",
        "cloud_points": int(len(cloud)),
        "collision": {"queries": args.queries, "colliding_queries": colliding, "agree_with_brute_force": bool(agree),
                      "kd_tree_queries_per_s": args.queries / t_fast, "brute_force_queries_per_s": args.queries / t_brute,
                      "speedup": t_brute / t_fast},
        "plan_s": plan_times,
        "plan_parts": plan_parts,
        "ir3ne_over_mycroft_plan_time": plan_times["IR3NE (Eq. 6)"] / plan_times["MYCROFT (Eq. 5)"],
        "belief_update_s": t_update,
        "belief_particles": 60,
        "executed_iteration_s": t_exec,
        "executed_sim_time_s": sim_time,
        "real_time_factor": sim_time / t_exec,
        "plan_over_update": plan_times["MYCROFT (Eq. 5)"] / t_update,
        "execution_over_plan": t_exec / plan_times["MYCROFT (Eq. 5)"],
        "goal_ik_ok": bool(ok and ok2),
    }
    path_out = write_benchmark("infogain_replanning", data, duration_s=time.perf_counter() - t_all)
    print(path_out)
    for k, v in data.items():
        print(f"{k}: {v}")
    return data


if __name__ == "__main__":
    main()
