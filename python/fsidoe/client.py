"""The REST API of `fsidoe serve` (its OpenAPI document: GET /api/openapi.json) from Python."""

from __future__ import annotations

import http.client
import ipaddress
import json
import math
import numbers
import urllib.error
import urllib.parse
import urllib.request
from dataclasses import dataclass
from typing import Any, Dict, Iterable, Iterator, List, Mapping, Optional, Sequence, Union

from fsidoe.errors import FsidoeError
from fsidoe.events import Event, parse_events

try:  # optional: predictions come as numpy arrays when it is there, lists otherwise
    import numpy as _np
except ImportError:  # pragma: no cover - depends on the machine
    _np = None

# Where the server's OpenAPI document states how many points one predict request may hold.
_PREDICT_ROUTE = "/api/campaigns/{name}/surrogates/{objective}/predict"
# The server sends a comment at least every 10 s: a stream quiet for this long is broken.
_STREAM_TIMEOUT_S = 30.0

Points = Union[Mapping[str, Sequence[float]], Iterable[Mapping[str, float]], Any]


@dataclass(frozen=True)
class Prediction:
    """An objective predicted by a campaign's surrogate, one value per point in the order asked.

    ``mean``, ``uncertainty`` and each of ``members`` are numpy arrays when numpy is importable, lists of
    floats otherwise; a value the server could not give (not finite) is NaN.

    Attributes:
        campaign, objective: what was predicted.
        version: the surrogate version that predicted every point.
        mean: the weighted ensemble's prediction.
        uncertainty: the members' weighted spread around it.
        members: each member's prediction, by the member's name (KRG, PRS, SVR1, ...).
        extrapolation: the points outside the design box: ``{"point": index, "variables": [names]}``.
    """

    campaign: str
    objective: str
    version: int
    mean: Any
    uncertainty: Any
    members: Dict[str, Any]
    extrapolation: List[Dict[str, Any]]


