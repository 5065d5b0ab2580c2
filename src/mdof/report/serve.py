"""Live preview (``make serve``): build, serve ``site/``, rebuild on every edit, reload the page.

* a watcher (watchdog) follows the model files and sources (``derivations/``), the handwritten
  pages (``docs/``), the engine and the report (``src/mdof/``) and ``mkdocs.yml``;
* after an edit (and a short quiet spell: an editor's several writes make one rebuild) it runs
  the builder (``tools/build_report.py``, a fresh process, so that an edited engine is the one
  used); its cache reruns only the sources whose inputs changed and skips mkdocs when nothing
  on the site changed;
* the server (``http.server``, on 127.0.0.1) adds a small script to every HTML page it sends —
  never to the files of ``site/``, which stay the build's bytes — that asks ``/__livereload``
  twice a second for the number of the last good build and reloads the page when it changes;
* a failing edit prints the builder's error in the terminal and leaves the last good ``site/``
  (the builder swaps ``site/`` only after a successful build), so the page stays as it was.

Each rebuild prints the time from the edit to the new site, i.e. to the reload.
"""
from __future__ import annotations

import argparse
import http.server
import subprocess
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

        def do_GET(self):
            if self.path.split("?")[0] == "/__livereload":
                body = str(state.version).encode()
                self.send_response(200)
                self.send_header("Content-Type", "text/plain")
                self.send_header("Cache-Control", "no-store")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)
                return
            path = Path(self.translate_path(self.path))
            if path.is_dir():
                path = path / "index.html"
            if path.suffix == ".html" and path.is_file():
                text = path.read_bytes()
                at = text.rfind(b"</body>")
                text = text[:at] + SCRIPT + text[at:] if at >= 0 else text + SCRIPT
                self.send_response(200)
                self.send_header("Content-Type", "text/html; charset=utf-8")
                self.send_header("Cache-Control", "no-store")
                self.send_header("Content-Length", str(len(text)))
                self.end_headers()
                self.wfile.write(text)
                return
            super().do_GET()

    return Handler


def watch(root: Path, state: State, outputs: list[Path]):
    from watchdog.events import FileSystemEventHandler
    from watchdog.observers import Observer

    class Changes(FileSystemEventHandler):
        def on_any_event(self, event):
            if event.event_type in ("opened", "closed_no_write"):
                return
            for name in filter(None, [getattr(event, "src_path", ""), getattr(event, "dest_path", "")]):
                path = Path(name)
                if any(part in IGNORED for part in path.parts) or path.name.startswith(".#") or name.endswith("~"):
                    continue
                if any(path.is_relative_to(out) for out in outputs):
                    continue
                if path.parent == root and path.name != "mkdocs.yml":
                    continue
                state.touch()
                return

    observer = Observer()
    for folder in ("derivations", "docs", "src/mdof"):
        if (root / folder).is_dir():
            observer.schedule(Changes(), str(root / folder), recursive=True)
    observer.schedule(Changes(), str(root), recursive=False)  # mkdocs.yml
    observer.start()
    return observer


def build(root: Path, extra: list[str]) -> bool:
    command = [sys.executable, str(root / "tools" / "build_report.py"), *extra]
    return subprocess.run(command, cwd=root).returncode == 0


def stamp(root: Path) -> str:
    path = root / "build" / "site.stamp"
    return path.read_text() if path.is_file() else ""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m mdof.report.serve",
                                     description="Build the report, serve site/ and rebuild and reload on every edit.")
    parser.add_argument("--port", type=int, default=8000)
    parser.add_argument("--root", type=Path, default=Path.cwd(), help="the project (default: the current folder)")
    parser.add_argument("--quiet-spell", type=float, default=0.15, metavar="S",
                        help="seconds without edits before a rebuild starts (default: 0.15)")
    args, extra = parser.parse_known_args(argv)
    root = args.root.resolve()
    site = root / "site"
    state = State()
    if not build(root, extra) and not site.is_dir():
        print("serve: the first build failed and there is no site yet; fix the error, the watcher goes on",
              file=sys.stderr)
    observer = watch(root, state, [root / "build", site, root / "figures"])
    server = http.server.ThreadingHTTPServer(("127.0.0.1", args.port), handler(site, state))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    print(f"serve: http://127.0.0.1:{args.port}/ — watching derivations/, docs/, src/mdof/ and mkdocs.yml "
          "(Ctrl-C stops)", flush=True)
    try:
        while True:
            state.changed.wait()
            while True:  # a quiet spell: several writes of one save make one rebuild
                state.changed.clear()
                if not state.changed.wait(args.quiet_spell):
                    break
            with state.lock:
                since, state.first_change = state.first_change, None
            before = stamp(root)
            ok = build(root, extra)
            elapsed = time.monotonic() - (since or time.monotonic())
            if not ok:
                print(f"serve: the build failed (above); the last good site stays in place "
                      f"({elapsed:.1f} s after the edit)", file=sys.stderr, flush=True)
            elif stamp(root) != before:
                state.version += 1
                print(f"serve: site rebuilt {elapsed:.1f} s after the edit; open pages reload", flush=True)
            else:
                print(f"serve: nothing on the site changed ({elapsed:.1f} s)", flush=True)
    except KeyboardInterrupt:
        return 0
    finally:
        observer.stop()
        server.shutdown()


if __name__ == "__main__":
    sys.exit(main())
