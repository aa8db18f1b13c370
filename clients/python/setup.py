"""Generates the roboemu.v1 stubs into the build (metadata: pyproject.toml).

The stubs come from the repository's proto/ (../../proto, or PROTO_DIR)
through generate.sh, so the build needs protoc and grpc_python_plugin.
"""

import os
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))


class BuildWithStubs(build_py):
    def run(self):
        super().run()
        subprocess.run(["sh", os.path.join(HERE, "generate.sh"),
                        self.build_lib], check=True)


setup(cmdclass={"build_py": BuildWithStubs})
