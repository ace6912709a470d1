"""A.6: dual-arm handoff planning (database, semantic graph, Dijkstra, conversions, execution)."""
from __future__ import annotations

import os
import sqlite3
from dataclasses import replace

import networkx as nx
import numpy as np
import pytest

from pacman_lab.handoff_planning import builders, database, graph, planner
from pacman_lab.handoff_planning import reference_search as rs
from pacman_lab.handoff_planning.database import Database, DatabaseError
from pacman_lab.handoff_planning.graph import ArcCosts, State

TABLE, LEFT, RIGHT = builders.TABLE, builders.LEFT, builders.RIGHT


@pytest.fixture
def fig4(tmp_path):
    path = builders.build_fig4(tmp_path / "fig4.sqlite")
    return database.load(path)


# ------------------------------------------------------------------------------- database
def test_fig4_file_has_the_tables_and_rows_of_fig4(tmp_path):
    path = builders.build_fig4(tmp_path / "fig4.sqlite")
    conn = sqlite3.connect(path)  # a plain SQLite file, readable without our code
    rows = dict(conn.execute("SELECT Grasp_id, Grasp_name FROM Grasps").fetchall())
    assert rows == {g: n for g, (_, n, _) in builders.FIG4_GRASPS.items()}
    movable = dict(conn.execute("SELECT Name, Movable FROM EndEffectors").fetchall())
    assert movable == {"Table": 0, "LeftArm": 1, "RightArm": 1}
    reach = sorted(conn.execute("SELECT * FROM Reachability").fetchall())
    assert reach == [(1, 1), (1, 2), (1, 3), (2, 1), (2, 2), (3, 2), (3, 3)]
    assert sorted(conn.execute("SELECT * FROM WorkspacesAdjacency").fetchall()) == [(1, 2), (2, 3)]
    trans = conn.execute("SELECT Source_id, Target_id, Transition_type FROM Grasp_transitions").fetchall()
    allowed = {(g, t) for g, (_, _, ts) in builders.FIG4_GRASPS.items() for t in ts}
    assert {(a, b) for a, b, _ in trans} == allowed
    assert dict(((a, b), t) for a, b, t in trans)[(3, 7)] == "pick"
    assert dict(((a, b), t) for a, b, t in trans)[(5, 2)] == "place"
    assert dict(((a, b), t) for a, b, t in trans)[(4, 9)] == "handoff"
    conn.close()


def test_grasp_info_round_trips(fig4):
    g = fig4.grasps[7]  # TopRightArm
    T = builders.pose_mat(g.ee_trajectory[-1])
    T_obj_in_hand = builders.pose_mat(g.object_in_hand)
    assert np.allclose(T @ T_obj_in_hand, np.eye(4), atol=1e-9)
    assert len(g.hand_trajectory) == len(g.ee_trajectory) > 1
    # the approach ends at the final pose and starts 10 cm back along the palm normal
    T0 = builders.pose_mat(g.ee_trajectory[0])
    assert np.isclose(np.linalg.norm(T[:3, 3] - T0[:3, 3]), builders.APPROACH)


def _db_with_basics():
    db = Database()
    db.add_object(1, "cylinder")
    db.add_end_effector(1, "Table", False)
    db.add_end_effector(2, "LeftArm", True)
    db.add_workspace(1, "Left", [(0, 0), (1, 0), (1, 1)])
    ident = builders.pose_vec(np.eye(4))
    db.add_grasp(database.Grasp(1, 1, 1, "BottomTable", (ident,), (), ident))
    db.add_grasp(database.Grasp(2, 1, 2, "TopLeft", (ident,), (), ident))
    return db, ident


def test_inserts_are_validated_with_clear_messages():
    db, ident = _db_with_basics()
    with pytest.raises(DatabaseError, match=r"^unknown end-effector id 7$"):
        db.add_grasp(database.Grasp(3, 1, 7, "X", (ident,), (), ident))
    with pytest.raises(DatabaseError, match=r"^unknown object id 3$"):
        db.add_grasp(database.Grasp(3, 3, 1, "X", (ident,), (), ident))
    with pytest.raises(DatabaseError, match=r"^duplicate grasp id 1$"):
        db.add_grasp(database.Grasp(1, 1, 1, "X", (ident,), (), ident))
    with pytest.raises(DatabaseError, match=r"^transition \(1 -> 42\) names a missing grasp: 42$"):
        db.add_transition(1, 42)
    with pytest.raises(DatabaseError, match=r"^end-effector 2 \(LeftArm\) cannot reach unknown workspace 9$"):
        db.add_reachability(2, [1, 9])
    with pytest.raises(DatabaseError, match=r"^unknown workspace id 5$"):
        db.add_adjacency(1, 5)
    with pytest.raises(DatabaseError, match=r"has type 'handoff', expected 'pick'"):
        db.add_transition(1, 2, "handoff")
    # the failed reachability insert left no partial row (w1 was valid, w9 was not)
    assert db.counts()["Reachability"] == 0
    db.add_transition(1, 2)
    assert db.snapshot().transitions[0].type == "pick"


def test_file_is_never_half_written(tmp_path):
    path = builders.build_fig4(tmp_path / "db.sqlite")
    before = path.read_bytes()
    with pytest.raises(DatabaseError):
        with Database.build(path) as db:
            db.add_object(1, "cylinder")
            db.add_end_effector(1, "Table", False)
            db.add_reachability(1, [3])  # unknown workspace: the whole build is abandoned
    assert path.read_bytes() == before  # the old file is untouched
    assert [p.name for p in tmp_path.iterdir()] == ["db.sqlite"]  # no temp file left behind
    with pytest.raises(DatabaseError, match="is not a grasp database"):
        sqlite3.connect(tmp_path / "other.sqlite").close()
        Database.open(tmp_path / "other.sqlite")


