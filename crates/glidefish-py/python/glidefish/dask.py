"""Basin maps and spiral sweeps on a Dask cluster (``dask.distributed``).

The work is split into index ranges; each range is one task that runs the Rust code with the
GIL released (:func:`glidefish.basin` with ``start``/``stop``, or :func:`glidefish.sweep_spiral`
on a slice of the points), and the parts are assembled in index order. A basin row is a
function of its index alone, so the result is the single-machine result row for row and bit
for bit. A spiral sweep continues each point from its predecessor within a chain of 1,024
points (``equilibrium::sweep::CHAIN``); the ranges here are cut at multiples of 1,024 so every
chain is solved exactly as on one machine, and the repair pass of a failed point from its
predecessor (which crosses chain boundaries) is rerun on the assembled result, so the sweep
is the single-machine sweep too.

>>> from dask.distributed import Client, LocalCluster          # doctest: +SKIP
>>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))  # doctest: +SKIP
>>> rows = glidefish.dask.basin(vary={"phi": "-80deg..80deg:100"}, client=client)  # doctest: +SKIP
"""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

import glidefish as _gf

#: Points per continuation chain of the library's parallel sweeps.
CHAIN = 1024


def _client(client):
    if client is not None:
        return client
    from distributed import get_client

    return get_client()


def _ranges(total: int, parts: int, align: int = 1) -> List[range]:
    if parts < 1:
        raise ValueError(f"partitions: must be at least 1 (got {parts})")
    step = max(align, -(-total // parts))
    step = -(-step // align) * align
    return [range(a, min(a + step, total)) for a in range(0, total, step)]


def _concat(parts: Sequence[Dict[str, np.ndarray]]) -> Dict[str, np.ndarray]:
    keys = list(parts[0])
    return {k: np.concatenate([p[k] for p in parts]) for k in keys}


def _basin_part(vehicle_toml: str, origin: str, kwargs: Dict[str, Any], start: int, stop: int):
    v = _gf.Vehicle.from_toml(vehicle_toml, origin)
    return _gf.basin(v, start=start, stop=stop, **kwargs)


def _count(vary: Mapping[str, Any], random: Optional[int]) -> int:
    if random is not None:
        return int(random)
    n = 1
    for name, r in vary.items():
        unit = {"phi": "rad", "theta": "rad", "psi": "rad", "v1": "m/s", "v2": "m/s", "v3": "m/s", "w1": "rad/s", "w2": "rad/s", "w3": "rad/s"}.get(str(name).strip())
        if unit is None:
            raise ValueError(f"vary: unknown component {name!r}; components: phi, theta, psi, v1, v2, v3, w1, w2, w3")
        n *= np.size(_gf.values(f"vary[{name!r}]", r, unit))
    return n


def basin(vehicle: Any = "miniature-glider", *, client=None, partitions: Optional[int] = None, as_frame: bool = False, **kwargs):
    """:func:`glidefish.basin` on a Dask cluster: the map's rows split into ``partitions``
    index ranges (default: 4 per worker), one task each, assembled in index order. The same
    keyword arguments as :func:`glidefish.basin` (except ``start``, ``stop``, ``progress``)."""
    for k in ("start", "stop", "progress"):
        if k in kwargs:
            raise ValueError(f"{k}: not available in a distributed run (the ranges are the tasks)")
    v = _gf._vehicle(vehicle)
    c = _client(client)
    total = _count(kwargs.get("vary", {}), kwargs.get("random"))
    if partitions is None:
        partitions = 4 * max(1, len(c.scheduler_info().get("workers", {})))
    futures = [c.submit(_basin_part, v.to_toml(), v.origin, kwargs, r.start, r.stop, pure=False) for r in _ranges(total, partitions)]
    d = _concat(c.gather(futures))
    return _gf._frame(d) if as_frame else d


def _sweep_part(vehicle_toml: str, origin: str, m0, r_p1, tail, options):
    v = _gf.Vehicle.from_toml(vehicle_toml, origin)
    return _gf.sweep_spiral(v, m0, r_p1, tail, **options)


def sweep_spiral(vehicle: Any, m0: Any, r_p1: Any, tail: Any, *, client=None, partitions: Optional[int] = None, grid: bool = False, as_frame: bool = False, **options):
    """:func:`glidefish.sweep_spiral` on a Dask cluster. The points (broadcast, or the
    Cartesian product in the library's snake order with ``grid=True``) are split into ranges of
    whole 1,024-point chains, one task each; the parts are assembled in order and the failed
    points are retried from their predecessors as the single-machine sweep does, so the result
    equals :func:`glidefish.sweep_spiral`'s."""
    v = _gf._vehicle(vehicle)
    c = _client(client)
    names, units = ("m0", "r_p1", "tail"), ("kg", "m", "rad")
    if grid:
        (a, b, t), shape = _gf._sweep_inputs(names, (m0, r_p1, tail), units, True)
        idx = _snake(shape)
        pts = [a[idx[:, 0]], b[idx[:, 1]], t[idx[:, 2]]]
    else:
        pts, shape = _gf._sweep_inputs(names, (m0, r_p1, tail), units, False)
        idx = None
    total = len(pts[0])
    if partitions is None:
        partitions = 4 * max(1, len(c.scheduler_info().get("workers", {})))
    parts = _ranges(total, partitions, align=CHAIN)
    futures = [c.submit(_sweep_part, v.to_toml(), v.origin, pts[0][r.start:r.stop], pts[1][r.start:r.stop], pts[2][r.start:r.stop], options, pure=False) for r in parts]
    d = _concat(c.gather(futures))
    _repair(v, d, options)
    if grid:
        order = np.ravel_multi_index(tuple(idx.T), shape)
        out = {}
        for k, col in d.items():
            z = np.empty_like(col)
            z[order] = col
            out[k] = z.reshape(shape)
        d = out
    else:
        d = {k: col.reshape(shape) for k, col in d.items()}
    return _gf._frame(d) if as_frame else d


def _snake(shape) -> np.ndarray:
    """The library's snake order of a grid (``equilibrium::sweep::snake_order``)."""
    out = [()]
    for n in shape:
        nxt = []
        for k, prefix in enumerate(out):
            js = range(n) if k % 2 == 0 else range(n - 1, -1, -1)
            nxt.extend(prefix + (j,) for j in js)
        out = nxt
    return np.array(out, dtype=np.int64).reshape(-1, len(shape))


def _repair(v, d: Dict[str, np.ndarray], options) -> None:
    """The parallel sweep's repair pass across part boundaries (the library's
    ``chains_then_repair``): where the first point of a part failed and its predecessor was
    solved, the point, and each failed point after it in turn, is solved from its predecessor's
    solution; the predecessor chain is solved again for that solution
    (:func:`glidefish._glidefish._spiral_repair`). Within a part the task did the same."""
    n = len(d["converged"])
    for b in range(CHAIN, n, CHAIN):
        if d["converged"][b] or not d["converged"][b - 1]:
            continue
        end = b
        while end < n and not d["converged"][end]:
            end += 1
        ch = slice(b - CHAIN, b)
        nx = slice(b, end)
        fixed = _gf._glidefish._spiral_repair(v, d["m0_kg"][ch], d["r_p1_m"][ch], d["tail_rad"][ch], d["m0_kg"][nx], d["r_p1_m"][nx], d["tail_rad"][nx], **options)
        k = len(fixed["converged"])
        for key in d:
            d[key][b:b + k] = fixed[key]
