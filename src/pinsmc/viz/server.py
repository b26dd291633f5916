"""A meshcat server that listens on the loopback interface only: ``python -m pinsmc.viz.server``.

meshcat 0.3.2's server (``meshcat.servers.zmqserver.ZMQWebSocketBridge``, started by
``meshcat.Visualizer()``) binds its ZMQ socket to ``tcp://127.0.0.1`` but starts its web and websocket
server with tornado's ``Application.listen(port)``, whose default address binds every interface
(``0.0.0.0`` and ``::``): the viewer would be reachable from the network. This bridge is meshcat's own with
that one call given ``address="127.0.0.1"``. Like meshcat's server it prints ``zmq_url=...`` and
``web_url=...`` on its first two lines, then serves until terminated (or, with ``--exit-with-stdin``, until
its standard input closes: :class:`pinsmc.viz.live.LiveServer` gives it a pipe only it holds, so the
server dies with the process that started it, SIGKILL included).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import Any

from pinsmc.lifeline import exit_at_end_of_file
from pinsmc.viz._deps import meshcat

LOOPBACK = "127.0.0.1"


def make_bridge(zmq_port: int | None = None, web_port: int | None = None) -> Any:
    """The meshcat ZMQ/websocket bridge with both sockets on 127.0.0.1 (free ports from 6000, 7000)."""
    meshcat()
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class LoopbackBridge(ZMQWebSocketBridge):  # type: ignore[misc]
        def make_app(self) -> Any:
            app = super().make_app()
            listen = app.listen

            def listen_on_loopback(port: int, address: str | None = None, **kwargs: Any) -> Any:
                return listen(port, address=LOOPBACK, **kwargs)

            app.listen = listen_on_loopback
            return app

    zmq_url = f"tcp://{LOOPBACK}:{int(zmq_port)}" if zmq_port else None
    return LoopbackBridge(zmq_url=zmq_url, host=LOOPBACK, port=web_port)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the server until terminated."""
    parser = argparse.ArgumentParser(prog="python -m pinsmc.viz.server", description=__doc__.splitlines()[0])
    parser.add_argument("--zmq-port", type=int, default=None, help="ZMQ port (default: first free from 6000)")
    parser.add_argument("--web-port", type=int, default=None, help="web port (default: first free from 7000)")
    parser.add_argument("--exit-with-stdin", action="store_true",
                        help="stop when standard input reaches end of file (the parent's pipe: the server then "
                        "dies with the process that started it, however that process dies)")
    args = parser.parse_args(argv)
    if args.exit_with_stdin:
        exit_at_end_of_file(sys.stdin.buffer)
    bridge = make_bridge(args.zmq_port, args.web_port)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
