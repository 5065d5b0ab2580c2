"""Live preview (``make serve``): build, serve ``site/``, rebuild on every edit, reload the page.

* a watcher (watchdog) follows the model files and sources (``derivations/``), the handwritten
  pages (``docs/``), the engine and the report (``src/mdof/``) and ``mkdocs.yml``;
* after an edit (and a short quiet spell: an editor's several writes make one rebuild; shorter
  once a write has ended, :func:`quiet`) a *build server* rebuilds: a child process that
  imported the builder and mkdocs once and keeps kernels ready
  (:class:`mdof.report.execute.KernelPool`: started, set up, the imports of sympy, numpy,
  scipy, matplotlib and mdof done), so that an edited source runs at once in a kernel of its
  own, which is then stopped and replaced in the background. The cache reruns only
  the sources whose inputs changed and skips mkdocs when nothing on the site changed; the site
  engine converts and indexes again only the pages whose text changed since its last build in
  this process (:func:`mdof.report.engine.rendered_once`, :func:`~mdof.report.engine.indexed_once`);
  ``docs/`` is staged while the sources run, and the previous ``site/`` removed after the swap;
  the build is the one ``make report`` runs (:func:`mdof.report.build.run`), so its bytes are the same;
* when anything under ``src/mdof/`` changed, the build server (and with it every kernel, which
  imported the old engine, and the builder's own modules) is replaced by a fresh one before
  the build: an edited engine is always the one used;
* the server (``http.server``, on 127.0.0.1) adds a small script to every HTML page it sends —
  never to the files of ``site/``, which stay the build's bytes — that asks ``/__livereload``
  for the number of the last good build, which answers as soon as it differs from the page's
  (:func:`newer_build`), and reloads the page then.
  It answers every request (:class:`Server`, :func:`site_file`): a thread per connection, each
  closed after :data:`CONNECTION_SECONDS`; 400 for a malformed request or path, 414 for an
  overlong one, 404 for a missing file, a folder without ``index.html`` (none is listed) and
  anything outside ``site/``; a refused request prints one line, never a traceback;
* a failing edit prints the builder's error in the terminal and leaves the last good ``site/``
  (the builder swaps ``site/`` only after a successful build), so the page stays as it was;
* a model file just added shows its first pages (free-body and Lagrange) while its results page
  is computed (:mod:`mdof.report.first_pages`): the open pages reload then and again once the
  whole site is in place; the record of a build (``figures/``, the stamps) is written after
  the answer (:func:`recorded`), so the reload does not wait for it.

Each rebuild prints the time from the edit to the new site, i.e. to the reload. This module
itself (the watcher and the server) is not reloaded: after editing it, restart ``make serve``.
"""
from __future__ import annotations

import argparse
import http.server
import io
import os
import re
import shutil
import signal
import sys
import threading
import time
import urllib.parse
from pathlib import Path
from typing import Any, Callable

#: The script added to every page: it asks ``/__livereload`` for the number of the last good build,
#: then again with that number (``?v=``), which the server answers when the number changes (or
#: after :data:`HOLD_SECONDS`), and reloads the page when it does; after a failed request it
#: asks again half a second later.
SCRIPT = b"""<script>(function(){var v=null;function poll(){fetch("/__livereload"+(v===null?"":"?v="+v),{cache:"no-store"})
.then(function(r){return r.text()}).then(function(t){if(v===null){v=t}else if(t!==v){location.reload();return}
setTimeout(poll,0)},function(){setTimeout(poll,500)})}poll()})();</script>"""
#: How long ``/__livereload?v=N`` waits for a build other than N before it answers N again
#: (well within a connection's :data:`CONNECTION_SECONDS`), and how often it looks meanwhile.
HOLD_SECONDS, HOLD_STEP = 20.0, 0.02
IGNORED = ("__pycache__", ".git", ".ipynb_checkpoints", ".venv")


class State:
    def __init__(self) -> None:
        self.version = 0
        self.changed = threading.Event()
        self.first_change: float | None = None
        self.settled = False  # whether the last edit's last event ended a write (settles)
        self.lock = threading.Lock()

    def touch(self, settled: bool | None = False) -> None:
        """An edit's event: ``settled`` if it ends a write (:func:`settles`); ``None`` for one
        that says nothing of it, which leaves the last event's say."""
        with self.lock:
            if self.first_change is None:
                self.first_change = time.monotonic()
            if settled is not None:
                self.settled = settled
        self.changed.set()