# ------------------------------------------------------------------------------- graph
def test_fig4_graph_nodes_and_arcs(fig4):
    G = graph.build_graph(fig4)
    # table 3 grasps x 3 workspaces, each hand 3 grasps x 2 workspaces
    assert G.number_of_nodes() == 9 + 6 + 6
    t1 = [(u, v) for u, v, d in G.edges(data=True) if d["type"] == 1]
    assert len(t1) == 12 and all(u.e != TABLE and u.g == v.g for u, v in t1)
    assert all(G.has_edge(v, u) for u, v in t1)  # both ways
    t2 = [(u, v, d) for u, v, d in G.edges(data=True) if d["type"] == 2]
    assert all(u.w == v.w and d["weight"] == 2.0 for u, v, d in t2)
    # hand-hand transitions only exist in the shared workspace w2
    assert {u.w for u, v, _ in t2 if u.e != TABLE and v.e != TABLE} == {builders.W_MIDDLE}
    assert not G.has_edge(State(TABLE, 1, 1), State(TABLE, 1, 2))  # the table does not move


def test_fig5_drawing(fig4):
    import matplotlib

    matplotlib.use("Agg")
    G = graph.build_graph(fig4)
    ax = graph.draw_graph(G, fig4)
    labels = sorted(t.get_text() for t in ax.texts if t.get_text() in "TBS")
    assert labels.count("T") == labels.count("B") == labels.count("S") == 7
    assert graph.ee_colour("LeftArm") == "cyan" and graph.ee_colour("RightArm") == "green"
    assert graph.ee_colour("Table") == "red"
    assert len(ax.get_legend().get_texts()) == 5


FIG7 = (State(TABLE, 3, 3), State(TABLE, 3, 1))  # upright in the right workspace -> upright on the left
FIG8 = (State(TABLE, 2, 3), State(TABLE, 2, 1))  # lying on its side, right -> left


def _best_via_table(db, start, target):
    """Cheapest cost of a path forced through an intermediate table state (independent search)."""
    d0 = rs.uniform_cost(db, start)
    best = np.inf
    for s, c in d0.items():
        if s.e == TABLE and s not in (start, target):
            best = min(best, c + rs.uniform_cost(db, s).get(target, np.inf))
    return best


def test_fig7_table_avoided(fig4):
    G = graph.build_graph(fig4)
    p = planner.plan(G, *FIG7)
    assert rs.check_plan_stepwise(fig4, p.states, p.cost) == []
    assert not p.uses_intermediate(TABLE)
    assert p.cost == 8.0 and p.n_transitions == 3  # pick, handoff, place
    assert _best_via_table(fig4, *FIG7) > p.cost  # using the table needs more transitions


def test_replace_plan_is_the_cheapest_cycle_through_another_state(fig4):
    """move_object: start == target (a re-place onto the target pose) gives the cheapest cycle."""
    G = graph.build_graph(fig4)
    s = FIG8[1]
    assert planner.plan(G, s, s).states == [s]  # without it: nothing to do
    p = planner.plan(G, s, s, move_object=True)
    assert p.states[0] == p.states[-1] == s and len(p.states) >= 3
    # after the first arc, the rest is an optimal plan back (independent search, step by step)
    assert rs.check_plan_stepwise(fig4, p.states[1:], p.cost - G.edges[s, p.states[1]]["weight"]) == []
    # independent: one arc out, the uniform-cost search back
    best = min(G.edges[s, n]["weight"] + rs.uniform_cost(fig4, n).get(s, np.inf) for n in G.successors(s))
    assert p.cost == best and p.n_transitions == 2  # pick and put down again
    other = FIG8[0]  # a different target: the ordinary plan
    assert planner.plan(G, other, s, move_object=True).states == planner.plan(G, other, s).states


def test_fig8_table_used_as_shortest(fig4):
    G = graph.build_graph(fig4)
    p = planner.plan(G, *FIG8)
    assert rs.check_plan_stepwise(fig4, p.states, p.cost) == []
    assert p.uses_intermediate(TABLE)
    H = G.copy()
    H.remove_nodes_from([s for s in G if s.e == TABLE and s not in FIG8])
    assert planner.plan(H, *FIG8).cost > p.cost  # avoiding the table is longer


def test_no_path_names_start_and_target(fig4):
    G = graph.build_graph(fig4)
    G.remove_edges_from([(u, v) for u, v in G.edges if v.w == 1])
    with pytest.raises(planner.NoPathError, match=r"^no path from S\(e1, g3, w3\) to S\(e1, g3, w1\)$"):
        planner.plan(G, *FIG7)
    with pytest.raises(planner.NoPathError, match=r"start state S\(e9, g3, w3\) is not a node"):
        planner.plan(G, State(9, 3, 3), FIG7[1])


def test_replanning_removes_failing_arc(fig4):
    G = graph.build_graph(fig4)
    first = planner.plan(G, *FIG7)
    bad = (first.states[2], first.states[3])  # the aerial handoff of the first plan fails IK
    p = planner.plan_with_feasibility(G, *FIG7, arc_feasible=lambda a, b: (a, b) != bad)
    assert p.removed_arcs == [bad] and p.replans == 1
    assert bad not in set(zip(p.states[:-1], p.states[1:]))
    assert p.cost >= first.cost
    with pytest.raises(planner.NoPathError, match="after removing"):
        planner.plan_with_feasibility(G, *FIG7, arc_feasible=lambda a, b: a.w != 2)


