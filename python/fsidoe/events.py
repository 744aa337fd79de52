"""Server-sent events (the WHATWG HTML standard's text/event-stream), as /api/events sends them."""

import json
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, Iterator, Optional


@dataclass(frozen=True)
class Event:
    """One event of the store's event feed.

    Attributes:
        id: the event's id (increasing; resume after it with ``Client.events(after=id)``).
        kind: campaign_created, campaign_state, point_state, progress or surrogate_version.
        campaign: the campaign's name, None for an event of no campaign.
        data: the whole payload: ``id``, ``kind``, ``at`` (seconds since the epoch), ``campaign`` and the
            kind's own members (``point`` and ``state`` of a point_state, ``step`` of a progress, ...).
    """

    id: int
    kind: str
    campaign: Optional[str]
    data: Dict[str, Any] = field(default_factory=dict)


def parse_events(lines: Iterable[bytes]) -> Iterator[Event]:
    """The events in a stream's lines, each yielded once its blank line has arrived.

    Comments (the server's keep-alives) and ``retry:`` are skipped; an event without data is none (as an
    EventSource treats it). A ``data`` that is not a JSON object is a protocol error (ValueError).
    """
    kind, data, last_id = "", [], ""
    for raw in lines:
        line = raw.decode("utf-8").rstrip("\r\n")
        if not line:
            if data:
                yield _event(kind or "message", "\n".join(data), last_id)
            kind, data = "", []
            continue
        if line.startswith(":"):
            continue
        name, _, value = line.partition(":")
        if value.startswith(" "):
            value = value[1:]
        if name == "data":
            data.append(value)
        elif name == "event":
            kind = value
        elif name == "id":
            last_id = value
    # A stream cut in the middle of an event: that event is incomplete, and dropped as EventSource drops it.


def _event(kind: str, text: str, last_id: str) -> Event:
    payload = json.loads(text)
    if not isinstance(payload, dict):
        raise ValueError(f"event {last_id or '?'}: data is not a JSON object: {text[:200]}")
    campaign = payload.get("campaign")
    return Event(id=int(last_id) if last_id else int(payload.get("id", 0)), kind=kind,
                 campaign=campaign if isinstance(campaign, str) else None, data=payload)
