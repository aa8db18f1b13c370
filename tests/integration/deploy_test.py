#!/usr/bin/python3
"""Checks deploy/ against the binaries it runs (no Docker engine needed).

Parses deploy/Dockerfile (instructions, stages), deploy/compose.yaml,
deploy/compose.scale.yaml, deploy/systemd/roboemu-server.service and every
manifest in deploy/k8s and deploy/k8s-scale, and
checks that every flag they pass exists in `roboemu-server --help` /
`roboemu health --help`, that the ports agree (50051), that the store volume
is the directory of --db, that a non-loopback --listen comes with TLS and a
token or an explicit --insecure (the server refuses it otherwise), that the
processes run as non-root, and that the runtime packages installed by
`scripts/setup.sh --runtime` provide every shared library the binaries need.

Usage: deploy_test.py --deploy-dir DIR --server BIN --cli BIN
"""

import argparse
import glob
import json
import os
import posixpath
import re
import shlex
import subprocess
import sys
import tempfile
import time
import unittest

import yaml

PORT = 50051
STORE_DIR = "/var/lib/roboemu"
ARGS = None


def help_flags(command):
    """The long flags (--name) that a CLI11 --help lists."""
    out = subprocess.run(command + ["--help"], capture_output=True, text=True,
                         check=True).stdout
    flags = set()
    for line in out.splitlines():
        # "  --listen TEXT [..]  help" or "  -h,--help  help"
        match = re.match(r"^\s+((?:-\w,)?--[\w-]+(?:,--[\w-]+)*)", line)
        if match:
            flags.update(f for f in match.group(1).split(",")
                         if f.startswith("--"))
    return flags


def split_flags(args):
    """{flag: value or None} of ["--a=1", "--b", "2", "--c"] style args."""
    flags = {}
    i = 0
    while i < len(args):
        arg = args[i]
        if not arg.startswith("--"):
            raise AssertionError(f"unexpected positional argument {arg!r} in "
                                 f"{args}")
        if "=" in arg:
            name, value = arg.split("=", 1)
        elif i + 1 < len(args) and not args[i + 1].startswith("--"):
            name, value = arg, args[i + 1]
            i += 1
        else:
            name, value = arg, None
        flags[name] = value
        i += 1
    return flags


def parse_dockerfile(path):
    """[(stage_name, [(INSTRUCTION, text)])] with continuations joined."""
    lines, current = [], ""
    with open(path) as f:
        for raw in f:
            line = raw.rstrip("\n")
            if not current and (not line.strip() or
                                line.lstrip().startswith("#")):
                continue
            if current and line.lstrip().startswith("#"):
                continue  # comment inside a continued instruction
            if line.endswith("\\"):
                current += line[:-1] + " "
                continue
            lines.append(current + line)
            current = ""
    assert not current, "Dockerfile ends inside a continued line"
    stages = []
    for line in lines:
        word, _, rest = line.strip().partition(" ")
        word = word.upper()
        if word == "FROM":
            parts = rest.split()
            name = parts[2] if len(parts) >= 3 and parts[1].upper() == "AS" \
                else str(len(stages))
            stages.append((name, [("FROM", parts[0])]))
        else:
            assert stages, f"{word} before FROM"
            stages[-1][1].append((word, rest.strip()))
    return stages


def exec_form(text):
    """The JSON array of an exec-form instruction."""
    value = json.loads(text)
    assert isinstance(value, list) and all(isinstance(v, str) for v in value), \
        f"not an exec-form array: {text}"
    return value


class Binaries:
    """The flags each binary accepts, read once."""
    _server = None
    _health = None

    @classmethod
    def server(cls):
        if cls._server is None:
            cls._server = help_flags([ARGS.server])
        return cls._server

    @classmethod
    def health(cls):
        if cls._health is None:
            cls._health = help_flags([ARGS.cli, "health"])
        return cls._health