#: The quiet spell after an event that ended a write (:func:`settles`): the editor's save is
#: whole, and what its other writes of the same save (a backup removed, a rename) still add
#: comes within milliseconds. After any other event the builder waits the full quiet spell
#: (``--quiet-spell``), as a file being written may be half written.
SETTLE_SECONDS = 0.03


def settles(event: Any, followed: Callable[[str], bool] = lambda path: True) -> bool | None:
    """Whether a watcher's ``event`` ends a write: a file closed after writing, moved into place
    (an atomic save's rename: its destination ``followed``) or removed. ``None`` for an event
    that says nothing of it: a folder's own change (its entries changed, and their own events
    say how) and a change of a file's attributes (vim sets the file's mode after closing it);
    ``False`` for the rest: created, modified (more may follow), moved away (an editor's
    backup, ``file~``, at the start of its save)."""
    if event.event_type == "attrib" or (getattr(event, "is_directory", False) and event.event_type == "modified"):
        return None
    if event.event_type == "moved":
        return followed(getattr(event, "dest_path", "") or "")
    return event.event_type in ("closed", "deleted")


def quiet(state: State, quiet_spell: float, settle: float = SETTLE_SECONDS) -> None:
    """Wait, after a first event, until no other comes for a spell: ``settle`` seconds when the
    last event ended a write, ``quiet_spell`` otherwise (several writes of one save make one
    rebuild)."""
    while True:
        state.changed.clear()
        with state.lock:
            spell = settle if state.settled else quiet_spell
        if not state.changed.wait(spell):
            return


#: The longest request target answered, in bytes (query included): over ten times the longest address
#: of a report and half of Linux's PATH_MAX; a longer one is 414 (http.server's own bound is a
#: request line of 64 KiB).
MAX_TARGET = 2048
#: Seconds one connection may take, from its acceptance to its answer's last byte: a client that
#: sends or reads slowly (or not at all) loses its connection instead of holding a thread.
CONNECTION_SECONDS = 30.0


class Refused(Exception):
    """A request answered with an error: ``status`` and a short reason (ASCII, one line)."""

    def __init__(self, status: int, reason: str):
        super().__init__(reason)
        self.status, self.reason = status, reason


class Moved(Exception):
    """A folder asked for without its final ``/``: redirected to ``location``."""

    def __init__(self, location: str):
        super().__init__(location)
        self.location = location


BAD_ESCAPE = re.compile(r"%(?![0-9A-Fa-f]{2})")


def request_path(target: str) -> str:
    """The path a request target names, decoded once (percent-escapes, UTF-8), or :class:`Refused`:
    414 beyond :data:`MAX_TARGET`; 400 for a target that is not a path, a bad escape, a NUL or
    another control character, a ``..`` segment (a browser sends none of them: it resolves ``..``
    and ``%2e%2e`` itself)."""
    if len(target) > MAX_TARGET:  # http.server reads the request line as Latin-1: one character a byte
        raise Refused(414, "Request-URI Too Long")
    if not target.startswith("/"):
        raise Refused(400, "The request target is not a path")
    raw = target.split("?", 1)[0].split("#", 1)[0]
    if BAD_ESCAPE.search(raw):
        raise Refused(400, "A bad percent-escape in the path")
    try:
        path = urllib.parse.unquote(raw, errors="strict")
    except UnicodeDecodeError:
        raise Refused(400, "The path is not UTF-8") from None
    if "\x00" in path:
        raise Refused(400, "A NUL byte in the path")
    if any(ord(c) < 0x20 or ord(c) == 0x7F for c in path):
        raise Refused(400, "A control character in the path")
    if ".." in path.split("/"):
        raise Refused(400, "A '..' segment in the path")
    return path


