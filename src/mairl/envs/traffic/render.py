"""RGB frames of the grid drawn with NumPy, and a GIF writer (Pillow, imported lazily).

A frame shows the roads (grey, right-hand traffic: each direction on its own half),
per approach link a bar from the stop line backwards whose red part is the queue and
whose blue part the moving vehicles (length proportional to occupancy / capacity), and
at every stop line a signal square: green if the current phase serves the approach
through, cyan if it serves its left turn, amber during lost time, red otherwise.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mairl.envs.traffic.network import PHASE_SIDES

BACKGROUND = (34, 85, 34)
ROAD = (90, 90, 90)
QUEUE = (220, 40, 40)
MOVING = (70, 140, 230)
GREEN, CYAN, AMBER, RED = (40, 220, 60), (40, 220, 220), (250, 190, 20), (160, 20, 20)


def render_frame(sim: Any, b: int = 0, *, cell: int | None = None) -> np.ndarray:
    """Frame of simulation ``b`` of ``sim``: uint8 array (H, W, 3).

    ``H = (rows + 1) * cell`` and ``W = (cols + 1) * cell``; ``cell`` is the distance
    in pixels between neighbouring intersections (default: 96, smaller for big grids so
    that a frame stays under about 800 pixels, but at least 24).
    """
    rows, cols = sim.config.rows, sim.config.cols
    if cell is None:
        cell = max(24, min(96, 800 // (max(rows, cols) + 1)))
    if cell < 12:
        from mairl.errors import ValidationError

        raise ValidationError(f"cell must be at least 12 pixels; got {cell}")
    img = np.empty(((rows + 1) * cell, (cols + 1) * cell, 3), np.uint8)
    img[:] = BACKGROUND
    half = max(2, cell // 12)  # half the road width; one lane per direction is drawn
    centres_y = cell // 2 + cell * np.arange(rows) + cell // 2
    centres_x = cell // 2 + cell * np.arange(cols) + cell // 2
    for y in centres_y:
        img[y - half : y + half, :] = ROAD
    for x in centres_x:
        img[:, x - half : x + half] = ROAD
    net = sim.net
    occ, q = sim.occ[b], sim.q_cnt[b].sum(axis=1)
    for node in range(net.n_nodes):
        r, c = divmod(node, cols)
        cy, cx = int(centres_y[r]), int(centres_x[c])
        phase, lost = int(sim.phase[b, node]), int(sim.lost_left[b, node]) > 0
        for side in range(4):
            link = 4 * node + side
            internal = net.link_from[link] >= 0
            span = (cell if internal else cell // 2 + cell // 2) - 2 * half
            cap = float(net.link_cap[link])
            n_queue = round(span * min(1.0, q[link] / cap))
            n_all = round(span * min(1.0, occ[link] / cap))
            _bar(img, side, cy, cx, half, n_queue, n_all)
            if lost:
                colour = AMBER
            elif side in PHASE_SIDES[phase]:
                colour = GREEN if phase < 2 else CYAN
            else:
                colour = RED
            _signal(img, side, cy, cx, half, colour)
    return img


def _lane_box(side: int, cy: int, cx: int, half: int, start: int, stop: int) -> tuple[int, ...]:
    """Pixel box (y0, y1, x0, x1) of the incoming lane from ``side``, ``start``..``stop``
    pixels back from the stop line (right-hand traffic)."""
    if side == 0:  # from the north, heading south: western half of the vertical road
        return cy - half - stop, cy - half - start, cx - half, cx
    if side == 2:  # from the south, heading north: eastern half
        return cy + half + start, cy + half + stop, cx, cx + half
    if side == 1:  # from the east, heading west: northern half of the horizontal road
        return cy - half, cy, cx + half + start, cx + half + stop
    return cy, cy + half, cx - half - stop, cx - half - start  # from the west, heading east


def _fill(img: np.ndarray, box: tuple[int, ...], colour: tuple[int, int, int]) -> None:
    y0, y1, x0, x1 = (max(0, v) for v in box)
    img[y0:y1, x0:x1] = colour


def _bar(img: np.ndarray, side: int, cy: int, cx: int, half: int, n_queue: int, n_all: int) -> None:
    if n_all > n_queue:
        _fill(img, _lane_box(side, cy, cx, half, n_queue, n_all), MOVING)
    if n_queue > 0:
        _fill(img, _lane_box(side, cy, cx, half, 0, n_queue), QUEUE)


def _signal(img: np.ndarray, side: int, cy: int, cx: int, half: int, colour: tuple) -> None:
    _fill(img, _lane_box(side, cy, cx, half, -half // 2, half // 2 + 1), colour)


def save_gif(frames: Sequence[np.ndarray], path: str | Path, *, fps: float = 10.0) -> Path:
    """Write ``frames`` (each uint8 (H, W, 3)) to an animated GIF at ``path``."""
    try:
        from PIL import Image
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("writing GIFs needs Pillow: pip install 'mairl[plot]'") from exc
    if len(frames) == 0:
        from mairl.errors import ValidationError

        raise ValidationError("save_gif needs at least one frame; got 0")
    images = [Image.fromarray(np.asarray(f, dtype=np.uint8)) for f in frames]
    out = Path(path)
    images[0].save(out, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
    return out


def record_episode_gif(
    env: Any,
    path: str | Path,
    *,
    policy: Callable[[Any, Any], dict[str, int]] | Any = None,
    steps: int = 200,
    seed: int | None = None,
    every: int = 1,
    fps: float = 10.0,
) -> Path:
    """Run ``env`` (a parallel env with ``render_mode="rgb_array"``) for ``steps`` steps
    and write every ``every``-th frame to a GIF. ``policy(observations, infos)`` (or an
    object with ``act``) chooses actions; default: keep every signal's phase."""
    act = getattr(policy, "act", policy)
    obs, infos = env.reset(seed=seed)
    if hasattr(policy, "reset"):
        policy.reset(seed=seed)
    frames = [env.render()]
    for t in range(steps):
        actions = act(obs, infos) if act is not None else {a: infos[a]["phase"] for a in env.agents}
        obs, _r, _te, _tr, infos = env.step(actions)
        if (t + 1) % every == 0:
            frames.append(env.render())
        if not env.agents:
            break
    return save_gif(frames, path, fps=fps)
