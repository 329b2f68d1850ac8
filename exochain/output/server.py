"""Live playback of a `Trajectory` on meshcat's own server, on localhost.

`serve` records the chain's scene and animation (`exochain.output.playback.build_animation`),
starts meshcat's server in a subprocess bound to 127.0.0.1 (`PlaybackServer`), sends it the
commands (with the page's stable ids, `exochain.output.playback.Playback.lowered`) and prints
the page's URL; it serves until Ctrl-C, or returns the running server.

The server dies with the process that started it, however that ends (Ctrl-C, SIGTERM,
SIGKILL): on Linux the server asks the kernel for SIGTERM when its parent dies
(``prctl(PR_SET_PDEATHSIG)``, first thing in the server's own process rather than in a
``preexec_fn``, which is unsafe in a process with threads), then checks that its parent is
still the one that started it; on every system it exits within half a second of seeing a
different parent process (the parent died and the server was adopted).
"""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
import time
import weakref
import webbrowser

import meshcat

from exochain.chain import Chain
from exochain.errors import PlaybackError
from exochain.output.playback import build_animation
from exochain.simulation.trajectory import Trajectory


class PlaybackServer:
    """A meshcat server subprocess on localhost (see `serve`); ``close()`` stops it.

    Attributes:
        url: The page to open in a browser.
        zmq_url: The server's command socket.
        process: The server subprocess.
        visualizer: A meshcat ``Visualizer`` connected to it.
    """

    def __init__(self, port: int | None) -> None:
        self.process = subprocess.Popen(
            [sys.executable, "-u", "-c", _SERVER, str(port or 0), str(os.getpid())],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,
        )
        self._finalizer = weakref.finalize(self, _stop, self.process)
        assert self.process.stdout is not None
        with self.process.stdout as out:
            lines = dict(line.strip().partition("=")[::2] for line in iter(out.readline, ""))
            if "web_url" not in lines:
                self._finalizer()
                if port is not None and "in use" in lines.get("error", ""):
                    raise PlaybackError(f"port {port} on 127.0.0.1 is in use; try another")
                reason = lines.get("error") or f"exit code {self.process.returncode}"
                raise PlaybackError(f"the meshcat server did not start: {reason}")
        self.zmq_url, self.url = lines["zmq_url"], lines["web_url"]
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL too
            self.visualizer = meshcat.Visualizer(zmq_url=self.zmq_url)

    def close(self) -> None:
        """Disconnect and stop the server subprocess; closing twice is harmless."""
        if self._finalizer.alive and hasattr(self, "visualizer"):
            self.visualizer.window.zmq_socket.close(linger=0)
        self._finalizer()

    def __enter__(self) -> PlaybackServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def serve(
    chain: Chain,
    traj: Trajectory,
    *,
    port: int | None = None,
    fps: float = 30.0,
    speed: float = 1.0,
    open_browser: bool = False,
    block: bool = True,
    loop: bool = True,
) -> PlaybackServer:
    """Play ``traj`` on a meshcat server on localhost and print its URL.

    Args:
        chain: The chain the trajectory was recorded on.
        traj: A single-run trajectory of ``chain``.
        port: The web port (None: meshcat's first free port from 7000).
        fps: Playback frame rate, 1 to 120.
        speed: Simulation seconds per playback second.
        open_browser: Open the URL in the default browser.
        block: Serve until interrupted (Ctrl-C), then stop the server; else return at once.
        loop: Repeat the animation (else play it once).

    Returns:
        The `PlaybackServer`, already closed if ``block``; else ``close()`` it when done.

    Raises:
        PlaybackError: Bad input (see `build_animation`), ``port`` is taken, or the server
            cannot start or exits.
    """
    if port is not None and (type(port) is not int or not 1 <= port <= 65535):
        raise PlaybackError(f"port={port!r}: accepted: None or an integer in [1, 65535]")
    playback = build_animation(chain, traj, fps=fps, speed=speed)
    server = PlaybackServer(port)
    try:
        for command in playback.lowered(loop=loop):
            server.visualizer.window.send(_Lowered(command))
        print(f"meshcat playback of {chain.name}: {server.url}", flush=True)
        if open_browser:
            webbrowser.open(server.url, new=2)
        while block and server.process.poll() is None:
            time.sleep(0.2)
        if block:
            raise PlaybackError(f"the meshcat server exited (code {server.process.returncode})")
    except KeyboardInterrupt:
        pass
    except BaseException:
        server.close()
        raise
    if block:
        server.close()
    return server


class _Lowered:
    """A command already lowered (`Playback.lowered`), as meshcat's ``window.send`` takes it."""

    def __init__(self, data: dict) -> None:
        self.data = data

    def lower(self) -> dict:
        return self.data


# meshcat's own server with the web port chosen, on localhost only (meshcat listens on every
# interface), and the zmq port left to the OS; it dies with its parent (argv[2], see above).
_SERVER = """
import os, sys
parent = int(sys.argv[2])
if sys.platform.startswith("linux"):
    import ctypes, signal
    ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM))  # 1: PR_SET_PDEATHSIG
if os.getppid() != parent:
    sys.exit("error=the process that started the server has exited")
import tornado.ioloop, tornado.web, zmq
from meshcat.servers.zmqserver import ZMQWebSocketBridge
listen = tornado.web.Application.listen
tornado.web.Application.listen = lambda app, port, **kw: listen(app, port, "127.0.0.1", **kw)
try:
    bridge = ZMQWebSocketBridge(zmq_url="tcp://127.0.0.1:*", port=int(sys.argv[1]) or None)
except OSError as exc:
    sys.exit("error=" + (exc.strerror or str(exc)))
print("zmq_url=" + bridge.zmq_socket.getsockopt_string(zmq.LAST_ENDPOINT))
print("web_url=" + bridge.web_url, flush=True)
os.dup2(os.open(os.devnull, os.O_WRONLY), 1)
os.dup2(1, 2)
def watch():
    if os.getppid() != parent:
        os._exit(0)
tornado.ioloop.PeriodicCallback(watch, 500).start()
try:
    bridge.run()
except KeyboardInterrupt:
    pass
"""


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=5)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