def site_file(site: Path, target: str) -> Path:
    """The file of ``site`` a request target names (``index.html`` for a folder), or :class:`Refused`
    (see :func:`request_path`): a file that is not there, a folder without ``index.html`` (no
    folder is listed) and anything whose real path, symbolic links followed, is outside ``site``
    are 404. A folder named without its final ``/`` is :class:`Moved` there, as a static host
    does, so that the page's relative links resolve."""
    path = request_path(target)
    raw = target.split("?", 1)[0].split("#", 1)[0]
    root = site.resolve()
    try:
        found = root.joinpath(*[p for p in path.split("/") if p not in ("", ".")]).resolve()
        if found.is_relative_to(root) and found.is_dir():
            index = (found / "index.html").resolve()
            if index.is_relative_to(root) and index.is_file() and not raw.endswith("/"):
                query = target[len(raw):]
                raise Moved(raw + "/" + (query if query.startswith("?") else ""))
            found = index
        if found.is_relative_to(root) and found.is_file():
            return found
    except (OSError, ValueError):  # a name too long for the file system, a loop of links
        pass
    raise Refused(404, "Not Found")


class _DeadlineReader(io.RawIOBase):
    """The connection's input, each read waiting at most until the connection's deadline."""

    def __init__(self, sock, deadline: float):
        self.sock, self.deadline = sock, deadline

    def readable(self) -> bool:
        return True

    def readinto(self, buffer) -> int:
        self.sock.settimeout(_remaining(self.deadline))
        return self.sock.recv_into(buffer)


class _DeadlineWriter(io.BufferedIOBase):
    """The connection's output, each write done by the connection's deadline."""

    def __init__(self, sock, deadline: float):
        self.sock, self.deadline = sock, deadline

    def writable(self) -> bool:
        return True

    def write(self, data) -> int:
        self.sock.settimeout(_remaining(self.deadline))
        self.sock.sendall(data)
        return len(data)


def _remaining(deadline: float) -> float:
    left = deadline - time.monotonic()
    if left <= 0:
        raise TimeoutError(f"the connection took more than {CONNECTION_SECONDS:g} s")
    return left


class Server(http.server.ThreadingHTTPServer):
    """The preview's HTTP server: a daemon thread per connection (a browser asks for a page's
    styles, scripts, fonts and figures at once, and none of them waits for another), a listen
    queue for a burst of them (the default of 5 left connections waiting for the client's
    retries, seconds each, and left some unanswered after a minute), and one line, never a
    traceback, for a client too slow (none for one gone: a reload cancels what the page asked)."""

    daemon_threads = True
    request_queue_size = 512  # 128 still left a third of 200 at once waiting a second

    def handle_error(self, request, client_address) -> None:
        error = sys.exc_info()[1]
        if isinstance(error, ConnectionError):  # the browser went away (a reload cancels what it asked)
            return
        if isinstance(error, OSError):  # a timeout (see CONNECTION_SECONDS), a socket error
            print(f"serve: {client_address[0]}: {error}", file=sys.stderr, flush=True)
            return
        super().handle_error(request, client_address)  # a bug here: its traceback


def newer_build(state: State, target: str, head: bool = False) -> int:
    """The number of the last good build for ``/__livereload``: at once, or, when the page
    already has it (``?v=`` that number), once another build replaces it, or after
    :data:`HOLD_SECONDS` (at most half a connection's time). The page then reloads as the new
    site is swapped in, not up to half a second later, as it did when it asked twice a second."""
    query = urllib.parse.parse_qs(urllib.parse.urlsplit(target).query)
    seen = (query.get("v") or [""])[0]
    end = time.monotonic() + min(HOLD_SECONDS, CONNECTION_SECONDS / 2)
    while not head and seen == str(state.version) and time.monotonic() < end:
        time.sleep(HOLD_STEP)
    return state.version


