#!/usr/bin/env python3
"""Watches dodge-monitor's live view in a headless Chromium over the DevTools protocol.

    browser_watch.py CDP_PORT OUT_DIR TIMEOUT_S

Connects to the page Chromium has open (started with --remote-debugging-port=CDP_PORT on
127.0.0.1), reads what the page shows every 200 ms, saves OUT_DIR/during.png the first time the
page lists a robot declared dead and OUT_DIR/complete.png once its verdict says complete, then
prints what the page showed last as one JSON line and exits 0; exits 1 when TIMEOUT_S passes
first. Python's standard library only: the WebSocket client is the few lines the protocol needs.
"""

import base64
import json
import os
import socket
import struct
import sys
import time
import urllib.request

# What the page shows, read from its elements (monitor/web/index.html).
READ_PAGE = """JSON.stringify({
  connection: document.getElementById('connection').textContent,
  verdict: document.getElementById('verdict').textContent,
  coverage: document.getElementById('coverage').textContent,
  alive: document.getElementById('alive').textContent,
  robots: document.getElementById('robot-count').textContent,
  rows: document.querySelectorAll('#robots tbody tr').length,
  events: document.getElementById('events').textContent,
  latency_ms: document.getElementById('latency').textContent,
  updates: document.getElementById('messages').textContent
})"""


class DevTools:
    def __init__(self, url):
        host_port, path = url[len("ws://"):].split("/", 1)
        host, port = host_port.split(":")
        self.sock = socket.create_connection((host, int(port)), timeout=10)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET /{path} HTTP/1.1\r\nHost: {host_port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
        reply = b""
        while b"\r\n\r\n" not in reply:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise EOFError("DevTools closed during the handshake")
            reply += chunk
        head, self.buffer = reply.split(b"\r\n\r\n", 1)
        if b" 101 " not in head.split(b"\r\n")[0]:
            raise RuntimeError("DevTools refused the WebSocket: " + head.split(b"\r\n")[0].decode())
        self.next_id = 0

    def _send(self, text):
        data = text.encode()
        mask = os.urandom(4)
        n = len(data)
        header = bytes([0x81])
        if n < 126:
            header += bytes([0x80 | n])
        elif n < 65536:
            header += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            header += bytes([0x80 | 127]) + struct.pack(">Q", n)
        self.sock.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def _need(self, k):
        while len(self.buffer) < k:
            chunk = self.sock.recv(1 << 16)
            if not chunk:
                raise EOFError("DevTools closed the connection")
            self.buffer += chunk

    def _receive(self):
        message = b""
        while True:
            self._need(2)
            first, second = self.buffer[0], self.buffer[1]
            n, at = second & 0x7F, 2
            if n == 126:
                self._need(4)
                n, at = struct.unpack(">H", self.buffer[2:4])[0], 4
            elif n == 127:
                self._need(10)
                n, at = struct.unpack(">Q", self.buffer[2:10])[0], 10
            self._need(at + n)
            message += self.buffer[at:at + n]
            self.buffer = self.buffer[at + n:]
            if first & 0x80:
                return message.decode()

    def call(self, method, params):
        self.next_id += 1
        self._send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            reply = json.loads(self._receive())
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]


def page_socket(cdp_port, deadline):
    while time.time() < deadline:
        try:
            with urllib.request.urlopen(f"http://127.0.0.1:{cdp_port}/json/list", timeout=2) as r:
                pages = [p for p in json.load(r) if p.get("type") == "page"]
            if pages:
                return pages[0]["webSocketDebuggerUrl"]
        except OSError:
            pass
        time.sleep(0.2)
    raise TimeoutError("Chromium's DevTools did not list a page")


def screenshot(tools, path):
    data = tools.call("Page.captureScreenshot", {"format": "png"})["data"]
    with open(path, "wb") as f:
        f.write(base64.b64decode(data))


def main():
    cdp_port, out_dir, timeout_s = int(sys.argv[1]), sys.argv[2], float(sys.argv[3])
    deadline = time.time() + timeout_s
    os.makedirs(out_dir, exist_ok=True)
    tools = DevTools(page_socket(cdp_port, deadline))
    shown, saw_death = {}, False
    while time.time() < deadline:
        result = tools.call("Runtime.evaluate", {"expression": READ_PAGE, "returnByValue": True})["result"]
        if "value" not in result:  # the page is still loading: its elements are not there yet
            time.sleep(0.2)
            continue
        shown = json.loads(result["value"])
        if not saw_death and "declared dead" in shown["events"]:
            saw_death = True
            screenshot(tools, os.path.join(out_dir, "during.png"))
        if shown["verdict"].startswith("complete"):
            screenshot(tools, os.path.join(out_dir, "complete.png"))
            print(json.dumps(shown))
            return 0
        time.sleep(0.2)
    print(json.dumps(shown))
    return 1


if __name__ == "__main__":
    sys.exit(main())
