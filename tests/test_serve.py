"""The live preview's warm kernels (mdof.report.execute.KernelPool) and build server
(mdof.report.serve): each source runs in a kernel of its own, the ready kernels are dropped when
the engine changes, a failing source says what a cold build says, and a rebuild in the preview
gives the bytes of a cold build. No timing here: speed is measured by ``make bench`` only.
"""

from __future__ import annotations

import json
import shutil
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from test_site import FIXTURES, ROOT, run_builder, tree

from mdof.report import build, cache, execute, serve
from mdof.report.messages import BuildError

HEADER = "# ---\n# jupyter:\n#   jupytext:\n#     text_representation:\n#       extension: .py\n#       format_name: percent\n# ---\n\n"


def source(folder: Path, stem: str, code: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{stem}.py"
    path.write_text(HEADER + f'# %% [markdown] page="{stem}"\n# # {stem}\n\n# %%\n{code}\n', encoding="utf-8")
    return path


def run(sources: Path, cache_dir: Path, pool=None, force: bool = False) -> dict[Path, Path]:
    args = SimpleNamespace(force=force, timeout=120, traceback=False, jobs=2, root=ROOT, pool=pool)
    return build.run_sources(sources, cache_dir, args)


def page(entry: Path) -> str:
    (texts,) = cache.read_pages(entry).values()
    return texts["es"]


@pytest.fixture
def pool():
    """The preview's pool, keeping one kernel ready (``make serve`` keeps more): each test runs
    one source at a time, and every kernel started beyond the first is stopped unused when the
    test's next folder (another key) or its end comes; each is a second of imports."""
    p = execute.KernelPool(warm=1)
    yield p
    p.close()


def test_a_warm_kernel_runs_one_source_and_shares_nothing_with_the_next(tmp_path, pool):
    first = tmp_path / "first"
    source(first, "a", "import sys\nfrom mdof.report.literate import md\n"
                       "md('warm' if 'sympy' in sys.modules else 'cold')\nleak = 42")
    run(first, tmp_path / "cache", pool)
    second = tmp_path / "second"
    source(second, "b", "import sys\nfrom mdof.report.literate import md\n"
                        "md('warm' if 'sympy' in sys.modules else 'cold')\n"
                        "md('leaked' if 'leak' in globals() or 'sympy' in globals() else 'clean')")
    # The kernel made ready ahead is for the second folder: one refilled for the first would be
    # stopped unused when the second build prepares the pool (another key).
    key = (str(second), cache.dependencies_digest(second, ROOT))
    pool.prepare(*key)
    pool.refill()
    assert [pool._call(_result(t)).key for t in list(pool.ready)] == [key]
    entries = run(second, tmp_path / "cache", pool)
    assert pool.ready == []  # the second source took it
    text = page(entries[second / "b.py"])
    assert "warm" in text  # the imports were done before the source arrived
    assert "clean" in text  # and neither the other source's variables nor the warm-up's names


FIGURE = """from matplotlib.figure import Figure
from mdof.report.literate import figure
def draw(lang):
    fig = Figure(figsize=(2, 1.5))
    fig.add_subplot().set_xlabel(r"$\\ddot{x}_{1}$ (m/s²)")
    return fig
figure("f", draw, caption="$x$")
"""


def test_the_next_warm_kernel_has_parsed_the_labels_the_last_build_drew(tmp_path, pool):
    from mdof.draw import svg

    sources = tmp_path / "sources"
    source(sources, "a", FIGURE)
    run(sources, tmp_path / "cache", pool)
    record = tmp_path / "cache" / cache.SVG_STORE / "mathtext" / "a.json"
    assert pool.prime == [str(record)]
    assert any(call[1] == r"$\ddot{x}_{1}$ (m/s²)" for call in json.loads(record.read_text(encoding="utf-8")))
    pool.refill()
    source(sources, "b", "from mdof.draw import svg\nfrom mdof.report.literate import md\n"
                         "md(f'parsed ahead: {svg._shared.cache_info().currsize}, asked: {len(svg._parsed)}')")
    entries = run(sources, tmp_path / "cache", pool)
    count = len(json.loads(record.read_text(encoding="utf-8")))
    assert f"parsed ahead: {count}, asked: 0" in page(entries[sources / "b.py"])
    # a record that is not one is skipped, and a replay asks for nothing itself
    (tmp_path / "bad.json").write_text('{"not": "a record"}', encoding="utf-8")
    assert svg.replay_mathtext(tmp_path / "bad.json", tmp_path / "missing.json", record) == count
    assert svg._parsed == {}


def test_the_downloaded_notebook_is_the_same_from_a_warm_kernel(tmp_path, pool):
    sources = tmp_path / "src"
    source(sources, "n", "x = 1 + 1\nx")
    cold = run(sources, tmp_path / "cold")
    pool.prepare(str(sources), cache.dependencies_digest(sources, ROOT))
    pool.refill()
    warm = run(sources, tmp_path / "warm", pool)
    path = sources / "n.py"
    assert cache.notebook(warm[path]).read_bytes() == cache.notebook(cold[path]).read_bytes()
    nb = json.loads(cache.notebook(warm[path]).read_text())
    assert [c.get("execution_count") for c in nb["cells"] if c["cell_type"] == "code"] == [1]


def test_ready_kernels_of_an_other_engine_are_stopped(tmp_path, pool):
    sources = tmp_path / "src"
    source(sources, "s", "pass")
    pool.prepare(str(sources), "engine-before")
    pool.refill()
    kernels = [pool._call(_result(t)) for t in list(pool.ready)]
    assert kernels and all(k.key == (str(sources), "engine-before") for k in kernels)
    pool.prepare(str(sources), "engine-after")  # what run_sources does after an edit of src/mdof
    assert pool.ready == []
    assert all(not pool._call(k.km.is_alive()) for k in kernels)


async def _result(task):
    return await task


@pytest.mark.parametrize("stem", ["bad", "noisy", "warns"])
def test_a_failing_source_says_the_same_in_a_warm_kernel(tmp_path, pool, stem):
    """The cold build of one source launches its kernel from nothing (no zygote for one source);
    the preview's warm kernel is a fork of its pool's zygote (mdof.report.zygote): one message."""
    sources = tmp_path / "failing"
    sources.mkdir()
    shutil.copy(FIXTURES / "failing" / f"{stem}.py", sources)
    messages = []
    for cache_dir, p in [(tmp_path / "cold", None), (tmp_path / "warm", pool)]:
        if p is not None:
            p.prepare(str(sources), cache.dependencies_digest(sources, ROOT))
            p.refill()
        with pytest.raises(BuildError) as exc:
            run(sources, cache_dir, p)
        messages.append(str(exc.value))
    assert pool.zygote is not None and pool.zygote.failure is None  # the warm one was forked
    assert messages[0] == messages[1]
    assert f"failing/{stem}.py: cell 2" in messages[0] and "Traceback" not in messages[0]


def test_stored_derivations_print_the_same_as_fresh_ones(tmp_path, monkeypatch):
    import sympy as sp

    import mdof

    model = ROOT / "derivations" / "systems" / "sistema_2.yaml"
    monkeypatch.setenv(cache.ENV_DERIVED, str(tmp_path / "store"))
    monkeypatch.setenv(cache.ENV_DERIVED_KEY, "digest")
    stored = cache.derived(model)  # derives and stores
    (file,) = (tmp_path / "store").glob("sistema_2-*.pickle")
    loaded = cache.derived(model)  # loads
    assert loaded is not stored
    fresh = mdof.derive(model)
    for d in (stored, loaded):
        names = d.model.symbol_names
        assert sp.latex(d.linear.M, symbol_names=names) == sp.latex(fresh.linear.M, symbol_names=names)
        assert sp.latex(d.linear.K, symbol_names=names) == sp.latex(fresh.linear.K, symbol_names=names)
        assert d.agreement.checks == fresh.agreement.checks and d.agreement.identity == fresh.agreement.identity
        assert list(map(str, d.fbd.reactions)) == list(map(str, fresh.fbd.reactions))
    monkeypatch.setenv(cache.ENV_DERIVED_KEY, "an edited engine")
    cache.derived(model)
    assert not file.exists()  # replaced, not kept beside the new one


#: A bob on a link above its pivot, no spring: its ``analysis:`` reads, and its results page
#: fails when the modes find the equilibrium unstable (after its first pages were built).
INVERTED = """\
name: inverted
title: {es: "Péndulo invertido", en: "Inverted pendulum"}
parameters: {m: {latex: m}, L: {latex: L}, g: {latex: g}}
coordinates: {theta: {latex: \\theta}}
gravity: g
bodies:
  bob: {mass: m, position: ["L*sin(theta)", "L*cos(theta)"], shape: {type: bob}}
points:
  O: {at: [0, 0]}
joints:
  T: {type: link, body: bob, at: O}
analysis:
  values: {m: 1 kg, L: 0.5 m, g: 9.81 m/s^2}
  initial: {theta: 0.1}
  duration: 2
"""


def test_the_preview_rebuilds_the_bytes_of_a_cold_build_and_restarts_for_a_new_engine(tmp_path, monkeypatch, capfd):
    sources, docs = tmp_path / "sources", tmp_path / "docs"
    shutil.copytree(FIXTURES / "sources", sources)
    shutil.copytree(FIXTURES / "docs", docs)
    (docs / "about").mkdir()
    for lang in ("es", "en"):  # what a generated chapter links to (the real site's comparison.py makes it)
        (docs / "about" / f"checks.{lang}.md").write_text("# Checks\n", encoding="utf-8")
    extra = ["--sources", str(sources), "--docs", str(docs), "--config", str(FIXTURES / "mkdocs.yml"),
             "--site", str(tmp_path / "preview" / "site"), "--build", str(tmp_path / "preview" / "build"),
             "--figures", str(tmp_path / "preview" / "figures")]
    digests = iter(["an engine from before the edit"])
    real = serve.engine_digest
    monkeypatch.setattr(serve, "engine_digest", lambda: next(digests, None) or real())
    builder = serve.Builder(ROOT, extra, warm=1)
    try:
        assert "error" not in builder.info
        # the build server was started for another engine: it asks to be replaced, and the
        # fresh one builds
        assert builder.build()
        assert "the engine changed" in capfd.readouterr().out
        demo = sources / "demo.py"
        demo.write_text(demo.read_text(encoding="utf-8").replace("La ecuación", "La ecuación editada"), encoding="utf-8")
        assert builder.build() and builder.rebuilt  # in a warm kernel of the same build server
        assert "the engine changed" not in capfd.readouterr().out
        # a new model file: its pages and figures join the site's files, which change no other
        # page's links (those pages' conversions are reused: mdof.report.engine.Looked); its
        # first pages are in place before its last one (mdof.report.first_pages)
        (sources / "systems").mkdir()
        shutil.copy(ROOT / "tests" / "fixtures" / "systems" / "simple_pendulum.yaml", sources / "systems")
        shown: list[str] = []
        assert builder.build(shown.extend) and builder.rebuilt
        assert shown == ["simple_pendulum"]
        # a new model file whose last page fails (an unstable analysis:): its first pages were
        # shown, and the failed build puts the site from before it back
        before = tree(tmp_path / "preview" / "site")
        (sources / "systems" / "inverted.yaml").write_text(INVERTED, encoding="utf-8")
        shown.clear()
        assert not builder.build(shown.extend)
        assert shown == ["inverted"]
        assert "inverted.yaml: analysis.values: the stiffness matrix is not positive semi-definite" in capfd.readouterr().err
        assert tree(tmp_path / "preview" / "site") == before
        (sources / "systems" / "inverted.yaml").unlink()
        assert builder.build() and not builder.rebuilt  # the site from before is the site of these sources
    finally:
        builder.stop()
    assert not builder.process.is_alive()
    cold = run_builder(tmp_path / "cold", sources, docs=docs)
    assert cold.returncode == 0, cold.stderr
    preview = tree(tmp_path / "preview" / "site")
    assert "editada" in preview["fbd/sistema_1.html"].decode()
    assert "fbd/simple_pendulum.html" in preview and "en/lagrange/simple_pendulum.html" in preview
    assert preview == tree(tmp_path / "cold" / "site")


# --- the preview's HTTP server (serve.Server, serve.handler) over a small site of its own ---------

PAGE = b"<!doctype html><html><body><p>Sistema 1</p></body></html>"


@pytest.fixture
def site(tmp_path):
    """A site as the builder writes it (pages, a folder of downloads, assets, an English home),
    beside a file outside it and links that lead out of it."""
    root = tmp_path / "site"
    for name, data in {"index.html": PAGE, "fbd/sistema_1.html": PAGE, "en/index.html": PAGE,
                       "downloads/sistema_1.zip": b"PK\x03\x04 zip", "assets/javascripts/bundle.js": b"var b;",
                       "assets/stylesheets/main.css": b"p{}", "figures/sistema_1/fbd.svg": b"<svg/>"}.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_bytes(data)
    (tmp_path / "secret.txt").write_bytes(b"outside the site")
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "elsewhere" / "index.html").write_bytes(b"outside the site")
    (root / "out.txt").symlink_to(tmp_path / "secret.txt")
    (root / "out").symlink_to(tmp_path / "elsewhere")
    (root / "inside.html").symlink_to(root / "fbd" / "sistema_1.html")  # a link within the site is served
    return root