class DeployChecks(unittest.TestCase):
    """Checks shared by every deployment form (a base, run once itself)."""

    def check_server_args(self, args, where, require_tls_or_insecure=True,
                          shared_store=False):
        flags = split_flags(args)
        unknown = set(flags) - Binaries.server()
        self.assertFalse(unknown, f"{where}: roboemu-server has no {unknown}")
        listen = flags.get("--listen")
        self.assertIsNotNone(listen, f"{where}: no --listen")
        host, _, port = listen.rpartition(":")
        self.assertEqual(port, str(PORT), f"{where}: --listen {listen}")
        self.assertEqual(host, "0.0.0.0", f"{where}: --listen {listen}")
        if require_tls_or_insecure:
            tls = all(f in flags for f in
                      ("--tls-cert", "--tls-key", "--token-file"))
            self.assertTrue(tls or "--insecure" in flags,
                            f"{where}: 0.0.0.0 needs --tls-cert, --tls-key "
                            f"and --token-file, or --insecure")
            self.assertFalse(tls and "--insecure" in flags,
                             f"{where}: both TLS and --insecure")
        for name in ("--insecure",):
            if name in flags:
                self.assertIsNone(flags[name], f"{where}: {name} takes no "
                                  f"value")
        db = flags.get("--db")
        self.assertIsNotNone(db, f"{where}: no --db")
        if shared_store:
            # Replicas share a PostgreSQL database, never an SQLite file.
            self.assertRegex(db, r"^(postgresql://|\$\(\w+\)$)",
                             f"{where}: --db")
        else:
            self.assertEqual(posixpath.dirname(db), STORE_DIR,
                             f"{where}: --db")
        return flags

    def check_health_args(self, argv, where, server_flags):
        self.assertEqual(posixpath.basename(argv[0]), "roboemu", where)
        self.assertEqual(argv[1], "health", where)
        flags = split_flags(argv[2:])
        unknown = set(flags) - Binaries.health()
        self.assertFalse(unknown, f"{where}: roboemu health has no {unknown}")
        self.assertEqual(flags.get("--server"), f"127.0.0.1:{PORT}", where)
        # TLS on the port means the probe must speak TLS, and vice versa.
        self.assertEqual("--tls-ca" in flags, "--tls-cert" in server_flags,
                         f"{where}: probe and server disagree on TLS")
        if "--tls-ca" in flags:
            # The CA sits beside the server's certificate.
            self.assertEqual(posixpath.dirname(flags["--tls-ca"]),
                             posixpath.dirname(server_flags["--tls-cert"]),
                             where)
        # The health service is open: the probe carries no token.
        self.assertNotIn("--token-file", flags, where)
        return flags



class HealthProbeTest(unittest.TestCase):

    def test_health_probe_fails_without_server(self):
        """`roboemu health` exists and fails (exit 1) with no server."""
        result = subprocess.run(
            [ARGS.cli, "health", "--server=127.0.0.1:1", "--timeout=1"],
            capture_output=True, text=True)
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn("UNAVAILABLE", result.stderr)


