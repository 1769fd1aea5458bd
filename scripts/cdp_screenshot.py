#!/usr/bin/env python3
"""Screenshot of the page open in a headless Chromium, over its DevTools port (standard library only).

usage: cdp_screenshot.py DEVTOOLS_PORT OUT.png [WIDTH HEIGHT]

Without a size the page is captured as the browser window lays it out (--window-size).
"""
import base64
import json
import os
import socket
import struct
import sys
import time
import urllib.request


def page_websocket_url(port):
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/json") as response:
        targets = json.load(response)
    pages = [t for t in targets if t.get("type") == "page"]
    if not pages:
        sys.exit("cdp_screenshot: no page target in Chromium")
    return pages[0]["webSocketDebuggerUrl"]


class WebSocket:
    """The client half of RFC 6455, enough for DevTools: masked text frames out, unfragmented or fragmented in."""

    def __init__(self, url):
        rest = url.split("://", 1)[1]
        host_port, path = rest.split("/", 1)
        host, port = host_port.split(":")
        self.sock = socket.create_connection((host, int(port)), timeout=60)
        key = base64.b64encode(os.urandom(16)).decode()
        request = (
            f"GET /{path} HTTP/1.1\r\nHost: {host_port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
            f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n"
        )
        self.sock.sendall(request.encode())
        response = b""
        while b"\r\n\r\n" not in response:
            chunk = self.sock.recv(4096)
            if not chunk:
                sys.exit("cdp_screenshot: DevTools closed the connection during the handshake")
            response += chunk
        if b" 101 " not in response.split(b"\r\n", 1)[0]:
            sys.exit(f"cdp_screenshot: handshake refused: {response[:200]!r}")
        self.buffer = response.split(b"\r\n\r\n", 1)[1]

    def send(self, text):
        payload = text.encode()
        header = bytes([0x81])
        n = len(payload)
        if n < 126:
            header += bytes([0x80 | n])
        elif n < 65536:
            header += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            header += bytes([0x80 | 127]) + struct.pack(">Q", n)
        mask = os.urandom(4)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
        self.sock.sendall(header + mask + masked)

    def _read(self, n):
        while len(self.buffer) < n:
            chunk = self.sock.recv(1 << 20)
            if not chunk:
                sys.exit("cdp_screenshot: DevTools closed the connection")
            self.buffer += chunk
        out, self.buffer = self.buffer[:n], self.buffer[n:]
        return out

    def receive(self):
        message = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._read(8))[0]
            message += self._read(n)
            if b0 & 0x80:
                return message.decode()


def main():
    if len(sys.argv) not in (3, 5):
        sys.exit(__doc__)
    port, out = sys.argv[1], sys.argv[2]
    ws = WebSocket(page_websocket_url(port))
    next_id = 0

    def call(method, params=None):
        nonlocal next_id
        next_id += 1
        ws.send(json.dumps({"id": next_id, "method": method, "params": params or {}}))
        while True:
            reply = json.loads(ws.receive())
            if reply.get("id") == next_id:
                if "error" in reply:
                    sys.exit(f"cdp_screenshot: {method}: {reply['error']}")
                return reply["result"]

    if len(sys.argv) == 5:
        width, height = int(sys.argv[3]), int(sys.argv[4])
        call("Emulation.setDeviceMetricsOverride", {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})
        # The viewer lays out again after a resize; a capture right away misses the plots' lines.
        time.sleep(5)
    shot = call("Page.captureScreenshot", {"format": "png"})
    with open(out, "wb") as f:
        f.write(base64.b64decode(shot["data"]))
    print(f"cdp_screenshot: wrote {out}")


if __name__ == "__main__":
    main()
