#!/usr/bin/python3
"""The Python client against the real roboemu-server.

Usage: client_test.py --server BIN [--stubs DIR] [unittest arguments]

DIR holds the generated roboemu/v1 stubs (the roboemu_python_stubs target's
STUBS_DIR); without it they are generated into a scratch directory with
generate.sh. Scratch files go under $TEST_TMPDIR when it is set.
"""

import argparse
import atexit
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE_DIR = os.path.dirname(HERE)


def _parse_args():
    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument("--server", required=True)
    parser.add_argument("--stubs")
    args, rest = parser.parse_known_args()
    sys.argv[1:] = rest
    return args


def _scratch_dir():
    path = tempfile.mkdtemp(prefix="python_client_",
                            dir=os.environ.get("TEST_TMPDIR"))
    atexit.register(shutil.rmtree, path, ignore_errors=True)
    return path


ARGS = _parse_args()
if ARGS.stubs is None:
    ARGS.stubs = _scratch_dir()
    subprocess.run(["sh", os.path.join(PACKAGE_DIR, "generate.sh"),
                    ARGS.stubs], check=True)
sys.path[0:0] = [PACKAGE_DIR, ARGS.stubs]

import roboemu  # noqa: E402
from roboemu import trainer_pb2  # noqa: E402
from server_process import ServerProcess  # noqa: E402

TIMEOUT = 30
# The small job every query test uses.
SMALL_JOB = dict(hidden_units=4, training_patterns=40, test_patterns=40,
                 max_cycles=20)
# A job that runs until stopped (cycles take about a millisecond), bounded
# by max_seconds.
LONG_JOB = dict(hidden_units=32, training_patterns=2000, test_patterns=40,
                max_cycles=100000, max_seconds=120)
# docs/model.md §2 defaults.
WT, R, REAR, SEP = 0.5, 3.0, 2.0, 2.5 / 12


def right_sensor_readings(pose):
    """The straight-wall readings of the right sensors (docs/model.md §4)."""
    _, y, theta = pose
    n = np.arange(12)
    d = ((y - WT) / math.cos(theta) - (REAR - (n + 0.5) * SEP) *
         math.tan(theta) - 0.5)
    return np.clip(d, -R, R)


class ServerTestCase(unittest.TestCase):
    """Starts a server (with extra_flags) for the class's tests."""

    extra_flags = ()

    @classmethod
    def setUpClass(cls):
        cls.dir = _scratch_dir()
        cls.server = ServerProcess(ARGS.server, cls.dir, *cls.extra_flags)
        cls.addClassCleanup(cls.server.stop)

    def assertFails(self, code, call, *args, **kwargs):
        with self.assertRaises(roboemu.RoboemuError) as caught:
            call(*args, **kwargs)
        self.assertEqual(caught.exception.code, code)
        self.assertTrue(caught.exception.message)
        return caught.exception