class Client:
    """A connection to one fsidoe server.

    Args:
        url: the server, as `fsidoe serve` prints it (``http://127.0.0.1:8080``).
        token: the bearer token (``fsidoe token --db STORE`` prints it); needed to submit, cancel, pause,
            resume and retry, and for everything on a server started with ``--token-for-reads``.
        timeout: seconds to wait for an answer (the event stream waits at least 30 s for its next line).
        max_body_bytes: the largest predict request body sent; larger batches are split. The server
            refuses bodies over 32 MiB by default.

    Every method raises FsidoeError for what the server refuses (with its status, message and path) and
    for a server that cannot be reached (status None). Proxies from the environment (http_proxy) are used,
    except for a loopback address, which no proxy can mean.
    """

    def __init__(self, url: str, token: Optional[str] = None, timeout: float = 60.0,
                 max_body_bytes: int = 16 << 20) -> None:
        parts = urllib.parse.urlsplit(url)
        if parts.scheme not in ("http", "https") or not parts.hostname:
            raise ValueError(f"url {url!r}: expected http://HOST:PORT (as `fsidoe serve` prints it)")
        self.url = url.rstrip("/")
        self.token = token
        self.timeout = timeout
        self.max_body_bytes = max_body_bytes
        handlers = [urllib.request.ProxyHandler({})] if _is_loopback(parts.hostname) else []
        self._opener = urllib.request.build_opener(*handlers)
        self._predict_limit: Optional[int] = None

    def __repr__(self) -> str:
        return f"Client({self.url!r}, token={'...' if self.token else None})"

    # Reading.

    def campaigns(self) -> List[Dict[str, Any]]:
        """Every campaign: name, state, created_at and counts per point state."""
        return self._json("GET", "/api/campaigns")["campaigns"]

    def campaign(self, name: str) -> Dict[str, Any]:
        """One campaign: its normalized spec, counts per point state, eta_s, mean_wall_s and last_event
        (the newest event id: ``events(name, after=last_event)`` follows it from there)."""
        return self._json("GET", _campaign_path(name))

    def points(self, name: str, state: Optional[str] = None, role: Optional[str] = None,
               as_frame: bool = False) -> Any:
        """The campaign's points, optionally only those in `state` (pending, running, done, failed,
        timeout, cancelled) or of `role` (train, test).

        A list of dicts (id, role, origin, state, attempts, scaled, physical, nondim, objectives, wall_s,
        warnings, progress), or with `as_frame` a pandas DataFrame indexed by id whose nested members are
        columns named ``physical.St``, ``objectives.thrust``, ...
        """
        query = {k: v for k, v in (("state", state), ("role", role)) if v is not None}
        rows = self._json("GET", _campaign_path(name) + "/points", query)["points"]
        if not as_frame:
            return rows
        pandas = _pandas()
        frame = pandas.json_normalize(rows, sep=".") if rows else pandas.DataFrame(columns=["id"])
        return frame.set_index("id")

    def point(self, name: str, point: str) -> Dict[str, Any]:
        """One point with every attempt (exit code, message, stderr tail) and its result."""
        return self._json("GET", _point_path(name, point))

    def history(self, name: str, point: str, as_frame: bool = False) -> Any:
        """A done point's time histories (t, C_T, C_L, tip deflection, ...): a dict of columns by name
        (values that are not finite numbers are None), or with `as_frame` a pandas DataFrame."""
        body = self._json("GET", _point_path(name, point) + "/history")
        if not as_frame:
            return body["columns"]
        return _pandas().DataFrame({n: body["columns"][n] for n in body["names"]}, dtype=float)

    def validation(self, name: str, objective: Optional[str] = None) -> Dict[str, Any]:
        """How far to trust the surrogates: per objective the members' RMS PRESS and weights, the test
        points' errors and the training points' leave-one-out predictions (fitted first where needed).
        With `objective`, only that one."""
        query = {"objective": objective} if objective is not None else None
        return self._json("GET", _campaign_path(name) + "/validation", query)

    def predict(self, name: str, objective: str, points: Points,
                batch_size: Optional[int] = None) -> Prediction:
        """Predicts `objective` with the campaign's surrogate at `points` (physical values of every
        design variable).

        `points` is a list of dicts ({"St": 0.2, "h_s_star": 1e-3}), a dict of equally long columns
        ({"St": [...], "h_s_star": [...]}, numpy arrays welcome) or a pandas DataFrame. They are sent in
        batches of at most the server's limit (its OpenAPI document's, 100 000) or `batch_size`, and of
        at most max_body_bytes; an error names the point by its index in `points` (/points/INDEX/VAR).
        Raises FsidoeError also when the surrogate was refitted between two batches (the campaign is
        still running): predict again.
        """
        rows = _rows(points)
        if not rows:
            raise ValueError("predict: no points")
        limit = batch_size if batch_size is not None else self._server_predict_limit()
        if limit < 1:
            raise ValueError(f"predict: batch_size {limit} (expected 1 or more)")
        path = _campaign_path(name) + "/surrogates/" + _quote(objective) + "/predict"
        mean: List[float] = []
        uncertainty: List[float] = []
        members: Dict[str, List[float]] = {}
        extrapolation: List[Dict[str, Any]] = []
        version: Optional[int] = None
        for offset, body in self._batches(rows, limit):
            try:
                answer = self._json("POST", path, body=body)
            except FsidoeError as e:
                raise _shifted(e, offset) from None
            if version is not None and answer["version"] != version:
                raise FsidoeError(None, f"the surrogate of {objective!r} changed from version {version} to "
                                  f"{answer['version']} between two batches (the campaign is still "
                                  "running): predict again", path)
            version = answer["version"]
            mean += answer["mean"]
            uncertainty += answer["uncertainty"]
            for member, values in answer["members"].items():
                members.setdefault(member, []).extend(values)
            extrapolation += [dict(e, point=e["point"] + offset) for e in answer["extrapolation"]]
        assert version is not None
        return Prediction(campaign=name, objective=objective, version=version, mean=_numbers(mean),
                          uncertainty=_numbers(uncertainty),
                          members={k: _numbers(v) for k, v in members.items()},
                          extrapolation=extrapolation)

    def events(self, name: Optional[str] = None, after: Optional[int] = None) -> Iterator[Event]:
        """The server's events as they happen, of the campaign `name` or of every campaign.

        Without `after` only new events follow; with it, every event after that id first (a campaign's
        ``last_event``, or the id of the last event seen). The generator ends when the server ends the
        stream (after 30 s by default) and never reconnects: call events(after=last.id) again to go on.
        The request is sent at the first next(); closing the generator (close(), leaving a for loop, or
        garbage) closes the connection, and the server frees the stream at once.
        """
        query: Dict[str, str] = {}
        if name is not None:
            query["campaign"] = name
        if after is not None:
            query["after"] = str(after)
        response = self._send("GET", "/api/events", query, accept="text/event-stream",
                              timeout=max(self.timeout, _STREAM_TIMEOUT_S))
        with response:
            try:
                yield from parse_events(response)
            except (OSError, http.client.HTTPException) as e:
                raise FsidoeError(None, f"the event stream broke: {e}", "/api/events") from None
            except ValueError as e:  # not UTF-8, or data that is not a JSON object
                raise FsidoeError(None, f"the event stream sent what is no event: {e}",
                                  "/api/events") from None

    # Writing (these need the token).

    def submit(self, campaign: Mapping[str, Any]) -> Dict[str, Any]:
        """Registers a campaign (as a campaign file holds it) and has the server start `fsidoe run` for it.

        Returns the campaign (as campaign() does) with ``runner``: whether one was started, and why not.
        Submitting the same definition again changes nothing; an invalid campaign raises FsidoeError 400
        with every issue in ``body["issues"]``, a name taken by another definition 409 with
        ``body["changed"]``.
        """
        return self._json("POST", "/api/campaigns", body=_encode(campaign, "the campaign"))

    def cancel(self, name: str) -> Dict[str, Any]:
        """Cancels the campaign: pending points cancelled, running solvers stopped."""
        return self._json("POST", _campaign_path(name) + "/cancel")

    def pause(self, name: str) -> Dict[str, Any]:
        """Pauses the campaign: no point starts until resume() (running ones run to their end)."""
        return self._json("POST", _campaign_path(name) + "/pause")

    def resume(self, name: str) -> Dict[str, Any]:
        """Resumes a paused campaign (a runner is started when none waits)."""
        return self._json("POST", _campaign_path(name) + "/resume")

    def retry(self, name: str, point: Optional[str] = None) -> List[Dict[str, Any]]:
        """Makes a failed, timed-out or cancelled point pending again, or without `point` every such point
        of the campaign, and has a runner run them. Returns the server's answer per point retried."""
        if point is not None:
            labels = [point]
        else:
            labels = sorted(p["id"] for state in ("failed", "timeout", "cancelled")
                            for p in self.points(name, state=state))
        return [self._json("POST", _point_path(name, label) + "/retry") for label in labels]

    # The HTTP underneath.

    def _server_predict_limit(self) -> int:
        if self._predict_limit is None:
            document = self._json("GET", "/api/openapi.json")
            try:
                schema = document["paths"][_PREDICT_ROUTE]["post"]["requestBody"]["content"][
                    "application/json"]["schema"]
                self._predict_limit = int(schema["properties"]["points"]["maxItems"])
            except (KeyError, TypeError, ValueError):
                raise FsidoeError(None, "the server's OpenAPI document gives no points.maxItems for "
                                  f"POST {_PREDICT_ROUTE}: give predict() a batch_size",
                                  "/api/openapi.json") from None
        return self._predict_limit

    def _batches(self, rows: List[Mapping[str, Any]], limit: int) -> Iterator[tuple]:
        """(index of the batch's first point, request body) for batches of at most `limit` points and
        max_body_bytes bytes."""
        head, tail = b'{"points":[', b"]}"
        batch: List[bytes] = []
        size = len(head) + len(tail)
        offset = 0
        for index, row in enumerate(rows):
            encoded = _encode(_plain(row, index), f"point {index}")
            if len(head) + len(encoded) + len(tail) > self.max_body_bytes:
                raise ValueError(f"point {index} alone is larger than max_body_bytes ({self.max_body_bytes})")
            if batch and (len(batch) == limit or size + 1 + len(encoded) > self.max_body_bytes):
                yield offset, head + b",".join(batch) + tail
                offset, batch, size = index, [], len(head) + len(tail)
            size += len(encoded) + (1 if batch else 0)
            batch.append(encoded)
        yield offset, head + b",".join(batch) + tail

    def _json(self, method: str, path: str, query: Optional[Mapping[str, str]] = None,
              body: Optional[bytes] = None) -> Any:
        with self._send(method, path, query, body=body) as response:
            try:
                text = response.read()
            except (OSError, http.client.HTTPException) as e:
                raise FsidoeError(None, f"{method} {path}: the answer broke off: {e}", path) from None
        try:
            return json.loads(text)
        except ValueError:
            raise FsidoeError(None, f"{method} {path}: the answer is not JSON: {text[:200]!r}",
                              path) from None

    def _send(self, method: str, path: str, query: Optional[Mapping[str, str]] = None,
              body: Optional[bytes] = None, accept: str = "application/json",
              timeout: Optional[float] = None) -> http.client.HTTPResponse:
        url = self.url + path + ("?" + urllib.parse.urlencode(query) if query else "")
        headers = {"Accept": accept}
        if body is not None:
            headers["Content-Type"] = "application/json"
        if self.token:
            headers["Authorization"] = f"Bearer {self.token}"
        request = urllib.request.Request(url, data=body, method=method, headers=headers)
        try:
            return self._opener.open(request, timeout=self.timeout if timeout is None else timeout)
        except urllib.error.HTTPError as e:
            with e:
                raise _server_error(e.code, e.read(), path) from None
        except urllib.error.URLError as e:
            raise FsidoeError(None, f"cannot reach {self.url}: {e.reason}", path) from None
        except (OSError, http.client.HTTPException) as e:
            raise FsidoeError(None, f"{method} {path}: {e}", path) from None