class DockerfileTest(DeployChecks):

    def setUp(self):
        self.stages = parse_dockerfile(
            os.path.join(ARGS.deploy_dir, "Dockerfile"))

    def instructions(self, stage, word):
        return [text for w, text in stage[1] if w == word]

    def test_stages_are_debian_12(self):
        self.assertGreaterEqual(len(self.stages), 2)
        for name, body in self.stages:
            self.assertRegex(body[0][1], r"^debian:bookworm(-slim)?$", name)

    def test_build_stage_uses_setup_and_builds_both_binaries(self):
        build = self.stages[0]
        runs = " ".join(self.instructions(build, "RUN"))
        self.assertRegex(runs, r"scripts/setup\.sh( --build)?\b")
        self.assertIn("-DROBOEMU_NATIVE=OFF", runs)
        self.assertRegex(runs, r"--target roboemu-server roboemu\b")
        with open(os.path.join(ARGS.deploy_dir, "..", "scripts",
                               "setup.sh")) as f:
            setup = f.read()
        for option in re.findall(r"setup\.sh (--[\w-]+)", runs):
            self.assertIn(f"  {option})", setup, f"setup.sh has no {option}")

    def test_context_excludes_build_trees(self):
        """The context is the repo root, full of build-* trees and .git."""
        with open(os.path.join(ARGS.deploy_dir, "Dockerfile.dockerignore")) as f:
            patterns = {line.strip() for line in f
                        if line.strip() and not line.startswith("#")}
        for pattern in (".git", "build", "build-*", "deploy/secrets",
                        "deploy/tls"):
            self.assertIn(pattern, patterns)

    def test_runtime_stage(self):
        runtime = self.stages[-1]
        runs = " ".join(self.instructions(runtime, "RUN"))
        self.assertIn("setup.sh --runtime", runs)
        # Both binaries come from the build stage's build dir, at the paths
        # where CMake puts them (as in this test's own build dir).
        copies = self.instructions(runtime, "COPY")
        build_dir = os.path.dirname(os.path.dirname(ARGS.server))
        wanted = {os.path.relpath(ARGS.server, build_dir): "roboemu-server",
                  os.path.relpath(ARGS.cli, build_dir): "roboemu"}
        for relative, name in wanted.items():
            self.assertTrue(any(
                c.startswith(f"--from={self.stages[0][0]} ") and
                f"/build/{relative} " in c and c.endswith(f"/bin/{name}")
                for c in copies), f"no COPY of {relative}: {copies}")
        user = self.instructions(runtime, "USER")
        self.assertEqual(len(user), 1)
        self.assertNotIn(user[0].split(":")[0], ("root", "0"))
        self.assertIn(user[0].split(":")[0], runs)  # created by useradd
        volumes = [v for text in self.instructions(runtime, "VOLUME")
                   for v in exec_form(text)]
        self.assertEqual(volumes, [STORE_DIR])
        self.assertIn(STORE_DIR, runs)  # created, owned by the user
        self.assertEqual(self.instructions(runtime, "EXPOSE"), [str(PORT)])

    def test_command_and_healthcheck_match_binaries(self):
        runtime = self.stages[-1]
        entrypoint = exec_form(self.instructions(runtime, "ENTRYPOINT")[-1])
        self.assertEqual(entrypoint, ["/usr/local/bin/roboemu-server"])
        cmd = exec_form(self.instructions(runtime, "CMD")[-1])
        flags = self.check_server_args(cmd, "Dockerfile CMD")
        health = self.instructions(runtime, "HEALTHCHECK")
        self.assertEqual(len(health), 1)
        options, _, probe = health[0].partition(" CMD ")
        for option in re.findall(r"--[\w-]+", options):
            self.assertIn(option, ("--interval", "--timeout", "--start-period",
                                   "--retries", "--start-interval"))
        self.check_health_args(exec_form(probe), "HEALTHCHECK", flags)
        # Docker stops with 10 s by default: the grace period must fit.
        self.assertLess(float(flags.get("--shutdown-seconds", "10")), 10)


    def test_command_serves_and_healthcheck_passes(self):
        """Runs the CMD and the HEALTHCHECK for real, paths moved to a temp
        dir and the port to a free one (0.0.0.0:0, read from --port-file)."""
        runtime = self.stages[-1]
        cmd = exec_form(self.instructions(runtime, "CMD")[-1])
        health = self.instructions(runtime, "HEALTHCHECK")[0]
        probe = exec_form(health.partition(" CMD ")[2])
        with tempfile.TemporaryDirectory() as tmp:
            moves = {STORE_DIR: f"{tmp}/store", "/etc/roboemu/tls": f"{tmp}/tls",
                     "/run/secrets": f"{tmp}/secrets"}
            for path in moves.values():
                os.makedirs(path)
            tls = moves["/etc/roboemu/tls"]
            subprocess.run(
                ["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes",
                 "-days", "1", "-subj", "/CN=roboemu",
                 "-addext", "subjectAltName=DNS:localhost,DNS:roboemu",
                 "-keyout", f"{tls}/tls.key", "-out", f"{tls}/tls.crt"],
                check=True, capture_output=True)
            with open(f"{tls}/tls.crt") as src, open(f"{tls}/ca.crt", "w") as dst:
                dst.write(src.read())  # self-signed: its own CA
            with open(f"{moves['/run/secrets']}/roboemu_token", "w") as f:
                f.write("t0ken\n")

            def move(arg):
                for old, new in moves.items():
                    arg = arg.replace(old, new)
                return arg.replace(f":{PORT}", ":0")

            port_file = f"{tmp}/port"
            server = subprocess.Popen(
                [ARGS.server] + [move(a) for a in cmd] +
                [f"--port-file={port_file}"], stderr=subprocess.PIPE,
                text=True)
            try:
                deadline = time.time() + 30
                while not os.path.exists(port_file):
                    if server.poll() is not None:
                        self.fail(f"server exited: {server.communicate()[1]}")
                    self.assertLess(time.time(), deadline, "no port file")
                    time.sleep(0.05)
                with open(port_file) as f:
                    port = int(f.read())
                argv = [ARGS.cli] + [move(a).replace(":0", f":{port}")
                                     for a in probe[1:]]
                result = subprocess.run(argv, capture_output=True, text=True)
                self.assertEqual(result.returncode, 0, result.stderr)
                self.assertEqual(result.stdout.strip(), "SERVING")
            finally:
                server.terminate()
                _, errors = server.communicate(timeout=30)
            self.assertEqual(server.returncode, 0, errors)
            self.assertTrue(os.path.exists(f"{moves[STORE_DIR]}/roboemu.db"))


