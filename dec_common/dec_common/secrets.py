"""Secrets (API keys, passwords): read from an environment variable or a file named by a parameter, never
from a parameter value, so they stay out of `dec param dump`, logs, run folders and bags (no rclpy)."""
from __future__ import annotations

import os
from pathlib import Path


class SecretError(ValueError):
    """No secret where the configuration says to look; the message says where to put it (never a value)."""


def read_secret(what: str, env_name: str = "", file_path: str = "") -> str:
    """The secret from ``$env_name`` (first) or the first line of ``file_path``; '' when neither is set.

    A file that is named but unreadable or empty is an error: the deployment meant to use it.
    """
    if env_name and os.environ.get(env_name, "").strip():
        return os.environ[env_name].strip()
    if not file_path:
        return ""
    path = Path(file_path).expanduser()
    try:
        text = path.read_text().strip()
    except OSError as exc:
        raise SecretError(f"{what}: cannot read the key file {path}: {exc.strerror}") from None
    if not text:
        raise SecretError(f"{what}: the key file {path} is empty")
    return text.splitlines()[0].strip()


def where_to_put(what: str, env_name: str, file_parameter: str) -> str:
    """The message for a missing secret."""
    places = [f"the {env_name} environment variable"] if env_name else []
    places.append(f"a file named by the {file_parameter} parameter")
    return f"no {what}: put it in " + " or ".join(places)


def redact(text: str, *secrets: str) -> str:
    """``text`` with every secret (longer than 3 characters) replaced by '***'."""
    for secret in secrets:
        if secret and len(secret) > 3:
            text = text.replace(secret, "***")
    return text
