"""A roboemu-server child process on a loopback port, for the tests."""

import os
import subprocess
import time

_START_SECONDS = 30


class ServerProcess:
    """Runs `binary` with its store in `directory`; extra_args are flags.

    start() binds a free port the first time (--listen=127.0.0.1:0, the
    bound port read from --port_file) and may be given the same port again
    after kill(), with the same store.
    """

    def __init__(self, binary, directory, *extra_args):
        self._binary = binary
        self._directory = directory
        self._extra_args = list(extra_args)
        self._process = None
        self.port = 0
        self.start()

    @property
    def address(self):
        return f"127.0.0.1:{self.port}"

    def start(self, port=0):
        port_file = os.path.join(self._directory, "port")
        if os.path.exists(port_file):
            os.remove(port_file)
        log_path = os.path.join(self._directory, "server.log")
        with open(log_path, "ab") as log:
            self._process = subprocess.Popen(
                [self._binary, f"--listen=127.0.0.1:{port}",
                 f"--port_file={port_file}",
                 "--db=" + os.path.join(self._directory, "store.db"),
                 "--threads=1", *self._extra_args],
                stdout=log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + _START_SECONDS
        while not os.path.exists(port_file):
            if self._process.poll() is not None or time.monotonic() > deadline:
                self.kill()
                with open(log_path, errors="replace") as log:
                    raise RuntimeError(
                        f"roboemu-server did not start: {log.read()}")
            time.sleep(0.02)
        with open(port_file) as f:
            self.port = int(f.read())

    def kill(self):
        """SIGKILL: the store is left as a crash leaves it."""
        if self._process is not None and self._process.poll() is None:
            self._process.kill()
        self._wait()

    def stop(self):
        if self._process is not None and self._process.poll() is None:
            self._process.terminate()
        self._wait()

    def _wait(self):
        if self._process is not None:
            self._process.wait(timeout=_START_SECONDS)
