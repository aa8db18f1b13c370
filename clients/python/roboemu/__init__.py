"""Python client of the roboemu training server.

    import numpy as np
    import roboemu

    with roboemu.Client("127.0.0.1:50051") as client:
        job_id = client.start_job("en1v4", hidden_units=8, max_cycles=30)
        for point in client.watch(job_id):
            print(point.cycle, point.train_rms_pct)
        job = client.wait(job_id)
        outputs = client.query(job.model_id, np.array([[1.0, 2.0, 0.3]]))

The gRPC stubs are the subpackage roboemu.v1 (roboemu.v1.trainer_pb2, ...),
generated from proto/roboemu/v1 and never committed: `pip install
clients/python` generates them into the installed package, and
`clients/python/generate.sh OUTDIR` writes OUTDIR/roboemu/v1, found through
this package's __path__ when OUTDIR is on sys.path (README.md).
"""

import pkgutil

# Adds OUTDIR/roboemu of every sys.path entry, so roboemu.v1 may come from
# the stubs directory while this file comes from the sources.
__path__ = pkgutil.extend_path(__path__, __name__)

try:
    from roboemu.v1 import trainer_pb2
except ModuleNotFoundError as error:
    if error.name not in ("roboemu.v1", "roboemu.v1.trainer_pb2"):
        raise
    raise ModuleNotFoundError(
        "roboemu.v1: the generated stubs are missing; run "
        "clients/python/generate.sh OUTDIR and put OUTDIR on PYTHONPATH, or "
        "pip install clients/python", name=error.name) from error

from roboemu.client import Client, JobWatch
from roboemu.errors import RoboemuError
from roboemu.v1 import emulators_pb2, simulator_pb2, types_pb2

# The messages the client returns, and the job states to compare with.
Job = trainer_pb2.Job
CurvePoint = trainer_pb2.CurvePoint
Model = emulators_pb2.Model
JobState = trainer_pb2.JobState

__all__ = ["Client", "CurvePoint", "Job", "JobState", "JobWatch", "Model",
           "RoboemuError", "emulators_pb2", "simulator_pb2", "trainer_pb2",
           "types_pb2"]
