"""The event-stream parser on streams written by hand: what the server sends, and what the format allows."""

import pytest

from fsidoe.events import Event, parse_events


def lines(text):
    return [line.encode() for line in text.splitlines(keepends=True)]


def test_events_with_comments_retry_and_crlf():
    stream = lines("retry: 1000\n\n"
                   "id: 7\nevent: point_state\ndata: {\"campaign\": \"c\", \"point\": \"p0001\", \"id\": 7}\n\n"
                   ": keep-alive\n\n"
                   "id: 8\r\nevent: progress\r\ndata: {\"campaign\": null, \"step\": 3}\r\n\r\n")
    assert list(parse_events(stream)) == [
        Event(7, "point_state", "c", {"campaign": "c", "point": "p0001", "id": 7}),
        Event(8, "progress", None, {"campaign": None, "step": 3}),
    ]


def test_data_over_several_lines_is_joined_and_a_cut_event_dropped():
    stream = lines('id: 1\nevent: campaign_state\ndata: {"state":\ndata:"paused"}\n\n'
                   'id: 2\nevent: campaign_state\ndata: {"state": "active"}\n')
    assert list(parse_events(stream)) == [Event(1, "campaign_state", None, {"state": "paused"})]


def test_data_that_is_not_an_object_is_an_error():
    with pytest.raises(ValueError, match=r"^event 3: data is not a JSON object: \[1\]$"):
        list(parse_events(lines("id: 3\nevent: progress\ndata: [1]\n\n")))