@pytest.mark.parametrize("seed", range(25))
def test_random_databases_match_independent_bfs(seed, tmp_path):
    rng = np.random.default_rng(seed)
    snap = builders.random_snapshot(rng, n_workspaces=int(rng.integers(2, 6)), n_end_effectors=int(rng.integers(2, 5)))
    if seed < 3:  # a few go through the SQLite file to exercise the validated inserts
        snap = database.load(database.snapshot_to_file(snap, tmp_path / "r.sqlite"))
    G = graph.build_graph(snap)
    nodes = sorted(G.nodes)
    for _ in range(10):
        s, t = (nodes[i] for i in rng.integers(0, len(nodes), 2))
        ref = rs.bfs_cost(snap, s, t)
        if ref is None:
            with pytest.raises(planner.NoPathError):
                planner.plan(G, s, t)
            assert not nx.has_path(G, s, t)
        else:
            p = planner.plan(G, s, t)
            assert p.cost == ref
            assert rs.check_plan_stepwise(snap, p.states, p.cost) == []


def test_quality_costs_prefer_better_grasps(fig4):
    # Fig. 8 ties between the table's side (g2) and top (g1) grasps in w2; a poor g1 decides it
    import dataclasses

    for bad in (1, 2):
        db = dataclasses.replace(fig4, grasps=dict(fig4.grasps))
        db.grasps[bad] = dataclasses.replace(db.grasps[bad], quality=0.1)
        costs = ArcCosts(quality=5.0)
        p = planner.plan(graph.build_graph(db, costs), *FIG8)
        assert all(s.g != bad for s in p.states[1:-1])
        assert rs.check_plan_stepwise(db, p.states, p.cost, costs) == []


# ------------------------------------------------------------------------------- conversions
from pacman_lab.handoff_planning import conversion  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402


def _resting(db, gid, x, y, yaw, z=0.0):
    return conversion.resting_pose(db, gid, (x, y), yaw, z)


def test_cartesian_to_semantic_invariant_to_translation_and_yaw(fig4):
    rng = np.random.default_rng(3)
    for gid, name in ((3, "BottomTable"), (2, "SideTable"), (1, "TopTable")):
        for _ in range(10):
            x, y = rng.uniform(-1.6, -0.1), rng.uniform(-0.55, 0.55)
            T = _resting(fig4, gid, x, y, rng.uniform(-np.pi, np.pi), z=rng.uniform(0, 1))
            # a symmetric cylinder may also be turned about its own axis
            T = T @ conversion._axis_rotation((0, 0, 1), rng.uniform(-np.pi, np.pi))
            s = conversion.cartesian_to_semantic(fig4, T)
            assert fig4.grasps[s.g].name == name and s.e == TABLE
            assert fig4.workspaces[s.w].contains((x, y))
    T = _resting(fig4, 3, -0.8, 0.0, 0.0)
    T[:3, :3] = Rotation.from_euler("x", 45, degrees=True).as_matrix()  # tilted: no table grasp
    with pytest.raises(conversion.ConversionError, match=r"no table grasp matches the object pose in workspace 2: best 45.0 deg"):
        conversion.cartesian_to_semantic(fig4, T)
    with pytest.raises(conversion.ConversionError, match=r"^object position \(0.500, 0.000\) lies in no workspace$"):
        conversion.cartesian_to_semantic(fig4, _resting(fig4, 3, 0.5, 0.0, 0.0))


def test_normal_mismatch_ignores_rotations_about_the_normal():
    rng = np.random.default_rng(0)
    for _ in range(20):
        R = Rotation.random(random_state=rng).as_matrix()
        Rz = Rotation.from_euler("z", rng.uniform(-np.pi, np.pi)).as_matrix()
        assert conversion.normal_mismatch(Rz @ R, R) < 1e-6
        tilt = Rotation.from_euler("x", 30, degrees=True).as_matrix()
        assert abs(np.rad2deg(conversion.normal_mismatch(tilt @ R, R)) - 30) < 1e-6


def test_plan_simplification(fig4):
    p = planner.plan(graph.build_graph(fig4), *FIG7)
    steps = conversion.simplify(p.states)
    assert [s.kind for s in steps] == ["transition", "move", "transition", "move", "transition"]
    long = [State(2, 5, 1), State(2, 5, 2), State(2, 5, 3), State(1, 2, 3)]
    steps = conversion.simplify(long)
    assert [s.kind for s in steps] == ["move", "transition"] and steps[0].dst == State(2, 5, 3)


class _FakeArms:
    """A robot whose IK fails for every palm pose higher than ``ceiling`` (0.2 m: no aerial handoff)."""

    table_z = 0.0
    arm_index = {LEFT: np.arange(0, 7), RIGHT: np.arange(7, 14)}

    def __init__(self, ceiling=0.3):
        self.ceiling, self.calls = ceiling, 0

    def movable(self, ee):
        return ee in (LEFT, RIGHT)

    def ik(self, ee, T_palm, q_seed, valid=None):
        self.calls += 1
        return q_seed, bool(T_palm[2, 3] < self.ceiling)

    def preferred_direction(self, ee, point):
        return np.array([0.0, 1.0 if ee == LEFT else -1.0, 0.0])

    def home(self):
        return np.zeros(14)

    def collision_free(self, q, T_obj=None, holding=None):
        return True


