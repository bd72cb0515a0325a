#!/usr/bin/env python3
"""The deployment files (docker/, deploy/) checked without a Docker engine or a cluster.

There is no Docker engine on the build machines, so these tests check what can be checked
without one: that the Dockerfile's build steps are the scripts CI runs and copies what the
build makes; that the runtime image's packages (scripts/setup --runtime) hold every library
the shipped programs link; that the flags in the compose file, the Kubernetes manifest and
the systemd environment file start a real gymrpc-server (and gymrpc-train) that serves, and
serves metrics where the flags ask for them; that the compose file's Prometheus scrapes the
server's metrics port with a configuration promtool accepts, and that the Kubernetes scrape
annotations name the pod's metrics port; that systemd-analyze accepts the unit; and that
gymrpc-health-check, the image's health check, tells serving, draining and absent servers
apart. Run by CTest (tests/interop/CMakeLists.txt).
"""

import os
import pathlib
import re
import select
import shlex
import signal
import subprocess
import tempfile
import time
import unittest
import urllib.request

import yaml

from taxi_interop_test import START_TIMEOUT_SECONDS, ServerProcess, path_from_env

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCKERFILE = ROOT / "docker" / "Dockerfile"
COMPOSE = ROOT / "docker" / "compose.yaml"
K8S = ROOT / "docker" / "k8s" / "gymrpc-server.yaml"
COMPOSE_PROMETHEUS = ROOT / "docker" / "prometheus.yml"
UNIT = ROOT / "deploy" / "gymrpc-server.service"
UNIT_ENV = ROOT / "deploy" / "gymrpc-server.env"
# Libraries of Debian's base system, in every image the Dockerfile starts from.
BASE_PACKAGES = {"libc6", "libgcc-s1"}
RUN_TIMEOUT_SECONDS = 60
PROMTOOL = pathlib.Path("/usr/bin/promtool")  # Debian's prometheus package


def dockerfile_stages():
    """The Dockerfile's instructions, as {stage: [(INSTRUCTION, arguments)]}."""
    text = DOCKERFILE.read_text().replace("\\\n", " ")
    stages, current = {}, None
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        instruction, _, arguments = line.partition(" ")
        instruction = instruction.upper()
        if instruction == "FROM":
            current = arguments.split()[-1]
            stages[current] = []
        stages[current].append((instruction, " ".join(arguments.split())))
    return stages


def instruction_arguments(stage, instruction):
    return [arguments for name, arguments in stage if name == instruction]


def runtime_packages():
    """The packages of `scripts/setup --runtime`, read by bash itself."""
    script = ("source <(sed -n '/^runtime_packages=(/,/^)/p' scripts/setup); "
              'echo "${runtime_packages[@]}"')
    return set(subprocess.run(["bash", "-c", script], cwd=ROOT, check=True,
                              capture_output=True, text=True).stdout.split())


def linked_packages(binary):
    """The Debian packages that own the libraries `binary` names as NEEDED."""
    dynamic = subprocess.run(["readelf", "-d", binary], check=True, capture_output=True,
                             text=True).stdout
    needed = re.findall(r"\(NEEDED\).*\[(.+)\]", dynamic)
    resolved = {}
    for line in subprocess.run(["ldd", binary], check=True, capture_output=True,
                               text=True).stdout.splitlines():
        match = re.match(r"\s*(\S+) => (\S+)", line)
        if match:
            resolved[match.group(1)] = match.group(2)
    packages = {}
    for library in needed:
        real = os.path.realpath(resolved[library])
        owner = subprocess.run(["dpkg", "-S", real], capture_output=True, text=True)
        if owner.returncode != 0:  # usrmerge: dpkg may know the /lib path instead.
            owner = subprocess.run(["dpkg", "-S", real.replace("/usr/lib/", "/lib/", 1)],
                                   capture_output=True, text=True)
        packages[library] = owner.stdout.split(":")[0] if owner.returncode == 0 else None
    return packages


def without_listen_flags(flags):
    """`flags` without --host and --port, and with --metrics_address on 127.0.0.1:0: the tests
    listen on loopback, on free ports."""
    return [re.sub(r"^--metrics_address=.*", "--metrics_address=127.0.0.1:0", flag)
            for flag in flags if not re.match(r"--(host|port)=", flag)]


def metrics_port(flags):
    """The port of the --metrics_address in `flags`, or None without one."""
    for flag in flags:
        match = re.fullmatch(r"--metrics_address=(?:.*:)?(\d+)", flag)
        if match:
            return int(match.group(1))
    return None


