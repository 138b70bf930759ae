"""The per-job side of warm jobs: hand one rule script to the warm server, wait, and exit with its status.

Run as ``python -I -S client.py SOCKET SCRIPT [USAGE_JSON]`` (standard library only, ~40 ms). It sends the
server its standard streams (as file descriptors), working folder, environment and script, and exits with the
script's exit status; where ``USAGE_JSON`` is given it writes the job's resource use there (peak RSS, CPU,
block I/O, from the server's ``wait4``) for Snakemake's benchmark record. Where the server cannot be reached
or declines the job (an environment its imports would not match), it says so in one line on stderr and becomes
the plain ``python SCRIPT`` by ``execv``: a warm job never fails for want of a server. If this process dies
(Snakemake stops the job), its connection closes and the server kills the job's process group.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import sys

MAX_MESSAGE = 1 << 22  # bytes: a request carries the job's environment


def send_message(sock: socket.socket, message: dict, fds: list[int] = ()) -> None:
    """One JSON line, with ``fds`` passed alongside (SCM_RIGHTS)."""
    data = json.dumps(message).encode() + b"\n"
    sent = socket.send_fds(sock, [data], list(fds)) if fds else sock.send(data)
    if sent < len(data):
        sock.sendall(data[sent:])


def receive_message(sock: socket.socket, maxfds: int = 0) -> tuple[dict | None, list[int]]:
    """The next JSON line and the file descriptors that came with it; (None, []) where the peer closed first."""
    chunks: list[bytes] = []
    fds: list[int] = []
    size = 0
    while True:
        if maxfds and not fds:
            data, got, _flags, _addr = socket.recv_fds(sock, 65536, maxfds)
            fds.extend(got)
        else:
            data = sock.recv(65536)
        if not data:
            for fd in fds:
                os.close(fd)
            return None, []
        chunks.append(data)
        size += len(data)
        if data.endswith(b"\n") or size > MAX_MESSAGE:
            return json.loads(b"".join(chunks)), fds


def _run_cold(script: str) -> None:
    """Become the plain ``python SCRIPT`` (this interpreter, without -I -S)."""
    os.execv(sys.executable, [sys.executable, script])


def main(argv: list[str]) -> int:
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # Ctrl-C ends the client quietly; the server then kills the job
    sock_path, script = argv[1], argv[2]
    usage_path = argv[3] if len(argv) > 3 else None
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        sock.connect(sock_path)
        send_message(sock, {"script": os.path.abspath(script), "cwd": os.getcwd(), "env": dict(os.environ)},
                     [0, 1, 2])
        reply, _ = receive_message(sock)
    except OSError:
        reply = {"declined": "the warm server is not there"}
    sock.close()
    if reply is None:
        print("warm jobs: the server stopped before the job ended", file=sys.stderr)
        return 1
    if "declined" in reply:
        print(f"warm jobs: this job runs cold ({reply['declined']})", file=sys.stderr, flush=True)
        _run_cold(script)
    if usage_path:
        with open(usage_path, "w") as fh:
            json.dump(reply["usage"], fh)
    if reply["signal"]:  # end as the job ended: killed by the same signal
        signal.signal(reply["signal"], signal.SIG_DFL)
        os.kill(os.getpid(), reply["signal"])
        return 128 + reply["signal"]
    return reply["exit"]


if __name__ == "__main__":
    sys.exit(main(sys.argv))
