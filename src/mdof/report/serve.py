"""Live preview (``make serve``): build, serve ``site/``, rebuild on every edit, reload the page.

* a watcher (watchdog) follows the model files and sources (``derivations/``), the handwritten
  pages (``docs/``), the engine and the report (``src/mdof/``) and ``mkdocs.yml``;
* after an edit (and a short quiet spell: an editor's several writes make one rebuild) a
  *build server* rebuilds: a child process that imported the builder and mkdocs once and keeps
  kernels ready (:class:`mdof.report.execute.KernelPool`: started, set up, the imports of
  sympy, numpy, scipy, matplotlib and mdof done), so that an edited source runs at once in a
  kernel of its own, which is then stopped and replaced in the background. The cache reruns only
  the sources whose inputs changed and skips mkdocs when nothing on the site changed; the build
  is the one ``make report`` runs (:func:`mdof.report.build.run`), so its bytes are the same;
* when anything under ``src/mdof/`` changed, the build server (and with it every kernel, which
  imported the old engine, and the builder's own modules) is replaced by a fresh one before
  the build: an edited engine is always the one used;
* the server (``http.server``, on 127.0.0.1) adds a small script to every HTML page it sends —
  never to the files of ``site/``, which stay the build's bytes — that asks ``/__livereload``
  twice a second for the number of the last good build and reloads the page when it changes;
* a failing edit prints the builder's error in the terminal and leaves the last good ``site/``
  (the builder swaps ``site/`` only after a successful build), so the page stays as it was.

Each rebuild prints the time from the edit to the new site, i.e. to the reload. This module
itself (the watcher and the server) is not reloaded: after editing it, restart ``make serve``.
"""
from __future__ import annotations

import argparse
import http.server
import os
import signal
import sys
import threading
import time
from pathlib import Path

SCRIPT = b"""<script>(function(){var v=null;function poll(){fetch("/__livereload",{cache:"no-store"})
.then(function(r){return r.text()}).then(function(t){if(v===null){v=t}else if(t!==v){location.reload()}})
.catch(function(){}).then(function(){setTimeout(poll,500)})}poll()})();</script>"""
IGNORED = ("__pycache__", ".git", ".ipynb_checkpoints", ".venv")


class State:
    def __init__(self) -> None:
        self.version = 0
        self.changed = threading.Event()
        self.first_change: float | None = None
        self.lock = threading.Lock()

    def touch(self) -> None:
        with self.lock:
            if self.first_change is None:
                self.first_change = time.monotonic()
        self.changed.set()


def handler(site: Path, state: State):
    class Handler(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, directory=str(site), **kwargs)

        def log_message(self, format, *args):  # quiet: the terminal is for the builds
            pass

        def send(self, body: bytes, kind: str) -> None:
            """``body`` as a fresh answer: never cached, so a reload shows the new build."""
            self.send_response(200)
            self.send_header("Content-Type", kind)
            self.send_header("Cache-Control", "no-store")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def do_GET(self):
            if self.path.split("?")[0] == "/__livereload":
                return self.send(str(state.version).encode(), "text/plain")
            path = Path(self.translate_path(self.path))
            if path.is_dir():
                path = path / "index.html"
            if path.suffix == ".html" and path.is_file():
                text = path.read_bytes()
                at = text.rfind(b"</body>")
                return self.send(text[:at] + SCRIPT + text[at:] if at >= 0 else text + SCRIPT,
                                 "text/html; charset=utf-8")
            super().do_GET()

    return Handler