def _server_error(status: int, text: bytes, path: str) -> FsidoeError:
    """The server's {"error", "path"} body as an exception; a body of something else (a proxy's page)
    is quoted."""
    try:
        body = json.loads(text)
    except ValueError:
        body = None
    if isinstance(body, dict) and isinstance(body.get("error"), str):
        return FsidoeError(status, body["error"], str(body.get("path", path)), body)
    return FsidoeError(status, f"HTTP {status}: {text[:200].decode('utf-8', 'replace')}", path)


def _shifted(error: FsidoeError, offset: int) -> FsidoeError:
    """A batch's error with the point's index in the whole request (/points/5/St of the batch that
    starts at 100 is /points/105/St)."""
    parts = error.path.split("/")
    if offset == 0 or len(parts) < 3 or parts[1] != "points" or not parts[2].isdigit():
        return error
    parts[2] = str(int(parts[2]) + offset)
    path = "/".join(parts)
    return FsidoeError(error.status, error.error, path, dict(error.body, path=path))


def _rows(points: Points) -> List[Mapping[str, Any]]:
    """The points as a list of dicts, from rows, columns or a DataFrame."""
    if hasattr(points, "to_dict") and hasattr(points, "columns"):  # a pandas DataFrame
        return points.to_dict(orient="records")
    if isinstance(points, Mapping):
        names = list(points)
        columns = [points[n] for n in names]
        if any(isinstance(c, (str, bytes)) or not hasattr(c, "__len__") for c in columns):
            raise TypeError("predict: a dict of points holds one sequence of values per variable "
                            "(for a single point, pass [point])")
        lengths = {n: len(c) for n, c in zip(names, columns)}
        if len(set(lengths.values())) > 1:
            raise ValueError(f"predict: the columns differ in length: {lengths}")
        return [dict(zip(names, values)) for values in zip(*columns)]
    rows = list(points)
    for index, row in enumerate(rows):
        if not isinstance(row, Mapping):
            raise TypeError(f"predict: point {index} is a {type(row).__name__}, not a dict of variables")
    return rows