#: How often a test's server looks whether it is asked to stop (``serve_forever``'s poll): its
#: default, half a second, was the wait of every test's teardown (0.5 s × 20 tests of a worker).
STOP_POLL = 0.02


@pytest.fixture
def preview(site):
    """The preview's server over ``site`` on 127.0.0.1 at a free port: (port, its State)."""
    import threading

    state = serve.State()
    state.version = 7
    httpd = serve.Server(("127.0.0.1", 0), serve.handler(site, state))
    threading.Thread(target=httpd.serve_forever, kwargs={"poll_interval": STOP_POLL}, daemon=True).start()
    yield httpd.server_address[1], state
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture
def server(preview):
    return preview[0]


def ask(port: int, request: bytes, timeout: float = 30) -> tuple[int | None, bytes, bytes]:
    """Send ``request`` as it is (no client library tidies it) and read the whole answer:
    its status (None when none came), its head and its body."""
    import socket

    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
        s.sendall(request)
        answer = b""
        while chunk := s.recv(65536):
            answer += chunk
    head, _, body = answer.partition(b"\r\n\r\n")
    status = int(head.split()[1]) if head.startswith(b"HTTP/1.") else None
    return status, head, body


def get(port: int, target: bytes, method: bytes = b"GET") -> tuple[int | None, bytes, bytes]:
    return ask(port, method + b" " + target + b" HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")


