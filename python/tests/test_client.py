"""The client against a real `fsidoe serve` (conftest.py): reads, predictions, events, writes, errors."""

import itertools
import math
import os
import sys
import time
from pathlib import Path

import numpy
import pandas
import pytest

import fsidoe.client
from conftest import fault_campaign, wait_gone
from fsidoe import Client, FsidoeError, Prediction

DONE = "py-done"  # 10 training and 3 test points, every one done (conftest.seeded_store)


def thrust(st, h):  # the fault solver's
    return st * h * 1e3


def test_campaigns_lists_the_done_campaign(fault_server):
    listed = {c["name"]: c for c in fault_server.client().campaigns()}
    assert listed[DONE]["state"] == "active"
    assert listed[DONE]["counts"]["done"] == listed[DONE]["counts"]["total"] == 13


def test_campaign_has_its_spec_counts_and_last_event(fault_server):
    c = fault_server.client().campaign(DONE)
    assert c["spec"]["name"] == DONE
    assert [v["name"] for v in c["spec"]["variables"]] == ["St", "h_s_star"]
    assert c["counts"]["done"] == 13
    assert c["last_event"] > 0


def test_points_as_dicts_and_as_a_frame(fault_server):
    client = fault_server.client()
    rows = client.points(DONE)
    assert len(rows) == 13 and all(p["state"] == "done" for p in rows)
    p = rows[0]
    assert p["objectives"]["thrust"] == pytest.approx(thrust(p["physical"]["St"], p["physical"]["h_s_star"]))

    frame = client.points(DONE, as_frame=True)
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.index) == [r["id"] for r in rows]
    for column in ("state", "role", "physical.St", "physical.h_s_star", "objectives.thrust", "nondim.Re"):
        assert column in frame.columns, column
    expected = thrust(frame["physical.St"], frame["physical.h_s_star"])
    assert numpy.allclose(frame["objectives.thrust"], expected)


def test_points_filtered_by_state_and_role(fault_server):
    client = fault_server.client()
    assert len(client.points(DONE, role="test")) == 3
    assert len(client.points(DONE, state="done", role="train")) == 10
    assert client.points(DONE, state="failed") == []
    assert client.points(DONE, state="failed", as_frame=True).empty


def test_a_bad_filter_is_the_servers_400_naming_the_parameter(fault_server):
    with pytest.raises(FsidoeError) as raised:
        fault_server.client().points(DONE, state="finished")
    e = raised.value
    assert (e.status, e.path) == (400, "?state")
    assert e.error.startswith('unknown state "finished" (expected ')