def test_ik_failure_removes_the_arc_and_dijkstra_reruns(fig4):
    G = graph.build_graph(fig4)
    T_s = _resting(fig4, 3, -0.85, 0.35, 0.0)
    T_g = _resting(fig4, 3, -0.85, -0.35, 0.0)
    first = planner.plan(G, *FIG7)
    assert any(a.e != TABLE and b.e != TABLE for a, b in zip(first.states[:-1], first.states[1:]) if a.g != b.g)
    cp = conversion.plan_and_convert(G, fig4, _FakeArms(ceiling=0.2), *FIG7, T_s, T_g)
    assert cp.plan.removed_arcs and cp.plan.replans >= 1
    # arcs of the first plan failed (its top grasp approaches from above, its handoff is 0.35 m up)
    assert set(cp.plan.removed_arcs) & set(zip(first.states[:-1], first.states[1:]))
    assert all(G.edges[a, b]["type"] == 2 for a, b in cp.plan.removed_arcs)
    assert cp.plan.states != first.states
    for ex in cp.exchanges:  # every hand pose of the converted plan satisfies the (fake) IK
        for st in (ex.step.src, ex.step.dst):
            if st.e != TABLE:
                for k in (0, -1):
                    assert conversion.palm_pose(fig4, st.g, ex.T_obj, k)[2, 3] < 0.2
    mid = [ex for ex in cp.exchanges if ex.step.dst.w == 2]
    assert mid and np.allclose(mid[0].T_obj[:2, 3], fig4.workspaces[2].centroid())
    with pytest.raises(planner.NoPathError, match="arcs that failed IK"):
        conversion.plan_and_convert(G, fig4, _FakeArms(ceiling=-1.0), *FIG7, T_s, T_g)


def test_hand_to_hand_exchange_pose_is_035_above_the_table(fig4):
    arms = _FakeArms(ceiling=10.0)
    step = conversion.Step("transition", State(RIGHT, 7, 2), State(LEFT, 5, 2))
    ex = conversion.exchange_pose(fig4, arms, step, arms.home(), np.random.default_rng(0))
    assert np.allclose(ex.T_obj[:3, 3], [*fig4.workspaces[2].centroid(), conversion.EXCHANGE_Z_HANDOFF])
    # the orientation is the best aligned with the hands' preferred directions among the candidates
    approach_left = ex.T_obj[:3, :3] @ builders.pose_mat(fig4.grasps[5].ee_trajectory[-1])[:3, 0]
    assert approach_left[1] > 0.5


def test_exchange_pose_skip_returns_the_next_solution_for_backtracking(fig4):
    """exchange_pose(skip=k): the (k+1)-th solution in the order of the candidates, None past the last."""
    arms = _FakeArms(ceiling=10.0)  # every candidate pose is feasible
    step = conversion.Step("transition", State(RIGHT, 7, 2), State(LEFT, 5, 2))
    sols = [conversion.exchange_pose(fig4, arms, step, arms.home(), np.random.default_rng(0), skip=k) for k in range(3)]
    assert [ex.tries for ex in sols] == [1, 2, 3]  # the first, second and third candidate
    assert not np.allclose(sols[0].T_obj[:3, :3], sols[1].T_obj[:3, :3])
    assert conversion.exchange_pose(fig4, arms, step, arms.home(), np.random.default_rng(0), skip=10**6) is None


def test_conversion_backtracks_to_the_transition_before(fig4, monkeypatch):
    """A transition without an exchange pose makes the one before take its next solution."""
    G = graph.build_graph(fig4)
    p = planner.plan(G, *FIG7)
    trans = [i for i, st in enumerate(conversion.simplify(p.states)) if st.kind == "transition"]
    assert len(trans) >= 2
    calls = []

    def fake(db, robot, step, q, rng, skip=0, **kw):
        calls.append((step, skip))
        first, second = (conversion.simplify(p.states)[i] for i in trans[:2])
        if step == second and not any(c == (first, 1) for c in calls):
            return None  # feasible only after the first transition's second solution
        return conversion.Exchange(step, np.eye(4), q.copy(), {}, skip + 1)  # tries: which solution

    monkeypatch.setattr(conversion, "exchange_pose", fake)
    T = _resting(fig4, 3, -0.85, 0.35, 0.0)
    cp, bad = conversion.semantic_to_cartesian(fig4, _FakeArms(), p, T, T)
    assert bad is None and [ex.tries for ex in cp.exchanges[:2]] == [2, 1]
    steps = conversion.simplify(p.states)
    assert [(steps.index(st), sk) for st, sk in calls[:4]] == [(trans[0], 0), (trans[1], 0), (trans[0], 1), (trans[1], 0)]
    # no backtracking allowed: the first failing arc is reported
    calls.clear()
    cp, bad = conversion.semantic_to_cartesian(fig4, _FakeArms(), p, T, T, backtracks=0)
    assert cp is None and bad == (steps[trans[1]].src, steps[trans[1]].dst)


# ------------------------------------------------------------------------------- robot (IK, collisions)
@pytest.fixture(scope="module")
def vito():
    from pacman_lab.handoff_planning.robot import VitoPlanner

    return VitoPlanner(seed=0)  # the chapter's IK seed table (600 samples): exp2's plan needs it


