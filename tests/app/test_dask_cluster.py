"""Studies and the optimal control on a dask.distributed cluster of two worker processes.

The cluster path must give what the local pool gives: the same deterministic solutions
(computed in other processes, so equal to round-off, asserted at 1e-12), finished cases written
by the workers into the results directory, and a restart that serves them from there.
"""

import os

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

from aeroelastic.app.studies.cases import QUICK_SETTINGS  # noqa: E402
from aeroelastic.app.studies.runner import Case, run_study  # noqa: E402
from aeroelastic.control.optimize import optimize_stiffness  # noqa: E402
from aeroelastic.executor import SerialExecutor  # noqa: E402
from aeroelastic.flight import FlightCondition, SolverSettings  # noqa: E402
from aeroelastic.trim.solve import solve  # noqa: E402

SERIAL = SerialExecutor()

#: one worker of the test run starts the module's cluster
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("dask")]


@pytest.fixture(scope="module")
def client():
    # worker processes (spawned by dask's nanny), one thread each: the deployment of a sweep
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as c,
    ):
        yield c


def test_study_on_a_cluster_equals_serial_and_resumes_from_its_files(client, tmp_path, bo105):
    cases = [
        Case(
            f"mu{mu}",
            solve,
            {
                "rotor": bo105,
                "flight": FlightCondition(mu),
                "inflow": "drees",
                "settings": QUICK_SETTINGS,
            },
        )
        for mu in (0.3, 0.35)
    ]
    on_cluster = run_study("solves", cases, tmp_path, executor=client)
    files = sorted((tmp_path / "solves").glob("*.nc"))
    assert len(files) == 2  # each worker wrote its finished case
    stamps = [os.stat(f).st_mtime_ns for f in files]
    serial = run_study("solves", cases, None, executor=SERIAL)
    for c, s in zip(on_cluster, serial, strict=True):
        np.testing.assert_allclose(c.hub_vibration, s.hub_vibration, rtol=1e-12)
        np.testing.assert_allclose(c.controls, s.controls, rtol=1e-12)
    # a restart (here in this process) serves both cases from the files, rewriting neither
    resumed = run_study("solves", cases, tmp_path, executor=SERIAL)
    assert [os.stat(f).st_mtime_ns for f in files] == stamps
    for r, c in zip(resumed, on_cluster, strict=True):
        np.testing.assert_array_equal(r.hub_vibration, c.hub_vibration)


def test_transfer_matrix_columns_on_a_cluster_equal_serial(client, bo105):
    kwargs = {
        "inputs": {"flap": [2, 3]},
        "iterations": 1,
        "settings": SolverSettings(time_elements=6, time_order=4),
    }
    flight = FlightCondition(mu=0.3)
    serial = optimize_stiffness(bo105, flight, executor=SERIAL, **kwargs)
    on_cluster = optimize_stiffness(bo105, flight, executor=client, **kwargs)
    np.testing.assert_allclose(on_cluster.T.values, serial.T.values, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(on_cluster.u_optimal, serial.u_optimal, rtol=1e-12, atol=0.0)
