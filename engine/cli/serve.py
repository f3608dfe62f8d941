"""``manip serve``: the HTTP JSON service (engine/service.py) on uvicorn, in the foreground until
Ctrl-C."""

from __future__ import annotations

import json
import os
import signal
import sys

from ..errors import KBError


def cmd_serve(args) -> int:
    """Serve until stopped; says where on standard error (``--json``: on standard output)."""
    import uvicorn

    from ..service import API_VERSION, Settings

    if not 0 < args.port < 65536:
        raise KBError(f"--port must be between 1 and 65535, got {args.port}")
    if args.workers < 1:
        raise KBError(f"--workers must be at least 1, got {args.workers}")
    settings = Settings(args.kb.resolve() if args.kb else None, args.db.resolve() if args.db else None,
                        args.cache_dir.resolve() if args.cache_dir else None, cache=not args.no_cache,
                        user_rules=args.allow_user_rules)
    os.environ.update(settings.environment())   # the worker processes read their settings from it
    url = f"http://{args.host}:{args.port}"
    where = {"url": f"{url}/{API_VERSION}/", "openapi": f"{url}/{API_VERSION}/openapi.json", "workers": args.workers}
    if args.json:
        print(json.dumps(where), flush=True)
    else:
        print(f"manip serve: {where['url']} ({args.workers} worker{'s' if args.workers > 1 else ''}; "
              f"OpenAPI schema at {where['openapi']}; Ctrl-C stops)", file=sys.stderr, flush=True)
    # uvicorn shuts down gracefully on SIGTERM, then raises it again under the handler it found:
    # Python's default, death by the signal, skips the exit handlers, and the fork server's
    # temporary folder (multiprocessing removes it at exit) was left behind by every service
    # that grounded a user's rules. Under this handler that last SIGTERM is a normal exit.
    signal.signal(signal.SIGTERM, _exit_terminated)
    uvicorn.run("engine.service:app_from_environment", factory=True, host=args.host, port=args.port,
                workers=args.workers, log_level="warning")
    return 0


def _exit_terminated(number, _frame) -> None:
    """SIGTERM ends the process as a normal exit (its exit handlers run), with the status a shell
    gives a command ended by it, 128 + 15."""
    raise SystemExit(128 + number)
