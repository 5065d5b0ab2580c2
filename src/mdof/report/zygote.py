"""The kernels' zygote: a process that has done a kernel's imports once and forks each kernel.

A kernel started from nothing (``python -m ipykernel_launcher``) spends about 1.8 s of CPU
importing ipykernel, sympy, numpy, scipy, matplotlib and mdof before its source's first cell.
The zygote (as Android's zygote, or :mod:`multiprocessing`'s forkserver) is one process of this
environment, in the sources' folder, that imports ipykernel's application and runs
:data:`mdof.report.execute.WARM_UP` (with warnings as errors and stderr watched, as a kernel does
it), then waits; each kernel is a ``fork()`` of it that becomes an ordinary ipykernel
(``IPKernelApp`` with the connection file), in a session of its own, its stdin, stdout and stderr
those the kernel manager gave, its environment the launch's. A fork costs milliseconds; each
source still gets a process of its own that no other source ran in. The zygote creates no zmq
context, thread or event loop before it forks (OpenBLAS' worker threads are stopped by
OpenBLAS' own ``pthread_atfork`` handler and start again in the child on its first product).

The kernel manager asks for a kernel through jupyter_client's extension point: a
:class:`~jupyter_client.provisioning.LocalProvisioner` (made by :func:`provide`) whose
``launch_kernel`` asks the zygote; the process object it keeps (:class:`ForkedKernel`) polls,
waits, signals and kills like :class:`subprocess.Popen`. The zygote reaps its children, and a
child is reaped only once the builder has closed its connection, so a pid the builder signals
is never another process's. The zygote dies with its builder (its stdin is the builder's pipe)
and kills the kernels left; a kernel dies with its zygote (ipykernel's parent poller). Anything
that goes wrong — the zygote does not start, its imports fail or write to stderr, an environment
or folder that is not the zygote's, a fork that fails — gives today's launch instead
(``LocalProvisioner``), with the same results.

This file is also the zygote's program (:func:`serve`, run by path, so that nothing of mdof is
imported before the imports a kernel makes, in the order it makes them): at module level it
imports the standard library only.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import sys
from typing import Any

#: How a zygote is run: this file by path (``runpy``), not ``-m mdof.report.zygote``, which would
#: import ``mdof`` before ipykernel and outside the warnings filter of the warm-up.
BOOT = "import runpy, sys; runpy.run_path(sys.argv[1], run_name='__main__')"

#: What a launch request may carry: the kernel's stdin, stdout and stderr.
STREAMS = 3
LENGTH = 8  # bytes of a request's length prefix

STARTUP_TIMEOUT = 120

#: What a kernel imports before its first cell, in its order, with the folder not on sys.path:
#: the launcher's application, and the debugger the application imports as it starts (debugpy,
#: 0.1 s of every fork otherwise).
KERNEL_IMPORTS = ("ipykernel.kernelapp", "ipykernel.debugger")


class ZygoteError(RuntimeError):
    """The zygote could not give a kernel (the launch falls back to a process of its own)."""


# --- the zygote's side (the process that forks)


def _warm_up(code: str, fd_capture: int) -> str | None:
    """Run ``code`` (the warm-up) as a kernel runs it: warnings are errors, anything written to
    stderr is a failure; ``None``, or what went wrong."""
    import io
    import traceback
    import warnings

    stderr, stdout = sys.stderr, sys.stdout
    saved = os.dup(2), os.dup(1)
    sink = os.open(os.devnull, os.O_WRONLY)
    written = io.StringIO()
    try:
        os.dup2(fd_capture, 2)  # what C code writes on stderr is seen as a kernel sees it
        os.dup2(sink, 1)
        sys.stderr, sys.stdout = written, io.StringIO()
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            exec(compile(code, "<warm-up>", "exec"), {"__name__": "__warm_up__"})
    except BaseException:  # noqa: BLE001 - any failure: the zygote is not used
        problem = traceback.format_exc(limit=-1).strip().splitlines()[-1]
    else:
        problem = None
    finally:
        sys.stderr, sys.stdout = stderr, stdout
        os.dup2(saved[0], 2)
        os.dup2(saved[1], 1)
        for fd in (*saved, sink):
            os.close(fd)
    os.lseek(fd_capture, 0, os.SEEK_SET)
    raw = os.read(fd_capture, 4096).decode(errors="replace")
    problem = problem or (written.getvalue() + raw).strip() or None
    return problem


def _recv_request(conn: socket.socket) -> tuple[dict[str, Any], list[int]]:
    data, fds, _flags, _address = socket.recv_fds(conn, 1 << 16, STREAMS)
    try:
        if len(data) < LENGTH:
            raise ZygoteError("a request shorter than its length")
        size = int.from_bytes(data[:LENGTH], "big")
        body = bytearray(data[LENGTH:])
        while len(body) < size:
            chunk = conn.recv(size - len(body))
            if not chunk:
                raise ZygoteError("a request cut short")
            body += chunk
        request = json.loads(bytes(body))
        if len(fds) != STREAMS:
            raise ZygoteError(f"{len(fds)} streams sent, not {STREAMS}")
    except BaseException:
        for fd in fds:
            os.close(fd)
        raise
    return request, fds


def _send(conn: socket.socket, message: dict[str, Any]) -> None:
    try:
        conn.sendall(json.dumps(message).encode() + b"\n")
    except OSError:  # the builder has gone: nothing to tell
        pass


def _become_kernel(request: dict[str, Any], fds: list[int], conn: socket.socket, launcher: str,
                   own: list[Any]) -> None:
    """In the forked child: become the kernel ``request`` asks for; never returns."""
    code = 1
    try:
        os.setsid()  # a session of its own, as jupyter_client's launch gives: signals reach its group
        signal.set_wakeup_fd(-1)
        signal.signal(signal.SIGCHLD, signal.SIG_DFL)
        for thing in own:  # the zygote's listener, selector, pipes and other connections
            thing.close() if hasattr(thing, "close") else os.close(thing)
        for target, fd in enumerate(fds):
            os.dup2(fd, target)
        for fd in fds:
            if fd > 2:
                os.close(fd)
        zygote = os.getppid()
        _send(conn, {"pid": os.getpid()})  # after setsid: the builder may signal the group now
        conn.close()
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        argv = request["argv"]
        sys.argv = [launcher, *argv[3:]]
        sys.orig_argv = list(argv)
        import importlib

        importlib.invalidate_caches()  # files the folder gained since the zygote looked
        # Generators seeded once at import would be shared by every fork: a fresh seed each, as a
        # fresh process has (``random`` reseeds itself at fork).
        if "numpy.random" in sys.modules:
            sys.modules["numpy.random"].seed()
        if "sympy.core.random" in sys.modules:
            sys.modules["sympy.core.random"].rng.seed()
        from ipykernel import kernelapp

        try:  # parent_handle: the kernel dies with its zygote (the default read the zygote's env)
            kernelapp.IPKernelApp.launch_instance(parent_handle=zygote)
            code = 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        import atexit

        atexit._run_exitfuncs()  # what an interpreter's exit runs (os._exit below does not)
    except BaseException:  # noqa: BLE001 - the child must never return into the zygote's loop
        import traceback

        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code)


def serve(path: str, warm_up: str) -> None:
    """The zygote's program: import, warm up, say ``ready`` on stdout (or why not, and exit),
    then fork a kernel for each request on the socket ``path`` until stdin closes."""
    import selectors
    import tempfile
    from pathlib import Path

    handshake = os.fdopen(os.dup(1), "w")
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.close(null)
    # As ipykernel_launcher: the folder is not on sys.path while ipykernel is imported.
    if sys.path and (sys.path[0] == "" or Path(sys.path[0]) == Path.cwd()):
        del sys.path[0]
    try:
        import importlib
        import importlib.util

        launcher = importlib.util.find_spec("ipykernel_launcher").origin
        for name in KERNEL_IMPORTS:
            importlib.import_module(name)
        from IPython.core.shellapp import InteractiveShellApp

        # The folder on sys.path where the kernel's application puts it (its own init_path),
        # before the warm-up imports, as in a kernel.
        InteractiveShellApp.init_path(type("App", (), {"ignore_cwd": False})())
        with tempfile.TemporaryFile() as capture:
            problem = _warm_up(warm_up, capture.fileno())
        if problem:
            raise ZygoteError(f"the warm-up failed: {problem}")
        listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        listener.bind(path)
        listener.listen(64)
    except BaseException as exc:  # noqa: BLE001 - said to the builder, which starts kernels as before
        handshake.write(f"failed: {type(exc).__name__}: {exc}".replace("\n", " ") + "\n")
        handshake.close()
        return
    wake_r, wake_w = os.pipe()
    os.set_blocking(wake_r, False)
    os.set_blocking(wake_w, False)
    signal.set_wakeup_fd(wake_w)
    signal.signal(signal.SIGCHLD, lambda *_: None)  # a handler: the wake-up fd is written
    selector = selectors.DefaultSelector()
    selector.register(listener, selectors.EVENT_READ, "accept")
    selector.register(0, selectors.EVENT_READ, "lifeline")
    selector.register(wake_r, selectors.EVENT_READ, "child")
    children: dict[int, socket.socket] = {}  # pid -> the connection it was asked for on
    exited: set[int] = set()  # told to the builder, not yet reaped (its pid stays reserved)
    handshake.write("ready\n")
    handshake.close()

    def reap(pid: int) -> None:
        conn = children.pop(pid)
        selector.unregister(conn)
        conn.close()
        if pid not in exited:  # the builder let go of a kernel still running: it is killed
            for kill in (os.killpg, os.kill):
                try:
                    kill(pid, signal.SIGKILL)
                    break
                except OSError:
                    pass
        exited.discard(pid)
        try:
            os.waitpid(pid, 0)
        except ChildProcessError:
            pass

    def fork(conn: socket.socket) -> None:
        conn.settimeout(10)
        try:
            request, fds = _recv_request(conn)
        except (OSError, ValueError, ZygoteError) as exc:
            _send(conn, {"error": f"{type(exc).__name__}: {exc}"})
            conn.close()
            return
        try:
            argv = request["argv"]
            if argv[1:3] != ["-m", "ipykernel_launcher"] or os.path.realpath(argv[0]) != os.path.realpath(sys.executable):
                raise ZygoteError(f"not a kernel of this interpreter: {argv[:3]}")
            if os.path.realpath(request["cwd"]) != os.path.realpath(os.getcwd()):
                raise ZygoteError(f"another folder: {request['cwd']}")
            sys.stdout.flush()
            sys.stderr.flush()
            own = [listener, selector, wake_r, wake_w, *children.values()]
            pid = os.fork()
        except BaseException as exc:  # noqa: BLE001 - said to the builder, which launches as before
            for fd in fds:
                os.close(fd)
            _send(conn, {"error": f"{type(exc).__name__}: {exc}"})
            conn.close()
            return
        if pid == 0:
            _become_kernel(request, fds, conn, launcher, own)
        for fd in fds:  # the child's now
            os.close(fd)
        conn.settimeout(None)
        children[pid] = conn
        selector.register(conn, selectors.EVENT_READ, pid)

    def report_exits() -> None:
        for pid in [p for p in children if p not in exited]:
            try:  # WNOWAIT: the status is read, the child stays a zombie until the builder lets go
                info = os.waitid(os.P_PID, pid, os.WEXITED | os.WNOHANG | os.WNOWAIT)
            except ChildProcessError:
                info = None
            if info is None:
                continue
            code = info.si_status if info.si_code == os.CLD_EXITED else -info.si_status
            exited.add(pid)
            _send(children[pid], {"returncode": code})

    running = True
    while running:
        for key, _events in selector.select():
            what = key.data
            if what == "accept":
                try:
                    conn, _ = listener.accept()
                except OSError:
                    continue
                fork(conn)
            elif what == "lifeline":
                if not os.read(0, 4096):
                    running = False
            elif what == "child":
                try:
                    while os.read(wake_r, 4096):
                        pass
                except BlockingIOError:
                    pass
                report_exits()
            else:  # a kernel's connection: the builder has closed it (or is gone)
                try:
                    more = key.fileobj.recv(4096)
                except OSError:
                    more = b""
                if not more:
                    report_exits()
                    reap(what)
    for pid in list(children):  # the builder is gone: so are its kernels
        reap(pid)
    listener.close()
    try:
        os.unlink(path)
    except OSError:
        pass


# --- the builder's side


class ForkedKernel:
    """A kernel forked by the zygote, as the provisioner sees it: what :class:`subprocess.Popen`
    is to :class:`~jupyter_client.provisioning.LocalProvisioner` (``pid``, ``poll``, ``wait``,
    ``send_signal``, ``terminate``, ``kill``; no pipes). Its exit status comes on the connection
    it was asked for on; closing that connection (``wait``) lets the zygote reap it."""

    stdin = stdout = stderr = None

    def __init__(self, conn: socket.socket, pid: int, buffer: bytes = b""):
        self.conn, self.pid, self.buffer = conn, pid, buffer
        self.returncode: int | None = None

    def _read(self, timeout: float | None) -> None:
        import select

        while self.returncode is None and self.conn is not None:
            if b"\n" in self.buffer:
                line, self.buffer = self.buffer.split(b"\n", 1)
                message = json.loads(line)
                if "returncode" in message:
                    self.returncode = int(message["returncode"])
                continue
            ready, _, _ = select.select([self.conn], [], [], timeout)
            if not ready:
                return
            try:
                chunk = self.conn.recv(4096)
            except OSError:
                chunk = b""
            if not chunk:  # the zygote is gone, and the kernel with it (its parent poller)
                self.returncode = -signal.SIGKILL
                return
            self.buffer += chunk

    def poll(self) -> int | None:
        self._read(0)
        return self.returncode

    def wait(self, timeout: float | None = None) -> int | None:
        self._read(timeout)
        if self.returncode is None:
            import subprocess

            raise subprocess.TimeoutExpired(f"kernel {self.pid}", timeout or 0)
        self.close()
        return self.returncode

    def close(self) -> None:
        """Let the zygote reap the kernel (and kill it, if it still runs)."""
        if self.conn is not None:
            self.conn.close()
            self.conn = None

    def send_signal(self, signum: int) -> None:
        if self.poll() is None:
            os.kill(self.pid, signum)

    def terminate(self) -> None:
        self.send_signal(signal.SIGTERM)

    def kill(self) -> None:
        self.send_signal(signal.SIGKILL)

    def __del__(self) -> None:
        self.close()


class Zygote:
    """A zygote for the kernels of one folder and environment: started at once (its imports run
    while the caller goes on), used once :meth:`ready`, stopped by :meth:`stop`. ``failure``
    says why it gives no kernels, if it does not."""

    def __init__(self, cwd: str, env: dict[str, str], warm_up: str):
        import subprocess
        import tempfile

        self.cwd, self.env = cwd, dict(env)
        self.env.pop("PYTHONEXECUTABLE", None)  # what jupyter_client takes out of a kernel's env
        self.failure: str | None = None
        self._ready: bool | None = None
        self._answer: Any = None  # the task reading the handshake
        self.tmp = tempfile.mkdtemp(prefix="mdof-zygote-")
        self.path = os.path.join(self.tmp, "zygote.sock")
        self.log = open(os.path.join(self.tmp, "zygote.log"), "w")  # noqa: SIM115 - closed by stop
        try:
            self.process: Any = subprocess.Popen(
                [sys.executable, "-c", BOOT, os.path.abspath(__file__), self.path, warm_up],
                cwd=cwd, env=self.env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log,
                start_new_session=True)
        except OSError as exc:
            self.process = None
            self.failure = f"could not start: {exc}"
            self._ready = False

    def _handshake(self) -> bool:
        line = self.process.stdout.readline().decode(errors="replace").strip()
        self.process.stdout.close()
        if line != "ready":
            self.failure = line or f"exited ({self.process.poll()})"
            return False
        return True

    async def ready(self) -> bool:
        """Wait for the zygote's imports (every caller the same wait); whether it gives kernels."""
        import asyncio

        if self._ready is None:
            if self._answer is None:
                loop = asyncio.get_running_loop()
                self._answer = asyncio.ensure_future(
                    asyncio.wait_for(loop.run_in_executor(None, self._handshake), STARTUP_TIMEOUT))
            try:
                ready = await asyncio.shield(self._answer)
            except Exception as exc:  # noqa: BLE001 - a zygote that does not answer is not used
                self.failure, ready = f"no answer: {exc!r}", False
            if self._ready is None:
                self._ready = ready
                if not ready:
                    self._kill()
        return self._ready

    def fork(self, cmd: list[str], kwargs: dict[str, Any]) -> ForkedKernel:
        """A kernel for ``cmd`` with the launch's ``kwargs`` (env, cwd, stdin, stdout, stderr), or
        :class:`ZygoteError`. Blocking: run it off the event loop."""
        env = dict(kwargs.get("env") or {})
        if env != self.env:
            raise ZygoteError("another environment than the zygote's")
        if os.path.realpath(kwargs.get("cwd") or os.getcwd()) != os.path.realpath(self.cwd):
            raise ZygoteError("another folder than the zygote's")
        unknown = set(kwargs) - {"env", "cwd", "stdin", "stdout", "stderr"}
        if unknown:
            raise ZygoteError(f"launch arguments the zygote does not give: {sorted(unknown)}")
        # What jupyter_client's launch_kernel gives a kernel: its parent's pid in the environment
        # and an empty pipe as stdin; stdout and stderr as the manager asked (None: this one's).
        env["JPY_PARENT_PID"] = str(os.getpid())
        streams = []
        for number, given in enumerate((kwargs.get("stdin"), kwargs.get("stdout"), kwargs.get("stderr"))):
            if given is None:
                streams.append(number)
            elif isinstance(given, int) and given >= 0:
                streams.append(given)
            elif hasattr(given, "fileno"):
                streams.append(given.fileno())
            else:
                raise ZygoteError(f"a stream the zygote does not give: {given!r}")
        read_end, write_end = os.pipe()
        if kwargs.get("stdin") is None:
            streams[0] = read_end
        body = json.dumps({"argv": [os.path.expanduser(s) for s in cmd], "env": env,
                           "cwd": kwargs.get("cwd") or os.getcwd()}).encode()
        data = len(body).to_bytes(LENGTH, "big") + body
        conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            conn.settimeout(30)
            conn.connect(self.path)
            sent = socket.send_fds(conn, [data], streams)
            conn.sendall(data[sent:])
            buffer = b""
            while b"\n" not in buffer:
                chunk = conn.recv(4096)
                if not chunk:
                    raise ZygoteError("the zygote closed the connection")
                buffer += chunk
            line, rest = buffer.split(b"\n", 1)
            reply = json.loads(line)
            if "pid" not in reply:
                raise ZygoteError(reply.get("error") or f"the kernel exited at once ({reply})")
        except BaseException:
            conn.close()
            raise
        finally:
            os.close(read_end)
            os.close(write_end)  # the kernel reads an empty stdin, as with jupyter_client's pipe
        conn.settimeout(None)
        return ForkedKernel(conn, int(reply["pid"]), rest)

    def _kill(self) -> None:
        if self.process is not None and self.process.poll() is None:
            self.process.kill()
            self.process.wait()

    def stop(self) -> None:
        """Close the zygote's stdin (it kills the kernels still running, reaps them and exits),
        wait for it (its CPU time and its kernels' are counted as this process's children's),
        remove its folder."""
        import shutil
        import subprocess

        if self.process is not None:
            try:
                self.process.stdin.close()
                self.process.wait(timeout=10)
            except (OSError, subprocess.TimeoutExpired):
                self._kill()
        self.log.close()
        shutil.rmtree(self.tmp, ignore_errors=True)