def watch(state: State, folders: list[Path], files: list[Path], outputs: list[Path]):
    """Follow ``folders`` (recursively) and ``files``; edits under ``outputs`` are the build's own."""
    from watchdog.events import FileSystemEventHandler
    from watchdog.observers import Observer

    files = [f.resolve() for f in files]

    class Changes(FileSystemEventHandler):
        def __init__(self, only: list[Path] | None = None):
            self.only = only

        def on_any_event(self, event):
            if event.event_type in ("opened", "closed_no_write"):
                return
            for name in filter(None, [getattr(event, "src_path", ""), getattr(event, "dest_path", "")]):
                path = Path(name)
                if any(part in IGNORED for part in path.parts) or path.name.startswith(".#") or name.endswith("~"):
                    continue
                if any(path.is_relative_to(out) for out in outputs):
                    continue
                if self.only is not None and path.resolve() not in self.only:
                    continue
                state.touch()
                return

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
    from mdof.report import build, execute

    args = build.parse_args(extra, Path(root))
    problem = build.missing_tools()
    if problem:  # the supervisor prints it
        conn.send({"error": problem})
        return
    conn.send({"folders": [str(args.sources.resolve()), str(args.docs.resolve()), str(ENGINE)],
               "files": [str(args.config.resolve())],
               "outputs": [str(p.resolve()) for p in (args.build, args.site, args.figures)],
               "site": str(args.site.resolve()), "stamp": str(args.build.resolve() / "site.stamp")})
    pool = args.pool = execute.KernelPool(warm)
    try:
        while conn.recv() == "build":
            if engine_digest() != digest:
                conn.send("restart")
                return
            conn.send(build.run(args))
            pool.refill()  # the next edit finds its kernels ready
    except (EOFError, KeyboardInterrupt, SystemExit):
        pass
    finally:
        pool.close()


class Builder:
    """The supervisor's side of the build server (:func:`build_server`)."""

    def __init__(self, root: Path, extra: list[str], warm: int):
        self.root, self.extra, self.warm = root, extra, warm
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

    def build(self) -> bool:
        for _ in range(2):
            try:
                self.conn.send("build")
                reply = self.conn.recv()
            except (EOFError, OSError):
                reply = None
            if reply not in ("restart", None):
                return reply == 0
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


def stamp(path: Path) -> str:
    return path.read_text() if path.is_file() else ""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m mdof.report.serve",
                                     description="Build the report, serve site/ and rebuild and reload on every edit. "
                                                 "Other options go to the builder (tools/build_report.py).")
    parser.add_argument("--port", type=int, default=8000, help="0: any free port (printed)")
    parser.add_argument("--root", type=Path, default=Path.cwd(), help="the project (default: the current folder)")
    parser.add_argument("--quiet-spell", type=float, default=0.15, metavar="S",
                        help="seconds without edits before a rebuild starts (default: 0.15)")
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
    site, stamp_path = Path(info["site"]), Path(info["stamp"])
    observer = server = None
    try:
        observer = watch(state, [Path(p) for p in info["folders"]], [Path(p) for p in info["files"]],
                         [Path(p) for p in info["outputs"]])
        if not builder.build() and not site.is_dir():
            print("serve: the first build failed and there is no site yet; fix the error, the watcher goes on",
                  file=sys.stderr)
        server = http.server.ThreadingHTTPServer(("127.0.0.1", args.port), handler(site, state))
        threading.Thread(target=server.serve_forever, daemon=True).start()
        watched = ", ".join(os.path.relpath(p, root) for p in [*info["folders"], *info["files"]])
        print(f"serve: http://127.0.0.1:{server.server_address[1]}/ — watching {watched} (Ctrl-C stops)", flush=True)
        while True:
            state.changed.wait()
            while True:  # a quiet spell: several writes of one save make one rebuild
                state.changed.clear()
                if not state.changed.wait(args.quiet_spell):
                    break
            with state.lock:
                since, state.first_change = state.first_change, None
            before = stamp(stamp_path)
            ok = builder.build()
            elapsed = time.monotonic() - (since or time.monotonic())
            if not ok:
                print(f"serve: the build failed (above); the last good site stays in place "
                      f"({elapsed:.1f} s after the edit)", file=sys.stderr, flush=True)
            elif stamp(stamp_path) != before:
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