class MetricsServerProcess(ServerProcess):
    """A ServerProcess whose server serves metrics: after its listening line it prints
    "gymrpc-server metrics on HOST:PORT", read into `metrics_target`."""

    METRICS_PREFIX = "gymrpc-server metrics on "

    def _read_target(self):
        output = b""
        deadline = time.monotonic() + START_TIMEOUT_SECONDS
        while output.count(b"\n") < 2:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise RuntimeError(f"gymrpc-server did not print its two lines; it printed "
                                   f"{output!r}")
            readable, _, _ = select.select([self._process.stdout], [], [], remaining)
            if readable:
                chunk = os.read(self._process.stdout.fileno(), 4096)
                if not chunk:
                    raise RuntimeError(f"gymrpc-server exited; it printed {output!r}")
                output += chunk
        listening, metrics = output.decode().split("\n")[:2]
        if (not listening.startswith(self.LISTENING_PREFIX)
                or not metrics.startswith(self.METRICS_PREFIX)):
            raise RuntimeError(f"unexpected lines from gymrpc-server: {output!r}")
        self.metrics_target = metrics[len(self.METRICS_PREFIX):]
        return listening[len(self.LISTENING_PREFIX):]


def scrape(target):
    """The text of http://`target`/metrics (straight, whatever proxy the environment names)."""
    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
    with opener.open(f"http://{target}/metrics", timeout=RUN_TIMEOUT_SECONDS) as answer:
        return answer.read().decode()


def health_check(target, **kwargs):
    return subprocess.run([path_from_env("GYMRPC_HEALTH_CHECK"), f"--target={target}",
                           "--timeout_seconds=5"], capture_output=True, text=True,
                          timeout=RUN_TIMEOUT_SECONDS, **kwargs)


class DockerfileTest(unittest.TestCase):
    def test_the_build_stage_runs_the_scripts_ci_runs(self):
        build = dockerfile_stages()["build"]
        self.assertTrue(instruction_arguments(build, "FROM")[0].startswith("debian:bookworm"))
        run = " && ".join(instruction_arguments(build, "RUN"))
        self.assertIn("scripts/setup", run)
        self.assertIn("scripts/build", run)
        # What scripts/build makes is what the runtime stage copies.
        self.assertRegex(run, r"--target gymrpc-server gymrpc-train gymrpc-health-check")

    def test_the_build_context_leaves_host_build_directories_out(self):
        # COPY . . would otherwise bring a host's build/CMakeCache.txt into /src/build, and
        # CMake refuses a cache made in another directory.
        ignored = (ROOT / ".dockerignore").read_text().split()
        for pattern in ("build/", "build-*/"):
            self.assertIn(pattern, ignored)

    def test_the_runtime_stage_ships_built_programs_as_a_non_root_user(self):
        runtime = dockerfile_stages()["runtime"]
        run = " && ".join(instruction_arguments(runtime, "RUN"))
        self.assertIn("setup --runtime", run)
        uid = re.search(r"useradd .*--uid (\d+)", run)
        self.assertIsNotNone(uid)
        self.assertNotEqual(uid.group(1), "0")
        self.assertEqual(instruction_arguments(runtime, "USER"), ["gymrpc"])
        copied = [arguments.split()[1:-1] for arguments in
                  instruction_arguments(runtime, "COPY") if arguments.startswith("--from=build")]
        self.assertEqual(len(copied), 1)
        build_dir = pathlib.Path(path_from_env("GYMRPC_SERVER")).parents[1]
        for source in copied[0]:
            relative = pathlib.PurePosixPath(source).relative_to("/src/build")
            self.assertTrue((build_dir / relative).is_file(), source)
        self.assertIn('"--host=0.0.0.0"', instruction_arguments(runtime, "ENTRYPOINT")[0])
        self.assertIn("gymrpc-health-check", instruction_arguments(runtime, "HEALTHCHECK")[0])
        self.assertEqual(instruction_arguments(runtime, "STOPSIGNAL"), ["SIGTERM"])

    def test_the_runtime_packages_hold_every_library_the_programs_link(self):
        allowed = runtime_packages() | BASE_PACKAGES
        for variable in ("GYMRPC_SERVER", "GYMRPC_TRAIN", "GYMRPC_HEALTH_CHECK"):
            binary = path_from_env(variable)
            for library, package in linked_packages(binary).items():
                with self.subTest(binary=os.path.basename(binary), library=library):
                    self.assertIn(package, allowed)


