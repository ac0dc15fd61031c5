"""What the Python test scripts share: named checks that print as they go and fail the
script at the end, and a free localhost port.

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "support"))
    from checks import check, finish, free_port
"""
import socket
import sys

failures = []


def check(ok, what):
    """Prints "ok" or "FAIL" with what was checked; a failure is remembered for finish()."""
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def finish():
    """Exits 1 naming how many checks failed, else says all passed."""
    if failures:
        sys.exit(f"{len(failures)} checks failed")
    print("all checks passed")


def free_port(kind=socket.SOCK_STREAM):
    """A port on 127.0.0.1 that nothing listens on now (TCP, or UDP with SOCK_DGRAM)."""
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def shared_trace(src, sub, name):
    """A recording of the shared corpus (../shared/traces beside the checkout, or
    $SKETCH_SHARED_TRACES), or None — after saying so — when it is not there; with
    SKETCH_REQUIRE_SHARED=1 its absence fails."""
    import os
    root = os.environ.get("SKETCH_SHARED_TRACES") or os.path.join(src, "..", "shared", "traces")
    path = os.path.join(root, sub, name)
    if os.path.exists(path):
        return path
    if os.environ.get("SKETCH_REQUIRE_SHARED") == "1":
        check(False, f"SKETCH_REQUIRE_SHARED=1 and {path} is not there")
    else:
        print(f"skipped: {path} is not there (the shared corpus)")
    return None
