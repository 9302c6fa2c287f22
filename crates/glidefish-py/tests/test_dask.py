import numpy as np
import pytest

import glidefish as gf

distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed")


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_basin_is_the_single_machine_basin_bit_for_bit(client):
    import glidefish.dask as gd

    kw = dict(vary={"phi": "-60deg..60deg:5", "v1": "0.1m/s..0.4m/s:3"}, max_time="30s")
    one = gf.basin(**kw)
    many = gd.basin(client=client, partitions=4, **kw)
    assert list(one) == list(many)
    for k in one:
        assert np.array_equal(one[k], many[k], equal_nan=True), k


def test_dask_sweep_is_the_single_machine_sweep_across_chain_boundaries(client):
    import glidefish.dask as gd

    # 2,500 points: three chains of 1,024 (and a short one), so parts meet at chain boundaries
    m0 = np.linspace(0.01, 0.04, 50)
    tail = np.deg2rad(np.linspace(20, 60, 50))
    one = gf.sweep_spiral("miniature-glider", m0, "0.5cm", tail, grid=True)
    many = gd.sweep_spiral("miniature-glider", m0, "0.5cm", tail, grid=True, client=client, partitions=3)
    for k in one:
        if k == "error":
            assert list(one[k].ravel()) == list(many[k].ravel())
        else:
            assert np.array_equal(one[k], many[k], equal_nan=True), k
