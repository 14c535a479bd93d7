#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
# A plain WebSocket client for the dashboard's tests (Python's standard library only):
#   ws_client.py status URL [ORIGIN]   the handshake's HTTP status (101 when accepted)
#   ws_client.py hold URL SECONDS      opens the stream and reads it for that long
#   ws_client.py stall URL SECONDS     opens the stream with a 4 KiB receive buffer and never
#                                      reads: a stalled browser. Prints the handshake status.
#   ws_client.py send URL TEXT         opens the stream, sends TEXT as one message, reads 1 s
# URL: ws://HOST:PORT/PATH. Every mode ends by itself.
import base64
import os
import socket
import sys
import time
import urllib.parse


def handshake(url, origin=None, small_buffer=False):
    u = urllib.parse.urlparse(url)
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    if small_buffer:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.settimeout(10)
    s.connect((u.hostname, u.port))
    key = base64.b64encode(os.urandom(16)).decode()
    lines = [f"GET {u.path or '/'} HTTP/1.1", f"Host: {u.hostname}:{u.port}", "Upgrade: websocket",
             "Connection: Upgrade", f"Sec-WebSocket-Key: {key}", "Sec-WebSocket-Version: 13"]
    if origin:
        lines.append(f"Origin: {origin}")
    s.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
    answer = b""
    while b"\r\n\r\n" not in answer:
        chunk = s.recv(1)
        if not chunk:
            break
        answer += chunk
    status = int(answer.split(b" ", 2)[1]) if answer.startswith(b"HTTP/1.1 ") else 0
    return s, status


def main():
    mode, url = sys.argv[1], sys.argv[2]
    if mode == "status":
        s, status = handshake(url, sys.argv[3] if len(sys.argv) > 3 else None)
        s.close()
        print(status)
    elif mode in ("hold", "stall"):
        seconds = float(sys.argv[3])
        s, status = handshake(url, small_buffer=(mode == "stall"))
        print(status, flush=True)
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            if mode == "hold":
                s.settimeout(max(0.1, end - time.monotonic()))
                try:
                    if not s.recv(65536):
                        break
                except socket.timeout:
                    break
            else:
                time.sleep(0.2)
        s.close()
    elif mode == "send":
        s, status = handshake(url)
        payload = sys.argv[3].encode()
        mask = os.urandom(4)
        assert len(payload) < 126
        s.sendall(bytes([0x81, 0x80 | len(payload)]) + mask +
                  bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))
        time.sleep(1)
        s.close()
        print(status)
    else:
        sys.exit("usage: ws_client.py status|hold|stall|send URL [ORIGIN|SECONDS|TEXT]")


if __name__ == "__main__":
    main()