_PROVISIONER: Any = None


def _provisioner_class() -> Any:
    global _PROVISIONER
    if _PROVISIONER is None:
        from jupyter_client.provisioning import LocalProvisioner

        class ZygoteProvisioner(LocalProvisioner):
            """A local provisioner whose kernel is a fork of a zygote, or launched as the
            LocalProvisioner launches it when the zygote cannot give one."""

            zygote: Zygote | None = None

            async def launch_kernel(self, cmd: list[str], **kwargs: Any) -> Any:
                import asyncio

                zygote = self.zygote
                if zygote is not None and await zygote.ready():
                    loop = asyncio.get_running_loop()
                    try:  # (the scrub is jupyter_client's own, private: if it goes, launched as before)
                        scrubbed = LocalProvisioner._scrub_kwargs(kwargs)
                        self.process = await loop.run_in_executor(None, zygote.fork, cmd, scrubbed)
                    except Exception as exc:  # noqa: BLE001 - launched as before, same results
                        zygote.failure = f"{type(exc).__name__}: {exc}"
                    else:
                        self.pid = self.pgid = self.process.pid  # a session leader: its own group
                        self.cwd = kwargs.get("cwd") or os.getcwd()
                        return self.connection_info
                return await super().launch_kernel(cmd, **kwargs)

            async def send_signal(self, signum: int) -> None:
                # LocalProvisioner signals the group first; a forked kernel's status is read
                # first: until it is known, the zygote has not reaped it and its pid is its own.
                if isinstance(self.process, ForkedKernel) and self.process.poll() is not None:
                    return
                await super().send_signal(signum)

        _PROVISIONER = ZygoteProvisioner
    return _PROVISIONER


def provide(km: Any, zygote: Zygote) -> None:
    """Have the kernel manager ``km`` (not started) launch its kernel from ``zygote``."""
    import uuid

    km.kernel_id = km.kernel_id or str(uuid.uuid4())
    km.provisioner = _provisioner_class()(kernel_id=km.kernel_id, kernel_spec=km.kernel_spec, parent=km)
    km.provisioner.zygote = zygote


if __name__ == "__main__":
    serve(sys.argv[2], sys.argv[3])
    sys.stderr.flush()
    os._exit(0)  # its children reaped: no second of tearing down what the imports built