def test_ik_round_trips(vito):
    rng = np.random.default_rng(1)
    q0 = vito.home()
    for ee in (LEFT, RIGHT):
        idx = vito.arm_index[ee]
        for _ in range(4):
            q = q0.copy()
            q[idx] = rng.uniform(vito.kin.lower[idx], vito.kin.upper[idx]) * 0.8
            T = vito.kin.frame_pose(q, vito.palm_frame(ee))
            q2, ok = vito.ik(ee, T, q0)
            assert ok
            assert np.allclose(vito.kin.frame_pose(q2, vito.palm_frame(ee)), T, atol=2e-3)
            other = vito.arm_index[LEFT if ee == RIGHT else RIGHT]
            assert np.array_equal(q2[other], q0[other])  # only the arm involved moves


def test_collision_checker_sees_table_and_object(vito):
    q = vito.home()
    assert vito.collision_free(q)
    T = np.eye(4)
    T[:3, 3] = vito.kin.frame_pose(q, vito.palm_frame(LEFT))[:3, 3]  # the object inside the left palm
    assert vito.collision_free(q, T, holding=(LEFT,))  # a held object may touch its hand
    ok, pairs = vito.collision_free(q, T, holding=(), return_pairs=True)
    assert not ok and any("object" in p for p in pairs[0])
    T[:3, 3] = (-0.875, 0.0, vito.table_z - 0.01)  # resting on (touching) the table: not a collision
    assert vito.collision_free(q, T, holding=())
    # random left-arm configurations: some hit the table, some the torso or the other arm, some are free
    Q, _ = vito._seed_table[LEFT]
    hits = set()
    n_free = 0
    for qa in Q[:60]:
        qq = q.copy()
        qq[vito.arm_index[LEFT]] = qa
        ok, pairs = vito.collision_free(qq, return_pairs=True)
        n_free += ok
        hits |= {g for p in pairs for g in p if not g.startswith("left")}
    assert n_free > 0 and "table" in hits


# ------------------------------------------------------------------------------- execution
def test_rrt_connect_path_is_collision_free(vito):
    from pacman_lab.handoff_planning import execution

    q0 = vito.home()
    # a palm pose low over the left workspace, palm down
    T = builders.frame([0, 0, -1.0], [0, 1.0, 0], (-0.85, -0.3, vito.table_z + 0.2))
    q1, ok = vito.ik(LEFT, T, q0, valid=lambda q: vito.collision_free(q))
    assert ok
    path = execution.rrt_connect(vito, q0, q1, LEFT, lambda q: vito.collision_free(q, moving=LEFT), time_limit=5.0)
    assert np.allclose(path[0], q0) and np.allclose(path[-1], q1, atol=1e-6)
    assert np.max(np.abs(np.diff(path, axis=0))) <= 0.05 + 1e-9  # densified
    assert all(vito.collision_free(q) for q in path[::3])
    right = vito.arm_index[RIGHT]
    assert np.all(path[:, right] == q0[right])  # one arm moves


def test_sapien_object_moves_only_by_contact_and_monitor_sees_a_drop(vito):
    from pacman_lab.handoff_planning import execution

    T_obj = np.eye(4)
    T_obj[:3, 3] = (-0.85, 0.33, vito.table_z + builders.CYLINDER_HEIGHT / 2)
    q0 = vito.home()
    segs = [execution.Segment("close", RIGHT, eta=1.5, T_obj_expected=T_obj),  # far from the object
            execution.Segment("open", RIGHT, eta=0.0, T_obj_expected=T_obj)]
    script = execution.Script(segs, q0, T_obj, T_obj, 0.0)
    xp = execution.ExecParams(close_time=0.5, settle_time=0.1)
    r = execution.execute(script, vito, xp, record=False)
    # nothing touched the cylinder: it stays where it stands (no attachment, no teleport)
    assert r.position_error < 1e-3 and r.angle_error < 1e-2 and r.success and not r.monitor_events
    assert r.segments_done == 2

    def knock(k, scene, obj):  # a disturbance after the first segment: the object is pushed off
        if k == 0:
            obj.find_component_by_type(__import__("sapien").physx.PhysxRigidDynamicComponent).set_linear_velocity([0, 2.0, 0])

    r = execution.execute(script, vito, xp, record=False, perturb=knock)
    # seen at the next check (the push acts during segment 1), and the script stops there
    assert r.monitor_events and r.monitor_events[0]["segment"] == 1 and r.segments_done == 2
    assert r.monitor_events[0]["deviation_m"] > xp.slip_tol and not r.success