class ClientTest(ServerTestCase):
    """One small en1v4 job trained at set-up; queries of its model."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.client = roboemu.Client(cls.server.address, timeout=TIMEOUT)
        cls.addClassCleanup(cls.client.close)
        cls.job_id = cls.client.start_job("en1v4", **SMALL_JOB)
        cls.watch = cls.client.watch(cls.job_id)
        cls.points = list(cls.watch)
        cls.job = cls.client.wait(cls.job_id)
        cls.model = cls.client.get_model(cls.job.model_id)

    def inputs(self, rows, seed=1):
        """Poses inside en1's region (headings away from the +/-pi wrap)."""
        rng = np.random.default_rng(seed)
        return np.column_stack([rng.uniform(0, 6, rows),
                                rng.uniform(0, 4.5, rows),
                                rng.uniform(-2.5, 2.5, rows)])

    def test_watch_sends_every_point_in_order(self):
        self.assertEqual([p.cycle for p in self.points], list(range(1, 21)))
        for point in self.points:
            self.assertIsInstance(point, roboemu.CurvePoint)
            self.assertTrue(math.isfinite(point.train_rms_pct))
            self.assertGreater(point.train_rms_pct, 0)
        elapsed = [p.elapsed_seconds for p in self.points]
        self.assertEqual(elapsed, sorted(elapsed))

    def test_watch_from_a_cycle_sends_the_rest(self):
        rest = list(self.client.watch(self.job_id, from_cycle=15))
        self.assertEqual(rest, self.points[14:])

    def test_wait_returns_the_final_job(self):
        self.assertIsInstance(self.job, roboemu.Job)
        self.assertEqual(self.job.id, self.job_id)
        self.assertEqual(self.job.state, trainer_pb2.JOB_STATE_SUCCEEDED)
        self.assertEqual(self.job.stop_reason,
                         trainer_pb2.STOP_REASON_MAX_CYCLES)
        self.assertEqual(self.job.cycles, 20)
        self.assertTrue(self.job.model_id)
        self.assertEqual(self.watch.final_job, self.job)
        options = self.job.request.options
        self.assertEqual((options.hidden_units, options.training_patterns,
                          options.test_patterns, options.max_cycles),
                         (4, 40, 40, 20))

    def test_get_and_list(self):
        self.assertEqual(self.client.get_job(self.job_id), self.job)
        self.assertIn(self.job_id, [j.id for j in self.client.list_jobs()])
        self.assertIn(self.job_id,
                      [j.id for j in self.client.list_jobs("succeeded")])
        self.assertNotIn(self.job_id,
                         [j.id for j in self.client.list_jobs("failed")])
        self.assertIn(self.model.id,
                      [m.id for m in self.client.list_models()])
        self.assertIsInstance(self.model, roboemu.Model)
        self.assertEqual(self.model.job_id, self.job_id)
        self.assertEqual(list(self.model.input_names), ["x", "y", "theta"])
        self.assertEqual((self.model.num_inputs, self.model.hidden_units,
                          self.model.num_outputs), (3, 4, 34))

    def test_query_shapes(self):
        x = self.inputs(5)
        outputs = self.client.query(self.model, x)
        self.assertIsInstance(outputs, np.ndarray)
        self.assertEqual(outputs.shape, (5, 34))
        self.assertTrue(np.all(np.isfinite(outputs)))
        same, jacobians = self.client.query(self.model.id, x, jacobian=True)
        np.testing.assert_array_equal(same, outputs)
        self.assertEqual(jacobians.shape, (5, 34, 3))
        # One row at a time gives the same rows, to the bit: a row's answer
        # does not depend on the batch it came in.
        for row, expected in zip(x, outputs):
            np.testing.assert_array_equal(
                self.client.query(self.model, row[np.newaxis]), [expected])
        empty, no_jacobians = self.client.query(self.model, np.empty((0, 3)),
                                                jacobian=True)
        self.assertEqual((empty.shape, no_jacobians.shape),
                         ((0, 34), (0, 34, 3)))

    def test_jacobian_matches_central_differences(self):
        x = self.inputs(6)
        _, jacobians = self.client.query(self.model, x, jacobian=True)
        h = 1e-5
        steps = np.eye(3) * h
        plus = self.client.query(self.model,
                                 np.concatenate([x + s for s in steps]))
        minus = self.client.query(self.model,
                                  np.concatenate([x - s for s in steps]))
        # differences[i] is d outputs / d input i, rows x outputs.
        differences = ((plus - minus) / (2 * h)).reshape(3, 6, 34)
        np.testing.assert_allclose(jacobians,
                                   differences.transpose(1, 2, 0),
                                   rtol=1e-5,
                                   atol=1e-5 * np.abs(jacobians).max())

    def test_query_checks_the_inputs(self):
        with self.assertRaisesRegex(ValueError, "inputs"):
            self.client.query(self.model, [1.0, 2.0, 0.3])
        error = self.assertFails("INVALID_ARGUMENT", self.client.query,
                                 self.model, np.zeros((2, 2)))
        self.assertIn("packed: must hold row_count x 3 = 6 values, got 4",
                      error.message)
        with self.assertRaisesRegex(TypeError, "model"):
            self.client.query(42, np.zeros((1, 3)))

    def test_answers_past_one_message_are_batched(self):
        # 5000 rows with Jacobians: 5000 x 34 x (1 + 3) doubles, 5.4 MB, more
        # than one unary answer may carry.
        x = self.inputs(5000, seed=3)
        outputs, jacobians = self.client.query(self.model, x, jacobian=True)
        self.assertEqual(jacobians.shape, (5000, 34, 3))
        np.testing.assert_array_equal(outputs, self.client.query(self.model,
                                                                 x))
        # 3739 rows fit one answer with Jacobians: the first batch's last
        # row and the second's first.
        for i in (0, 3738, 3739, 4999):
            one, one_jacobian = self.client.query(self.model, x[i:i + 1],
                                                  jacobian=True)
            np.testing.assert_array_equal(one[0], outputs[i])
            np.testing.assert_array_equal(one_jacobian[0], jacobians[i])

    def test_export_import_round_trip(self):
        text = self.client.export_model(self.model)
        self.assertTrue(text.startswith("roboemu-emulator 4\n"))
        copy_id = self.client.import_model(text, display_name="copy")
        self.assertNotEqual(copy_id, self.model.id)
        copy = self.client.get_model(copy_id)
        self.assertEqual(copy.job_id, "")
        self.assertEqual(copy.display_name, "copy")
        x = self.inputs(4, seed=2)
        np.testing.assert_array_equal(self.client.query(copy, x),
                                      self.client.query(self.model, x))
        # The network part is the same text; the metadata block now carries
        # the copy's own display name.
        def network_part(t):
            return t[:t.index("\nmetadata ")]
        again = self.client.export_model(copy_id)
        self.assertEqual(network_part(again), network_part(text))
        self.assertIn('"displayName":"copy"', again)
        self.client.delete_model(copy_id)
        self.assertFails("NOT_FOUND", self.client.get_model, copy_id)
        self.assertFails("DATA_LOSS", self.client.import_model,
                         text.replace("kind sensors", "kind sensor5"))

    def test_unknown_ids_are_not_found(self):
        for call in (self.client.get_job, self.client.stop_job,
                     self.client.wait, lambda i: list(self.client.watch(i)),
                     self.client.get_model, self.client.export_model,
                     lambda i: self.client.query(i, np.zeros((1, 3)))):
            self.assertFails("NOT_FOUND", call, "no-such-id")

    def test_training_options_by_name(self):
        with self.assertRaisesRegex(TypeError, "'hidden_unitz'"):
            self.client.start_job("en1v4", hidden_unitz=4)
        with self.assertRaisesRegex(TypeError, "hidden_units"):
            self.client.start_job("en1v4", hidden_units="four")
        with self.assertRaisesRegex(ValueError, "algorithm: 'adamm'"):
            self.client.start_job("en1v4", algorithm="adamm")
        with self.assertRaisesRegex(TypeError, "encoding: no field 'f0rm'"):
            self.client.start_job("en1v4", encoding={"f0rm": "per_sensor"})
        error = self.assertFails("INVALID_ARGUMENT", self.client.start_job,
                                 "en1v4", hidden_units=0)
        self.assertIn("hidden_units", error.message)
        job_id = self.client.start_job(
            emulator="en1", display_name="rprop", algorithm="rprop",
            encoding={"heading_cos_sin": True}, **SMALL_JOB)
        job = self.client.wait(job_id, timeout=TIMEOUT)
        self.assertEqual(job.state, trainer_pb2.JOB_STATE_SUCCEEDED)
        self.assertEqual(job.display_name, "rprop")
        self.assertEqual(job.request.standard_emulator, "en1")
        self.assertEqual(job.request.options.algorithm,
                         roboemu.types_pb2.ALGORITHM_RPROP)
        self.assertTrue(job.request.options.encoding.heading_cos_sin)
        custom = self.client.start_job(
            "en1v4", emulator={"base": "en1", "y": {"lo": 1.0, "hi": 2.0}},
            **SMALL_JOB)
        model = self.client.get_model(self.client.wait(custom).model_id)
        self.assertEqual((model.spec.y.lo, model.spec.y.hi), (1.0, 2.0))

    def test_stop_and_delete(self):
        job_id = self.client.start_job("en1v4", **LONG_JOB)
        watch = self.client.watch(job_id)
        first = next(watch)
        watch.close()
        self.assertEqual(first.cycle, 1)
        self.client.stop_job(job_id)
        job = self.client.wait(job_id, timeout=TIMEOUT)
        self.assertEqual(job.state, trainer_pb2.JOB_STATE_STOPPED)
        self.assertEqual(job.stop_reason,
                         trainer_pb2.STOP_REASON_STOP_REQUESTED)
        self.assertLess(job.cycles, LONG_JOB["max_cycles"])
        self.assertFails("FAILED_PRECONDITION", self.client.resume_job,
                         job_id)
        self.client.delete_job(job_id)
        self.assertFails("NOT_FOUND", self.client.get_job, job_id)
        # The model stays.
        self.client.get_model(job.model_id)

    def test_server_status(self):
        status = self.client.server_status()
        self.assertRegex(status.version, r"^\d+\.\d+\.\d+$")
        self.assertEqual(status.pool_threads, 1)
        self.assertGreaterEqual(status.stored_jobs, 1)

    def test_simulate_sensors_next_to_the_straight_wall(self):
        poses = np.array([(x, y, theta) for x in (0.0, 3.0)
                          for y in (0.6, 1.0, 2.0, 4.5)
                          for theta in (-1.3, -0.5, 0.0, 0.4, 1.2)])
        expected = np.array([right_sensor_readings(p) for p in poses])
        # Both clamps occur.
        self.assertEqual((expected.min(), expected.max()), (-R, R))
        for env in (None, "straight", {"name": "straight",
                                       "wall_thickness": WT}):
            readings = self.client.simulate_sensors(poses, env=env)
            self.assertEqual(readings.shape, (len(poses), 34))
            np.testing.assert_allclose(readings[:, :12], expected, rtol=0,
                                       atol=1e-12)
        self.assertEqual(self.client.simulate_sensors(np.empty((0, 3))).shape,
                         (0, 34))

    def test_simulate_sensors_with_obstacles(self):
        # Main vehicle at y = 5, far from the wall: its right sensors read R
        # unless the obstacle's top side (y = 4, x in [-1.5, 0.5]) is below
        # them; the sensors sit at x = -2 + (n + 1/2) * SEP, so n >= 2 are
        # 0.5 above it.
        blocked = np.array([R, R] + [0.5] * 10)
        obstacle = [0.5, 3.5, 0.0]
        poses = [[0.0, 5.0, 0.0], [0.0, 5.0, 0.0]]
        shared = self.client.simulate_sensors(poses, obstacles=[obstacle])
        np.testing.assert_allclose(shared[:, :12], [blocked, blocked],
                                   atol=1e-12)
        per_scene = self.client.simulate_sensors(
            poses, obstacles=[[obstacle], [[50.0, 50.0, 0.0]]])
        np.testing.assert_allclose(per_scene[:, :12], [blocked, [R] * 12],
                                   atol=1e-12)
        # "open": no wall, so nothing within R of the left sensors either.
        open_readings = self.client.simulate_sensors([[0.0, 0.6, 1.3]],
                                                     env="open")
        np.testing.assert_array_equal(open_readings, np.full((1, 34), R))
        with self.assertRaisesRegex(ValueError, "obstacles"):
            self.client.simulate_sensors(poses, obstacles=[1.0, 2.0])
        with self.assertRaisesRegex(ValueError, "poses"):
            self.client.simulate_sensors([[0.0, 5.0]])

    def test_describe_vehicle(self):
        vehicle = self.client.describe_vehicle()
        self.assertEqual(len(vehicle.sensors), 34)
        self.assertAlmostEqual(vehicle.sensors[0].position.x,
                               -REAR + 0.5 * SEP, places=12)
        narrow = self.client.describe_vehicle({"right_sensors": 3})
        self.assertEqual(len(narrow.sensors), 25)
        error = self.assertFails("INVALID_ARGUMENT",
                                 self.client.describe_vehicle,
                                 {"width": -1.0})
        self.assertIn("width", error.message)

    def test_example_script_runs(self):
        # With the PYTHONPATH line of README.md.
        env = dict(os.environ, PYTHONPATH=f"{PACKAGE_DIR}:{ARGS.stubs}")
        run = subprocess.run(
            [sys.executable, os.path.join(PACKAGE_DIR, "examples",
                                          "train_en1.py"),
             "--server", self.server.address, "--cycles", "5",
             "--plot", os.path.join(self.dir, "curve.png")],
            env=env, capture_output=True, text=True, timeout=TIMEOUT,
            check=False)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("JOB_STATE_SUCCEEDED after 5 cycles", run.stdout)
        self.assertIn("sensor 0: emulated", run.stdout)


