"""Starting and stopping a local rerun viewer (a native window or the web viewer), listening
on 127.0.0.1 only.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import time


def port_open(port: int, host: str = "127.0.0.1") -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.settimeout(0.2)
        return s.connect_ex((host, port)) == 0


def wait_for_port(port: int, proc: subprocess.Popen, timeout_s: float) -> bool:
    t_end = time.monotonic() + timeout_s
    while time.monotonic() < t_end:
        if port_open(port):
            return True
        if proc.poll() is not None:
            return False
        time.sleep(0.1)
    return False


def grpc_url(port: int) -> str:
    return f"rerun+http://127.0.0.1:{port}/proxy"


def stop_process_group(proc: subprocess.Popen) -> None:
    """Stop a process started here in a session of its own, and its children (its group)."""
    killpg = getattr(os, "killpg", None)  # POSIX; elsewhere the process alone
    for sig, fallback in ((signal.SIGTERM, proc.terminate),
                          (getattr(signal, "SIGKILL", signal.SIGTERM), proc.kill)):
        if proc.poll() is not None and killpg is None:
            return
        try:
            if killpg is None:
                raise OSError
            killpg(proc.pid, sig)
        except OSError:  # the group is gone already (or no process groups here)
            if proc.poll() is None:
                fallback()
        try:
            proc.wait(timeout=5.0)
            return
        except subprocess.TimeoutExpired:
            continue