def test_sapien_recovery_runs_on_in_the_same_scene_until_the_object_is_on_target(vito):
    """execute(recover=...): a script ending with the object off its target calls ``recover`` with
    the observed pose, runs the returned script on, and stops after ``ExecParams.recoveries``."""
    from pacman_lab.handoff_planning import execution

    T_obj = np.eye(4)
    T_obj[:3, 3] = (-0.85, 0.33, vito.table_z + builders.CYLINDER_HEIGHT / 2)
    T_goal = T_obj.copy()
    T_goal[1, 3] -= 0.05  # 5 cm away: beyond goal_tol
    q0 = vito.home()
    far = [execution.Segment("close", RIGHT, eta=1.0, T_obj_expected=T_obj, leg=0)]  # touches nothing
    seen = []

    def recover(T_obs):
        seen.append(T_obs)
        return execution.Script(list(far), q0, T_obs, T_goal, 0.0, ["nothing"])

    xp = execution.ExecParams(close_time=0.2, settle_time=0.05, recoveries=2)
    r = execution.execute(execution.Script(list(far), q0, T_obj, T_goal, 0.0, ["first"]), vito, xp,
                          record=False, recover=recover)
    assert len(seen) == 2 and len(r.recoveries) == 2 and r.segments_total == 3 and r.segments_done == 3
    assert np.linalg.norm(seen[0][:3, 3] - T_obj[:3, 3]) < 1e-3  # the observed pose, not the plan's
    assert abs(r.recoveries[0]["position_error_m"] - 0.05) < 1e-3 and not r.success
    assert [lg["step"] for lg in r.legs] == ["first", "re-place 1: nothing", "re-place 2: nothing"]
    # on target: never called
    r = execution.execute(execution.Script(list(far), q0, T_obj, T_obj, 0.0, ["first"]), vito, xp,
                          record=False, recover=recover)
    assert len(seen) == 2 and not r.recoveries and r.success
    # after a drop (the monitor stops the script), the closed hand opens first (homing_segments)
    def knock(k, scene, obj):
        if k == 0:
            obj.find_component_by_type(__import__("sapien").physx.PhysxRigidDynamicComponent).set_linear_velocity([0, 2.0, 0])

    xp1 = replace(xp, recoveries=1)
    r = execution.execute(execution.Script(list(far) * 2, q0, T_obj, T_obj, 0.0, ["first"]), vito, xp1,
                          record=False, recover=recover, perturb=knock)
    assert r.monitor_events[0]["segment"] == 1 and r.recoveries[0]["after_drop"] and len(seen) == 3
    assert [x["kind"] for x in r.segment_log] == ["close", "close", "open", "close"] and not r.success
    # a recovery that does not start where the robot is
    q_bad = q0.copy()
    q_bad[vito.arm_index[RIGHT][0]] += 0.5
    with pytest.raises(RuntimeError, match="a recovery script must start where the robot is"):
        execution.execute(execution.Script(list(far), q0, T_obj, T_goal, 0.0, ["first"]), vito, xp, record=False,
                          recover=lambda T: execution.Script(list(far), q_bad, T, T_goal, 0.0, ["x"]))


def test_experiment_database_and_experiment2_plan(vito):
    """Sec. VI-B, Experiment 2: a lying cylinder goes right -> left through the table."""
    from pacman_lab.handoff_planning import experiment_db as ed
    from pacman_lab.handoff_planning.chapter import EXPERIMENTS, resting

    az = (np.pi / 2, 3 * np.pi / 2)
    # the synthesis step is stood in by its recorded geometry here (the chapter runs the A.1 trials)
    synth = [ed.SynthesisResult(k, a, builders.hand_grasp_pose(k, a), False, "not simulated", np.zeros(33), 0.0,
                                np.linalg.inv(builders.hand_grasp_pose(k, a)), 0.0, 0.0)
             for k in ed.KINDS for a in az]
    snap, rep = ed.experiment_snapshot(ed.ExperimentDBParams(azimuths=az), synth=synth)
    names = {g.id: g.name for g in snap.grasps.values()}
    side_table = [g for g, n in names.items() if n == "SideTable"][0]
    partners = {names[t.target] for t in snap.transitions if t.source == side_table}
    assert partners == {"SideLeftHand@90", "SideRightHand@90"}  # only from above when it lies down
    top_top = [(names[t.source], names[t.target]) for t in snap.transitions
               if names[t.source].startswith("Top") and names[t.target].startswith("Top") and "Table" not in names[t.source] + names[t.target]]
    assert not top_top  # two hands cannot both hold the top face
    assert rep["pairs_checked"] == 3 * 12 + 6 * 6  # table x hands + left x right
    spec = EXPERIMENTS["exp2"]
    T_s, T_g = resting("side", *spec["start"], vito.table_z), resting("side", *spec["goal"], vito.table_z)
    s, g = conversion.cartesian_to_semantic(snap, T_s), conversion.cartesian_to_semantic(snap, T_g)
    G = graph.build_graph(snap)
    cp = conversion.plan_and_convert(G, snap, vito, s, g, T_s, T_g, end_over_end=True)
    assert cp.plan.uses_intermediate(TABLE)
    assert [names[x.g] for x in cp.plan.states][1].startswith("SideRightHand")
    assert [names[x.g] for x in cp.plan.states][-2].startswith("SideLeftHand")
    for ex in cp.exchanges:  # IK round trip of every hand pose of the Cartesian plan
        for st in (ex.step.src, ex.step.dst):
            if st.e != TABLE:
                T_palm = conversion.palm_pose(snap, st.g, ex.T_obj, -1)
                q_arm = ex.q if st == ex.step.dst else None
                if q_arm is not None:
                    assert np.allclose(vito.kin.frame_pose(q_arm, vito.palm_frame(st.e)), T_palm, atol=2e-3)


# ------------------------------------------------------------------ grasp holding (A.1 harness)
@pytest.mark.parametrize("kind", ["side", "top"])
def test_synthesised_cylinder_grasp_holds_by_friction(kind):
    """The A.1 trial holds the experiment cylinder with the palm at GRASP_DEPTH; with the
    object axis at builders.PALM_DEPTH (behind the finger bases) the fingertips push it out."""
    from pacman_lab.handoff_planning import experiment_db as ed

    r = ed.synthesise_grasp(kind, np.pi / 2)
    assert r.stable and r.status == "stable", r.status
    assert r.drift < 0.06  # m: the can settles in the fingers, it does not fall
    assert r.synergy < 0.8 * 24.92  # the fingers stopped on the can, not at the closed limits
    old = dict(ed.GRASP_DEPTH)
    try:
        ed.GRASP_DEPTH[kind] = builders.PALM_DEPTH
        bad = ed.synthesise_grasp(kind, np.pi / 2)
    finally:
        ed.GRASP_DEPTH.update(old)
    assert not bad.stable and bad.status in ("dropped", "ejected")


