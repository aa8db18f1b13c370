"""Client: the roboemu server's Trainer, Emulators and Simulator services."""

import os
import time

import grpc
import numpy as np

from roboemu import messages
from roboemu.errors import RoboemuError
from roboemu.v1 import emulators_pb2
from roboemu.v1 import emulators_pb2_grpc
from roboemu.v1 import simulator_pb2
from roboemu.v1 import simulator_pb2_grpc
from roboemu.v1 import trainer_pb2
from roboemu.v1 import trainer_pb2_grpc

# Batches of rows can exceed gRPC's 4 MB default (as in the C++ client).
_MESSAGE_BYTES = 256 << 20
# Rows per Query / SimulateSensors request, well under the server's limits.
_BATCH_ROWS = 4096
# The bytes of one unary Query answer, as the server counts them: at most
# 4 MiB - 64 KiB, 8 a value and 16 a row.
_ANSWER_BYTES = (4 << 20) - (64 << 10)
# from_cycle past every cycle: the watch sends only the final job.
_PAST_LAST_CYCLE = 2**63 - 1


class Client:
    """A connection to a roboemu server.

    address: "host:port". tls_ca: PEM root certificate(s), as a file path or
    bytes; connects with TLS. token: bearer token sent with every call as
    "authorization: Bearer <token>"; needs tls_ca (gRPC sends call
    credentials only over TLS, and the server accepts tokens only there).
    timeout: deadline in seconds of each unary call (None: none); watch and
    wait are not bounded by it. tls_server_name: the name to expect in the
    server's certificate when it differs from the address's host.

    Returned jobs, models and curve points are the roboemu.v1 messages
    (roboemu.Job, roboemu.Model, roboemu.CurvePoint). A failed call raises
    RoboemuError. Usable as a context manager (closes the channel).
    """

    def __init__(self, address, token=None, tls_ca=None, timeout=None, *,
                 tls_server_name=None):
        options = [("grpc.max_receive_message_length", _MESSAGE_BYTES),
                   ("grpc.max_send_message_length", _MESSAGE_BYTES)]
        if tls_ca is not None:
            credentials = grpc.ssl_channel_credentials(
                root_certificates=_read_pem(tls_ca))
            if token:
                credentials = grpc.composite_channel_credentials(
                    credentials, grpc.access_token_call_credentials(token))
            if tls_server_name:
                options.append(
                    ("grpc.ssl_target_name_override", tls_server_name))
            self._channel = grpc.secure_channel(address, credentials, options)
        elif token:
            raise ValueError("token: a bearer token needs tls_ca; it would "
                             "travel in plaintext")
        else:
            self._channel = grpc.insecure_channel(address, options)
        self._timeout = timeout
        self._trainer = trainer_pb2_grpc.TrainerStub(self._channel)
        self._emulators = emulators_pb2_grpc.EmulatorsStub(self._channel)
        self._simulator = simulator_pb2_grpc.SimulatorStub(self._channel)
        self._outputs_of = {}

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()

    # Trainer.

    def start_job(self, preset=None, *, emulator=None, display_name="",
                  **overrides):
        """Queues a job and returns its id.

        preset: a preset of docs/model.md §8 ("en1v4", ...). emulator: a
        standard emulator's name ("en1", ...) or a custom EmulatorSpec (the
        message or a dict of its fields). overrides: TrainingOptions fields by
        name (hidden_units=8, max_cycles=30, algorithm="adam", encoding={...});
        an unknown name raises TypeError naming it.
        """
        request = trainer_pb2.StartJobRequest(preset=preset or "",
                                              display_name=display_name)
        if isinstance(emulator, str):
            request.standard_emulator = emulator
        elif emulator is not None:
            messages.assign(request, "custom_emulator", emulator,
                            "start_job: emulator")
        messages.fill(request.options, overrides, "start_job")
        return self._call(self._trainer.StartJob, request).job_id

    def start_controller_job(self, task, sensors="analytical",
                             dynamics="analytical", *, display_name="",
                             **fields):
        """Queues a controller job (docs/model.md §10) and returns its id.

        task: "follow_wall" or "pass". sensors, dynamics: the ids (or Model
        messages) of the emulators to train through, or "analytical".
        fields: ControllerJob fields by name (hidden_units=16,
        scenes_per_batch=32, max_seconds=60, stages=[{"adam_steps": 100,
        "rollout_steps": 60}], ...); an unknown name raises TypeError.
        """
        request = trainer_pb2.StartJobRequest(display_name=display_name)
        request.controller.task = task
        request.controller.sensors = _model_or_analytical(sensors)
        request.controller.dynamics = _model_or_analytical(dynamics)
        messages.fill(request.controller, fields, "start_controller_job")
        return self._call(self._trainer.StartJob, request).job_id

    def watch(self, job_id, from_cycle=0, *, retry_seconds=60.0):
        """A JobWatch: the job's curve points from from_cycle on, in order.

        A stream that drops (UNAVAILABLE: the server restarted, the network
        failed) is reopened from the cycle after the last point received,
        for up to retry_seconds without a message.
        """
        return JobWatch(self._trainer.WatchJob, job_id, from_cycle,
                        retry_seconds)

    def wait(self, job_id, timeout=None, *, retry_seconds=60.0):
        """Blocks until the job is final and returns it (a Job).

        timeout: seconds to wait at most (None: as long as the job runs);
        past it RoboemuError DEADLINE_EXCEEDED.
        """
        watch = JobWatch(self._trainer.WatchJob, job_id, _PAST_LAST_CYCLE,
                         retry_seconds, timeout)
        for _ in watch:
            pass
        return watch.final_job

    def get_job(self, job_id):
        return self._call(self._trainer.GetJob,
                          trainer_pb2.GetJobRequest(job_id=job_id))

    def list_jobs(self, state=None):
        """Every job (newest first), or those in `state` ("running", ...)."""
        request = trainer_pb2.ListJobsRequest(page_size=1000)
        if state is not None:
            request.state = messages.enum_value(
                trainer_pb2.JobState.DESCRIPTOR, state, "list_jobs: state")
        return self._pages(self._trainer.ListJobs, request, "jobs")

    def stop_job(self, job_id):
        """Stops the job and returns it; a running one stops at its next
        cycle."""
        return self._call(self._trainer.StopJob,
                          trainer_pb2.StopJobRequest(job_id=job_id))

    def resume_job(self, job_id):
        """Requeues an INTERRUPTED job from its checkpoint; returns it."""
        return self._call(self._trainer.ResumeJob,
                          trainer_pb2.ResumeJobRequest(job_id=job_id))

    def delete_job(self, job_id):
        """Deletes a finished job and its curve (its model stays)."""
        self._call(self._trainer.DeleteJob,
                   trainer_pb2.DeleteJobRequest(job_id=job_id))

    def server_status(self):
        return self._call(self._trainer.ServerStatus,
                          trainer_pb2.ServerStatusRequest())

    # Emulators. `model` is a model id or a Model.

    def get_model(self, model):
        return self._call(self._emulators.GetModel,
                          emulators_pb2.GetModelRequest(
                              model_id=_model_id(model)))

    def list_models(self):
        """Every model, newest first."""
        return self._pages(self._emulators.ListModels,
                           emulators_pb2.ListModelsRequest(page_size=1000),
                           "models")

    def delete_model(self, model):
        self._call(self._emulators.DeleteModel,
                   emulators_pb2.DeleteModelRequest(model_id=_model_id(model)))

    def query(self, model, inputs, jacobian=False):
        """Evaluates an emulator, or a controller, on rows of inputs.

        inputs: rows x num_inputs (physical units; a controller's are
        r0..r33, lane_cos, lane_sin). Returns the rows x num_outputs
        outputs, and with jacobian=True also the rows x num_outputs x
        num_inputs array of d output / d input: (outputs, jacobians). Rows
        travel packed, in batches whose answers fit gRPC's 4 MB default.
        """
        model_id = _model_id(model)
        x = messages.matrix(inputs, None, "query: inputs")
        num_outputs = self._num_outputs(model_id)
        width = x.shape[1]
        outputs = np.empty((len(x), num_outputs))
        jacobians = np.empty((len(x) if jacobian else 0, num_outputs, width))
        per_row = 8 * num_outputs * (1 + (width if jacobian else 0)) + 16
        rows = max(1, min(_BATCH_ROWS, _ANSWER_BYTES // per_row))
        for first in range(0, len(x), rows):
            batch = x[first:first + rows]
            answer = self._call(self._emulators.Query,
                                emulators_pb2.QueryRequest(
                                    model_id=model_id, row_count=len(batch),
                                    packed=batch.ravel(),
                                    want_jacobian=jacobian))
            end = first + len(batch)
            outputs[first:end] = np.asarray(
                answer.packed_outputs).reshape(len(batch), num_outputs)
            if jacobian:
                jacobians[first:end] = np.asarray(
                    answer.packed_jacobians).reshape(len(batch), num_outputs,
                                                     width)
        return (outputs, jacobians) if jacobian else outputs

    def _num_outputs(self, model_id):
        """The model's output count; models never change, so it is kept."""
        if model_id not in self._outputs_of:
            self._outputs_of[model_id] = self.get_model(model_id).num_outputs
        return self._outputs_of[model_id]

    def export_model(self, model):
        """The model's portable text form."""
        return self._call(self._emulators.ExportModel,
                          emulators_pb2.ExportModelRequest(
                              model_id=_model_id(model))).serialized

    def import_model(self, text, display_name=""):
        """Adds a model from export_model's text; returns its new id."""
        return self._call(self._emulators.ImportModel,
                          emulators_pb2.ImportModelRequest(
                              serialized=text,
                              display_name=display_name)).id

    # Simulator: the analytical models.

    def describe_vehicle(self, vehicle=None):
        """The resolved VehicleGeometry and its sensor layout."""
        request = simulator_pb2.DescribeVehicleRequest()
        if vehicle is not None:
            messages.assign(request, "vehicle", vehicle,
                            "describe_vehicle: vehicle")
        return self._call(self._simulator.DescribeVehicle, request)

    def simulate_sensors(self, poses, env=None, obstacles=None, vehicle=None):
        """The exact sensor readings of vehicles at `poses`.

        poses: rows x 3 (x, y, theta). env: None (the straight wall of
        thickness 0.5), a layout name ("straight", "l_shape", "open") or an
        Environment (message or dict, e.g. {"name": "straight",
        "wall_thickness": 0.5} or {"walls": [...]}). obstacles: obstructing
        vehicles, K x 3 for the same ones in every scene or rows x K x 3 per
        scene. vehicle: VehicleGeometry overrides. Returns rows x sensors
        readings in docs/model.md §2 order.
        """
        where = "simulate_sensors"
        main = messages.matrix(poses, 3, f"{where}: poses")
        request = simulator_pb2.SimulateSensorsRequest()
        if isinstance(env, str):
            request.environment.name = env
        elif env is not None:
            messages.assign(request, "environment", env, f"{where}: env")
        if vehicle is not None:
            messages.assign(request, "vehicle", vehicle, f"{where}: vehicle")
        others = _scene_obstacles(obstacles, len(main), where)
        if len(main) == 0:
            return np.empty((0, len(self.describe_vehicle(vehicle).sensors)))
        readings = []
        for batch_poses, batch_obstacles in zip(_batches(main),
                                                _batches(others)):
            batch = simulator_pb2.SimulateSensorsRequest()
            batch.CopyFrom(request)
            for pose, scene_obstacles in zip(messages.poses(batch_poses),
                                             batch_obstacles):
                batch.scenes.add(pose=pose,
                                 obstacles=messages.poses(scene_obstacles))
            readings.append(_rows_array(
                self._call(self._simulator.SimulateSensors, batch).readings))
        return np.concatenate(readings)

    def rollout(self, controller, task=None, *, scenes=1, seed=1,
                task_steps=0):
        """Closed-loop rollouts of a controller model on the analytical
        models: a RolloutResponse with one ControllerTrajectory per start
        scene (each vehicle's poses, collided, success, error) and the
        success and collision rates. task: None for the controller's own.
        """
        return self._call(self._simulator.Rollout, simulator_pb2.RolloutRequest(
            controller_model_id=_model_id(controller), task=task or "",
            scenes=scenes, seed=seed, task_steps=task_steps))

    def _call(self, method, request):
        try:
            return method(request, timeout=self._timeout)
        except grpc.RpcError as error:
            raise RoboemuError.from_rpc_error(error) from error

    def _pages(self, method, request, field):
        items = []
        while True:
            response = self._call(method, request)
            items.extend(getattr(response, field))
            if not response.next_page_token:
                return items
            request.page_token = response.next_page_token


class JobWatch:
    """Iterates a job's CurvePoints in cycle order, none skipped.

    Once the iteration ends, final_job holds the job in its final state. A
    stream that fails with UNAVAILABLE is reopened from the cycle after the
    last point received; after retry_seconds without a message the error is
    raised. close() (or leaving a for loop early) cancels the stream.
    """

    def __init__(self, open_stream, job_id, from_cycle, retry_seconds,
                 timeout=None):
        self.final_job = None
        self._points = self._follow(open_stream, job_id, from_cycle,
                                    retry_seconds, timeout)

    def __iter__(self):
        return self

    def __next__(self):
        return next(self._points)

    def close(self):
        self._points.close()

    def _follow(self, open_stream, job_id, next_cycle, retry_seconds,
                timeout):
        deadline = None if timeout is None else time.monotonic() + timeout
        give_up = None
        delay = 0.05
        while True:
            remaining = None
            if deadline is not None:
                remaining = max(deadline - time.monotonic(), 0.0)
            stream = open_stream(trainer_pb2.WatchJobRequest(
                job_id=job_id, from_cycle=next_cycle), timeout=remaining)
            try:
                for event in stream:
                    give_up, delay = None, 0.05
                    if event.HasField("final_job"):
                        self.final_job = event.final_job
                        return
                    next_cycle = event.point.cycle + 1
                    yield event.point
                raise RoboemuError("INTERNAL",
                                   f"watch of {job_id} ended without the "
                                   "final job")
            except grpc.RpcError as error:
                if error.code() != grpc.StatusCode.UNAVAILABLE:
                    raise RoboemuError.from_rpc_error(error) from error
                now = time.monotonic()
                if give_up is None:
                    give_up = now + retry_seconds
                if now >= give_up:
                    raise RoboemuError.from_rpc_error(error) from error
                time.sleep(delay)
                delay = min(2 * delay, 1.0)
            finally:
                stream.cancel()


def _model_id(model):
    if isinstance(model, emulators_pb2.Model):
        return model.id
    if isinstance(model, str):
        return model
    raise TypeError(f"model: expected a model id or a Model, got "
                    f"{type(model).__name__}")


def _model_or_analytical(model):
    return model if model == "analytical" else _model_id(model)


def _read_pem(tls_ca):
    if isinstance(tls_ca, bytes):
        return tls_ca
    with open(os.fspath(tls_ca), "rb") as f:
        return f.read()


def _batches(array):
    return [array[i:i + _BATCH_ROWS] for i in range(0, len(array),
                                                    _BATCH_ROWS)]


def _rows_array(rows):
    return messages.from_rows(rows, len(rows[0].values) if rows else 0)


def _scene_obstacles(obstacles, rows, where):
    """Per scene, a K x 3 array of obstructing poses."""
    if obstacles is None:
        return [np.empty((0, 3))] * rows
    array = np.asarray(obstacles, dtype=np.float64)
    if array.ndim == 2 and array.shape[1] == 3:
        return [array] * rows
    if array.ndim == 3 and array.shape[0] == rows and array.shape[2] == 3:
        return list(array)
    raise ValueError(f"{where}: obstacles: expected K x 3 or {rows} x K x 3, "
                     f"got shape {array.shape}")