def handler(site: Path, state: State):
    class Handler(http.server.SimpleHTTPRequestHandler):
        #: an answer with a status line even to a request whose version could not be read
        default_request_version = "HTTP/1.0"

        def __init__(self, *args, **kwargs):
            super().__init__(*args, directory=str(site), **kwargs)

        def setup(self) -> None:  # StreamRequestHandler's, with a deadline for the whole connection
            self.connection = self.request
            deadline = time.monotonic() + CONNECTION_SECONDS
            self.rfile = io.BufferedReader(_DeadlineReader(self.connection, deadline))
            self.wfile = _DeadlineWriter(self.connection, deadline)

        def log_message(self, format, *args):  # quiet: the terminal is for the builds
            pass

        def log_error(self, format, *args) -> None:
            """One line for a request refused, but none for a missing file (ordinary) or for a
            connection that asked nothing in time (a browser opens some ahead and leaves them)."""
            line = getattr(self, "raw_requestline", None)
            if args and (args[0] == 404 or isinstance(args[0], TimeoutError) and not line):
                return
            line = line if isinstance(line, bytes) else b""
            shown = repr(line[:80].rstrip(b"\r\n"))[2:-1] + ("..." if len(line) > 80 else "")
            said = (f"timed out (a connection is closed after {CONNECTION_SECONDS:g} s)"
                    if args and isinstance(args[0], TimeoutError) else format % args)
            print(f"serve: {self.client_address[0]} \"{shown}\": {said}", file=sys.stderr, flush=True)

        def parse_request(self) -> bool:
            if not super().parse_request():
                return False
            if len(self.requestline.split()) != 3:  # HTTP/0.9: no headers to say what it is
                self.send_error(400, "A request line without an HTTP version")
                return False
            return True

        def list_directory(self, path):  # never a listing (do_GET does not come here either)
            self.send_error(404, "Not Found")
            return None

        def send(self, body: bytes, kind: str, head: bool = False) -> None:
            """``body`` as a fresh answer: never cached, so a reload shows the new build."""
            self.send_response(200)
            self.send_header("Content-Type", kind)
            self.send_header("Cache-Control", "no-store")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            if not head:
                self.wfile.write(body)

        def answer(self, head: bool) -> None:
            try:
                if request_path(self.path) == "/__livereload":
                    return self.send(str(newer_build(state, self.path, head)).encode(), "text/plain", head)
                path = site_file(site, self.path)
                file = path.open("rb")
            except Refused as refused:
                return self.send_error(refused.status, refused.reason)
            except Moved as moved:
                self.send_response(301)
                self.send_header("Location", moved.location)
                self.send_header("Content-Length", "0")
                return self.end_headers()
            except OSError:  # removed since (a rebuild's swap), unreadable
                return self.send_error(404, "Not Found")
            with file:
                if path.suffix == ".html":
                    body = file.read()
                    at = body.rfind(b"</body>")
                    return self.send(body[:at] + SCRIPT + body[at:] if at >= 0 else body + SCRIPT,
                                     "text/html; charset=utf-8", head)
                self.send_response(200)
                self.send_header("Content-Type", self.guess_type(str(path)))
                self.send_header("Cache-Control", "no-store")  # a figure or the search index of the new build
                self.send_header("Content-Length", str(os.fstat(file.fileno()).st_size))
                self.end_headers()
                if not head:
                    shutil.copyfileobj(file, self.wfile)

        def do_GET(self):
            self.answer(head=False)

        def do_HEAD(self):
            self.answer(head=True)

    return Handler


def watch(state: State, folders: list[Path], files: list[Path], outputs: list[Path]):
    """Follow ``folders`` (recursively) and ``files``; edits under ``outputs`` are the build's own."""
    from watchdog.events import FileSystemEventHandler
    from watchdog.observers import Observer

    files = [f.resolve() for f in files]

    class Changes(FileSystemEventHandler):
        def __init__(self, only: list[Path] | None = None):
            self.only = only

        def followed(self, name: str) -> bool:
            path = Path(name)
            if any(part in IGNORED for part in path.parts) or path.name.startswith(".#") or name.endswith("~"):
                return False
            if any(path.is_relative_to(out) for out in outputs):
                return False
            return self.only is None or path.resolve() in self.only

        def on_any_event(self, event):
            if event.event_type in ("opened", "closed_no_write"):
                return
            if any(self.followed(name) for name in filter(None, [getattr(event, "src_path", ""), getattr(event, "dest_path", "")])):
                state.touch(settles(event, self.followed))

    observer = Observer()
    for folder in folders:
        if folder.is_dir():
            observer.schedule(Changes(), str(folder), recursive=True)
    for parent in sorted({f.parent for f in files}):
        observer.schedule(Changes([f for f in files if f.parent == parent]), str(parent), recursive=False)
    observer.start()
    return observer


