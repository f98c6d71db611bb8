"""Layout drift: the ctypes mirrors against the Rust samples, as the helirig binary reports
them (`helirig wire-layout`: sizes and alignments as iceoryx2 records them, offsets from
`core::mem::offset_of!`, field types from `core::any::type_name`, iceoryx2 type names), and
the protocol's numbers (service names, event ids, service sizing) against the Python ones.

The binary comes from HELIRIG_BIN (`.ci/run` sets it to the one `cargo test` built).
"""

import ctypes
import json
import os
import subprocess

import iceoryx2 as iox2
import pytest

from helirig import logic, samples, wire

_SCALARS = {
    ctypes.c_uint64: "u64",
    ctypes.c_uint32: "u32",
    ctypes.c_uint8: "u8",
    ctypes.c_double: "f64",
}


@pytest.fixture(scope="module")
def rust():
    exe = os.environ.get("HELIRIG_BIN")
    if not exe:
        pytest.skip("skipped: HELIRIG_BIN (the helirig binary) not set; .ci/run sets it")
    out = subprocess.run([exe, "wire-layout"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def rust_type(t) -> str:
    """The Rust spelling of a ctypes field type, as `core::any::type_name` prints it."""
    if t in _SCALARS:
        return _SCALARS[t]
    if issubclass(t, ctypes.Array):
        return f"[{rust_type(t._type_)}; {t._length_}]"
    return "wire::samples::" + t.__name__


def test_every_sample_has_a_mirror_with_the_same_layout_and_type_name(rust):
    mirrors = {c.__name__: c for c in samples.ALL}
    assert [s["name"] for s in rust["samples"]] == list(mirrors), "same samples, same order"
    for s in rust["samples"]:
        c = mirrors[s["name"]]
        # What the iceoryx2 Python binding puts in the service's type details.
        assert iox2.get_type_name(c) == s["type_name"], s["name"]
        assert (ctypes.sizeof(c), ctypes.alignment(c)) == (s["size"], s["align"]), s["name"]
        fields = [(name, getattr(c, name).offset, getattr(c, name).size, rust_type(t))
                  for name, t in c._fields_]
        want = [(f["name"], f["offset"], f["size"], f["type"]) for f in s["fields"]]
        assert fields == want, s["name"]


def test_the_constants_are_the_rust_ones(rust):
    assert samples.WIRE_VERSION == rust["wire_version"]
    assert wire.WIRE_VERSION_KEY == rust["wire_version_key"]
    for name, value in rust["constants"].items():
        mine = logic.LIMIT_RAD if name == "INPUT_LIMIT_RAD" else getattr(samples, name)
        assert mine == value, name


def test_names_event_ids_and_sizing_are_the_rust_ones(rust):
    run = rust["example_run"]
    assert wire.prefix(run) == rust["prefix"]
    assert wire.NODE_SUBSCRIBER_BUFFER == rust["node_subscriber_buffer"]
    assert (wire.APPLIED_EVENT, wire.READY_BASE) == (rust["applied_event"], rust["ready_base"])
    assert [t["topic"] for t in rust["topics"]] == list(wire.TOPICS)
    for t in rust["topics"]:
        name = t["topic"]
        assert wire.topic_service(run, name) == t["service"]
        assert wire.event_id(name) == t["event_id"]
        mine = (wire.TOPIC_HISTORY, wire.TOPICS[name][1], wire.TOPIC_MAX_SUBSCRIBERS,
                wire.MAX_SUBSCRIBER_BUFFER, wire.TOPIC_MAX_NODES)
        theirs = (t["history"], t["max_publishers"], t["max_subscribers"],
                  t["max_subscriber_buffer"], t["max_nodes"])
        assert mine == theirs, name
    assert [r["role"] for r in rust["roles"]] == wire.ROLES
    for r in rust["roles"]:
        assert wire.wake_service(run, r["role"]) == r["wake"]
        assert wire.ready_event_id(r["role"]) == r["ready_event_id"]
    w = rust["wake"]
    assert (wire.WAKE_MAX_NOTIFIERS, wire.WAKE_MAX_LISTENERS, wire.WAKE_MAX_NODES) == (
        w["max_notifiers"], w["max_listeners"], w["max_nodes"])