class ComposeTest(DeployChecks):

    def setUp(self):
        with open(os.path.join(ARGS.deploy_dir, "compose.yaml")) as f:
            self.compose = yaml.safe_load(f)
        self.service = self.compose["services"]["roboemu"]

    def test_build_points_at_dockerfile(self):
        build = self.service["build"]
        context = os.path.normpath(os.path.join(ARGS.deploy_dir,
                                                build["context"]))
        self.assertTrue(os.path.isfile(os.path.join(context,
                                                    build["dockerfile"])))
        self.assertTrue(os.path.isfile(os.path.join(context, "scripts",
                                                    "setup.sh")))

    def test_command_ports_volumes_secrets(self):
        flags = self.check_server_args(self.service["command"], "compose")
        self.assertEqual(self.service["ports"], [f"{PORT}:{PORT}"])
        mounts = {}
        for volume in self.service["volumes"]:
            source, target = volume.split(":")[:2]
            mounts[target] = source
        self.assertIn(mounts.get(STORE_DIR), self.compose["volumes"])
        self.assertEqual(mounts.get(posixpath.dirname(flags["--tls-cert"])),
                         "./tls")
        self.assertEqual(posixpath.dirname(flags["--tls-key"]),
                         posixpath.dirname(flags["--tls-cert"]))
        # Compose mounts secret NAME at /run/secrets/NAME.
        secret = posixpath.basename(flags["--token-file"])
        self.assertEqual(flags["--token-file"], f"/run/secrets/{secret}")
        self.assertIn(secret, self.service["secrets"])
        self.assertIn(secret, self.compose["secrets"])
        self.assertNotIn(self.service["user"].split(":")[0], ("0", "root"))
        # stop_grace_period (e.g. "30s") outlasts --shutdown-seconds.
        grace = float(self.service["stop_grace_period"].rstrip("s"))
        self.assertGreater(grace, float(flags["--shutdown-seconds"]))

    def test_healthcheck(self):
        flags = split_flags(self.service["command"])
        test = self.service["healthcheck"]["test"]
        self.assertEqual(test[0], "CMD")
        self.check_health_args(test[1:], "compose healthcheck", flags)


class SystemdTest(DeployChecks):

    def setUp(self):
        self.sections = {}
        section = None
        with open(os.path.join(ARGS.deploy_dir, "systemd",
                               "roboemu-server.service")) as f:
            for line in f:
                line = line.strip()
                if not line or line.startswith(("#", ";")):
                    continue
                if line.startswith("["):
                    section = self.sections.setdefault(line.strip("[]"), {})
                    continue
                key, _, value = line.partition("=")
                section.setdefault(key, []).append(value)
        self.service = self.sections["Service"]

    def one(self, key):
        self.assertEqual(len(self.service.get(key, [])), 1, key)
        return self.service[key][0]

    def test_exec_start(self):
        argv = shlex.split(self.one("ExecStart"))
        self.assertEqual(posixpath.basename(argv[0]), "roboemu-server")
        flags = self.check_server_args(argv[1:], "ExecStart")
        # StateDirectory=roboemu is /var/lib/roboemu.
        self.assertEqual(posixpath.join("/var/lib", self.one("StateDirectory")),
                         STORE_DIR)
        # Credentials (%d) named by LoadCredential=NAME:PATH.
        credentials = {c.split(":")[0] for c in self.service["LoadCredential"]}
        for name in ("--tls-cert", "--tls-key", "--token-file"):
            value = flags[name]
            self.assertTrue(value.startswith("%d/"), f"{name}={value}")
            self.assertIn(value[3:], credentials, name)
        self.assertGreater(float(self.one("TimeoutStopSec")),
                           float(flags["--shutdown-seconds"]))
        # The server's usage-error exit status.
        self.assertEqual(self.one("RestartPreventExitStatus"), "2")

    def test_hardening(self):
        self.assertTrue(self.one("DynamicUser") == "yes" or
                        self.service.get("User", ["root"])[0] != "root")
        self.assertEqual(self.one("ProtectSystem"), "strict")
        self.assertEqual(self.one("NoNewPrivileges"), "yes")
        self.assertEqual(self.one("CapabilityBoundingSet"), "")
        self.assertEqual(self.one("PrivateTmp"), "yes")