def test_time_scale_limits_speed_and_acceleration():
    from pacman_lab.handoff_planning.execution import time_scale

    path = np.array([[0.0, 0.0], [0.5, -0.2], [0.5, 0.6]])
    dt, vmax, amax = 0.004, 0.8, 0.4
    out = list(time_scale(path, vmax, amax, dt))
    q = np.array([o[0] for o in out])
    v = np.array([o[1] for o in out])
    assert np.allclose(q[-1], path[-1], atol=1e-9) and np.allclose(v[-1], 0.0, atol=1e-9)
    speed = np.max(np.abs(v), axis=1)
    assert speed.max() <= vmax + 1e-9
    assert np.max(np.abs(np.diff(speed))) / dt <= amax * 1.01
    assert np.all(np.max(np.abs(np.diff(np.vstack([path[0], q]), axis=0)), axis=1) <= vmax * dt + 1e-9)


# ------------------------------------------------------------------ physical execution
def test_floor_is_an_obstacle_beside_the_table(vito):
    """SAPIEN's ground (z = 0) is in the planner's model: an arm below it, off the table, collides."""
    q0 = vito.home()
    down = builders.frame([0, 0, -1.0], [0, -1.0, 0], (-0.35, -0.45, -0.04))  # off the table (x > -0.51), below z = 0
    q, ok = vito.ik(LEFT, down, q0)
    assert ok
    free, pairs = vito.collision_free(q, return_pairs=True)
    assert not free and any("table_floor" in p for p in pairs)
    assert vito.collision_free(q0)  # the home pose, hands above the table, is clear of it


def test_straight_line_keeps_the_palm_on_the_segment(vito):
    q0 = vito.home()
    T_a = vito.kin.frame_pose(q0, vito.palm_frame(RIGHT))
    T_b = T_a.copy()
    T_b[:3, 3] += (0.0, -0.10, -0.08)
    path = vito.straight_line(RIGHT, q0, T_b)
    assert path is not None and np.allclose(path[0], q0)
    assert np.max(np.abs(np.diff(path, axis=0))) <= 0.02 + 1e-9
    d = T_b[:3, 3] - T_a[:3, 3]
    for q in path:
        p = vito.kin.frame_pose(q, vito.palm_frame(RIGHT))[:3, 3] - T_a[:3, 3]
        off = p - d * np.clip(p @ d / (d @ d), 0, 1)
        assert np.linalg.norm(off) < 0.005  # within 5 mm of the line, also between IK waypoints
    assert np.allclose(vito.kin.frame_pose(path[-1], vito.palm_frame(RIGHT))[:3, 3], T_b[:3, 3], atol=2e-3)
    far = T_a.copy()
    far[:3, 3] = (-3.0, 0.0, 0.5)  # out of reach
    why = []
    assert vito.straight_line(RIGHT, q0, far, why=why) is None
    assert why and (why[0][0] == "ik failed" or why[0][0].startswith("jump"))


def test_close_before_open_and_symmetric_pose_error():
    from pacman_lab.handoff_planning import execution
    from pacman_lab.handoff_planning.chapter import _close_before_open
    from pacman_lab.handoff_planning.experiment_db import FLIP

    good = [{"kind": "close", "arm": LEFT, "leg": 1, "holder": RIGHT}, {"kind": "open", "arm": RIGHT, "leg": 1, "holder": LEFT}]
    bad = [{"kind": "open", "arm": RIGHT, "leg": 1, "holder": LEFT}, {"kind": "close", "arm": LEFT, "leg": 1, "holder": None}]
    assert _close_before_open(good) and not _close_before_open(bad)
    T = np.eye(4)
    T[:3, 3] = (0.1, 0.2, 0.3)
    # the cylinder turned end over end is the same physical pose
    assert execution.pose_error(T @ FLIP, T) == pytest.approx((0.0, 0.0), abs=1e-7)
    assert execution.pose_error(T @ FLIP, T, end_over_end=False)[1] == pytest.approx(np.pi)


def test_experiment1_plan_is_the_papers_aerial_handoff(vito):
    """Sec. VI-B, Exp. 1: right top grasp, aerial handoff in the shared workspace to a left bottom
    grasp, put down in the left workspace (on the face the hand leaves free: the same physical pose)."""
    from pacman_lab.handoff_planning import experiment_db as ed
    from pacman_lab.handoff_planning.chapter import EXPERIMENTS, _nearest_symmetric_goal, resting

    az = (np.pi / 2, 3 * np.pi / 2)
    synth = [ed.SynthesisResult(k, a, builders.hand_grasp_pose(k, a), False, "not simulated", np.zeros(33), 0.0,
                                np.linalg.inv(builders.hand_grasp_pose(k, a)), 0.0, 0.0)
             for k in ed.KINDS for a in az]
    snap, _ = ed.experiment_snapshot(ed.ExperimentDBParams(azimuths=az), synth=synth)
    spec = EXPERIMENTS["exp1"]
    T_s, T_g = resting("bottom", *spec["start"], vito.table_z), resting("bottom", *spec["goal"], vito.table_z)
    s, g = conversion.cartesian_to_semantic(snap, T_s), conversion.cartesian_to_semantic(snap, T_g)
    G = graph.build_graph(snap)
    g2, T_g2 = _nearest_symmetric_goal(G, snap, s, g, T_g)
    assert snap.grasps[g.g].name == "BottomTable" and snap.grasps[g2.g].name == "TopTable"
    assert planner.plan(G, s, g2).cost < planner.plan(G, s, g).cost  # the aerial handoff is the shorter
    from pacman_lab.handoff_planning import execution

    assert execution.pose_error(T_g2, T_g) == pytest.approx((0.0, 0.0), abs=1e-7)
    names = [snap.grasps[x.g].name for x in planner.plan(G, s, g2).states]
    # right top grasp, then straight to a left-hand grasp: an aerial handoff, no table in between
    # (which left grasp depends on the transition check; with the simulated grasps, the bottom one)
    k = max(i for i, n in enumerate(names) if n.startswith("TopRightHand"))
    assert names[1].startswith("TopRightHand") and "LeftHand" in names[k + 1]
    assert not any(n.endswith("Table") for n in names[1:-1])