def test_the_preview_answers_200_parallel_requests(server, site):
    import threading
    import time
    from concurrent.futures import ThreadPoolExecutor, wait

    files = [b"/fbd/sistema_1.html", b"/assets/javascripts/bundle.js", b"/assets/stylesheets/main.css",
             b"/figures/sistema_1/fbd.svg", b"/downloads/sistema_1.zip"]
    count = 200
    together = threading.Barrier(count)

    def one(i):
        together.wait(timeout=30)  # all connect at once, as a burst of a browser's requests does
        return get(server, files[i % len(files)])

    started = time.monotonic()
    with ThreadPoolExecutor(count) as pool:
        futures = [pool.submit(one, i) for i in range(count)]
        done, late = wait(futures, timeout=60)
    elapsed = time.monotonic() - started
    assert not late, f"{len(late)} of {count} requests unanswered after 60 s"
    answers = [f.result() for f in futures]
    assert [status for status, _, _ in answers] == [200] * count
    for i, (_, _, body) in enumerate(answers):
        expected = (site / files[i % len(files)].decode()[1:]).read_bytes()
        assert body.startswith(expected[:-len(b"</body></html>")] if expected == PAGE else expected)
    print(f"{count} parallel requests answered in {elapsed:.2f} s")  # for the record (-s), not a bound