class KubernetesTest(DeployChecks):

    def setUp(self):
        self.objects = []
        for path in sorted(glob.glob(os.path.join(ARGS.deploy_dir, "k8s",
                                                  "*.yaml"))):
            with open(path) as f:
                for doc in yaml.safe_load_all(f):
                    if doc:
                        self.assertIn("apiVersion", doc, path)
                        self.assertIn("kind", doc, path)
                        self.objects.append(doc)

    def of_kind(self, kind):
        return [o for o in self.objects if o["kind"] == kind]

    def test_kustomization_lists_every_manifest(self):
        kustomization = self.of_kind("Kustomization")[0]
        files = {os.path.basename(p) for p in
                 glob.glob(os.path.join(ARGS.deploy_dir, "k8s", "*.yaml"))}
        self.assertEqual(set(kustomization["resources"]),
                         files - {"kustomization.yaml"})

    def test_deployment(self):
        (deployment,) = self.of_kind("Deployment")
        # One writer of the SQLite store, never two during a rollout.
        self.assertEqual(deployment["spec"]["replicas"], 1)
        self.assertEqual(deployment["spec"]["strategy"]["type"], "Recreate")
        pod = deployment["spec"]["template"]
        labels = pod["metadata"]["labels"]
        for key, value in deployment["spec"]["selector"]["matchLabels"].items():
            self.assertEqual(labels.get(key), value)
        spec = pod["spec"]
        self.assertTrue(spec["securityContext"]["runAsNonRoot"])
        self.assertNotEqual(spec["securityContext"]["runAsUser"], 0)
        (container,) = spec["containers"]
        # The image's ENTRYPOINT is roboemu-server; args are its flags.
        self.assertNotIn("command", container)
        flags = self.check_server_args(container["args"], "k8s args")
        self.assertLess(float(flags["--shutdown-seconds"]),
                        spec["terminationGracePeriodSeconds"])
        ports = {p["name"]: p["containerPort"] for p in container["ports"]}
        self.assertEqual(ports, {"grpc": PORT})
        for probe in ("readinessProbe", "livenessProbe"):
            self.assertEqual(container[probe]["grpc"]["port"], PORT, probe)
        # kubelet grpc: probes can't do TLS: the port must be plaintext.
        self.assertIn("--insecure", flags)
        self.assertNotIn("--tls-cert", flags)
        context = container["securityContext"]
        self.assertFalse(context["allowPrivilegeEscalation"])
        self.assertTrue(context["readOnlyRootFilesystem"])
        self.assertEqual(context["capabilities"]["drop"], ["ALL"])
        mounts = {m["mountPath"]: m["name"] for m in container["volumeMounts"]}
        volume_name = mounts[posixpath.dirname(flags["--db"])]
        volumes = {v["name"]: v for v in spec["volumes"]}
        claim = volumes[volume_name]["persistentVolumeClaim"]["claimName"]
        self.assertIn(claim, [p["metadata"]["name"] for p in
                              self.of_kind("PersistentVolumeClaim")])

    def test_service_and_network_policy(self):
        (deployment,) = self.of_kind("Deployment")
        labels = deployment["spec"]["template"]["metadata"]["labels"]
        (container,) = deployment["spec"]["template"]["spec"]["containers"]
        port_names = {p["name"]: p["containerPort"] for p in container["ports"]}
        (service,) = self.of_kind("Service")
        for key, value in service["spec"]["selector"].items():
            self.assertEqual(labels.get(key), value)
        self.assertEqual(service["spec"].get("type", "ClusterIP"), "ClusterIP")
        (port,) = service["spec"]["ports"]
        self.assertEqual(port["port"], PORT)
        target = port["targetPort"]
        self.assertEqual(port_names.get(target, target), PORT)
        (policy,) = self.of_kind("NetworkPolicy")
        for key, value in policy["spec"]["podSelector"]["matchLabels"].items():
            self.assertEqual(labels.get(key), value)
        allowed = [p["port"] for rule in policy["spec"]["ingress"]
                   for p in rule["ports"]]
        self.assertEqual(allowed, [PORT])