def _plain(row: Mapping[str, Any], index: int) -> Dict[str, Any]:
    """A point with numpy's numbers as Python floats; what is not a number goes as it is (the server
    names it)."""
    point = {}
    for name, value in row.items():
        if isinstance(value, numbers.Real) and not isinstance(value, bool):
            value = float(value)
            if not math.isfinite(value):
                raise ValueError(f"predict: point {index}: {name} is {value} "
                                 "(JSON carries finite numbers only)")
        point[str(name)] = value
    return point


def _encode(value: Any, what: str) -> bytes:
    try:
        return json.dumps(value, allow_nan=False, separators=(",", ":")).encode("utf-8")
    except (TypeError, ValueError) as e:
        raise ValueError(f"{what} cannot be sent as JSON: {e}") from None


def _numbers(values: List[Optional[float]]) -> Any:
    plain = [math.nan if v is None else float(v) for v in values]
    return _np.asarray(plain, dtype=float) if _np is not None else plain


def _pandas() -> Any:
    try:
        import pandas
    except ImportError:
        raise ImportError("as_frame=True needs pandas (Debian: apt-get install python3-pandas)") from None
    return pandas


def _quote(segment: str) -> str:
    return urllib.parse.quote(segment, safe="")


def _campaign_path(name: str) -> str:
    return "/api/campaigns/" + _quote(name)


def _point_path(name: str, point: str) -> str:
    return _campaign_path(name) + "/points/" + _quote(point)


def _is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False
