"""The app's error: a message and the HTTP status it is sent with.

>>> e = AppError(404, "no agent 'x'")
>>> e.status, str(e)
(404, "no agent 'x'")
"""

from __future__ import annotations

from tutoring.errors import TutoringError

__all__ = ["AppError"]


class AppError(TutoringError):
    """A request the app refuses (``status``: 400 bad input, 403 cross-origin, 404 unknown
    id, 409 not now, 413 too large, 415 not JSON, 422 a turn the agent cannot go on from,
    501 not available)."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status