def lease_flags(test, flags, where):
    """The queue's timing flags: a lease outlasting its heartbeat."""
    lease = float(flags["--lease-seconds"])
    heartbeat = float(flags["--heartbeat-seconds"])
    test.assertGreater(lease, 2 * heartbeat, f"{where}: lease vs heartbeat")


class ComposeScaleTest(DeployChecks):
    """compose.scale.yaml: PostgreSQL and three replicas sharing it."""

    def setUp(self):
        with open(os.path.join(ARGS.deploy_dir, "compose.scale.yaml")) as f:
            self.compose = yaml.safe_load(f)
        self.replicas = {name: service for name, service in
                         self.compose["services"].items()
                         if name.startswith("roboemu")}

    def test_replicas_share_postgres(self):
        self.assertGreaterEqual(len(self.replicas), 3)
        postgres = self.compose["services"]["postgres"]
        self.assertTrue(postgres["image"].startswith("postgres:15"))
        data = {v.split(":")[1]: v.split(":")[0] for v in postgres["volumes"]}
        self.assertIn(data.get("/var/lib/postgresql/data"),
                      self.compose["volumes"])
        host_ports = set()
        for name, service in self.replicas.items():
            flags = self.check_server_args(service["command"], name,
                                           shared_store=True)
            lease_flags(self, flags, name)
            self.assertRegex(flags["--db"], r"@postgres:5432/", name)
            self.assertNotIn("--replica-id", flags,
                             f"{name}: replicas need distinct ids")
            self.assertEqual(
                service["depends_on"]["postgres"]["condition"],
                "service_healthy", name)
            (port,) = service["ports"]
            host, _, container = port.partition(":")
            self.assertEqual(container, str(PORT), name)
            host_ports.add(host)
            self.assertNotIn(service["user"].split(":")[0], ("0", "root"))
            test = service["healthcheck"]["test"]
            self.check_health_args(test[1:], f"{name} healthcheck", flags)
        self.assertEqual(len(host_ports), len(self.replicas))