#: The engine and the report: the build server's code and what its kernels import.
ENGINE = Path(__file__).resolve().parent.parent


def engine_digest() -> str:
    """A digest of every file of ``src/mdof`` (the cache's, :func:`mdof.report.cache.hash_tree`)."""
    from mdof.report.cache import hash_tree

    return hash_tree(ENGINE).hexdigest()


def build_server(conn, root: str, extra: list[str], warm: int, digest: str) -> None:
    """The child process that builds: one build per ``"build"`` it receives, answered with the
    exit status (0: built), or ``"restart"`` when the engine changed since ``digest`` (taken by
    the supervisor before this process started, so before it imported anything)."""
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))  # stop the kernels on the way out
    os.chdir(root)
    from mdof.report import build, execute, systems
    from mdof.report import engine as engines

    args = build.parse_args(extra, Path(root))
    problem = build.missing_tools(args.engine)
    if problem:  # the supervisor prints it
        conn.send({"error": problem})
        return
    conn.send({"folders": [str(args.sources.resolve()), str(args.docs.resolve()), str(ENGINE)],
               "files": [str(args.config.resolve())],
               "outputs": [str(p.resolve()) for p in (args.build, args.site, args.figures)],
               "site": str(args.site.resolve())})
    pool = args.pool = execute.KernelPool(warm)
    # a new chapter's first pages, in place while its last one is computed (mdof.report.first_pages)
    args.shown = lambda stems: conn.send({"first": stems})
    try:
        while conn.recv() == "build":
            if engine_digest() != digest:
                conn.send("restart")
                return
            args.later = []  # a build that swaps site/ leaves its record here (build.build_report)
            status = build.run(args)
            conn.send({"status": status, "rebuilt": bool(args.later)})
            recorded(args.later)  # after the answer: the open pages reload meanwhile
            pool.refill()  # the next edit finds its kernels ready
            if status == 0 and engines.builds == 0:  # the first build found nothing changed: its engine's stores are empty
                build.warm_engine(args)  # after the answer, while the first page is shown
            systems.read_models_ahead(args.sources)  # once done, a no-op: for the first edit of a model file
    except (EOFError, KeyboardInterrupt, SystemExit):
        pass
    finally:
        pool.close()


def recorded(later: list[Callable[[], None]]) -> None:
    """Run a build's record (``figures/`` and the stamps, :func:`mdof.report.build.build_report`)
    after the preview's answer. One that fails says so in one line: the site stays in place, and
    the next build, finding no stamp, runs the site engine again."""
    for step in later:
        try:
            step()
        except Exception as exc:  # noqa: BLE001 - never the build server's end
            print(f"serve: the build's record was not written ({type(exc).__name__}: {exc}); "
                  "the next build runs the site engine again", file=sys.stderr, flush=True)
            return