class ManifestsTest(unittest.TestCase):
    def setUp(self):
        self.server_path = path_from_env("GYMRPC_SERVER")

    def serves_with(self, flags):
        """Starts the real server with `flags`, checks it is healthy (and serves metrics when
        they ask for them), stops it."""
        with_metrics = metrics_port(flags) is not None
        process = MetricsServerProcess if with_metrics else ServerProcess
        server = process(self.server_path, without_listen_flags(flags))
        try:
            checked = health_check(server.target)
            self.assertEqual(checked.returncode, 0, checked.stderr)
            if with_metrics:
                # Present from the start (environments' series come with their first Make).
                scraped = scrape(server.metrics_target)
                for metric in ("gymrpc_session_streams gauge", "gymrpc_idle_reaps_total counter",
                               "process_resident_memory_bytes gauge"):
                    self.assertTrue(f"# TYPE {metric}\n" in scraped, f"{metric} not scraped")
        finally:
            self.assertEqual(server.stop(), 0)

    def test_the_compose_files_server_and_trainer_run(self):
        compose = yaml.safe_load(COMPOSE.read_text())
        server, trainer = compose["services"]["server"], compose["services"]["trainer"]
        self.assertEqual(server["build"]["dockerfile"], "docker/Dockerfile")
        self.assertTrue((COMPOSE.parent / server["build"]["context"] / "docker" /
                         "Dockerfile").is_file())
        self.assertTrue(all(port.startswith("127.0.0.1:") for port in server["ports"]))
        self.assertEqual(trainer["depends_on"]["server"]["condition"], "service_healthy")
        self.assertEqual(trainer["entrypoint"], ["gymrpc-train"])
        self.serves_with(server["command"])

        # Prometheus scrapes the server's metrics port over the compose network, with a
        # configuration that promtool accepts, and is reachable from this machine only.
        prometheus = compose["services"]["prometheus"]
        self.assertTrue(prometheus["image"].startswith("prom/prometheus:"))
        self.assertTrue(all(port.startswith("127.0.0.1:") for port in prometheus["ports"]))
        config_mount = f"./{COMPOSE_PROMETHEUS.name}:/etc/prometheus/prometheus.yml:ro"
        self.assertIn(config_mount, prometheus["volumes"])
        config = yaml.safe_load(COMPOSE_PROMETHEUS.read_text())
        targets = [target for job in config["scrape_configs"]
                   for static in job["static_configs"] for target in static["targets"]]
        self.assertEqual(targets, [f"server:{metrics_port(server['command'])}"])
        self.assertNotIn(str(metrics_port(server["command"])), " ".join(server["ports"]))
        if PROMTOOL.is_file():
            checked = subprocess.run([str(PROMTOOL), "check", "config", str(COMPOSE_PROMETHEUS)],
                                     capture_output=True, text=True,
                                     timeout=RUN_TIMEOUT_SECONDS)
            self.assertEqual(checked.returncode, 0, checked.stdout + checked.stderr)

        # The trainer's command line, against a real server, with a small budget.
        server_process = ServerProcess(self.server_path, without_listen_flags(server["command"]))
        try:
            with tempfile.TemporaryDirectory() as runs:
                command = []
                for flag in trainer["command"]:
                    if flag.startswith("--server="):
                        self.assertEqual(flag, "--server=server:50051")
                        flag = f"--server={server_process.target}"
                    elif flag.startswith("--steps="):
                        flag = "--steps=300"
                    elif flag.startswith("--out=/runs/"):
                        flag = f"--out={runs}/{flag[len('--out=/runs/'):]}"
                    command.append(flag)
                trained = subprocess.run([path_from_env("GYMRPC_TRAIN"), *command],
                                         capture_output=True, text=True,
                                         timeout=RUN_TIMEOUT_SECONDS)
                self.assertEqual(trained.returncode, 0, trained.stderr)
                self.assertTrue(any(pathlib.Path(runs).rglob("episodes.csv")))
        finally:
            self.assertEqual(server_process.stop(), 0)

    def test_the_kubernetes_fleet_is_consistent_and_its_flags_serve(self):
        documents = {doc["kind"]: doc for doc in yaml.safe_load_all(K8S.read_text())}
        service, stateful_set = documents["Service"], documents["StatefulSet"]
        self.assertEqual(service["spec"]["clusterIP"], "None")  # Headless.
        self.assertEqual(stateful_set["spec"]["serviceName"], service["metadata"]["name"])
        template = stateful_set["spec"]["template"]
        self.assertEqual(service["spec"]["selector"], template["metadata"]["labels"])
        self.assertEqual(stateful_set["spec"]["selector"]["matchLabels"],
                         template["metadata"]["labels"])
        container = template["spec"]["containers"][0]
        port = container["ports"][0]["containerPort"]
        self.assertEqual(port, 50051)  # The image's entrypoint listens there.
        # The scrape annotations, the container's metrics port, the Service's and the flag agree.
        ports = {entry["name"]: entry["containerPort"] for entry in container["ports"]}
        annotations = template["metadata"]["annotations"]
        self.assertEqual(annotations["prometheus.io/scrape"], "true")
        self.assertEqual(annotations["prometheus.io/path"], "/metrics")
        self.assertEqual(annotations["prometheus.io/port"], str(ports["metrics"]))
        self.assertEqual(metrics_port(container["args"]), ports["metrics"])
        service_ports = {entry["name"]: entry for entry in service["spec"]["ports"]}
        self.assertEqual(service_ports["metrics"]["targetPort"], "metrics")
        self.assertEqual(container["readinessProbe"]["grpc"]["port"], port)
        self.assertEqual(container["livenessProbe"]["grpc"]["port"], port)
        self.assertTrue(template["spec"]["securityContext"]["runAsNonRoot"])
        dockerfile_uid = re.search(r"--uid (\d+)", DOCKERFILE.read_text()).group(1)
        self.assertEqual(template["spec"]["securityContext"]["runAsUser"], int(dockerfile_uid))
        mount = container["volumeMounts"][0]["mountPath"]
        args = container["args"]
        self.assertIn(f"--auth_token_file={mount}/tokens", args)
        with tempfile.TemporaryDirectory() as secret:
            tokens = pathlib.Path(secret) / "tokens"
            tokens.write_text("0123456789abcdef0123456789abcdef\n")
            self.serves_with([arg.replace(f"{mount}/", f"{secret}/") for arg in args])

    def test_systemd_accepts_the_unit_and_its_environment_file_serves(self):
        unit = UNIT.read_text()
        for setting in ("DynamicUser=yes", "Restart=on-failure", "KillSignal=SIGTERM",
                        "EnvironmentFile=/etc/default/gymrpc-server",
                        "ExecStart=/usr/local/bin/gymrpc-server $GYMRPC_SERVER_FLAGS"):
            self.assertIn(setting, unit.splitlines())
        with tempfile.TemporaryDirectory() as units:
            # systemd-analyze checks that ExecStart's program exists: point it at the build's.
            checked_unit = pathlib.Path(units) / UNIT.name
            checked_unit.write_text(unit.replace("/usr/local/bin/gymrpc-server",
                                                 self.server_path))
            verified = subprocess.run(["systemd-analyze", "verify", str(checked_unit)],
                                      capture_output=True, text=True,
                                      timeout=RUN_TIMEOUT_SECONDS)
            self.assertEqual(verified.returncode, 0, verified.stderr)
            self.assertEqual(verified.stderr.strip(), "")
        flags = dict(line.split("=", 1) for line in UNIT_ENV.read_text().splitlines()
                     if line and not line.startswith("#"))["GYMRPC_SERVER_FLAGS"]
        self.assertIn("--host=127.0.0.1", shlex.split(flags))  # Loopback unless told.
        self.serves_with(shlex.split(flags))


class HealthCheckTest(unittest.TestCase):
    def test_serving_draining_and_absent_servers_have_their_exit_codes(self):
        server = ServerProcess(path_from_env("GYMRPC_SERVER"), ["--drain_seconds=5"])
        target = server.target
        try:
            serving = health_check(target)
            self.assertEqual(serving.returncode, 0, serving.stderr)
            self.assertIn("SERVING", serving.stdout)
            server._process.send_signal(signal.SIGTERM)
            # The drain lasts 5 s from the signal; the first NOT_SERVING comes within it.
            draining = None
            for _ in range(40):
                draining = health_check(target)
                if draining.returncode != 0:
                    break
                time.sleep(0.05)
            self.assertEqual(draining.returncode, 1, draining.stdout + draining.stderr)
            self.assertIn("NOT_SERVING", draining.stdout)
        finally:
            self.assertEqual(server.stop(), 0)
        absent = health_check(target)
        self.assertEqual(absent.returncode, 2)


if __name__ == "__main__":
    unittest.main()