@pytest.mark.parametrize("target, reason", [
    (b"/fbd/sistema\x00_1.html", b"NUL"),
    (b"/fbd/sistema_1.html%00.js", b"NUL"),
    (b"/fbd/%0a/x", b"control character"),
    (b"/fbd/sistema_1%zz.html", b"percent-escape"),
    (b"/fbd/sistema_1%2.html", b"percent-escape"),
    (b"/%ff%fe", b"not UTF-8"),
    (b"http://127.0.0.1/index.html", b"not a path"),
])
def test_a_malformed_path_is_400_with_one_line_and_no_traceback(server, capfd, target, reason):
    status, head, _ = get(server, target)
    assert status == 400 and reason in head
    err = capfd.readouterr().err
    assert "Traceback" not in err and len(err.splitlines()) == 1 and "400" in err


@pytest.mark.parametrize("request_line", [
    b"\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\r\n\r\n",  # a TLS hello sent to http://
    b"GET /\r\n\r\n",  # HTTP/0.9: no version, no headers
    b"GET / HTTP/1.1 extra\r\n\r\n",
    b"GET / HTTP/x.y\r\n\r\n",
])
def test_a_malformed_request_is_400_with_a_status_line(server, capfd, request_line):
    status, _, _ = ask(server, request_line)
    assert status == 400
    err = capfd.readouterr().err
    assert "Traceback" not in err and len(err.splitlines()) == 1


def test_an_overlong_path_is_414_and_a_long_name_404(server, capfd):
    assert get(server, b"/" + b"a" * serve.MAX_TARGET)[0] == 414
    assert get(server, b"/index.html?" + b"q" * serve.MAX_TARGET)[0] == 414
    assert ask(server, b"GET /" + b"a" * 70000 + b" HTTP/1.1\r\n\r\n")[0] == 414  # http.server's own bound
    # a name longer than the file system allows (255 bytes), the target under the bound: not there
    assert get(server, b"/" + b"a" * 300 + b".html")[0] == 404
    assert get(server, b"/" + b"/".join([b"a" * 200] * 9))[0] == 404
    err = capfd.readouterr().err
    assert "Traceback" not in err and len(err.splitlines()) == 3  # the 414s; a missing file is ordinary


@pytest.mark.parametrize("folder", [b"/downloads/", b"/assets/", b"/assets/javascripts/", b"/figures/sistema_1/",
                                    b"/downloads", b"/fbd/"])
def test_no_folder_is_listed(server, folder):
    for method in (b"GET", b"HEAD"):
        status, _, body = get(server, folder, method)
        assert status == 404
        assert b"sistema_1" not in body and b"bundle" not in body and b"Directory listing" not in body


def test_a_folder_with_an_index_is_its_page(server):
    status, head, _ = get(server, b"/en")
    assert status == 301 and b"\r\nLocation: /en/\r\n" in head  # so that the page's relative links resolve
    status, head, _ = get(server, b"/en?x=1")
    assert status == 301 and b"\r\nLocation: /en/?x=1\r\n" in head
    for target in (b"/en/", b"/", b"/./en/./"):
        status, _, body = get(server, target)
        assert status == 200 and b"<p>Sistema 1</p>" in body


def test_nothing_outside_the_site_is_served(server, site):
    outside = site.parent / "secret.txt"
    targets = [b"/../secret.txt", b"/fbd/../../secret.txt", b"/%2e%2e/secret.txt", b"/%2E%2E%2Fsecret.txt",
               b"/fbd/%2e%2e/%2e%2e/secret.txt", b"/..%2fsecret.txt", str(outside).encode(),
               b"/" + str(outside).encode(), b"//" + str(outside).encode(), b"/out.txt", b"/out", b"/out/",
               b"/out/index.html", b"/%2e%2e/site/index.html", b"/.%2e/secret.txt"]
    for target in targets:
        status, _, body = get(server, target)
        assert status in (400, 404), target
        assert b"outside the site" not in body, target
    status, _, body = get(server, b"/inside.html")  # a link that stays inside is followed
    assert status == 200 and b"<p>Sistema 1</p>" in body