class Builder:
    """The supervisor's side of the build server (:func:`build_server`): :meth:`build` says
    whether a build succeeded, and :attr:`rebuilt` whether it put a new ``site/`` in place."""

    def __init__(self, root: Path, extra: list[str], warm: int):
        self.root, self.extra, self.warm = root, extra, warm
        self.rebuilt = False
        self.start()

    def start(self) -> None:
        import multiprocessing

        context = multiprocessing.get_context("spawn")  # a fresh interpreter: the engine as it is now
        self.conn, theirs = context.Pipe()
        self.process = context.Process(target=build_server, args=(theirs, str(self.root), self.extra, self.warm, engine_digest()),
                                       name="mdof-build-server")
        self.process.start()
        theirs.close()
        try:
            self.info = self.conn.recv()
        except EOFError:
            self.info = {"error": "the build server stopped (see above)"}

    def build(self, shown: Callable[[list[str]], None] | None = None) -> bool:
        """One build; ``shown(stems)`` when the first pages of these new chapters are in place
        before the whole site (:mod:`mdof.report.first_pages`)."""
        self.rebuilt = False
        for _ in range(2):
            try:
                self.conn.send("build")
                reply = self.conn.recv()
                while isinstance(reply, dict) and "first" in reply:
                    if shown is not None:
                        shown(reply["first"])
                    reply = self.conn.recv()
            except (EOFError, OSError):
                reply = None
            if isinstance(reply, dict):
                self.rebuilt = bool(reply["rebuilt"])
                return reply["status"] == 0
            if reply is None:  # it died (killed, out of memory, a bug above): a fresh one builds
                print("serve: the build server stopped; starting a fresh one", file=sys.stderr, flush=True)
            else:
                print("serve: the engine changed: a fresh builder and new kernels", flush=True)
            self.stop()
            self.start()
            if "error" in self.info:
                return False
        return False

    def stop(self) -> None:
        try:
            self.conn.close()  # the build server sees the end of its input and stops its kernels
        except OSError:
            pass
        self.process.join(timeout=30)
        if self.process.is_alive():
            self.process.terminate()
            self.process.join(timeout=10)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m mdof.report.serve",
                                     description="Build the report, serve site/ and rebuild and reload on every edit. "
                                                 "Other options go to the builder (tools/build_report.py).")
    parser.add_argument("--port", type=int, default=8000, help="0: any free port (printed)")
    parser.add_argument("--root", type=Path, default=Path.cwd(), help="the project (default: the current folder)")
    parser.add_argument("--quiet-spell", type=float, default=0.15, metavar="S",
                        help="seconds without edits before a rebuild starts (default: 0.15)")
    parser.add_argument("--settle", type=float, default=SETTLE_SECONDS, metavar="S",
                        help=f"the same after a file closed, moved into place or removed: its write "
                             f"is whole (default: {SETTLE_SECONDS})")
    parser.add_argument("--warm", type=int, default=3, metavar="N",
                        help="kernels kept ready, imports done (default: 3, what an edited model file "
                             "runs: its chapter, comparison and results)")
    args, extra = parser.parse_known_args(argv)
    root = args.root.resolve()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))  # stop the build server and its kernels too
    state = State()
    builder = Builder(root, extra, max(0, args.warm))
    if "error" in builder.info:
        print(f"serve: {builder.info['error']}", file=sys.stderr)
        builder.stop()
        return 2
    info = builder.info
    site = Path(info["site"])
    observer = server = None
    try:
        observer = watch(state, [Path(p) for p in info["folders"]], [Path(p) for p in info["files"]],
                         [Path(p) for p in info["outputs"]])
        if not builder.build() and not site.is_dir():
            print("serve: the first build failed and there is no site yet; fix the error, the watcher goes on",
                  file=sys.stderr)
        server = Server(("127.0.0.1", args.port), handler(site, state))
        threading.Thread(target=server.serve_forever, daemon=True).start()
        watched = ", ".join(os.path.relpath(p, root) for p in [*info["folders"], *info["files"]])
        print(f"serve: http://127.0.0.1:{server.server_address[1]}/ — watching {watched} (Ctrl-C stops)", flush=True)
        while True:
            state.changed.wait()
            quiet(state, args.quiet_spell, args.settle)
            with state.lock:
                since, state.first_change = state.first_change, None
            early: list[str] = []

            def shown(stems: list[str]) -> None:
                early.extend(stems)
                state.version += 1
                print(f"serve: the first pages of {', '.join(stems)} in place "
                      f"{time.monotonic() - (since or time.monotonic()):.1f} s after the edit; "
                      "open pages reload, and again once its last page is computed", flush=True)

            ok = builder.build(shown)
            elapsed = time.monotonic() - (since or time.monotonic())
            if not ok:
                if early:  # the site from before the edit is back in place of the first pages
                    state.version += 1
                print(f"serve: the build failed (above); the last good site stays in place "
                      f"({elapsed:.1f} s after the edit)", file=sys.stderr, flush=True)
            elif builder.rebuilt:
                state.version += 1
                print(f"serve: site rebuilt {elapsed:.1f} s after the edit; open pages reload", flush=True)
            else:
                print(f"serve: nothing on the site changed ({elapsed:.1f} s)", flush=True)
    except (KeyboardInterrupt, SystemExit):
        return 0
    finally:
        if observer is not None:
            observer.stop()
        if server is not None:
            server.shutdown()
        builder.stop()


if __name__ == "__main__":
    sys.exit(main())
