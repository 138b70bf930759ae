"""Logging for rule scripts: everything goes to the rule's log file and, for progress, also to stderr."""

from __future__ import annotations

import logging
import sys
from pathlib import Path


def setup_rule_logging(log_path: str | Path | None, name: str = "bearingrqa") -> logging.Logger:
    """Send the ``bearingrqa`` loggers to ``log_path`` (and stderr); return the named logger."""
    root = logging.getLogger("bearingrqa")
    root.setLevel(logging.INFO)
    root.handlers.clear()
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s", "%Y-%m-%d %H:%M:%S")
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if log_path:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path, mode="w"))
    for handler in handlers:
        handler.setFormatter(fmt)
        root.addHandler(handler)
    logging.captureWarnings(True)
    logger = logging.getLogger(name if name.startswith("bearingrqa") else f"bearingrqa.{name}")

    def log_uncaught(exc_type, exc, tb):  # the error that stops a job also lands in its log file
        logger.error("%s: %s", exc_type.__name__, exc, exc_info=(exc_type, exc, tb))

    sys.excepthook = log_uncaught
    return logger