def test_pages_get_the_livereload_script_and_files_stay_as_built(server, site):
    status, head, body = get(server, b"/fbd/sistema_1.html")
    assert status == 200 and b"Cache-Control: no-store" in head
    assert body == PAGE.replace(b"</body>", serve.SCRIPT + b"</body>")
    assert (site / "fbd" / "sistema_1.html").read_bytes() == PAGE  # the script is added on the way out only
    status, head, body = get(server, b"/fbd/sistema_1.html", b"HEAD")
    assert status == 200 and body == b"" and f"Content-Length: {len(PAGE) + len(serve.SCRIPT)}".encode() in head
    status, head, body = get(server, b"/__livereload")
    assert status == 200 and body == b"7" and b"no-store" in head
    status, head, body = get(server, b"/figures/sistema_1/fbd.svg")
    assert status == 200 and body == b"<svg/>" and b"image/svg+xml" in head and b"no-store" in head


def test_the_livereload_answers_when_a_build_replaces_the_pages(preview, monkeypatch):
    """``/__livereload`` answers at once without the page's number or with an old one, and
    with the page's own number only once another build is in place (the page reloads then,
    not at its next poll), or after the hold (the number again)."""
    import threading

    port, state = preview
    assert get(port, b"/__livereload")[2] == b"7" and get(port, b"/__livereload?v=6")[2] == b"7"
    answered: list[tuple[bytes, bool]] = []
    rebuilt = threading.Event()
    asking = threading.Thread(target=lambda: answered.append((get(port, b"/__livereload?v=7")[2], rebuilt.is_set())))
    asking.start()
    time.sleep(0.3)
    assert answered == []  # still held: no build since the page's
    rebuilt.set()
    state.version += 1  # what main() does after a good rebuild
    asking.join(timeout=30)
    assert answered == [(b"8", True)]
    monkeypatch.setattr(serve, "HOLD_SECONDS", 0.2)
    assert get(port, b"/__livereload?v=8")[2] == b"8"  # the hold over, the same number
    assert get(port, b"/__livereload?v=8", b"HEAD")[0] == 200  # a HEAD is never held


def test_a_client_that_sends_nothing_loses_its_connection_and_others_are_answered(site, monkeypatch, capfd):
    import socket
    import threading

    monkeypatch.setattr(serve, "CONNECTION_SECONDS", 0.5)
    httpd = serve.Server(("127.0.0.1", 0), serve.handler(site, serve.State()))
    threading.Thread(target=httpd.serve_forever, kwargs={"poll_interval": STOP_POLL}, daemon=True).start()
    try:
        port = httpd.server_address[1]
        with socket.create_connection(("127.0.0.1", port), timeout=30) as idle, \
             socket.create_connection(("127.0.0.1", port), timeout=30) as slow:
            slow.sendall(b"GET /index.html HTTP/1.1\r\n")  # a request line, then no headers
            assert get(port, b"/index.html")[0] == 200  # while those two hold their threads
            assert idle.recv(100) == b""  # closed by the server, well before the 30 s of this socket
            assert slow.recv(100) == b""
    finally:
        httpd.shutdown()
        httpd.server_close()
    err = capfd.readouterr().err
    assert "Traceback" not in err
    assert [line for line in err.splitlines() if "timed out" in line] == [
        'serve: 127.0.0.1 "GET /index.html HTTP/1.1": timed out (a connection is closed after 0.5 s)']


def test_an_open_page_reloads_when_the_build_changes_in_chromium(preview, browser):
    port, state = preview
    answers = []
    page = browser.new_page()  # the run's Chromium (tests/conftest.py)
    try:
        page.on("response", lambda r: answers.append((r.status, r.url)))
        page.goto(f"http://127.0.0.1:{port}/fbd/sistema_1.html", wait_until="load")
        page.wait_for_function("() => performance.getEntriesByName(location.origin + '/__livereload').length > 0",
                               timeout=20000)  # the script asks, and has the build's number
        page.evaluate("window.before = true")
        state.version += 1  # what main() does after a good rebuild
        page.wait_for_function("() => window.before === undefined", timeout=20000)  # a fresh page
        assert page.inner_text("p") == "Sistema 1"
    finally:
        page.close()
    assert answers and all(status == 200 for status, _ in answers), answers
    assert sum(url.endswith("/fbd/sistema_1.html") for _, url in answers) >= 2


# --- the pages the site engine converted, reused by the build server's next build ---------------

