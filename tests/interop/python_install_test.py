#!/usr/bin/env python3
"""`pip install ./client_python` works offline, and the installed package stands alone.

A copy of client_python/ and proto/ (so that the build leaves nothing in the source tree) is
installed into a new virtual environment that sees Debian's packages (python3-grpcio,
python3-protobuf, python3-numpy), with --no-build-isolation --no-deps, as docs/clients.md tells
a user to. The venv's interpreter, run from elsewhere with no PYTHONPATH, must then import gymrpc
and its generated stubs gymrpc.v1 from the venv, and play an episode of the example against the
real server. Run by CTest with GYMRPC_SERVER set to the server binary and GYMRPC_PY_EXAMPLE to
examples/random_agent.py.
"""

import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest

from taxi_interop_test import ServerProcess, path_from_env

REPO = pathlib.Path(__file__).resolve().parents[2]
STEP_TIMEOUT_SECONDS = 300


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True,
                            timeout=STEP_TIMEOUT_SECONDS, check=False, **kwargs)
    if result.returncode != 0:
        raise AssertionError(f"{' '.join(map(str, command))} exited with {result.returncode}:\n"
                             f"{result.stdout}\n{result.stderr}")
    return result.stdout


class InstallTest(unittest.TestCase):

    def test_pip_installs_the_client_with_its_stubs(self):
        server = ServerProcess(path_from_env("GYMRPC_SERVER"))
        self.addCleanup(server.stop)
        with tempfile.TemporaryDirectory() as scratch:
            scratch = pathlib.Path(scratch)
            shutil.copytree(REPO / "client_python", scratch / "src" / "client_python",
                            ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
            shutil.copytree(REPO / "proto", scratch / "src" / "proto")
            venv = scratch / "venv"
            run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)])
            python = venv / "bin" / "python"
            environment = {key: value for key, value in os.environ.items()
                           if key not in ("PYTHONPATH", "PIP_INDEX_URL")}
            environment["PIP_NO_INDEX"] = "1"  # offline: nothing may be downloaded
            run([python, "-m", "pip", "install", "--no-build-isolation", "--no-deps",
                 str(scratch / "src" / "client_python")], env=environment)

            report = run([python, "-c", (
                "import gymrpc, gymrpc.v1.env_service_pb2 as stubs\n"
                "print(gymrpc.__file__)\n"
                "print(stubs.__file__)\n"
                "print(sorted(stubs.DESCRIPTOR.services_by_name['EnvService'].methods_by_name))\n"
            )], env=environment, cwd=scratch)
            package, stubs, methods = report.splitlines()
            site = str(venv / "lib")
            self.assertTrue(package.startswith(site), package)
            self.assertTrue(stubs.startswith(site), stubs)
            self.assertIn("'Lease'", methods)
            self.assertIn("'Session'", methods)

            episode = run([python, path_from_env("GYMRPC_PY_EXAMPLE"),
                           f"--target={server.target}", "--seed=42"], env=environment,
                          cwd=scratch)
            self.assertIn("+---------+", episode)


if __name__ == "__main__":
    unittest.main()
