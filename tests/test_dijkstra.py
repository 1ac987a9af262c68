"""The incremental repair of T gives exactly the distances of a full recomputation."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from movplan.dijkstra import SubgoalGraph


@st.composite
def graphs_and_deletions(draw: st.DrawFn) -> tuple[int, list, list, list]:
    n = draw(st.integers(2, 40))
    node_cost = draw(st.lists(st.floats(0, 10), min_size=n, max_size=n))
    pairs = draw(
        st.lists(
            st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), st.floats(0.01, 5)),
            min_size=1,
            max_size=4 * n,
        )
    )
    edges = {(min(u, v), max(u, v)): g for u, v, g in pairs if u != v}
    edge_list = sorted(edges.items())
    order = draw(st.permutations(list(range(len(edge_list)))))
    k = draw(st.integers(0, len(edge_list)))
    deletions = [edge_list[i][0] for i in order[:k]]
    return n, node_cost, edge_list, deletions


def build(n: int, node_cost: list, edges: list) -> SubgoalGraph:
    g = SubgoalGraph(node_cost)
    for (u, v), c in edges:
        g.add_edge(u, v, c)
    return g


@settings(max_examples=400, deadline=None)
@given(graphs_and_deletions())
def test_repair_equals_full_recomputation(case: tuple) -> None:
    n, node_cost, edges, deletions = case
    inc = build(n, node_cost, edges)
    inc.full([0])
    for u, v in deletions:
        inc.delete_edge(u, v)
        ref = build(n, node_cost, [e for e in edges if e[0] in _alive(inc)])
        ref.full([0])
        assert inc.dist == ref.dist
        _assert_tree_consistent(inc)


def _alive(g: SubgoalGraph) -> set:
    return {(min(u, v), max(u, v)) for u in range(len(g)) for v in g.adj[u]}


def _assert_tree_consistent(g: SubgoalGraph) -> None:
    for x in range(len(g)):
        p = g.parent[x]
        if p < 0:
            assert x in g.sources or g.dist[x] == math.inf
            continue
        assert x in g.adj[p], "tree edge must exist in G"
        assert g.dist[x] == g.dist[p] + g.adj[p][x] + g.node_cost[x]
        assert x in g.children[p]


def test_repair_touches_only_the_subtree() -> None:
    # a path 0-1-2-3 plus a detour 0-4-3: deleting (2, 3) re-settles only node 3
    g = SubgoalGraph([0.0] * 5)
    for u, v, c in [(0, 1, 1.0), (1, 2, 1.0), (2, 3, 1.0), (0, 4, 2.0), (4, 3, 2.0)]:
        g.add_edge(u, v, c)
    g.full([0])
    assert g.parent[3] == 2
    stats = g.delete_edge(2, 3)
    assert stats is not None
    assert stats.kind == "repair"
    assert stats.settled == 1
    assert stats.changed == (3,)
    assert g.dist[3] == 4.0
    assert g.trace(3, {0}) == [0, 4, 3]


def test_deleting_a_non_tree_edge_changes_nothing() -> None:
    g = SubgoalGraph([0.0, 0.0, 0.0])
    g.add_edge(0, 1, 1.0)
    g.add_edge(1, 2, 1.0)
    g.add_edge(0, 2, 5.0)
    g.full([0])
    before = list(g.dist)
    assert g.delete_edge(0, 2) is None
    assert g.dist == before


def test_node_costs_count_on_entry() -> None:
    g = SubgoalGraph([1.0, 10.0, 0.0, 0.0])
    for u, v in [(0, 1), (1, 3), (0, 2), (2, 3)]:
        g.add_edge(u, v, 1.0)
    g.full([0])
    assert g.dist[3] == 1.0 + 1.0 + 0.0 + 1.0 + 0.0
    assert g.trace(3, {0}) == [0, 2, 3]