RENDER_PROBE = r"""
import inspect, json, logging, shutil, sys
from pathlib import Path
from mdof.report import engine as engines, site

engine = engines.named(sys.argv[1])
tmp = Path(sys.argv[2])
Page = engine.module("structure.pages").Page
code = inspect.getsource(Page.render)
relies = {"render": "render" in vars(Page),
          **{name: f"self.{name} =" in code for name in
             ("content", "toc", "_title_from_render", "present_anchor_ids", "links_to_anchors")}}
docs, config = tmp / "docs", tmp / "mkdocs.yml"
docs.mkdir()
(docs / "index.md").write_text("# Home\n\nSee [the second](second.md#twice) and [a third](third.md).\n")
(docs / "second.md").write_text("# Second\n\n## Twice\n\n## Twice\n\nBack [home](index.md#home).\n")
config.write_text("site_name: probe\ntheme: material\nuse_directory_urls: false\nmarkdown_extensions:\n  - toc:\n      permalink: true\n"
                  "validation:\n  links:\n    not_found: warn\n    anchors: warn\n")
converted = []
real = Page.render
def counted(self, config, files):
    converted.append(self.file.src_uri)
    return real(self, config, files)
Page.render = counted
Index = engines._search_index()
indexed = []
real_add = Index.add_entry_from_context
def counted_add(self, page):
    indexed.append(page.file.src_uri)
    return real_add(self, page)
Index.add_entry_from_context = counted_add
# the entries a page adds are those appended to the index's list while it is indexed
relies["index"] = "self.entries = []" in inspect.getsource(Index.__init__) and "self.entries.append(" in inspect.getsource(Index)

def built(name):
    converted.clear()
    indexed.clear()
    out = tmp / name
    with engine.log() as warnings:
        site.run_engine(site.load_config(config, docs, out, False, engine=engine), engine)
    pages = {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*"))
             if p.suffix == ".html" or p.name == "search_index.json"}
    return {"converted": sorted(converted), "indexed": sorted(indexed), "warned": len(warnings), "pages": pages}

first, again = built("first"), built("again")
(docs / "second.md").write_text("# Second\n\n## Twice, edited\n\n## Twice\n\nBack [home](index.md#home).\n")
edited = built("edited")
engines.RenderedPages.kept = {}
cold = built("cold")
print(json.dumps({"relies": relies, "installed_after": Page.render is counted,
                  "first": first["converted"], "again": again["converted"], "edited": edited["converted"],
                  "indexed": [first["indexed"], again["indexed"], edited["indexed"]],
                  "index": "search/search_index.json" in cold["pages"],
                  "warned": [first["warned"], again["warned"], edited["warned"]],
                  "same_again": first["pages"] == again["pages"], "same_cold": edited["pages"] == cold["pages"],
                  "changed": edited["pages"] != first["pages"]}))
"""


@pytest.mark.parametrize("name", ["mkdocs", "properdocs"])
def test_the_build_server_converts_again_only_the_pages_whose_markdown_changed(name, tmp_path):
    """The engine's build reuses a page converted by an earlier build of the process when its
    Markdown, its place and every file's place are the same (mdof.report.engine.rendered_once),
    and its search entries when its HTML is the same (indexed_once): the same bytes, the edited
    page converted and indexed again and giving a cold build's bytes, and a page whose
    conversion warned (a link to a missing page) converted, and warning, every time."""
    import subprocess
    import sys

    result = subprocess.run([sys.executable, "-c", RENDER_PROBE, name, str(tmp_path)], capture_output=True, text=True,
                            cwd=ROOT, timeout=300)
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout.splitlines()[-1])
    assert all(seen["relies"].values()), seen["relies"]  # what the patch reads of the pinned engine's Page
    assert seen["installed_after"]  # put back after each build: the counter installed by the probe is there
    assert seen["first"] == ["index.md", "second.md"]
    assert seen["again"] == ["index.md"]  # it links to a missing page: it warned, so it is not kept
    assert seen["edited"] == ["index.md", "second.md"]
    assert seen["warned"] == [1, 1, 1]
    # the search index (Material's, indexed_once): a page parsed again only when it changed
    # (the unchanged pages' entries reused) and the same index as a cold build's
    # (the page converted again for its warning gave the same HTML: not parsed again)
    assert seen["index"] and seen["indexed"] == [["index.md", "second.md"], [], ["second.md"]]
    assert seen["same_again"] and seen["changed"] and seen["same_cold"]


def test_the_previous_site_is_swapped_out_at_once_and_removed_in_the_background(tmp_path):
    """The preview's swap (site.swap with site.discard_later): the new site is in place and the
    temporary folder's name free when the swap returns; the previous site is gone once the
    thread that removes it ends, nothing left beside them."""
    import threading

    from mdof.report import site

    old, new = tmp_path / "site", tmp_path / ".site.tmp-1"
    for folder, text in [(old, "old"), (new, "new")]:
        (folder / "fbd").mkdir(parents=True)
        (folder / "fbd" / "sistema_1.html").write_text(text)
    site.swap(new, old, site.discard_later)
    assert (old / "fbd" / "sistema_1.html").read_text() == "new" and not new.exists()
    for thread in [t for t in threading.enumerate() if t.name == "mdof-discard"]:
        thread.join(timeout=60)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["site"]


def test_a_page_is_converted_at_every_build_when_an_extension_reads_other_files(tmp_path):
    """rendered_once reuses a conversion only when every Markdown extension is a function of the
    page's text (engine.PURE_EXTENSIONS): the real configuration's are; with pymdownx.snippets,
    whose included file can change under the same text, no page is reused."""
    import shutil

    from mdof.report.engine import ENGINES, _pure

    shutil.copy(ROOT / "mkdocs.yml", tmp_path / "mkdocs.yml")
    (tmp_path / "build" / "docs").mkdir(parents=True)  # the configuration's docs_dir
    config = ENGINES["mkdocs"].load_config(str(tmp_path / "mkdocs.yml"))
    assert _pure(config), config["markdown_extensions"]
    assert not _pure({"markdown_extensions": [*config["markdown_extensions"], "pymdownx.snippets"]})