class ControllerTest(ServerTestCase):
    """A small follow_wall controller trained through the analytical
    models (docs/model.md §10), queried and rolled out."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.client = roboemu.Client(cls.server.address, timeout=TIMEOUT)
        cls.addClassCleanup(cls.client.close)
        cls.job_id = cls.client.start_controller_job(
            "follow_wall", display_name="steer", hidden_units=8,
            scenes_per_batch=8, validation_scenes=10, report_every=10,
            stages=[{"adam_steps": 20, "rollout_steps": 30}])
        cls.job = cls.client.wait(cls.job_id, timeout=120)
        cls.model = cls.client.get_model(cls.job.model_id)

    def test_job_trains_a_controller_model(self):
        self.assertEqual(self.job.state, trainer_pb2.JOB_STATE_SUCCEEDED)
        self.assertEqual(self.job.request.controller.sensors, "analytical")
        self.assertEqual(self.job.cycles, 20)
        points = list(self.client.watch(self.job_id))
        self.assertEqual([p.cycle for p in points], [10, 20])
        for p in points:
            self.assertGreater(p.cost, 0)
            # Rates over 10 validation scenes.
            self.assertAlmostEqual(p.success_rate * 10,
                                   round(p.success_rate * 10))
        self.assertEqual(self.model.kind,
                         roboemu.types_pb2.EMULATOR_KIND_CONTROLLER)
        self.assertEqual((self.model.num_inputs, self.model.num_outputs),
                         (36, 1))
        self.assertEqual(list(self.model.input_names[-2:]),
                         ["lane_cos", "lane_sin"])

    def test_query_steers_within_the_limit(self):
        rng = np.random.default_rng(4)
        rows = np.column_stack([rng.uniform(-3, 3, (50, 34)),
                                np.ones(50), np.zeros(50)])
        steer, jacobians = self.client.query(self.model, rows, jacobian=True)
        self.assertEqual((steer.shape, jacobians.shape),
                         ((50, 1), (50, 1, 36)))
        self.assertTrue(np.all(np.abs(steer) <= 0.6))  # max_steer
        h = 1e-6
        bumped = rows.copy()
        bumped[:, 5] += h
        np.testing.assert_allclose(
            (self.client.query(self.model, bumped) - steer)[:, 0] / h,
            jacobians[:, 0, 5], rtol=1e-4, atol=1e-6)

    def test_rollouts_of_either_task(self):
        for task, vehicles, steps in (("follow_wall", 1, 100),
                                      ("pass", 2, 120)):
            answer = self.client.rollout(
                self.model, None if task == "follow_wall" else task,
                scenes=4, seed=9)
            self.assertEqual(answer.task, task)
            self.assertEqual(len(answer.trajectories), 4)
            for t in answer.trajectories:
                self.assertEqual(len(t.vehicles), vehicles)
                for path in t.vehicles:
                    self.assertEqual(len(path.poses), steps + 1)
            self.assertAlmostEqual(answer.success_rate, np.mean(
                [t.success for t in answer.trajectories]))
            self.assertAlmostEqual(answer.collision_rate, np.mean(
                [t.collided for t in answer.trajectories]))
        # A seed fixes the scenes: the same answer twice, another seed not.
        first = self.client.rollout(self.model, scenes=4, seed=9)
        self.assertEqual(first, self.client.rollout(self.model, scenes=4,
                                                    seed=9))
        self.assertNotEqual(first, self.client.rollout(self.model, scenes=4,
                                                       seed=10))

    def test_bad_controller_jobs(self):
        with self.assertRaisesRegex(TypeError, "'hidden_unitz'"):
            self.client.start_controller_job("follow_wall", hidden_unitz=8)
        error = self.assertFails("INVALID_ARGUMENT",
                                 self.client.start_controller_job,
                                 "follow_wall", sensors="no-such-model")
        self.assertIn("sensors", error.message)
        self.assertFails("INVALID_ARGUMENT", self.client.rollout, self.model,
                         "drive", scenes=1)


class WatchResumeTest(ServerTestCase):
    """A watch survives the server's kill -9 and restart on the same port."""

    def test_watch_resumes_after_a_dropped_stream(self):
        client = roboemu.Client(self.server.address, timeout=TIMEOUT)
        self.addCleanup(client.close)
        job_id = client.start_job("en1v4", **LONG_JOB)
        watch = client.watch(job_id)
        cycles = []
        for point in watch:
            cycles.append(point.cycle)
            if len(cycles) == 3:
                self.server.kill()
                self.server.start(port=self.server.port)
        # Reopened from the cycle after the last one received: none twice,
        # none skipped, and the final job comes from the restarted server.
        self.assertGreaterEqual(len(cycles), 3)
        self.assertEqual(cycles, list(range(1, len(cycles) + 1)))
        self.assertEqual(watch.final_job.state,
                         trainer_pb2.JOB_STATE_INTERRUPTED)
        self.assertEqual(client.get_job(job_id).state,
                         trainer_pb2.JOB_STATE_INTERRUPTED)


