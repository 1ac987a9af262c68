"""The global planner G of Section 3.1: subgoals per cell by node cost, Dijkstra, repair.

Node 0 is the start s, node 1 the goal t, nodes 2.. the subgoals in cell order.
"""

from __future__ import annotations

import itertools
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .dijkstra import DijkstraStats, SubgoalGraph
from .errors import ResourceError
from .events import (
    CandidateSequence,
    DijkstraRun,
    EdgeDeleted,
    EdgesAdded,
    GridBuilt,
    Sink,
    SubgoalPromoted,
    SubgoalSampled,
)
from .geometry import Array
from .local_planner import Context, Motion, Runs
from .params import PlanParams
from .run import GOAL, START, PlanResult, Status, call_local, emit_run_start, finish_run
from .scene import Scene
from .world import World


@dataclass(frozen=True, slots=True)
class SubgoalLayout:
    positions: Array  # (n, 2)
    node_cost: Array  # (n,)
    cells: list[tuple[int, int]]
    nx: int
    ny: int
    #: admissible samples drawn in each node's cell (1 for s and t)
    admissible: NDArray[np.int64]


def node_costs(
    world: World, centers: Array, exact: bool = True
) -> tuple[Array, NDArray[np.bool_], NDArray[np.bool_]]:
    """f at each centre, whether the robot may stand there at all, and whether f is exact.

    f(v) = -sum_i min(0, w_i d(B_i, R)): the least work that clears the robot at v. A centre
    is inadmissible when the disk leaves the workspace or overlaps an immovable object.
    With ``exact`` off, f is exact except where the robot overlaps a multi-part object;
    there it is a lower bound.
    """
    pts = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
    n = len(pts)
    rows, cols, depth = world.robot_overlap_entries(pts, exact=exact)
    mov = world.movable[cols]
    work = depth[mov] * world.weight[cols[mov]]
    f: Array = -np.bincount(rows[mov], weights=work, minlength=n).astype(np.float64, copy=False)
    # a sum of one or two terms is the same in any order; three or more are summed as the
    # dense row of the movable objects always was, so f is bit for bit what it was
    per_row = np.bincount(rows[mov], minlength=n)
    many = np.nonzero(per_row >= 3)[0]
    if len(many):
        at = np.full(n, -1)
        at[many] = np.arange(len(many))
        col_of = np.cumsum(world.movable) - 1
        dense = np.zeros((len(many), int(world.movable.sum())))
        sel = at[rows[mov]] >= 0
        dense[at[rows[mov]][sel], col_of[cols[mov]][sel]] = work[sel]
        f[many] = -np.minimum(0.0, dense).sum(axis=1)
    known: NDArray[np.bool_] = np.ones(n, dtype=bool)
    if not exact:
        known[rows[world.multi_part[cols]]] = False
    ok = world.robot_border_penetration(pts) <= 0.0
    ok[rows[~mov]] = False  # overlaps only: an immovable object's d < 0 means inside
    return f, ok, known


#: bytes per sample while subgoals are drawn (its position, random numbers, node cost,
#: flags, and its few overlaps as sparse entries), per object (its padded parts and boxes,
#: with room for many vertices) and per cell (its subgoal, and its edges to the 8 cells
#: around it)
BYTES_PER_SAMPLE = 96 + 4 * 24
BYTES_PER_OBJECT = 4096
BYTES_PER_CELL = 9 * 3 * 8 + 256


#: more cells than this along one side is refused before anything is computed
MAX_CELLS_ACROSS = 1e12


def grid_memory(scene: Scene, params: PlanParams) -> tuple[int, int, int]:
    """The grid's cells across and up, and an estimate of the bytes planning it needs."""
    lo, hi = scene.workspace.min, scene.workspace.max
    size = params.cell_size
    across, up = (hi[0] - lo[0]) / size, (hi[1] - lo[1]) / size
    if not (across < MAX_CELLS_ACROSS and up < MAX_CELLS_ACROSS):
        # a cell size so small the count of cells is no longer a number a grid can have
        raise ResourceError(
            f"cell_size {size:g} makes a grid of more than {MAX_CELLS_ACROSS:.0e} cells "
            "across; choose a larger cell_size"
        )
    nx = max(1, math.ceil(across - 1e-9))
    ny = max(1, math.ceil(up - 1e-9))
    cells = nx * ny
    per_cell = params.samples_per_cell * BYTES_PER_SAMPLE + BYTES_PER_CELL
    return nx, ny, cells * per_cell + BYTES_PER_OBJECT * len(scene.objects)