WARM_PROBE = r"""
import json, sys
from pathlib import Path
from mdof.report import build, serve, engine as engines

root, tmp, warm = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3] == "warm"
extra = ["--sources", str(tmp / "sources"), "--docs", str(tmp / "docs"), "--config", sys.argv[4],
         "--site", str(tmp / "site"), "--build", str(tmp / "build"), "--figures", str(tmp / "figures")]
Page = engines.named().module("structure.pages").Page
converted, warmed = [], []
real = Page.render
def counted(self, config, files):
    converted.append(self.file.src_uri)
    return real(self, config, files)
Page.render = counted
real_warm = build.warm_engine
build.warm_engine = lambda args: warmed.append(real_warm(args) if warm else None)

class Conn:  # the supervisor's side of the pipe: two builds, the page edited between them
    def __init__(self):
        self.asks, self.sent = ["build", "build"], []
    def recv(self):
        if not self.asks:
            raise EOFError
        if len(self.asks) == 1:
            page = tmp / "docs" / "index.es.md"
            page.write_text(page.read_text(encoding="utf-8").replace(*json.loads(sys.argv[5])), encoding="utf-8")
            converted.clear()
        return self.asks.pop(0)
    def send(self, message):  # with whether the build's record was written when it was answered
        self.sent.append([message, (tmp / "build" / "site.stamp").is_file()])

conn = Conn()
serve.build_server(conn, str(root), extra, 0, serve.engine_digest())
from mdof.report import cache
stamp = json.loads((tmp / "build" / "site.stamp").read_text())
print(json.dumps({"answers": conn.sent[1:], "warmed": warmed, "converted": sorted(converted),
                  "reader": "mdof.reader" in sys.modules and "mdof.analysis" in sys.modules,
                  "recorded": stamp["site"] == cache.hash_tree(tmp / "site").hexdigest()}))
"""


#: The edit of the home page the build server's second build finds (the probe makes it).
EDIT = ("Introducción", "Introducción editada")


@pytest.fixture(scope="module")
def built_for_the_server(tmp_path_factory):
    """What the build server of both parameters below starts from, and what its edit must give:
    the fixture sources and docs built by ``make report`` in ``work/``, kept as they were in
    ``made/`` (each test puts them back in ``work/``, at the paths of the build, whose stamps
    name them), and one cold build of the edited docs in ``cold/``. The build and the edit are
    the same for both parameters, and so is the cold build that their edit's bytes must equal:
    built once, not once per parameter."""
    base = tmp_path_factory.mktemp("server")
    work = base / "work"
    for name in ("sources", "docs"):
        shutil.copytree(FIXTURES / name, work / name)
    made = run_builder(work, work / "sources", docs=work / "docs")
    assert made.returncode == 0, made.stderr
    shutil.copytree(work, base / "made")
    page = work / "docs" / "index.es.md"
    page.write_text(page.read_text(encoding="utf-8").replace(*EDIT), encoding="utf-8")
    cold = run_builder(base / "cold", work / "sources", docs=work / "docs")
    assert cold.returncode == 0, cold.stderr
    return base


@pytest.mark.parametrize("warm", ["warm", "cold"])
def test_the_build_server_warms_its_engine_when_its_first_build_finds_nothing_changed(warm, built_for_the_server):
    """make serve after make report: the build server's first build finds nothing changed and
    runs no engine, so its stores are empty; it then builds the staged pages once, its output
    discarded (build.warm_engine), and the first edit converts only the page it changed and the
    print page that holds it (cold, it converts every page) and gives a cold build's bytes, site/ untouched by the warming;
    it answers before it writes the build's record, then writes it; and it has imported the
    model reader for the first edit of a model file."""
    import subprocess
    import sys

    base = built_for_the_server
    work = base / "work"
    shutil.rmtree(work)
    shutil.copytree(base / "made", work)  # as make report left it
    before = tree(work / "site")
    result = subprocess.run([sys.executable, "-c", WARM_PROBE, str(ROOT), str(work), warm,
                             str(FIXTURES / "mkdocs.yml"), json.dumps(EDIT)],
                            capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout.splitlines()[-1])
    # the first build changed nothing; the edit's put a new site in place, and its answer came
    # before its record (the stamps, figures/: serve.recorded), which was written after it
    assert seen["answers"] == [[{"status": 0, "rebuilt": False}, True], [{"status": 0, "rebuilt": True}, False]]
    assert seen["recorded"]
    assert seen["warmed"] == ([True] if warm == "warm" else [None])  # after the first build only
    # the model readers imported after a build (systems.read_models_ahead), though no build read
    # a model file: the first edit of one does not wait for it
    assert seen["reader"]
    if warm == "warm":  # the edited page and, part by part, the print page of its language
        assert set(seen["converted"]) == {"index.es.md", "print.es.md"}
    else:
        assert {"index.en.md", "index.es.md", "print.en.md"} <= set(seen["converted"])
    after = tree(work / "site")
    assert after == tree(base / "cold" / "site") and after != before
    assert not [p.name for p in (work / "build").iterdir() if p.name.startswith(".site.tmp")]


