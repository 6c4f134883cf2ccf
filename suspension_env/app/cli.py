"""The ``suspension-env app`` subcommand: serve the interactive analysis page on localhost."""

from __future__ import annotations

import argparse
import logging
from typing import Any

from ..cli_types import int_at_least, positive_float
from ..extras import require_extra

_port = int_at_least(1, 65535, "a TCP port number")
_seconds = positive_float("seconds")


def add_app_parser(subparsers: Any) -> None:
    """Add the ``app`` subcommand to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    p = subparsers.add_parser(
        "app",
        help="serve the interactive suspension analysis page (quarter, half and full car) on localhost",
        description="Serve the interactive analysis page: presets and vehicle inputs (kg, N/mm, N s/mm), the seat, "
                    "road profile (bump, pothole, step, sine under both or one side of the car, ISO 8608 class), "
                    "speed in km/h; the animation (side view, and a rear view of a car that rolls), the response "
                    "over time, the transmissibility, the results panel, and skyhook, groundhook, LQR and pretrained "
                    "policies against passive on the same road. Every number is computed by the package. Needs the "
                    "'app' extra (pip install 'suspension-env[app]').",
    )
    p.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default: %(default)s, this machine only; the page has no "
                        "authentication, so any other address lets anyone who reaches it use this machine's CPU)")
    p.add_argument("--port", type=_port, default=8050, help="TCP port (default: %(default)s)")
    p.add_argument("--debug", action="store_true",
                   help="Dash debug mode (its development server: reloader, error pop-ups in the page)")
    p.add_argument("--analysis-timeout", type=_seconds, default=None, metavar="SECONDS",
                   help="seconds a request waits for its analysis before the page says it took too long (default: "
                        "the environment variable SUSPENSION_ENV_APP_TIMEOUT, else 120 s; raise it on a busy "
                        "machine, where the first analysis, which loads the pretrained policies, takes longest)")
    p.set_defaults(func=cmd_app)


def cmd_app(args: argparse.Namespace) -> int:
    require_extra("the app", "app")
    from .server import serve  # noqa: PLC0415
    from .service import timeout_from_env  # noqa: PLC0415

    timeout = timeout_from_env() if args.analysis_timeout is None else args.analysis_timeout  # ValueError: exit 2

    logging.basicConfig(format="%(asctime)s %(name)s %(levelname)s: %(message)s")
    logging.getLogger("suspension_env.app").setLevel(logging.INFO)  # one line per analysis computed
    # waitress warns of every request that waits for a thread; the app's own bound keeps those waits short
    logging.getLogger("waitress.queue").setLevel(logging.ERROR)
    serve(args.host, args.port, args.debug, timeout=timeout)
    return 0
