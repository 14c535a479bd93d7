#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
# A plain WebSocket client for the dashboard's tests (Python's standard library only):
#   ws_client.py status URL [ORIGIN] [SUBPROTOCOL]
#                                      the handshake's HTTP status (101 when accepted); an
#                                      empty ORIGIN sends none
#   ws_client.py hold URL SECONDS      opens the stream and reads it for that long
#   ws_client.py stall URL SECONDS     opens the stream with a 4 KiB receive buffer and never
#                                      reads: a stalled browser. Prints the handshake status.
#   ws_client.py send URL TEXT         opens the stream, sends TEXT as one message, reads 1 s
#   ws_client.py many URL N            N handshakes at once: prints how many were accepted (101)
#   ws_client.py pingflood URL N       opens the stream, sends N pings without reading: prints
#                                      "closed" when the server closes the connection within 5 s
#   ws_client.py sockets URL N SECONDS N TCP connections that never send a byte, held SECONDS:
#                                      prints how many the server closed at once
# URL: ws://HOST:PORT/PATH. Every mode ends by itself.
import base64
import os
import socket
import sys
import time
import urllib.parse


def handshake(url, origin=None, small_buffer=False, subprotocol=None):
    u = urllib.parse.urlparse(url)
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    if small_buffer:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.settimeout(10)
    s.connect((u.hostname, u.port))
    key = base64.b64encode(os.urandom(16)).decode()
    target = (u.path or "/") + (f"?{u.query}" if u.query else "")
    lines = [f"GET {target} HTTP/1.1", f"Host: {u.hostname}:{u.port}", "Upgrade: websocket",
             "Connection: Upgrade", f"Sec-WebSocket-Key: {key}", "Sec-WebSocket-Version: 13"]
    if origin:
        lines.append(f"Origin: {origin}")
    if subprotocol:
        lines.append(f"Sec-WebSocket-Protocol: {subprotocol}")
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
        s, status = handshake(url, sys.argv[3] if len(sys.argv) > 3 else None,
                              subprotocol=sys.argv[4] if len(sys.argv) > 4 else None)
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
    elif mode == "many":
        u = urllib.parse.urlparse(url)
        sockets = []
        for _ in range(int(sys.argv[3])):
            s = socket.create_connection((u.hostname, u.port), timeout=10)
            sockets.append(s)
        for s in sockets:  # every request out before any answer is read
            key = base64.b64encode(os.urandom(16)).decode()
            s.sendall((f"GET {u.path} HTTP/1.1\r\nHost: {u.hostname}:{u.port}\r\n"
                       "Upgrade: websocket\r\nConnection: Upgrade\r\n"
                       f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
        accepted = 0
        for s in sockets:
            try:
                accepted += s.recv(12).startswith(b"HTTP/1.1 101")
            except OSError:
                pass
        for s in sockets:
            s.close()
        print(accepted)
    elif mode == "pingflood":
        s, status = handshake(url)
        ping = bytes([0x89, 0x80]) + os.urandom(4)  # a masked ping without payload
        try:
            s.sendall(ping * int(sys.argv[3]))
        except OSError:
            pass
        s.settimeout(5)
        closed = False
        try:
            while True:
                data = s.recv(65536)
                if not data:
                    closed = True
                    break
                if b"too many pings" in data:
                    closed = True
                    break
        except OSError:
            closed = True
        print("closed" if closed else "open")
    elif mode == "sockets":
        u = urllib.parse.urlparse(url)
        sockets, refused = [], 0
        for _ in range(int(sys.argv[3])):
            try:
                sockets.append(socket.create_connection((u.hostname, u.port), timeout=5))
            except OSError:
                refused += 1
        time.sleep(1.5)  # the server accepts them one by one
        for s in sockets:
            s.setblocking(False)
            try:
                if s.recv(1) == b"":
                    refused += 1
            except BlockingIOError:
                pass
            except OSError:
                refused += 1
        print(refused, flush=True)
        time.sleep(float(sys.argv[4]))
        for s in sockets:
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