def test_as_frame_without_pandas_says_what_to_install(fault_server, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas raises ImportError
    message = r"^as_frame=True needs pandas \(Debian: apt-get install python3-pandas\)$"
    with pytest.raises(ImportError, match=message):
        fault_server.client().points(DONE, as_frame=True)


def test_point_and_its_history(fault_server):
    client = fault_server.client()
    point = client.point(DONE, "p0001")
    assert point["id"] == "p0001" and point["state"] == "done"
    assert point["attempts"][0]["outcome"] == "done"
    columns = client.history(DONE, "p0001")
    assert "t" in columns and len(columns["t"]) > 1
    frame = client.history(DONE, "p0001", as_frame=True)
    assert list(frame["t"]) == columns["t"]


@pytest.mark.parametrize("call", [
    lambda c: c.campaign("nope"),
    lambda c: c.points("nope"),
    lambda c: c.validation("nope"),
    lambda c: c.predict("nope", "thrust", [{"St": 0.2, "h_s_star": 1e-3}], batch_size=10),
    lambda c: c.pause("nope"),
])
def test_an_unknown_campaign_raises_with_the_servers_message_and_path(fault_server, call):
    with pytest.raises(FsidoeError) as raised:
        call(fault_server.client())
    e = raised.value
    assert (e.status, e.error, e.path) == (404, 'no campaign "nope"', "/api/campaigns/nope")
    assert e.body == {"error": 'no campaign "nope"', "path": "/api/campaigns/nope"}
    assert str(e) == '404: no campaign "nope" (at /api/campaigns/nope)'


def test_a_campaign_name_is_quoted_into_the_url(fault_server):
    with pytest.raises(FsidoeError) as raised:
        fault_server.client().campaign("a b?c#d")
    assert (raised.value.status, raised.value.error) == (404, 'no campaign "a b?c#d"')


def grid(n):
    st = numpy.linspace(0.075, 0.4, n)
    h = numpy.geomspace(5.6e-4, 4.23e-3, n)
    S, H = numpy.meshgrid(st, h)
    return {"St": S.ravel(), "h_s_star": H.ravel()}


def test_predict_gives_numpy_means_and_uncertainties(fault_server):
    points = grid(5)
    p = fault_server.client().predict(DONE, "thrust", points)
    assert isinstance(p, Prediction)
    assert (p.campaign, p.objective, p.version) == (DONE, "thrust", 1)
    assert isinstance(p.mean, numpy.ndarray) and p.mean.shape == (25,)
    assert isinstance(p.uncertainty, numpy.ndarray) and p.uncertainty.shape == (25,)
    assert (p.uncertainty >= 0).all()
    assert set(p.members) >= {"KRG", "PRS"} and all(v.shape == (25,) for v in p.members.values())
    # The surrogate of 10 points of a smooth function: close to it over the box.
    exact = thrust(points["St"], points["h_s_star"])
    assert numpy.abs(p.mean - exact).max() < 0.25 * (exact.max() - exact.min())
    assert p.extrapolation == []


def test_predict_takes_rows_columns_and_frames_alike(fault_server):
    client = fault_server.client()
    columns = grid(3)
    rows = [{"St": s, "h_s_star": h} for s, h in zip(columns["St"], columns["h_s_star"])]
    by_columns = client.predict(DONE, "bending_deg", columns)
    by_rows = client.predict(DONE, "bending_deg", rows)
    by_frame = client.predict(DONE, "bending_deg", pandas.DataFrame(rows))
    assert numpy.array_equal(by_columns.mean, by_rows.mean)
    assert numpy.array_equal(by_columns.mean, by_frame.mean)
    # numpy's other scalars go as Python floats.
    single = {k: v.astype(numpy.float32) for k, v in columns.items()}
    assert numpy.allclose(client.predict(DONE, "bending_deg", single).mean, by_columns.mean, atol=1e-4)


def test_predict_batches_to_the_servers_limit_and_keeps_the_order(fault_server, monkeypatch):
    client = fault_server.client()
    assert client._server_predict_limit() == 100000  # from the server's OpenAPI document
    points = grid(6)  # 36 points
    whole = client.predict(DONE, "thrust", points)

    posts = []
    send = Client._send

    def counted(self, method, path, *args, **kwargs):
        if method == "POST":
            posts.append(path)
        return send(self, method, path, *args, **kwargs)

    monkeypatch.setattr(Client, "_send", counted)
    # Points outside the box, in different batches: their indices are the whole request's.
    points["St"][[4, 31]] = 0.5
    batched = client.predict(DONE, "thrust", points, batch_size=10)
    assert len(posts) == 4
    assert batched.extrapolation == [{"point": 4, "variables": ["St"]}, {"point": 31, "variables": ["St"]}]
    inside = [i for i in range(36) if i not in (4, 31)]
    assert numpy.allclose(batched.mean[inside], whole.mean[inside], rtol=0, atol=1e-12)
    assert numpy.allclose(batched.uncertainty[inside], whole.uncertainty[inside], rtol=0, atol=1e-12)
    for name, values in whole.members.items():
        assert numpy.allclose(batched.members[name][inside], values[inside], rtol=0, atol=1e-12)

    # The body limit splits too: one point is 34-40 bytes here, so 100 bytes hold two.
    posts.clear()
    small = Client(fault_server.url, max_body_bytes=100)
    assert numpy.array_equal(small.predict(DONE, "thrust", {k: v[:6] for k, v in points.items()}).mean,
                             batched.mean[:6])
    assert len(posts) == 3


def test_predict_without_numpy_gives_lists(fault_server, monkeypatch):
    monkeypatch.setattr(fsidoe.client, "_np", None)
    p = fault_server.client().predict(DONE, "n_fsi", [{"St": 0.2, "h_s_star": 1e-3},
                                                      {"St": 0.3, "h_s_star": 2e-3}])
    assert isinstance(p.mean, list) and len(p.mean) == 2 and all(isinstance(v, float) for v in p.mean)
    assert isinstance(p.uncertainty, list) and isinstance(p.members["KRG"], list)
    assert p.mean[1] > p.mean[0]  # n_fsi = 4 + St


def test_a_bad_predict_point_names_it_by_its_index_in_the_whole_request(fault_server):
    client = fault_server.client()
    points = [{"St": 0.2, "h_s_star": 1e-3}] * 7
    points[5] = {"St": "fast", "h_s_star": 1e-3}
    with pytest.raises(FsidoeError) as raised:
        client.predict(DONE, "thrust", points, batch_size=2)
    assert (raised.value.status, raised.value.error, raised.value.path) == (400, "expected a number",
                                                                            "/points/5/St")
    assert raised.value.body["path"] == "/points/5/St"

    with pytest.raises(FsidoeError) as raised:
        client.predict(DONE, "thrust", [{"St": 0.2}])
    assert (raised.value.status, raised.value.error, raised.value.path) == (400, "missing variable",
                                                                            "/points/0/h_s_star")
    with pytest.raises(FsidoeError) as raised:
        client.predict(DONE, "thrust", [{"St": 0.2, "h_s_star": 1e-3, "Re": 5}])
    assert (raised.value.error, raised.value.path) == ("unknown variable (expected St, h_s_star)",
                                                       "/points/0/Re")
    with pytest.raises(FsidoeError) as raised:
        client.predict(DONE, "lift", [{"St": 0.2, "h_s_star": 1e-3}])
    assert raised.value.status == 404
    assert raised.value.error == ('campaign "py-done" has no objective "lift" '
                                  "(thrust, bending_deg, twist_deg, n_fsi)")
    assert raised.value.path == "/api/campaigns/py-done/surrogates/lift"


def test_predict_refuses_locally_what_json_cannot_carry(fault_server):
    client = fault_server.client()
    nan = r"^predict: point 1: St is nan \(JSON carries finite numbers only\)$"
    with pytest.raises(ValueError, match=nan):
        client.predict(DONE, "thrust", {"St": [0.2, math.nan], "h_s_star": [1e-3, 1e-3]})
    with pytest.raises(ValueError, match=r"^predict: the columns differ in length: "):
        client.predict(DONE, "thrust", {"St": [0.2, 0.3], "h_s_star": [1e-3]})
    with pytest.raises(TypeError, match=r"for a single point, pass \[point\]"):
        client.predict(DONE, "thrust", {"St": 0.2, "h_s_star": 1e-3})
    with pytest.raises(ValueError, match=r"^predict: no points$"):
        client.predict(DONE, "thrust", [])


def test_predict_refuses_to_mix_surrogate_versions(fault_server, monkeypatch):
    client = fault_server.client()
    answers = []
    json_of = Client._json

    def refitted_between(self, method, path, *args, **kwargs):
        answer = json_of(self, method, path, *args, **kwargs)
        if method == "POST":  # as if a point had finished between the two batches
            answer["version"] += len(answers)
            answers.append(answer)
        return answer

    monkeypatch.setattr(Client, "_json", refitted_between)
    with pytest.raises(FsidoeError) as raised:
        client.predict(DONE, "thrust", grid(2), batch_size=2)
    assert raised.value.status is None
    assert raised.value.error == ("the surrogate of 'thrust' changed from version 1 to 2 between two "
                                  "batches (the campaign is still running): predict again")


def test_validation_of_every_objective_and_of_one(fault_server):
    client = fault_server.client()
    every = client.validation(DONE)
    assert [o["objective"] for o in every["objectives"]] == ["thrust", "bending_deg", "twist_deg", "n_fsi"]
    one = client.validation(DONE, objective="thrust")
    assert [o["objective"] for o in one["objectives"]] == ["thrust"]
    thrust_validation = one["objectives"][0]
    assert len(thrust_validation["test_points"]) == 3
    assert len(thrust_validation["training_points"]) == 10
    with pytest.raises(FsidoeError) as raised:
        client.validation(DONE, objective="lift")
    assert (raised.value.status, raised.value.path) == (404, "/api/campaigns/py-done/surrogates/lift")


def test_events_replay_after_an_id_and_close_cleanly(fault_server):
    client = fault_server.client()
    stream = client.events(DONE, after=0)
    first = list(itertools.islice(stream, 3))
    assert [e.id for e in first] == sorted(e.id for e in first)
    assert first[0].kind == "campaign_created" and first[0].campaign == DONE
    assert first[0].data["points"] == 13
    assert all(e.data["campaign"] == DONE and e.data["id"] == e.id for e in first)
    opened = sockets()
    stream.close()  # the connection closes; the server notices and frees the stream
    assert sockets() == opened - 1
    assert next(client.events(DONE, after=first[1].id)).id == first[2].id
    # Many streams opened and left: each is closed as its generator goes.
    for _ in range(20):
        for event in client.events(after=0):
            break
    assert client.campaign(DONE)["name"] == DONE


def sockets():
    """This process's open sockets."""
    fds = Path("/proc/self/fd")
    count = 0
    for fd in fds.iterdir():
        try:
            count += os.readlink(fd).startswith("socket:")
        except FileNotFoundError:  # the directory's own descriptor, gone
            pass
    return count


def test_events_of_an_unknown_campaign_raise_at_the_first_next(fault_server):
    stream = fault_server.client().events("nope")
    with pytest.raises(FsidoeError) as raised:
        next(stream)
    assert (raised.value.status, raised.value.error, raised.value.path) == (404, 'no campaign "nope"',
                                                                            "?campaign")


def test_a_missing_or_wrong_token_is_the_servers_401(fault_server):
    without = Client(fault_server.url)
    with pytest.raises(FsidoeError) as raised:
        without.pause(DONE)
    assert (raised.value.status, raised.value.path) == (401, "Authorization")
    assert raised.value.error == ('this endpoint needs "Authorization: Bearer TOKEN" '
                                  "(`fsidoe token` prints it)")
    wrong = Client(fault_server.url, token="0" * 64)
    for write in (lambda: wrong.submit(fault_campaign("py-never")), lambda: wrong.cancel(DONE),
                  lambda: wrong.resume(DONE), lambda: wrong.retry(DONE, "p0001")):
        with pytest.raises(FsidoeError) as raised:
            write()
        assert (raised.value.status, raised.value.error, raised.value.path) == (401, "wrong bearer token",
                                                                                "Authorization")
    # Reads need none; a wrong one is not looked at.
    assert wrong.campaign(DONE)["name"] == DONE
    assert "py-never" not in [c["name"] for c in fault_server.client().campaigns()]


def test_an_invalid_campaign_is_a_400_with_every_issue(fault_server):
    bad = fault_campaign("py-bad")
    bad["variables"][0]["min"] = 1.0  # above its max
    bad["objectives"] = []
    with pytest.raises(FsidoeError) as raised:
        fault_server.client().submit(bad)
    e = raised.value
    assert e.status == 400
    assert e.body["issues"][0] == {"error": e.error, "path": e.path}
    assert [i["path"] for i in e.body["issues"]] == ["/variables/0/max", "/objectives"]
    assert e.error == "must be > min (1.0)"


def test_a_taken_name_is_a_409_with_the_changed_paths(fault_server):
    changed = fault_campaign(DONE)
    changed["design"]["seed"] = 2
    with pytest.raises(FsidoeError) as raised:
        fault_server.client().submit(changed)
    assert (raised.value.status, raised.value.path) == (409, "/name")
    assert raised.value.body["changed"] == ["/design/seed"]


def wait_for(what, predicate, seconds=20.0):
    end = time.monotonic() + seconds
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def test_submit_watch_pause_resume_cancel_retry(fault_server):
    client = fault_server.client()
    release = fault_server.directory / "release"
    release.unlink(missing_ok=True)
    name = "py-lifecycle"
    posted = client.submit(fault_campaign(name, training=9, test=0, slots=1))
    assert posted["name"] == name and posted["counts"]["total"] == 9
    assert posted["runner"]["started"], posted["runner"]
    fault_server.runner_pids.append(posted["runner"]["pid"])
    assert client.submit(fault_campaign(name, training=9, test=0, slots=1))["counts"]["total"] == 9  # again

    # The first point starts and waits for the release file.
    running = next(e for e in client.events(name, after=posted["last_event"])
                   if e.kind == "point_state" and e.data["state"] == "running")
    assert running.campaign == name and running.data["point"] == "p0001"

    paused = client.pause(name)
    assert (paused["state"], paused["changed"]) == ("paused", True)
    assert client.pause(name)["changed"] is False
    resumed = client.resume(name)
    assert (resumed["state"], resumed["changed"]) == ("active", True)

    cancelled = client.cancel(name)
    assert cancelled["state"] == "cancelled" and cancelled["cancelled"] == 8
    wait_for("the running point stopped", lambda: client.campaign(name)["counts"]["cancelled"] == 9)
    wait_gone(posted["runner"]["pid"], 20)
    with pytest.raises(FsidoeError) as raised:
        client.pause(name)
    assert (raised.value.status, raised.value.path) == (409, f"/api/campaigns/{name}/pause")

    # One point, then every other one, pending again; released, all of them finish.
    one = client.retry(name, "p0001")
    assert [(a["point"], a["state"], a["campaign_state"]) for a in one] == [("p0001", "pending", "active")]
    if one[0]["runner"]["started"]:
        fault_server.runner_pids.append(one[0]["runner"]["pid"])
    with pytest.raises(FsidoeError) as raised:
        client.retry(name, "p0001")
    assert (raised.value.status, raised.value.path) == (409, f"/api/campaigns/{name}/points/p0001/retry")
    rest = client.retry(name)
    assert [a["point"] for a in rest] == [f"p{i:04d}" for i in range(2, 10)]
    fault_server.runner_pids += [a["runner"]["pid"] for a in rest if a["runner"]["started"]]
    after = client.campaign(name)["last_event"]
    release.touch()
    done = set()
    # The server ends a stream after 30 s; on a loaded machine the nine points may take longer: go on
    # after the last event seen, within an overall bound.
    deadline = time.monotonic() + 180
    while len(done) < 9 and time.monotonic() < deadline:
        for event in client.events(name, after=after):
            after = event.id
            if event.kind == "point_state" and event.data["state"] == "done":
                done.add(event.data["point"])
            if len(done) == 9:
                break
    assert client.campaign(name)["counts"]["done"] == 9


def test_an_unreachable_server_is_an_error_without_status():
    with pytest.raises(FsidoeError) as raised:
        Client("http://127.0.0.1:9", timeout=5).campaigns()
    assert raised.value.status is None
    assert raised.value.error.startswith("cannot reach http://127.0.0.1:9: ")
    assert raised.value.path == "/api/campaigns"


def test_a_url_that_is_not_http_is_refused():
    with pytest.raises(ValueError, match=r"expected http://HOST:PORT"):
        Client("127.0.0.1:8080")