class TokenTest(ServerTestCase):
    """A server with TLS and a bearer token."""

    TOKEN = "correct-horse-battery-staple"

    @classmethod
    def setUpClass(cls):
        directory = _scratch_dir()
        cls.cert = os.path.join(directory, "cert.pem")
        key = os.path.join(directory, "key.pem")
        subprocess.run(
            ["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes",
             "-days", "1", "-subj", "/CN=localhost", "-addext",
             "subjectAltName=IP:127.0.0.1,DNS:localhost", "-keyout", key,
             "-out", cls.cert], check=True, capture_output=True)
        token_file = os.path.join(directory, "token")
        with open(token_file, "w") as f:
            f.write(cls.TOKEN + "\n")
        cls.extra_flags = (f"--tls_cert={cls.cert}", f"--tls_key={key}",
                           f"--token_file={token_file}")
        super().setUpClass()

    def list_jobs(self, **kwargs):
        with roboemu.Client(self.server.address, timeout=TIMEOUT,
                            **kwargs) as client:
            return client.list_jobs()

    def test_missing_token_is_unauthenticated(self):
        self.assertFails("UNAUTHENTICATED", self.list_jobs, tls_ca=self.cert)

    def test_wrong_token_is_unauthenticated(self):
        self.assertFails("UNAUTHENTICATED", self.list_jobs, tls_ca=self.cert,
                         token=self.TOKEN[:-1])

    def test_right_token_is_accepted(self):
        self.assertEqual(self.list_jobs(tls_ca=self.cert, token=self.TOKEN),
                         [])
        with open(self.cert, "rb") as f:
            pem = f.read()
        self.assertEqual(self.list_jobs(tls_ca=pem, token=self.TOKEN), [])

    def test_plaintext_cannot_reach_a_tls_server(self):
        self.assertFails("UNAVAILABLE", self.list_jobs)

    def test_token_needs_tls(self):
        with self.assertRaisesRegex(ValueError, "tls_ca"):
            roboemu.Client(self.server.address, token=self.TOKEN)


if __name__ == "__main__":
    unittest.main()