def default_memory_limit() -> int:
    """Half of this machine's memory."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2)
    except (ValueError, OSError, AttributeError):
        return 8 * 2**30


def check_memory(scene: Scene, params: PlanParams, limit: int | None) -> None:
    """Refuse, before allocating, a grid that would need more than ``limit`` bytes."""
    nx, ny, need = grid_memory(scene, params)
    cap = default_memory_limit() if limit is None else limit
    if need > cap:
        raise ResourceError(
            f"the grid of {nx:,} x {ny:,} cells with {params.samples_per_cell} samples each "
            f"needs about {need / 2**30:.3g} GiB, more than the limit of {cap / 2**30:.3g} GiB "
            "(--max-memory; or a larger cell_size)"
        )


def sample_subgoals(
    scene: Scene, world: World, params: PlanParams, rng: np.random.Generator
) -> SubgoalLayout:
    lo = np.array(scene.workspace.min)
    hi = np.array(scene.workspace.max)
    size = params.cell_size
    nx, ny, _ = grid_memory(scene, params)
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="xy")
    cell_i, cell_j = ii.ravel(), jj.ravel()  # row-major: y rows, x columns
    cell_lo = lo + np.stack([cell_i, cell_j], axis=1) * size
    cell_hi = np.minimum(cell_lo + size, hi)
    k = params.samples_per_cell
    u = rng.random((len(cell_i), k, 2))
    pts = cell_lo[:, None, :] + u * (cell_hi - cell_lo)[:, None, :]
    flat = pts.reshape(-1, 2)
    f, ok, known = node_costs(world, flat, exact=False)
    # f is exact but where the robot overlaps a multi-part object, and a bound below there;
    # only samples whose bound undercuts their cell's best exact cost can be its subgoal
    f, ok, known = f.reshape(-1, k), ok.reshape(-1, k), known.reshape(-1, k)
    best_known = np.where(ok & known, f, np.inf).min(axis=1, keepdims=True)
    redo = np.nonzero((ok & ~known & (f <= best_known)).reshape(-1))[0]
    if len(redo):
        f.reshape(-1)[redo] = node_costs(world, flat[redo])[0]
    masked = np.where(ok, f, np.inf)
    best = np.argmin(masked, axis=1)  # ties: the first sample drawn
    keep = ok.any(axis=1)
    rows = np.nonzero(keep)[0]
    start = np.array(scene.robot.start)
    goal = np.array(scene.robot.goal)
    f_st, _, _ = node_costs(world, np.stack([start, goal]))
    positions = np.vstack([start, goal, pts[rows, best[rows]]])
    costs = np.concatenate([f_st, masked[rows, best[rows]]])

    def cell_of(p: Array) -> tuple[int, int]:
        c = np.floor((p - lo) / size).astype(int)
        return (int(min(max(c[0], 0), nx - 1)), int(min(max(c[1], 0), ny - 1)))

    cells = [cell_of(start), cell_of(goal)] + [(int(cell_i[r]), int(cell_j[r])) for r in rows]
    admissible = np.concatenate([[1, 1], ok.sum(axis=1)[rows]]).astype(int)
    return SubgoalLayout(positions, costs, cells, nx, ny, admissible)


def build_graph(layout: SubgoalLayout) -> tuple[SubgoalGraph, list[tuple[int, int, float]]]:
    """Edges between nodes of the same or 8-adjacent cells, g = Euclidean distance."""
    by_cell: dict[tuple[int, int], list[int]] = {}
    for n, c in enumerate(layout.cells):
        by_cell.setdefault(c, []).append(n)
    graph = SubgoalGraph([float(x) for x in layout.node_cost])
    us: list[int] = []
    vs: list[int] = []
    for (ci, cj), nodes in sorted(by_cell.items()):
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                other = by_cell.get((ci + di, cj + dj))
                if not other:
                    continue
                for u in nodes:
                    for v in other:
                        if u < v:
                            us.append(u)
                            vs.append(v)
    # the lengths in one ufunc call, each as its own call would give it
    pos = layout.positions
    gap = pos[us] - pos[vs]
    gs = np.hypot(gap[:, 0], gap[:, 1]).tolist()
    edges = list(zip(us, vs, gs, strict=True))
    for u, v, g in edges:
        graph.add_edge(u, v, g)
    edges.sort()
    return graph, edges


def _pt(v: Array) -> tuple[float, float]:
    return (float(v[0]), float(v[1]))


def plan_grid(
    scene: Scene,
    prm: PlanParams,
    out: Sink,
    *,
    cancel: Callable[[], bool] | None = None,
    runs: Runs = Runs(),
    max_memory: int | None = None,
) -> PlanResult:
    """G over a grid of cells: one subgoal per cell by node cost, Dijkstra, repair (called
    through ``movplan.planner.plan``, which resolves the parameters and the sink). A grid
    that would need more than ``max_memory`` bytes (default half the machine's) is refused
    before anything is allocated."""
    check_memory(scene, prm, max_memory)
    t0 = time.perf_counter()
    rng = np.random.default_rng(prm.seed)
    world0 = World(scene)
    ctx = Context(prm, out, scene.robot.push_capacity, runs=runs)

    emit_run_start(out, ctx, scene, prm)
    layout = sample_subgoals(scene, world0, prm, rng)
    out.emit(
        GridBuilt(
            ctx.tick(), _pt(np.array(scene.workspace.min)), prm.cell_size, layout.nx, layout.ny
        )
    )
    for n in range(len(layout.positions)):
        out.emit(
            SubgoalSampled(
                ctx.tick(),
                n,
                layout.cells[n],
                _pt(layout.positions[n]),
                float(layout.node_cost[n]),
                int(layout.admissible[n]),
            )
        )
    graph, edges = build_graph(layout)
    out.emit(EdgesAdded(ctx.tick(), tuple(edges)))

    def emit_dijkstra(st: DijkstraStats) -> None:
        out.emit(DijkstraRun(ctx.tick(), st.kind, st.sources, st.settled, st.changed))

    emit_dijkstra(graph.full([START]))
    reached = {START}
    states: dict[int, Array] = {START: world0.offsets.copy()}
    came_from: dict[int, tuple[int, tuple[Motion, ...]]] = {}
    counters = {
        "subgoals": len(layout.positions) - 2,
        "edges": len(edges),
        "local_calls": 0,
        "deletions": 0,
        "dijkstra_repairs": 0,
        "shove_aside_calls": 0,
        "deepest_recursion": 0,
        "candidates": 0,
    }
    status: Status | None = None
    while status is None:
        rho = graph.trace(GOAL, reached)
        if rho is None:
            status = "no_path"
            break
        counters["candidates"] += 1
        out.emit(CandidateSequence(ctx.tick(), tuple(rho), graph.dist[GOAL]))
        for u, v in itertools.pairwise(rho):
            if cancel is not None and cancel():
                status = "interrupted"
                break
            if counters["local_calls"] >= prm.max_local_calls:
                status = "budget_exhausted"
                break
            counters["local_calls"] += 1
            world = world0.copy()
            world.offsets = states[u].copy()
            res = call_local(world, (u, v), _pt(layout.positions[u]), _pt(layout.positions[v]), ctx)
            if not res.reached:
                graph_stats = graph.delete_edge(u, v)
                counters["deletions"] += 1
                out.emit(EdgeDeleted(ctx.tick(), (u, v)))
                if graph_stats is not None:
                    counters["dijkstra_repairs"] += 1
                    emit_dijkstra(graph_stats)
                break
            reached.add(v)
            states[v] = res.offsets.copy()
            came_from[v] = (u, res.motions)
            out.emit(SubgoalPromoted(ctx.tick(), v, _pt(layout.positions[v]), u))
            if v == GOAL:
                status = "success"
                break
    chain: list[int] = []
    motions: list[Motion] = []
    final = world0.offsets
    if status == "success":
        node = GOAL
        pieces: list[tuple[Motion, ...]] = []
        while node != START:
            chain.append(node)
            prev, ms = came_from[node]
            pieces.append(ms)
            node = prev
        chain.append(START)
        chain.reverse()
        for ms in reversed(pieces):
            motions.extend(ms)
        final = states[GOAL]
    return finish_run(out, ctx, world0, status, motions, final, counters, chain, t0)