class KubernetesScaleTest(DeployChecks):
    """deploy/k8s-scale: N replicas, PostgreSQL as a StatefulSet."""

    def setUp(self):
        self.directory = os.path.join(ARGS.deploy_dir, "k8s-scale")
        self.objects = []
        for path in sorted(glob.glob(os.path.join(self.directory, "*.yaml"))):
            with open(path) as f:
                self.objects.extend(d for d in yaml.safe_load_all(f) if d)

    def of_kind(self, kind):
        return [o for o in self.objects if o["kind"] == kind]

    def test_kustomization_lists_every_manifest(self):
        (kustomization,) = self.of_kind("Kustomization")
        files = {os.path.basename(p) for p in
                 glob.glob(os.path.join(self.directory, "*.yaml"))}
        self.assertEqual(set(kustomization["resources"]),
                         files - {"kustomization.yaml"})

    def test_deployment_runs_replicas_on_the_secret_url(self):
        (deployment,) = self.of_kind("Deployment")
        self.assertGreaterEqual(deployment["spec"]["replicas"], 2)
        spec = deployment["spec"]["template"]["spec"]
        self.assertTrue(spec["securityContext"]["runAsNonRoot"])
        (container,) = spec["containers"]
        self.assertNotIn("command", container)
        flags = self.check_server_args(container["args"], "k8s-scale args",
                                       shared_store=True)
        lease_flags(self, flags, "k8s-scale")
        self.assertLess(float(flags["--shutdown-seconds"]),
                        spec["terminationGracePeriodSeconds"])
        for probe in ("readinessProbe", "livenessProbe"):
            self.assertEqual(container[probe]["grpc"]["port"], PORT, probe)
        self.assertIn("--insecure", flags)
        # $(VAR) in args is the container's env: the URL from the Secret,
        # the replica id from the pod's name.
        env = {e["name"]: e.get("valueFrom", {}) for e in container["env"]}
        db_var = re.fullmatch(r"\$\((\w+)\)", flags["--db"]).group(1)
        secret_ref = env[db_var]["secretKeyRef"]
        secrets = {o["metadata"]["name"]: o for o in self.of_kind("Secret")}
        self.assertIn(secret_ref["key"],
                      secrets[secret_ref["name"]]["stringData"])
        id_var = re.fullmatch(r"\$\((\w+)\)", flags["--replica-id"]).group(1)
        self.assertEqual(env[id_var]["fieldRef"]["fieldPath"],
                         "metadata.name")

    def test_postgres_statefulset_has_a_volume_and_service(self):
        (statefulset,) = self.of_kind("StatefulSet")
        spec = statefulset["spec"]
        (container,) = spec["template"]["spec"]["containers"]
        self.assertTrue(container["image"].startswith("postgres:15"))
        claims = {c["metadata"]["name"] for c in spec["volumeClaimTemplates"]}
        mounts = {m["name"] for m in container["volumeMounts"]}
        self.assertTrue(mounts & claims)
        services = {o["metadata"]["name"]: o for o in self.of_kind("Service")}
        self.assertIn(spec["serviceName"], services)
        # The Secret's URL names that Service.
        (secret,) = self.of_kind("Secret")
        self.assertIn(f"@{spec['serviceName']}:5432/",
                      secret["stringData"]["url"])
        roboemu = services["roboemu"]["spec"]
        (port,) = roboemu["ports"]
        self.assertEqual(port["port"], PORT)


class RuntimePackagesTest(unittest.TestCase):
    """`setup.sh --runtime` installs every library the binaries load."""

    def runtime_packages(self):
        with open(os.path.join(ARGS.deploy_dir, "..", "scripts",
                               "setup.sh")) as f:
            match = re.search(r"runtime_packages=\(([^)]*)\)", f.read())
        return match.group(1).split()

    def closure(self, roots):
        """Installed packages reachable from `roots` through Depends."""
        seen, todo = set(), list(roots)
        while todo:
            name = todo.pop()
            if name in seen:
                continue
            seen.add(name)
            result = subprocess.run(
                ["dpkg-query", "-W", "-f=${Depends},${Pre-Depends}", name],
                capture_output=True, text=True)
            if result.returncode != 0:
                continue  # a virtual or absent alternative
            for dep in re.split(r"[,|]", result.stdout):
                dep = dep.strip().split(" ")[0].split(":")[0]
                if dep:
                    todo.append(dep)
        return seen

    def test_shared_libraries_are_provided(self):
        packages = self.closure(self.runtime_packages())
        for binary in (ARGS.server, ARGS.cli):
            ldd = subprocess.run(["ldd", binary], capture_output=True,
                                 text=True, check=True).stdout
            for path in re.findall(r"=> (/\S+)", ldd):
                if re.search(r"/lib(a|ub|t|l)san\.so", path):
                    continue  # a sanitizer build's runtime, never in images
                owner = subprocess.run(["dpkg", "-S", os.path.realpath(path)],
                                       capture_output=True, text=True)
                if owner.returncode != 0:
                    owner = subprocess.run(["dpkg", "-S", path],
                                           capture_output=True, text=True)
                self.assertEqual(owner.returncode, 0, f"{path}: no package")
                package = owner.stdout.split(":")[0]
                self.assertIn(package, packages,
                              f"{binary} needs {path} from {package}, which "
                              f"setup.sh --runtime does not install")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--deploy-dir", required=True)
    parser.add_argument("--server", required=True)
    parser.add_argument("--cli", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
