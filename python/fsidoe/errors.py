"""The one exception the client raises for what the server (or the way to it) refuses."""

from typing import Any, Dict, Optional


class FsidoeError(Exception):
    """A request the fsidoe server refused, or one that never got an answer.

    Attributes:
        status: the HTTP status (404, 400, 401, ...); None when no answer came (the server is not
            reachable, the connection broke, or the answer was not what the API promises).
        error: the server's message (its body's ``error``), or what went wrong on the way.
        path: where the problem is, as the server names it: a JSON pointer into the request body
            (``/points/3/St``), a query parameter (``?state``), a header (``Authorization``) or the URL
            path of an unknown resource (``/api/campaigns/NAME``).
        body: the whole error body (a campaign's ``issues``, a conflict's ``changed`` paths), empty when
            there was none.
    """

    def __init__(self, status: Optional[int], error: str, path: str,
                 body: Optional[Dict[str, Any]] = None) -> None:
        super().__init__(f"{status if status is not None else 'no answer'}: {error} (at {path})")
        self.status = status
        self.error = error
        self.path = path
        self.body: Dict[str, Any] = dict(body) if body else {}