def test_single_joint_hands_carry_through_the_planner_and_geometry():
    """``Params.hand_sr_joints = "single"``: Vito's kinematics, the hand collision geometry and
    the synthesis all use the 19-joint SoftHand (the default stays the twin model)."""
    from pacman_lab.handoff_planning import experiment_db as ed
    from pacman_lab.handoff_planning.robot import VitoPlanner

    twin, single = VitoPlanner(), VitoPlanner(sr_joints="single")
    assert twin.kin.nq - single.kin.nq == 2 * (33 - 19)
    assert any(n.endswith("index_inner_joint") for n in single.kin.joint_names)
    geo = ed.HandGeometry("left", "single")
    q = geo.finger_q(np.full(19, 0.3))
    assert len(q) == 19 and all(n.startswith("left_hand_") for n in q)
    assert ed.synthesis_physics("single").sr_joints == "single" and ed.synthesis_physics().sr_joints == "twin"


def test_robustness_summary_counts_runs_and_names_unknown_experiments():
    import dataclasses

    from pacman_lab.handoff_planning import chapter as ch

    with pytest.raises(ValueError, match=r"^Params.robustness_experiments = \('exp9',\): must be a tuple of 'exp1', 'exp2'$"):
        dataclasses.replace(ch.Params.fast(), robustness_experiments=("exp9",))
    # no other seeds: the main run is the only row; a failed run, or a plan that failed, counts as
    # outside the tolerance
    p = dataclasses.replace(ch.Params.fast(), robustness_seeds=(), robustness_experiments=("exp1", "exp2"))
    ex = {"position_error_m": 0.03, "angle_error_deg": 2.0, "segments_done": 16, "segments_total": 16, "success": False}
    rb = ch._robustness(None, p, {"exp1": {"plan_names": ["a", "b"], "execution": ex}, "exp2": {"error": "no plan"}},
                        progress=False)
    assert rb["summary"]["exp1"] == {"runs": 1, "within_tolerance": 0, "open_loop_within": 0, "median_error_m": 0.03}
    sm2 = rb["summary"]["exp2"]
    assert sm2["runs"] == 1 and sm2["within_tolerance"] == 0 and np.isnan(sm2["median_error_m"])
    assert rb["runs"][1]["error"] == "no plan"
    assert "| exp1 | 0 | a -> b | 3.0 cm / 2 deg | 16 / 16 | - | no |" in ch.robustness_table(rb)
    row = ch._robust_row("exp2", 3, {"plan_names": ["a"], "script_error": "RRT-Connect found no path"})
    assert "| exp2 | 3 | a | not executed: RRT-Connect found no path | - | - | no |" in ch.robustness_table({"runs": [row]})
    # re-placed onto the target by the monitor: a success, but not of the plan alone
    rec = [{"position_error_m": 0.034, "angle_error_deg": 0.0, "after_drop": False, "script": {"legs": ["x"]}},
           {"position_error_m": 0.21, "angle_error_deg": 9.0, "after_drop": True, "script": None}]
    ok = dict(ex, position_error_m=0.014, success=True, segments_total=34, recoveries=rec)
    rb = ch._robustness(None, dataclasses.replace(p, robustness_experiments=("exp1",)),
                        {"exp1": {"plan_names": ["a", "b"], "execution": ok}}, progress=False)
    assert rb["summary"]["exp1"]["within_tolerance"] == 1 and rb["summary"]["exp1"]["open_loop_within"] == 0
    assert "| 1.4 cm / 2 deg | 16 / 34 | 2 (from 3.4, 21.0 (dropped) cm); 1 not planned | yes |" in ch.robustness_table(rb)
    assert ch._open_loop(ok) == {"error_m": 0.034, "angle_deg": 0.0, "dropped": False, "success": False}


def test_wider_ik_adds_seeds_after_the_robots_own_and_restores_them(vito):
    """``VitoPlanner.wider_ik`` (``conversion.plan_and_convert``'s second try): the first seeds stay."""
    Q0 = vito._seed_table[LEFT][0].copy()
    with vito.wider_ik(50):
        Q1 = vito._seed_table[LEFT][0]
        assert len(Q1) == len(Q0) + 50 and np.array_equal(Q1[: len(Q0)], Q0)
    assert np.array_equal(vito._seed_table[LEFT][0], Q0) and vito.extra_seed_samples == 0


def test_exec_params_release_learning_names_its_choices():
    from pacman_lab.handoff_planning import execution

    with pytest.raises(ValueError, match=r"^ExecParams.release_learning = 'yes': must be one of 'off', 'lying', 'all'$"):
        execution.ExecParams(release_learning="yes")
