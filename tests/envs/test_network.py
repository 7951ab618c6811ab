"""Topology and routes of the grid."""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.envs.traffic import GridConfig, build_network
from mairl.envs.traffic.network import PHASE_MOVES, PHASE_SIDES, exit_side, ramp_entries


@settings(max_examples=25, deadline=None)
@given(rows=st.integers(1, 5), cols=st.integers(1, 5))
def test_routes_are_shortest_and_end_at_their_exit(rows: int, cols: int) -> None:
    net = build_network(GridConfig(rows=rows, cols=cols))
    k = net.n_boundary
    assert k == 2 * (rows + cols) and net.n_links == 4 * rows * cols + k
    for a in range(k):
        for b in range(k):
            if a == b:
                continue
            path = net.route(a, b)
            assert path[0] == net.entry_link[a] and path[-1] == net.exit_link[b]
            nodes = [net.link_to[link] for link in path[:-1]]
            assert nodes[0] == net.boundary[a][0] and nodes[-1] == net.boundary[b][0]
            (r0, c0), (r1, c1) = divmod(nodes[0], cols), divmod(nodes[-1], cols)
            assert len(nodes) == abs(r1 - r0) + abs(c1 - c0) + 1  # Manhattan: shortest
            for u, v in itertools.pairwise(nodes):  # consecutive neighbours
                (ru, cu), (rv, cv) = divmod(u, cols), divmod(v, cols)
                assert abs(ru - rv) + abs(cu - cv) == 1
            assert net.route_ff[a, b] == sum(int(net.link_ff[link]) for link in path)


def test_capacities_and_free_flow_times() -> None:
    cfg = GridConfig(rows=2, cols=3, link_length=120.0, boundary_length=60.0, speed=12.0,
                     lanes=3, jam_spacing=8.0)  # fmt: skip
    net = build_network(cfg)
    internal = net.link_from[: 4 * 6] >= 0
    assert set(net.link_cap[: 4 * 6][internal]) == {45}  # floor(3 * 120 / 8)
    assert set(net.link_cap[: 4 * 6][~internal]) == {22}  # floor(3 * 60 / 8)
    assert set(net.link_ff[: 4 * 6][internal]) == {10}
    assert set(net.link_ff[: 4 * 6][~internal]) == {5}
    assert int(internal.sum()) == 2 * (2 * 2 + 3 * 1)


def test_movements_and_phases() -> None:
    # from the north (heading south): left = east side, through = south, right = west
    assert [exit_side(0, m) for m in range(3)] == [1, 2, 3]
    assert [exit_side(1, m) for m in range(3)] == [2, 3, 0]  # from the east, heading west
    # phase 3 (0-based 2) is the north/south lefts: N->E ("S-E" heading) and S->W ("N-W")
    assert {(int(s), int(m)) for s, m in zip(PHASE_SIDES[2], PHASE_MOVES[2], strict=True)
            if s >= 0} == {(0, 0), (2, 0)}  # fmt: skip
    assert {(int(s), int(m)) for s, m in zip(PHASE_SIDES[3], PHASE_MOVES[3], strict=True)
            if s >= 0} == {(1, 0), (3, 0)}  # fmt: skip
    served = [(int(s), int(m)) for p in range(4) for s, m in zip(PHASE_SIDES[p],
              PHASE_MOVES[p], strict=True) if s >= 0]  # fmt: skip
    assert sorted(served) == sorted({(s, m) for s in range(4) for m in range(3)})  # once each


def test_ramps_are_s1_north_and_last_south() -> None:
    net = build_network(GridConfig(rows=3, cols=4))
    names = [net.entry_names[k] for k in ramp_entries(3, 4)]
    assert names == ["S1-north", "S12-south"]
    rates = GridConfig(rows=3, cols=4).entry_rates()
    assert rates[ramp_entries(3, 4)].tolist() == [0.15, 0.15]
    assert set(rates.tolist()) == {0.05, 0.15}