def test_a_save_that_ended_settles_the_quiet_spell_and_a_half_written_file_does_not(tmp_path):
    """The watcher (watchdog's inotify, as make serve follows a folder) says of each edit whether
    its write ended: a file written and closed (its mode set after, as vim does), an atomic
    save's rename and a removal settle it; a file still open for writing, or renamed away as an
    editor's backup, does not, so the builder waits the full quiet spell for it."""
    said: list[bool | None] = []

    class Heard(serve.State):
        def touch(self, settled=False):
            said.append(settled)
            super().touch(settled)

    folder = tmp_path / "systems"
    folder.mkdir()
    model = folder / "m.yaml"
    observer = serve.watch(Heard(), [folder], [], [])

    def last_after(act, ends: bool) -> bool | None:
        """What the watcher said of the last of act()'s events (a folder's own: no say)."""
        said.clear()
        act()
        deadline = time.monotonic() + 10
        while (True not in said if ends else not said) and time.monotonic() < deadline:
            time.sleep(0.005)
        time.sleep(0.2)  # any later event of the act is heard too
        told = [s for s in said if s is not None]
        assert told, "the watcher heard nothing"
        return told[-1]

    def atomic():
        (folder / "m.yaml.tmp").write_text("name: m2\n")
        (folder / "m.yaml.tmp").replace(model)

    try:
        assert last_after(lambda: model.write_text("name: m\n"), ends=True) is True  # written, closed
        # vim's save: written, closed, then its mode set (an attribute's change says nothing)
        assert last_after(lambda: (model.write_text("name: m1\n"), model.chmod(0o644)), ends=True) is True
        assert last_after(atomic, ends=True) is True  # an atomic save: its rename ends it
        # an editor's backup (the file renamed to m.yaml~ before the new one is written) ends nothing
        assert last_after(lambda: model.replace(folder / "m.yaml~"), ends=False) is False
        (folder / "m.yaml~").replace(model)
        with open(model, "w") as handle:
            assert last_after(lambda: (handle.write("name: m3\n"), handle.flush()), ends=False) is False
        assert last_after(model.unlink, ends=True) is True
    finally:
        observer.stop()
        observer.join()


def test_the_quiet_spell_is_short_once_a_write_ended_and_starts_again_with_each_event():
    """:func:`mdof.report.serve.quiet`: the spell it waits for after each event is the settle
    after a write that ended and the full quiet spell otherwise; an event within it starts it
    again, with the spell of its own kind."""
    state = serve.State()
    asked: list[float] = []
    events = iter([(True, False), (True, True), (False, None)])  # (another event came, it settled)

    class Changed:
        def clear(self):
            pass

        def wait(self, spell):
            asked.append(spell)
            came, settled = next(events)
            if came:
                state.settled = settled
            return came

    state.changed = Changed()
    state.settled = True
    serve.quiet(state, quiet_spell=0.15, settle=0.03)
    assert asked == [0.03, 0.15, 0.03]


def test_a_new_chapter_s_first_pages_are_published_once_every_other_source_is_done(tmp_path):
    """mdof.report.first_pages on a real source (the fixtures' demo.py, pages fbd/sistema_1,
    results/index, comparison): its hook fires at the last code cell before its last page; the
    first pages' site is published once the other source is done, with the last page as the
    note under its title; not when the chapter is done before the others, nor for a source whose
    last page's cells are not together."""
    from types import SimpleNamespace

    import nbformat

    from mdof.report import cache
    from mdof.report.first_pages import FirstPages, pending_page
    from mdof.report.sources import Source

    path, other = FIXTURES / "sources" / "demo.py", tmp_path / "other.py"
    systems = {"demo": SimpleNamespace(titles={"es": "Demostración", "en": "Demo"}, stem="demo")}

    def run(pages: list[str] | None = None, chapter_first: bool = False):
        source = Source(path)
        source.pages = pages or source.pages
        published, shown = [], []
        first = FirstPages(systems, tmp_path / "cache", lambda entries: published.append(
            {p: cache.read_pages(e) for p, e in entries.items() if p == path}) or None, shown.extend)
        first.plan([path], [other], {path: tmp_path / "cache" / "demo", other: tmp_path / "cache" / "other"})
        notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(""), *source.nb.cells])
        for number, cell in enumerate(source.nb.cells, 1):
            if cell.cell_type == "code":
                first.hooks(path)["on_cell"](source, number, notebook, tmp_path / "figures")
                assert not published  # the other source still runs
        if chapter_first:
            first.hooks(path)["on_done"]()
        first.hooks(other)["on_done"]()
        first.join()
        assert not (tmp_path / "cache" / ".first" / "demo").exists()  # the first pages' entry goes
        return published, shown

    published, shown = run()
    assert shown == ["demo"] and len(published) == 1
    pages = published[0][path]
    assert pages["comparison"] == pending_page("comparison", systems["demo"].titles, "demo")
    assert "Sistema de prueba" in pages["fbd/sistema_1"]["es"] and "Test system" in pages["fbd/sistema_1"]["en"]
    assert run(chapter_first=True) == ([], [])
    split = Source(path).pages
    split[6] = "comparison"  # the last page's cells: one before results/index, two after
    assert run(pages=split) == ([], [])
