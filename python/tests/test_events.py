"""The event-stream parser on streams written by hand, and the client against answers that break the API
(a stand-in server: the real one never sends them)."""

import http.server
import threading

import pytest

from fsidoe import Client, FsidoeError
from fsidoe.events import Event, parse_events


def lines(text):
    return [line.encode() for line in text.splitlines(keepends=True)]


def test_events_with_comments_retry_and_crlf():
    stream = lines("retry: 1000\n\n"
                   'id: 7\nevent: point_state\ndata: {"campaign": "c", "point": "p0001", "id": 7}\n\n'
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


class Broken(http.server.BaseHTTPRequestHandler):
    """What a proxy in front, or a server of another kind, might answer."""

    answers = {
        "/api/events": (200, "text/event-stream", b"id: 1\nevent: progress\ndata: [1]\n\n"),
        "/api/campaigns": (502, "text/html", b"<html>Bad Gateway</html>"),
        "/api/campaigns/c": (200, "application/json", b"<html>a login page</html>"),
    }

    def do_GET(self):
        status, kind, body = self.answers[self.path.split("?")[0]]
        self.send_response(status)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, *args):
        pass


@pytest.fixture
def broken_server():
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Broken)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


def test_answers_that_break_the_protocol_are_errors_without_status(broken_server):
    client = Client(broken_server)
    with pytest.raises(FsidoeError) as raised:
        next(client.events())
    assert (raised.value.status, raised.value.path) == (None, "/api/events")
    assert raised.value.error == ("the event stream sent what is no event: "
                                  "event 1: data is not a JSON object: [1]")

    with pytest.raises(FsidoeError) as raised:
        client.campaigns()
    assert (raised.value.status, raised.value.error, raised.value.path) == (
        502, "HTTP 502: <html>Bad Gateway</html>", "/api/campaigns")
    assert raised.value.body == {}

    with pytest.raises(FsidoeError) as raised:
        client.campaign("c")
    assert (raised.value.status, raised.value.path) == (None, "/api/campaigns/c")
    assert raised.value.error == "GET /api/campaigns/c: the answer is not JSON: b'<html>a login page</html>'"
